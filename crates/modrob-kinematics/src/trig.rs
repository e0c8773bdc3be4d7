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
    let exponent = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i64;
    let n = (x * INV_PIO2 + TOINT) - TOINT;
    let mut r = x - n * PIO2_1;
    let mut w = n * PIO2_1T;
    let mut y0 = r - w;
    let ex = exponent(x);
    if ex - exponent(y0) > 16 {
        // Cancellation: a second part of π/2 (good to 118 bits).
        (r, w, y0) = reduce_further(n, r, PIO2_2, PIO2_2T);
        if ex - exponent(y0) > 49 {
            // And a third (151 bits, every case).
            (r, w, y0) = reduce_further(n, r, PIO2_3, PIO2_3T);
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

// musl's `__rem_pio2` constants, by their bits: 2/π, and π/2 in three parts with
// their tails.
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
const PIO2_1T: f64 = f64::from_bits(0x3DD0_B461_1A62_6331);
const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
const PIO2_2T: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);
const PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
const PIO2_3T: f64 = f64::from_bits(0x397B_839A_2520_49C1);
/// Round to the nearest integer, ties to even, by `(x + TOINT) − TOINT` (musl's
/// `toint` trick: no libm call on baseline x86-64).
const TOINT: f64 = 1.5 / f64::EPSILON;

/// One more step of the Cody–Waite reduction of [`sin_cos`] near a multiple of π/2:
/// the remainder `r` of `x − n·π/2` so far, reduced by the next `part` of π/2 (with
/// its `tail`); the new remainder, its correction `w` and `y0 = r − w`.
#[inline(always)]
fn reduce_further(n: f64, r: f64, part: f64, tail: f64) -> (f64, f64, f64) {
    let t = r;
    let w = n * part;
    let r = t - w;
    let w = n * tail - ((t - r) - w);
    (r, w, r - w)
}

/// The most `f64` lanes of a SIMD register [`sin_cos_simd`] and the batch forward
/// kinematics ([`crate::batch`]) meet: eight, AVX-512's.
pub(crate) const MAX_LANES: usize = 8;

/// The lanes of `v`, in the first `S::F64_LANES` entries.
#[inline(always)]
pub(crate) fn lanes_of<S: pulp::Simd>(v: S::f64s) -> [f64; MAX_LANES] {
    let mut a = [0.0; MAX_LANES];
    a[..S::F64_LANES].copy_from_slice(bytemuck::cast_slice(std::slice::from_ref(&v)));
    a
}

/// The register of the first `S::F64_LANES` values of `a` (an unaligned load).
#[inline(always)]
pub(crate) fn simd_of<S: pulp::Simd>(a: &[f64]) -> S::f64s {
    bytemuck::pod_read_unaligned(bytemuck::cast_slice(&a[..S::F64_LANES]))
}

/// [`sin_cos`] of every lane of `x`, in SIMD registers (`pulp`'s safe vector
/// operations, for the batch forward kinematics, [`crate::batch`]): the same
/// reduction and kernels, branch-free (each lane's branch of [`sin_cos`] taken by
/// selection; the rare refinements near multiples of π/2 and the fallback beyond
/// `1e5` lane by lane). Every lane's result is [`sin_cos`]'s to the bit: the same
/// operations in the same order, no fused multiply-adds.
///
/// ```
/// use modrob_kinematics::trig::{sin_cos, sin_cos_simd};
/// let simd = pulp::Scalar::new();
/// for x in [0.3, -2.0, 1e-300, 7.5e5] {
///     let (s, c) = sin_cos_simd(simd, x);
///     assert_eq!((s.to_bits(), c.to_bits()), (sin_cos(x).0.to_bits(), sin_cos(x).1.to_bits()));
/// }
/// ```
// `!(|x| < 1e5)` counts NaN as out of range, as `sin_cos` does.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
#[inline(always)]
pub fn sin_cos_simd<S: pulp::Simd>(simd: S, x: S::f64s) -> (S::f64s, S::f64s) {
    let k = |v: f64| simd.splat_f64s(v);
    let (add, sub, mul) = (
        |a, b| simd.add_f64s(a, b),
        |a, b| simd.sub_f64s(a, b),
        |a, b| simd.mul_f64s(a, b),
    );
    let any = |m: S::m64s| simd.first_true_m64s(m) < S::F64_LANES;
    // `ex - exponent(y) > k` of `sin_cos` as `|y| < 2^(ex - 1023 - k)`: the binade
    // of `x` (its exponent bits) scaled by `2^-k`, a comparison of floats.
    let two_m16 = f64::from_bits((1023 - 16) << 52);
    let two_m49 = f64::from_bits((1023 - 49) << 52);
    let ax = simd.abs_f64s(x);
    // |x| ≤ π/4 takes the kernels directly: with n = 0 the reduction below is the
    // identity (r = y0 = x, y1 = 0) and no cancellation test passes.
    let rounded = sub(add(mul(x, k(INV_PIO2)), k(TOINT)), k(TOINT));
    let small = simd.less_than_or_equal_f64s(ax, k(std::f64::consts::FRAC_PI_4));
    let n = simd.select_f64s(small, k(0.0), rounded);
    let mut r = sub(x, mul(n, k(PIO2_1)));
    let mut w = mul(n, k(PIO2_1T));
    let mut y0 = sub(r, w);
    let binade = simd.transmute_f64s_u64s(simd.and_u64s(
        simd.transmute_u64s_f64s(x),
        simd.splat_u64s(0x7FF0_0000_0000_0000),
    ));
    if any(simd.less_than_f64s(simd.abs_f64s(y0), mul(binade, k(two_m16)))) {
        // Near a multiple of π/2 (rare): lane by lane, as `sin_cos` refines.
        let (nv, limit) = (lanes_of::<S>(n), lanes_of::<S>(binade));
        let (mut ra, mut wa, mut ya) = (lanes_of::<S>(r), lanes_of::<S>(w), lanes_of::<S>(y0));
        for i in 0..S::F64_LANES {
            if ya[i].abs() < limit[i] * two_m16 {
                (ra[i], wa[i], ya[i]) = reduce_further(nv[i], ra[i], PIO2_2, PIO2_2T);
                if ya[i].abs() < limit[i] * two_m49 {
                    (ra[i], wa[i], ya[i]) = reduce_further(nv[i], ra[i], PIO2_3, PIO2_3T);
                }
            }
        }
        (r, w, y0) = (simd_of::<S>(&ra), simd_of::<S>(&wa), simd_of::<S>(&ya));
    }
    let y1 = sub(sub(r, y0), w);
    // msun's `__kernel_sin` and `__kernel_cos` ([`kernel_sin`], [`kernel_cos`]).
    let z = mul(y0, y0);
    let zz = mul(z, z);
    let rs = add(
        add(k(SIN[1]), mul(z, add(k(SIN[2]), mul(z, k(SIN[3]))))),
        mul(mul(z, zz), add(k(SIN[4]), mul(z, k(SIN[5])))),
    );
    let v = mul(z, y0);
    let ks = sub(
        y0,
        sub(
            sub(mul(z, sub(mul(k(0.5), y1), mul(v, rs))), y1),
            mul(v, k(SIN[0])),
        ),
    );
    let rc = add(
        mul(z, add(k(COS[0]), mul(z, add(k(COS[1]), mul(z, k(COS[2])))))),
        mul(
            mul(zz, zz),
            add(k(COS[3]), mul(z, add(k(COS[4]), mul(z, k(COS[5]))))),
        ),
    );
    let hz = mul(k(0.5), z);
    let wc = sub(k(1.0), hz);
    let kc = add(
        wc,
        add(sub(sub(k(1.0), wc), hz), sub(mul(z, rc), mul(y0, y1))),
    );
    // The quadrant n mod 4 in floats: d = n − 4·round(n/4) ∈ {−2, …, 2}, then
    // q = d mod 4 ∈ {0, 1, 2, 3}.
    let d = sub(
        n,
        mul(k(4.0), sub(add(mul(n, k(0.25)), k(TOINT)), k(TOINT))),
    );
    let q = add(
        d,
        simd.select_f64s(simd.less_than_f64s(d, k(0.0)), k(4.0), k(0.0)),
    );
    // Odd quadrants swap sine and cosine; 2 and 3 negate the sine, 1 and 2 the
    // cosine (a product by −1 is the negation, to the bit).
    let odd = simd.equal_f64s(simd.abs_f64s(sub(q, k(2.0))), k(1.0));
    let a = simd.select_f64s(odd, kc, ks);
    let b = simd.select_f64s(odd, ks, kc);
    let neg_s = simd.greater_than_or_equal_f64s(q, k(2.0));
    let neg_c = simd.less_than_f64s(simd.abs_f64s(sub(q, k(1.5))), k(1.0));
    let mut s = mul(a, simd.select_f64s(neg_s, k(-1.0), k(1.0)));
    let mut c = mul(b, simd.select_f64s(neg_c, k(-1.0), k(1.0)));
    let inside = simd.less_than_f64s(ax, k(1e5));
    // Not below 1e5 (NaN included): the complement of `inside`.
    let every = simd.equal_f64s(k(0.0), k(0.0));
    if any(simd.xor_m64s(inside, every)) {
        let xv = lanes_of::<S>(x);
        let (mut sa, mut ca) = (lanes_of::<S>(s), lanes_of::<S>(c));
        for i in 0..S::F64_LANES {
            if !(xv[i].abs() < 1e5) {
                (sa[i], ca[i]) = xv[i].sin_cos();
            }
        }
        (s, c) = (simd_of::<S>(&sa), simd_of::<S>(&ca));
    }
    (s, c)
}

/// msun's `__kernel_sin` coefficients S1 … S6, by their bits.
const SIN: [f64; 6] = [
    f64::from_bits(0xBFC5_5555_5555_5549),
    f64::from_bits(0x3F81_1111_1110_F8A6),
    f64::from_bits(0xBF2A_01A0_19C1_61D5),
    f64::from_bits(0x3EC7_1DE3_57B1_FE7D),
    f64::from_bits(0xBE5A_E5E6_8A2B_9CEB),
    f64::from_bits(0x3DE5_D93A_5ACF_D57C),
];

/// msun's `__kernel_cos` coefficients C1 … C6, by their bits.
const COS: [f64; 6] = [
    f64::from_bits(0x3FA5_5555_5555_554C),
    f64::from_bits(0xBF56_C16C_16C1_5177),
    f64::from_bits(0x3EFA_01A0_19CB_1590),
    f64::from_bits(0xBE92_7E4F_809C_52AD),
    f64::from_bits(0x3E21_EE9E_BDB4_B1C4),
    f64::from_bits(0xBDA8_FAE9_BE88_38D4),
];

/// `sin(x + y)` for `|x + y| ≤ π/4`, `y` the tail of `x` (msun's `__kernel_sin`).
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let [s1, s2, s3, s4, s5, s6] = SIN;
    let z = x * x;
    let w = z * z;
    let r = s2 + z * (s3 + z * s4) + z * w * (s5 + z * s6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * s1)
}

/// `cos(x + y)` for `|x + y| ≤ π/4`, `y` the tail of `x` (msun's `__kernel_cos`).
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let [c1, c2, c3, c4, c5, c6] = COS;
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
