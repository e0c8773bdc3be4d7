//! Seeded sampling, specified here rather than borrowed from `rand`'s
//! distributions, so that a seed names the same numbers whatever `rand` release
//! the workspace builds with.
//!
//! The random starts of the IK ([`crate::ik::Starts`]) and the searches of
//! `modrob-task` draw their numbers from a ChaCha8 stream (`rand_chacha`, seeded by
//! `SeedableRng::seed_from_u64`) through these functions only. `rand` changes how
//! it maps the stream's words to ranges between releases (0.9 moved integer
//! ranges to Canon's method and to 32-bit words for small `usize` ranges, and
//! closed float ranges to another scale), which would move every seeded figure
//! without any change to the stream itself. The maps below are the ones the
//! published figures were computed with (those of `rand` 0.8, with `usize` ranges
//! taken in 64-bit words on every target):
//!
//! - [`fn@unit`]: the top 53 bits of one `next_u64`, times 2⁻⁵³: `[0, 1)`;
//! - [`bit`]: the sign bit of one `next_u32`;
//! - [`below`]: Lemire's widening multiply of one `next_u64` by `n`, redrawn while
//!   the low word exceeds `(n << n.leading_zeros()) - 1`: uniform on `0..n`;
//! - [`half_open`] and [`closed`]: the top 52 bits of one `next_u64` as a
//!   fraction `u` in `[0, 1 - 2⁻⁵²]`, mapped to `lo + u·scale`; for `[lo, hi)` the
//!   scale is `hi - lo` and a value that rounds to `hi` is redrawn; for `[lo, hi]`
//!   the scale is `(hi - lo) / (1 - 2⁻⁵²)`, lowered by ulps until the largest
//!   fraction lands at most on `hi`.
//!
//! ```
//! use modrob_kinematics::sample;
//! use rand::SeedableRng;
//! let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
//! let i = sample::below(&mut rng, 10);
//! let x = sample::closed(&mut rng, -1.0, 1.0);
//! assert!(i < 10 && (-1.0..=1.0).contains(&x));
//! ```

use rand::Rng;

/// The bits of 1.0: a 52-bit fraction `f` or-ed in gives `1 + f·2⁻⁵²`.
const ONE_BITS: u64 = 1023 << 52;

/// A fraction in `[0, 1 - 2⁻⁵²]` from the top 52 bits of one `next_u64`.
fn fraction52<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    f64::from_bits(ONE_BITS | (rng.next_u64() >> 12)) - 1.0
}

/// A uniform `f64` in `[0, 1)` with 53 random bits.
pub fn unit<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A fair coin.
pub fn bit<R: Rng + ?Sized>(rng: &mut R) -> bool {
    (rng.next_u32() as i32) < 0
}

/// A uniform integer in `0..n`.
///
/// # Panics
/// If `n == 0`.
pub fn below<R: Rng + ?Sized>(rng: &mut R, n: usize) -> usize {
    assert!(n > 0, "sample::below: the range 0..0 is empty");
    let range = n as u64;
    let zone = (range << range.leading_zeros()).wrapping_sub(1);
    loop {
        let wide = u128::from(rng.next_u64()) * u128::from(range);
        if wide as u64 <= zone {
            return (wide >> 64) as usize;
        }
    }
}

/// A uniform `f64` in `[lo, hi)`.
///
/// # Panics
/// If `lo < hi` fails or `hi - lo` is not finite.
pub fn half_open<R: Rng + ?Sized>(rng: &mut R, lo: f64, hi: f64) -> f64 {
    assert!(
        lo < hi,
        "sample::half_open: the range [{lo}, {hi}) is empty"
    );
    let scale = hi - lo;
    assert!(scale.is_finite(), "sample::half_open: range overflow");
    loop {
        let x = fraction52(rng) * scale + lo;
        if x < hi {
            return x;
        }
    }
}

/// A uniform `f64` in `[lo, hi]`.
///
/// # Panics
/// If `lo <= hi` fails or `hi - lo` is not finite.
pub fn closed<R: Rng + ?Sized>(rng: &mut R, lo: f64, hi: f64) -> f64 {
    assert!(lo <= hi, "sample::closed: the range [{lo}, {hi}] is empty");
    let max = f64::from_bits(ONE_BITS | (u64::MAX >> 12)) - 1.0;
    let mut scale = (hi - lo) / max;
    assert!(scale.is_finite(), "sample::closed: range overflow");
    while scale * max + lo > hi {
        scale = f64::from_bits(scale.to_bits() - 1);
    }
    fraction52(rng) * scale + lo
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// The first draws of seed 1, as `rand` 0.8 (with `rand_chacha` 0.3) drew
    /// them: the numbers the published figures were computed with.
    #[test]
    fn draws_of_a_seed_are_pinned() {
        let mut r = ChaCha8Rng::seed_from_u64(1);
        let got = (
            below(&mut r, 7),
            below(&mut r, 1000),
            bit(&mut r),
            unit(&mut r).to_bits(),
            closed(&mut r, -3.0, 2.5).to_bits(),
            half_open(&mut r, -3.0, 2.5).to_bits(),
        );
        assert_eq!(got, PINNED);
    }

    const PINNED: (usize, usize, bool, u64, u64, u64) = (
        2,
        80,
        false,
        4600640338852720138,
        4609787772113997044,
        4611741945598606206,
    );

    #[test]
    fn ranges_hold_at_their_ends() {
        let mut r = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..1000 {
            assert!(below(&mut r, 3) < 3);
            let x = closed(&mut r, 0.5, 0.5);
            assert_eq!(x, 0.5);
            let y = half_open(&mut r, -1e-300, 1e-300);
            assert!((-1e-300..1e-300).contains(&y));
            assert!((0.0..1.0).contains(&unit(&mut r)));
        }
    }
}
