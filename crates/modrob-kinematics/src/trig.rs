//! `(sin x, cos x)` for forward kinematics, ported from FreeBSD's msun / musl.
//!
//! Every joint rotation of the product of exponentials (5.8), (5.12) needs one sine
//! and cosine; in an IK iteration the platform's `sincos` (glibc saves and restores
//! the rounding mode) was a fifth of the time. This is musl's routine, inlined.
//! The `libm` crate has the same algorithm but was 1.2× slower here (not inlined
//! across crates; 29 ms against 24 ms for 10⁶ arguments in [−50, 50] on an AMD EPYC)
//! and differs from this port in the last bit at 212 of those 10⁶ arguments, which
//! would move printed figures; so the port stays, in a module of its own.

/// `(sin x, cos x)`, for the joint rotations of forward kinematics (5.8), (5.12):
/// the argument reduction and polynomial kernels of FreeBSD's msun and musl
/// (`__rem_pio2`'s Cody–Waite reduction by π/2 in three parts, `__sin`, `__cos`),
/// with errors below one ulp. Inlined, and without the rounding-mode save and
/// restore of glibc's `sincos`, which made it a fifth of the time of an IK
/// iteration. Arguments beyond `1e5` in magnitude, infinities and NaN go to
/// [`f64::sin_cos`].
///
/// ```
/// use modrob_kinematics::trig::sin_cos;
/// let (s, c) = sin_cos(2.0);
/// assert!((s - 2f64.sin()).abs() < 2e-16 && (c - 2f64.cos()).abs() < 2e-16);
/// assert_eq!(sin_cos(0.0), (0.0, 1.0));
/// assert!(sin_cos(f64::NAN).0.is_nan());
/// ```
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax <= std::f64::consts::FRAC_PI_4 {
        return (kernel_sin(x, 0.0), kernel_cos(x, 0.0));
    }
    // Not below 1e5: large, infinite or NaN.
    if ax.partial_cmp(&1e5) != Some(std::cmp::Ordering::Less) {
        return x.sin_cos();
    }
    // x = n π/2 + (y0 + y1), |y0 + y1| ≲ π/4 (musl's __rem_pio2, medium case; the
    // constants as musl gives them, by their bits: π/2 in three parts and tails).
    const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
    let pio2_1 = f64::from_bits(0x3FF9_21FB_5440_0000);
    let pio2_1t = f64::from_bits(0x3DD0_B461_1A62_6331);
    let pio2_2 = f64::from_bits(0x3DD0_B461_1A60_0000);
    let pio2_2t = f64::from_bits(0x3BA3_198A_2E03_7073);
    let pio2_3 = f64::from_bits(0x3BA3_198A_2E00_0000);
    let pio2_3t = f64::from_bits(0x397B_839A_2520_49C1);
    let exponent = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i64;
    // Round to the nearest integer, ties to even (musl's `toint` trick: no libm call
    // on baseline x86-64).
    const TOINT: f64 = 1.5 / f64::EPSILON;
    let n = (x * INV_PIO2 + TOINT) - TOINT;
    let mut r = x - n * pio2_1;
    let mut w = n * pio2_1t;
    let mut y0 = r - w;
    let ex = exponent(x);
    if ex - exponent(y0) > 16 {
        // Cancellation: a second part of π/2 (good to 118 bits).
        let t = r;
        w = n * pio2_2;
        r = t - w;
        w = n * pio2_2t - ((t - r) - w);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            // And a third (151 bits, every case).
            let t = r;
            w = n * pio2_3;
            r = t - w;
            w = n * pio2_3t - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    match (n as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// [`sin_cos`] of every lane of `x`: the same reduction and kernels lane by lane,
/// branch-free (each lane's branch of [`sin_cos`] taken by selection), so that the
/// compiler evaluates the lanes in SIMD registers, for the batch forward kinematics
/// ([`crate::batch`]). Every lane's result is [`sin_cos`]'s to the bit: the same
/// operations in the same order (no fused multiply-adds).
///
/// ```
/// use modrob_kinematics::trig::{sin_cos, sin_cos_lanes};
/// let x = [0.3, -2.0, 1e-300, 7.5e5];
/// let (s, c) = sin_cos_lanes(&x);
/// for i in 0..4 {
///     assert_eq!((s[i].to_bits(), c[i].to_bits()), (sin_cos(x[i]).0.to_bits(), sin_cos(x[i]).1.to_bits()));
/// }
/// ```
// Index loops over the lanes of several arrays at once are what the compiler
// vectorises; `!(|x| < 1e5)` counts NaN as out of range, as `sin_cos` does.
#[allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]
#[inline(always)]
pub fn sin_cos_lanes<const L: usize>(x: &[f64; L]) -> ([f64; L], [f64; L]) {
    const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
    const TOINT: f64 = 1.5 / f64::EPSILON;
    let pio2_1 = f64::from_bits(0x3FF9_21FB_5440_0000);
    let pio2_1t = f64::from_bits(0x3DD0_B461_1A62_6331);
    let pio2_2 = f64::from_bits(0x3DD0_B461_1A60_0000);
    let pio2_2t = f64::from_bits(0x3BA3_198A_2E03_7073);
    let pio2_3 = f64::from_bits(0x3BA3_198A_2E00_0000);
    let pio2_3t = f64::from_bits(0x397B_839A_2520_49C1);
    // `ex - exponent(y) > k` of `sin_cos` as `|y| < 2^(ex - 1023 - k)`: the binade
    // of `x` (its exponent bits) scaled by `2^-k`, a comparison of floats.
    let two_m16 = f64::from_bits((1023 - 16) << 52);
    let two_m49 = f64::from_bits((1023 - 49) << 52);
    let binade = |v: f64| f64::from_bits(v.to_bits() & 0x7FF0_0000_0000_0000);
    let mut n = [0.0; L];
    let (mut r, mut w, mut y0) = ([0.0; L], [0.0; L], [0.0; L]);
    let mut limit = [0.0; L];
    // Non-short-circuit `|` and selections of values, no branches: the loops
    // vectorise.
    let mut any_cancel = false;
    let mut any_large = false;
    for i in 0..L {
        let ax = x[i].abs();
        // |x| ≤ π/4 takes the kernels directly: with n = 0 the reduction below is
        // the identity (r = y0 = x, y1 = 0) and no cancellation test passes.
        let k = (x[i] * INV_PIO2 + TOINT) - TOINT;
        n[i] = if ax <= std::f64::consts::FRAC_PI_4 {
            0.0
        } else {
            k
        };
        r[i] = x[i] - n[i] * pio2_1;
        w[i] = n[i] * pio2_1t;
        y0[i] = r[i] - w[i];
        limit[i] = binade(x[i]);
        any_cancel |= y0[i].abs() < limit[i] * two_m16;
        any_large |= !(ax < 1e5);
    }
    if any_cancel {
        // Near a multiple of π/2 (rare): lane by lane, as `sin_cos` refines.
        for i in 0..L {
            if y0[i].abs() < limit[i] * two_m16 {
                let t = r[i];
                w[i] = n[i] * pio2_2;
                r[i] = t - w[i];
                w[i] = n[i] * pio2_2t - ((t - r[i]) - w[i]);
                y0[i] = r[i] - w[i];
                if y0[i].abs() < limit[i] * two_m49 {
                    let t = r[i];
                    w[i] = n[i] * pio2_3;
                    r[i] = t - w[i];
                    w[i] = n[i] * pio2_3t - ((t - r[i]) - w[i]);
                    y0[i] = r[i] - w[i];
                }
            }
        }
    }
    let (mut ks, mut kc) = ([0.0; L], [0.0; L]);
    for i in 0..L {
        let y1 = (r[i] - y0[i]) - w[i];
        ks[i] = kernel_sin(y0[i], y1);
        kc[i] = kernel_cos(y0[i], y1);
    }
    let (mut s, mut c) = ([0.0; L], [0.0; L]);
    for i in 0..L {
        // The quadrant n mod 4 in floats: d = n − 4·round(n/4) ∈ {−2, …, 2}, then
        // q = d mod 4 ∈ {0, 1, 2, 3}.
        let d = n[i] - 4.0 * ((n[i] * 0.25 + TOINT) - TOINT);
        let q = d + if d < 0.0 { 4.0 } else { 0.0 };
        // Odd quadrants swap sine and cosine; 2 and 3 negate the sine, 1 and 2 the
        // cosine (a product by −1 is the negation, to the bit).
        let odd = (q - 2.0).abs() == 1.0;
        let a = if odd { kc[i] } else { ks[i] };
        let b = if odd { ks[i] } else { kc[i] };
        s[i] = a * if q >= 2.0 { -1.0 } else { 1.0 };
        c[i] = b * if (q - 1.5).abs() < 1.0 { -1.0 } else { 1.0 };
    }
    if any_large {
        for i in 0..L {
            if !(x[i].abs() < 1e5) {
                (s[i], c[i]) = x[i].sin_cos();
            }
        }
    }
    (s, c)
}

/// `sin(x + y)` for `|x + y| ≤ π/4`, `y` the tail of `x` (msun's `__kernel_sin`).
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let s1 = f64::from_bits(0xBFC5_5555_5555_5549);
    let s2 = f64::from_bits(0x3F81_1111_1110_F8A6);
    let s3 = f64::from_bits(0xBF2A_01A0_19C1_61D5);
    let s4 = f64::from_bits(0x3EC7_1DE3_57B1_FE7D);
    let s5 = f64::from_bits(0xBE5A_E5E6_8A2B_9CEB);
    let s6 = f64::from_bits(0x3DE5_D93A_5ACF_D57C);
    let z = x * x;
    let w = z * z;
    let r = s2 + z * (s3 + z * s4) + z * w * (s5 + z * s6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * s1)
}

/// `cos(x + y)` for `|x + y| ≤ π/4`, `y` the tail of `x` (msun's `__kernel_cos`).
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let c1 = f64::from_bits(0x3FA5_5555_5555_554C);
    let c2 = f64::from_bits(0xBF56_C16C_16C1_5177);
    let c3 = f64::from_bits(0x3EFA_01A0_19CB_1590);
    let c4 = f64::from_bits(0xBE92_7E4F_809C_52AD);
    let c5 = f64::from_bits(0x3E21_EE9E_BDB4_B1C4);
    let c6 = f64::from_bits(0xBDA8_FAE9_BE88_38D4);
    let z = x * x;
    let w = z * z;
    let r = z * (c1 + z * (c2 + z * c3)) + w * w * (c4 + z * (c5 + z * c6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The msun kernels against the platform's `sin_cos` within 1.5 ulp of 1 (the
    /// argument is an angle; below π/4 also relative to the value), over the joint
    /// range, far turns, the edges of every reduction quadrant, near multiples of
    /// π/2 (where the reduction cancels) and the fallback range.
    #[test]
    fn sin_cos_matches_the_platform() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut xs: Vec<f64> = Vec::new();
        for scale in [1e-9, 0.5, 0.785, 4.0, 40.0, 4e3, 9e4, 2e5] {
            xs.extend((0..20_000).map(|_| (2.0 * next() - 1.0) * scale));
        }
        for k in -200..=200 {
            let m = k as f64 * std::f64::consts::FRAC_PI_2;
            for d in [0.0, 1e-12, -1e-12, 1e-300, 0.785, -0.785] {
                xs.push(m + d);
            }
            xs.push(f64::from_bits(m.to_bits() + 1));
        }
        for &x in &xs {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            let tol_s = 1.5 * f64::EPSILON * if x.abs() <= 0.785 { s0.abs() } else { 1.0 };
            assert!(
                (s - s0).abs() <= tol_s.max(f64::MIN_POSITIVE),
                "sin {x:e}: {s:e} against {s0:e}"
            );
            assert!(
                (c - c0).abs() <= 1.5 * f64::EPSILON,
                "cos {x:e}: {c:e} against {c0:e}"
            );
        }
        for x in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan());
        }
    }
}
