//! Order-free summaries of Ψ (eq. 6.5) over a set of configurations: what the
//! exhaustive search reports (its best configuration, the count, the mean and largest
//! Ψ), and, on request, the `K` best configurations and a histogram of Ψ.
//!
//! Every part is a *mergeable* summary: summarising a set in any order, or
//! summarising its parts and merging them in any order, gives the same value bit for
//! bit. The sum behind the mean is exact ([`ExactSum`], a superaccumulator over the
//! f64 bits, rounded once at the end); the top `K` is taken in a strict total order;
//! the histogram's bins are powers of two wide, chosen from the largest value alone
//! ([`PsiHistogram`]); and the best configuration, the least configuration whose Ψ
//! equals the largest within [`crate::tolerance::FITNESS_EQUAL`], is chosen from
//! candidates that every part keeps with a margin ([`BestCandidates`]). The
//! one-process exhaustive search and the sharded one (`modrob-dist`) both finish
//! with [`Summary`], so their outputs are equal whatever the number of workers.

use super::{pick_best, GenerationStats};
use crate::space::Configuration;
use crate::tolerance::FITNESS_EQUAL;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

/// The most configurations `--top` keeps.
pub const MAX_TOP: usize = 100_000;

/// The most bins of a Ψ histogram.
pub const MAX_BINS: usize = 100_000;

/// What a [`Summary`] keeps besides its counts: the `top` best configurations and a
/// histogram of `bins` bins (0: none).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SummaryShape {
    /// How many of the best configurations are kept.
    pub top: usize,
    /// Bins of the Ψ histogram (0: no histogram).
    pub bins: usize,
}

impl SummaryShape {
    /// The shape, refused past [`MAX_TOP`] or [`MAX_BINS`].
    pub fn new(top: usize, bins: usize) -> Result<SummaryShape, String> {
        if top > MAX_TOP {
            return Err(format!(
                "--top {top}: at most {MAX_TOP} configurations (MAX_TOP)"
            ));
        }
        if bins > MAX_BINS {
            return Err(format!(
                "--histogram {bins}: at most {MAX_BINS} bins (MAX_BINS)"
            ));
        }
        Ok(SummaryShape { top, bins })
    }
}

/// 32-bit digits of an [`ExactSum`]; digit 0 weighs 2⁻¹⁰⁷⁴ (the least subnormal), and
/// 68 digits hold 2⁶⁴ values of the largest magnitude.
const DIGITS: usize = 68;

/// Values added between two carry propagations (each digit then stays below 2⁶²).
const NORMALISE_EVERY: u32 = 1 << 30;

/// The exact sum of f64 values: a fixed-point integer in units of 2⁻¹⁰⁷⁴ wide enough
/// for any finite value (a superaccumulator), so that additions are exact and
/// associative and [`ExactSum::value`] rounds once, to the nearest f64 (ties to even).
/// Infinities and NaNs are kept aside and give the IEEE sum's infinity or NaN.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(try_from = "ExactSumWire", into = "ExactSumWire")]
pub struct ExactSum {
    digits: [i64; DIGITS],
    pending: u32,
    nan: bool,
    plus_infinity: bool,
    minus_infinity: bool,
}

/// An [`ExactSum`] as it travels and is stored: its normalised non-zero digits.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExactSumWire {
    digits: Vec<(u8, i64)>,
    nan: bool,
    plus_infinity: bool,
    minus_infinity: bool,
}

impl Default for ExactSum {
    fn default() -> Self {
        ExactSum {
            digits: [0; DIGITS],
            pending: 0,
            nan: false,
            plus_infinity: false,
            minus_infinity: false,
        }
    }
}

impl PartialEq for ExactSum {
    fn eq(&self, other: &Self) -> bool {
        let (mut a, mut b) = (self.clone(), other.clone());
        a.normalise();
        b.normalise();
        a.digits == b.digits
            && (a.nan, a.plus_infinity, a.minus_infinity)
                == (b.nan, b.plus_infinity, b.minus_infinity)
    }
}

impl From<ExactSum> for ExactSumWire {
    fn from(mut s: ExactSum) -> Self {
        s.normalise();
        ExactSumWire {
            digits: s
                .digits
                .iter()
                .enumerate()
                .filter(|(_, &d)| d != 0)
                .map(|(i, &d)| (i as u8, d))
                .collect(),
            nan: s.nan,
            plus_infinity: s.plus_infinity,
            minus_infinity: s.minus_infinity,
        }
    }
}

impl TryFrom<ExactSumWire> for ExactSum {
    type Error = String;
    fn try_from(w: ExactSumWire) -> Result<Self, String> {
        let mut s = ExactSum {
            nan: w.nan,
            plus_infinity: w.plus_infinity,
            minus_infinity: w.minus_infinity,
            ..ExactSum::default()
        };
        for (i, d) in w.digits {
            let i = usize::from(i);
            let ok = if i + 1 < DIGITS {
                (0..1 << 32).contains(&d)
            } else {
                i < DIGITS && d.abs() < 1 << 32
            };
            if !ok {
                return Err(format!("digit {i} = {d} of an exact sum is out of range"));
            }
            s.digits[i] = d;
        }
        Ok(s)
    }
}

impl ExactSum {
    /// Adds `x` exactly.
    pub fn add(&mut self, x: f64) {
        if x.is_nan() {
            self.nan = true;
            return;
        }
        if x.is_infinite() {
            if x > 0.0 {
                self.plus_infinity = true;
            } else {
                self.minus_infinity = true;
            }
            return;
        }
        if x == 0.0 {
            return;
        }
        let bits = x.to_bits();
        let negative = bits >> 63 == 1;
        let exponent = ((bits >> 52) & 0x7ff) as u32;
        let fraction = bits & ((1 << 52) - 1);
        // x = ±m · 2^(s − 1074)
        let (m, s) = if exponent == 0 {
            (fraction, 0)
        } else {
            (fraction | 1 << 52, exponent - 1)
        };
        let at = (s / 32) as usize;
        let wide = u128::from(m) << (s % 32);
        for k in 0..3 {
            let d = ((wide >> (32 * k)) & 0xffff_ffff) as i64;
            if negative {
                self.digits[at + k] -= d;
            } else {
                self.digits[at + k] += d;
            }
        }
        self.pending += 1;
        if self.pending >= NORMALISE_EVERY {
            self.normalise();
        }
    }

    /// Adds another exact sum.
    pub fn merge(&mut self, other: &ExactSum) {
        let mut o = other.clone();
        o.normalise();
        self.normalise();
        for (a, b) in self.digits.iter_mut().zip(o.digits) {
            *a += b;
        }
        self.nan |= o.nan;
        self.plus_infinity |= o.plus_infinity;
        self.minus_infinity |= o.minus_infinity;
        self.normalise();
    }

    /// Propagates carries: every digit but the last in [0, 2³²), the last signed.
    fn normalise(&mut self) {
        let mut carry = 0i64;
        for d in self.digits.iter_mut().take(DIGITS - 1) {
            let v = *d + carry;
            *d = v & 0xffff_ffff;
            carry = v >> 32;
        }
        self.digits[DIGITS - 1] += carry;
        self.pending = 0;
    }

    /// The sum rounded to the nearest f64 (ties to even); ±∞ past the largest f64, NaN
    /// if a NaN or both infinities were added.
    pub fn value(&self) -> f64 {
        if self.nan || (self.plus_infinity && self.minus_infinity) {
            return f64::NAN;
        }
        if self.plus_infinity {
            return f64::INFINITY;
        }
        if self.minus_infinity {
            return f64::NEG_INFINITY;
        }
        let mut s = self.clone();
        s.normalise();
        let negative = s.digits[DIGITS - 1] < 0;
        if negative {
            for d in s.digits.iter_mut() {
                *d = -*d;
            }
            s.normalise();
        }
        // The magnitude's digits, each in [0, 2³²) (the last is below 2⁶ here).
        let digits: Vec<u64> = s.digits.iter().map(|&d| d as u64).collect();
        let magnitude = round_fixed(&digits);
        if negative {
            -magnitude
        } else {
            magnitude
        }
    }
}

/// Bit `i` of the little-endian 32-bit digits.
fn bit(digits: &[u64], i: usize) -> u64 {
    (digits[i / 32] >> (i % 32)) & 1
}

/// The non-negative fixed-point number `digits` (32-bit digits, units of 2⁻¹⁰⁷⁴)
/// rounded to the nearest f64, ties to even.
fn round_fixed(digits: &[u64]) -> f64 {
    let Some(top) = digits.iter().rposition(|&d| d != 0) else {
        return 0.0;
    };
    let length = 32 * top + (64 - digits[top].leading_zeros() as usize);
    if length <= 53 {
        let n = digits[0] | digits.get(1).map_or(0, |d| d << 32);
        // exact: n < 2⁵³ and n · 2⁻¹⁰⁷⁴ is representable
        return n as f64 * f64::from_bits(1);
    }
    let low = length - 53;
    let mut mantissa = 0u64;
    for i in (low..length).rev() {
        mantissa = mantissa << 1 | bit(digits, i);
    }
    let round = bit(digits, low - 1) == 1;
    let sticky = (0..low - 1).any(|i| bit(digits, i) == 1);
    let mut length = length;
    if round && (sticky || mantissa & 1 == 1) {
        mantissa += 1;
        if mantissa == 1 << 53 {
            mantissa >>= 1;
            length += 1;
        }
    }
    // value = mantissa · 2^(length − 53 − 1074), mantissa in [2⁵², 2⁵³)
    let biased = length as u64 - 52;
    if biased >= 2047 {
        return f64::INFINITY;
    }
    f64::from_bits(biased << 52 | (mantissa & ((1 << 52) - 1)))
}

/// A positive finite f64 as `m · 2^e` with `m` an integer below 2⁵³.
fn integer_and_exponent(v: f64) -> (u64, i32) {
    let bits = v.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    if exponent == 0 {
        (fraction, -1074)
    } else {
        (fraction | 1 << 52, exponent - 1075)
    }
}

/// A histogram of Ψ whose bins are decided by the values alone, so that it merges in
/// any order: Ψ = 0 counted apart (`zero`: no configuration of Ψ > 0 reaches every
/// point), Ψ > 0 in `bins` bins `[i·w, (i+1)·w)` of width `w = 2^width_log2`, the
/// least power of two for which the largest Ψ falls in the last bin or before it;
/// anything else (negative, infinite, NaN) counted as `other`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct PsiHistogram {
    /// Configurations with Ψ = 0.
    pub zero: u64,
    /// Configurations with a negative, infinite or NaN Ψ.
    pub other: u64,
    /// `log2` of the bin width (`None` until a Ψ > 0 is counted).
    pub width_log2: Option<i32>,
    /// Configurations per bin (`bins` of them once a Ψ > 0 is counted).
    pub counts: Vec<u64>,
    bins: usize,
}

impl PsiHistogram {
    /// An empty histogram of `bins` bins.
    pub fn new(bins: usize) -> PsiHistogram {
        PsiHistogram {
            zero: 0,
            other: 0,
            width_log2: None,
            counts: Vec::new(),
            bins,
        }
    }

    /// The number of bins.
    pub fn bins(&self) -> usize {
        self.bins
    }

    /// The bin width (2^width_log2), 0 when nothing positive was counted (or the
    /// width is below the least f64).
    pub fn width(&self) -> f64 {
        self.width_log2.map_or(0.0, pow2)
    }

    /// `⌊v / 2^j⌋` if it is a bin (below `bins`).
    fn bin(&self, v: f64, j: i32) -> Option<usize> {
        let (m, e) = integer_and_exponent(v);
        let d = j - e;
        let q: u128 = if d >= 0 {
            if d >= 64 {
                0
            } else {
                u128::from(m >> d)
            }
        } else if -d >= 64 {
            return None;
        } else {
            u128::from(m) << (-d)
        };
        (q < self.bins as u128).then_some(q as usize)
    }

    /// The least `j` at which `v` falls in a bin.
    fn least_width(&self, v: f64) -> i32 {
        let (_, e) = integer_and_exponent(v);
        let mut j = e + 64;
        while self.bin(v, j - 1).is_some() {
            j -= 1;
        }
        j
    }

    /// Widens the bins to `2^j` (merging neighbours).
    fn widen(&mut self, j: i32) {
        let Some(old) = self.width_log2 else {
            self.width_log2 = Some(j);
            self.counts = vec![0; self.bins];
            return;
        };
        if j <= old {
            return;
        }
        let d = (j - old) as u32;
        let mut counts = vec![0; self.bins];
        for (i, c) in self.counts.iter().enumerate() {
            let to = if d >= usize::BITS { 0 } else { i >> d };
            counts[to] += c;
        }
        self.counts = counts;
        self.width_log2 = Some(j);
    }

    /// Counts `v`.
    pub fn add(&mut self, v: f64) {
        if self.bins == 0 {
            return;
        }
        if v == 0.0 {
            self.zero += 1;
            return;
        }
        if !(v > 0.0 && v.is_finite()) {
            self.other += 1;
            return;
        }
        let at = match self.width_log2.and_then(|j| self.bin(v, j)) {
            Some(i) => i,
            None => {
                let j = self.least_width(v);
                self.widen(j);
                self.bin(v, j).unwrap_or(self.bins - 1)
            }
        };
        self.counts[at] += 1;
    }

    /// Adds another histogram of as many bins.
    pub fn merge(&mut self, other: &PsiHistogram) -> Result<(), String> {
        if other.bins != self.bins {
            return Err(format!(
                "a histogram of {} bins cannot be merged into one of {}",
                other.bins, self.bins
            ));
        }
        if let Some(j) = other.width_log2 {
            if other.counts.len() != self.bins {
                return Err(format!(
                    "a histogram of {} bins has {} counts",
                    other.bins,
                    other.counts.len()
                ));
            }
            let mut o = other.clone();
            let target = self.width_log2.map_or(j, |s| s.max(j));
            o.widen(target);
            self.widen(target);
            for (a, b) in self.counts.iter_mut().zip(&o.counts) {
                *a += b;
            }
        }
        self.zero += other.zero;
        self.other += other.other;
        Ok(())
    }
}

/// `2^j` as an f64 (0 below the least subnormal, ∞ past the largest f64).
fn pow2(j: i32) -> f64 {
    if j > 1023 {
        f64::INFINITY
    } else if j >= -1022 {
        f64::from_bits(((j + 1023) as u64) << 52)
    } else if j >= -1074 {
        f64::from_bits(1 << (j + 1074))
    } else {
        0.0
    }
}

/// A configuration with Ψ's bits, as summaries keep them.
pub type Kept = (Configuration, u64);

/// The order of the top `K`: larger Ψ first (`f64::total_cmp`), then the least
/// configuration — the order of a gallery ([`super::SearchOutcome::ranked`]).
fn best_first(a: &Kept, b: &Kept) -> Ordering {
    f64::from_bits(b.1)
        .total_cmp(&f64::from_bits(a.1))
        .then_with(|| a.0.cmp(&b.0))
}

/// The `k` best configurations, best first in the order of a gallery: larger Ψ first,
/// equal Ψ by the least configuration. (The search's best configuration is chosen
/// within [`FITNESS_EQUAL`] and may stand further down when two Ψ differ by
/// round-off only.)
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct TopK {
    k: usize,
    entries: Vec<Kept>,
}

impl TopK {
    /// An empty top `k`.
    pub fn new(k: usize) -> TopK {
        TopK {
            k,
            entries: Vec::new(),
        }
    }

    /// Keeps `c` if it is among the `k` best so far.
    pub fn add(&mut self, c: &Configuration, psi: f64) {
        if self.k == 0 {
            return;
        }
        let probe = (c.clone(), psi.to_bits());
        if self.entries.len() == self.k {
            if let Some(last) = self.entries.last() {
                if best_first(&probe, last) != Ordering::Less {
                    return;
                }
            }
        }
        let at = self
            .entries
            .partition_point(|e| best_first(e, &probe) == Ordering::Less);
        self.entries.insert(at, probe);
        self.entries.truncate(self.k);
    }

    /// Keeps the `k` best of both.
    pub fn merge(&mut self, other: &TopK) -> Result<(), String> {
        if other.k != self.k {
            return Err(format!(
                "a top {} cannot be merged into a top {}",
                other.k, self.k
            ));
        }
        for (c, psi) in &other.entries {
            self.add(c, f64::from_bits(*psi));
        }
        Ok(())
    }

    /// The configurations kept with their Ψ, best first.
    pub fn entries(&self) -> impl Iterator<Item = (&Configuration, f64)> {
        self.entries.iter().map(|(c, p)| (c, f64::from_bits(*p)))
    }
}

/// What every part keeps so that the merged parts choose the one-process search's
/// best configuration (the search's `pick_best`: the least configuration whose Ψ equals the
/// largest within [`FITNESS_EQUAL`]): the configurations within twice the tolerance of
/// the part's largest Ψ (a superset of those within it of the whole's largest), less
/// any non-negative one that a larger-or-equal Ψ of a lesser configuration makes
/// redundant; and the least configuration of Ψ neither NaN nor +∞, the answer when
/// the largest Ψ is +∞.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct BestCandidates {
    /// The largest Ψ's bits (NaN ignored, as `f64::max` does); `None` before any.
    max: Option<u64>,
    entries: Vec<Kept>,
    least: Option<Kept>,
}

/// Whether `v` may still be within [`FITNESS_EQUAL`] of the whole's largest Ψ when
/// the part's is `max` (twice the tolerance; see [`BestCandidates`]).
fn near(v: f64, max: f64) -> bool {
    (v - max).abs() <= 2.0 * FITNESS_EQUAL * v.abs().max(max.abs()).max(1.0)
}

impl BestCandidates {
    fn max_value(&self) -> f64 {
        self.max.map_or(f64::NEG_INFINITY, f64::from_bits)
    }

    /// Takes `c` with Ψ `v` into account.
    pub fn add(&mut self, c: &Configuration, v: f64) {
        if v.is_nan() {
            return;
        }
        if v != f64::INFINITY && self.least.as_ref().is_none_or(|(l, _)| c < l) {
            self.least = Some((c.clone(), v.to_bits()));
        }
        let max = self.max_value().max(v);
        if self.max.is_none() || max.to_bits() != self.max.unwrap_or(0) {
            self.max = Some(max.to_bits());
            self.entries.retain(|(_, p)| near(f64::from_bits(*p), max));
        }
        if !near(v, max) {
            return;
        }
        // a configuration met again (a part merged with another that holds it too, as
        // the part's least one) is kept once
        if self
            .entries
            .iter()
            .any(|(d, p)| d == c && *p == v.to_bits())
        {
            return;
        }
        if v >= 0.0
            && self
                .entries
                .iter()
                .any(|(d, p)| f64::from_bits(*p) >= v && d < c)
        {
            return;
        }
        self.entries.retain(|(d, p)| {
            let p = f64::from_bits(*p);
            !(p >= 0.0 && v >= p && c < d)
        });
        self.entries.push((c.clone(), v.to_bits()));
    }

    /// Takes another part's candidates into account.
    pub fn merge(&mut self, other: &BestCandidates) {
        for (c, v) in &other.entries {
            self.add(c, f64::from_bits(*v));
        }
        if let Some((c, v)) = &other.least {
            self.add(c, f64::from_bits(*v));
        }
        if let Some(m) = other.max {
            let max = self.max_value().max(f64::from_bits(m));
            self.max = Some(max.to_bits());
            self.entries.retain(|(_, p)| near(f64::from_bits(*p), max));
        }
    }

    /// The one-process search's best: the least configuration whose Ψ equals the
    /// largest within [`FITNESS_EQUAL`] (`None` if there is none).
    pub fn best(&self) -> Option<(Configuration, f64)> {
        if self.max_value() == f64::INFINITY {
            // every Ψ but +∞ and NaN is "equal" to +∞ within a relative tolerance
            return self
                .least
                .as_ref()
                .map(|(c, v)| (c.clone(), f64::from_bits(*v)));
        }
        pick_best(self.entries.iter().map(|(c, v)| (c, f64::from_bits(*v))))
    }
}

/// A mergeable summary of Ψ over configurations: their count, the exact sum and the
/// largest Ψ (the exhaustive search's one history entry), the best configuration's
/// candidates, and, as [`SummaryShape`] asks, the top `K` and a histogram.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Configurations summarised.
    pub count: u64,
    /// The exact sum of their Ψ.
    pub sum: ExactSum,
    /// The bits of the largest Ψ, from 0 (`fold(0.0, f64::max)`, as the history
    /// takes it).
    maximum: u64,
    /// The best configuration's candidates.
    pub best: BestCandidates,
    /// The best configurations.
    pub top: TopK,
    /// The histogram of Ψ.
    pub histogram: PsiHistogram,
}

impl Summary {
    /// An empty summary.
    pub fn new(shape: SummaryShape) -> Summary {
        Summary {
            count: 0,
            sum: ExactSum::default(),
            maximum: 0f64.to_bits(),
            best: BestCandidates::default(),
            top: TopK::new(shape.top),
            histogram: PsiHistogram::new(shape.bins),
        }
    }

    /// The summary of `all`.
    pub fn of<'a>(
        shape: SummaryShape,
        all: impl IntoIterator<Item = (&'a Configuration, f64)>,
    ) -> Summary {
        let mut s = Summary::new(shape);
        for (c, v) in all {
            s.add(c, v);
        }
        s
    }

    /// Counts `c` with Ψ `v`.
    pub fn add(&mut self, c: &Configuration, v: f64) {
        self.count += 1;
        self.sum.add(v);
        self.maximum = f64::from_bits(self.maximum).max(v).to_bits();
        self.best.add(c, v);
        self.top.add(c, v);
        self.histogram.add(v);
    }

    /// Adds another summary of the same shape (of other configurations).
    pub fn merge(&mut self, other: &Summary) -> Result<(), String> {
        self.top.merge(&other.top)?;
        self.histogram.merge(&other.histogram)?;
        self.count += other.count;
        self.sum.merge(&other.sum);
        self.maximum = f64::from_bits(self.maximum)
            .max(f64::from_bits(other.maximum))
            .to_bits();
        self.best.merge(&other.best);
        Ok(())
    }

    /// The largest Ψ (0 for none).
    pub fn maximum(&self) -> f64 {
        f64::from_bits(self.maximum)
    }

    /// The exact mean, rounded once, and the largest Ψ, as generation `generation`.
    pub fn stats(&self, generation: usize) -> GenerationStats {
        GenerationStats {
            generation,
            average: self.sum.value() / self.count.max(1) as f64,
            maximum: self.maximum(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(i: usize) -> Configuration {
        Configuration {
            tree: i % 3,
            patterns: vec![i, i / 2],
        }
    }

    /// A candidate both parts hold (in one as an entry, in the other as its least
    /// configuration too) is kept once by the merge.
    #[test]
    fn merged_candidates_are_kept_once() {
        let mut a = BestCandidates::default();
        let mut b = BestCandidates::default();
        for i in [4, 7] {
            a.add(&config(i), 2.0);
            b.add(&config(i), 2.0);
        }
        a.merge(&b);
        let mut one = BestCandidates::default();
        for i in [4, 7] {
            one.add(&config(i), 2.0);
        }
        assert_eq!(a.entries, one.entries);
        assert_eq!(a.best(), one.best());
    }

    #[test]
    fn exact_sums_round_once() {
        let mut s = ExactSum::default();
        for x in [1e100, 1.0, -1e100] {
            s.add(x);
        }
        assert_eq!(s.value(), 1.0);
        let mut t = ExactSum::default();
        for _ in 0..10 {
            t.add(0.1);
        }
        // 10 · fl(0.1) = 1.0000000000000000555…, nearest f64 1.0; the sequential sum
        // is 0.9999999999999999
        assert_eq!(t.value(), 1.0);
        let mut u = ExactSum::default();
        u.add(f64::MIN_POSITIVE / 4.0);
        u.add(f64::MAX);
        u.add(-f64::MAX);
        assert_eq!(u.value(), f64::MIN_POSITIVE / 4.0);
        let mut v = ExactSum::default();
        v.add(f64::MAX);
        v.add(f64::MAX);
        assert_eq!(v.value(), f64::INFINITY);
        let mut w = ExactSum::default();
        w.add(-2.5);
        w.add(0.25);
        assert_eq!(w.value(), -2.25);
        assert_eq!(ExactSum::default().value(), 0.0);
        // ties to even: 2^53 + 1 is halfway between 2^53 and 2^53 + 2
        let mut h = ExactSum::default();
        h.add(9007199254740992.0);
        h.add(1.0);
        assert_eq!(h.value(), 9007199254740992.0);
        h.add(1.0);
        assert_eq!(h.value(), 9007199254740994.0);
    }

    #[test]
    fn exact_sums_travel_and_refuse_bad_digits() {
        let mut s = ExactSum::default();
        for x in [0.3, 1e-300, 7e200, -0.125] {
            s.add(x);
        }
        let text = serde_json::to_string(&s).unwrap();
        let back: ExactSum = serde_json::from_str(&text).unwrap();
        assert_eq!(back, s);
        assert_eq!(back.value().to_bits(), s.value().to_bits());
        let bad = r#"{"digits":[[3,-1]],"nan":false,"plus_infinity":false,"minus_infinity":false}"#;
        assert!(serde_json::from_str::<ExactSum>(bad).is_err());
        let bad =
            r#"{"digits":[[200,1]],"nan":false,"plus_infinity":false,"minus_infinity":false}"#;
        assert!(serde_json::from_str::<ExactSum>(bad).is_err());
    }

    #[test]
    fn histograms_widen_by_powers_of_two() {
        let mut h = PsiHistogram::new(4);
        for v in [0.0, 0.1, 0.3, 0.0, -1.0] {
            h.add(v);
        }
        assert_eq!((h.zero, h.other), (2, 1));
        // 0.3 < 4 · 2⁻³ = 0.5 and not < 4 · 2⁻⁴: bins of 0.125
        assert_eq!(h.width(), 0.125);
        assert_eq!(h.counts, vec![1, 0, 1, 0]);
        h.add(1.7);
        assert_eq!(h.width(), 0.5);
        assert_eq!(h.counts, vec![2, 0, 0, 1]);
        let mut g = PsiHistogram::new(4);
        g.add(1.7);
        let mut f = PsiHistogram::new(4);
        for v in [0.0, 0.1, 0.3, 0.0, -1.0] {
            f.add(v);
        }
        g.merge(&f).unwrap();
        assert_eq!(g, h);
        assert!(g.merge(&PsiHistogram::new(3)).is_err());
    }

    #[test]
    fn summaries_merge_in_any_order() {
        let values: Vec<f64> = (0..200)
            .map(|i| match i % 7 {
                0 => 0.0,
                k => (i as f64 * 0.37).sin().abs() * k as f64 + 1e-9 * i as f64,
            })
            .collect();
        let all: Vec<(Configuration, f64)> = values
            .iter()
            .enumerate()
            .map(|(i, &v)| (config(i), v))
            .collect();
        let shape = SummaryShape { top: 5, bins: 8 };
        let whole = Summary::of(shape, all.iter().map(|(c, v)| (c, *v)));
        for cut in [1, 7, 64] {
            let mut parts: Vec<Summary> = all
                .chunks(cut)
                .map(|ch| Summary::of(shape, ch.iter().map(|(c, v)| (c, *v))))
                .collect();
            parts.reverse();
            let mut merged = Summary::new(shape);
            for p in &parts {
                merged.merge(p).unwrap();
            }
            assert_eq!(merged.count, whole.count);
            assert_eq!(merged.sum, whole.sum);
            assert_eq!(merged.top, whole.top);
            assert_eq!(merged.histogram, whole.histogram);
            assert_eq!(merged.best.best(), whole.best.best());
            assert_eq!(
                merged.stats(0).average.to_bits(),
                whole.stats(0).average.to_bits()
            );
        }
        assert_eq!(
            whole.best.best(),
            pick_best(all.iter().map(|(c, v)| (c, *v)))
        );
        let top: Vec<_> = whole.top.entries().map(|(c, v)| (c.clone(), v)).collect();
        let mut sorted = all.clone();
        sorted.sort_by(|a, b| b.1.total_cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
        assert_eq!(top, sorted[..5].to_vec());
    }

    #[test]
    fn the_best_within_tolerance_survives_the_parts() {
        // Within FITNESS_EQUAL of the largest: the least configuration wins even when
        // its part's own largest is smaller.
        let all = [
            (config(9), 2.0),
            (config(1), 2.0 - 1.5e-4),
            (config(0), 1.0),
            (config(2), 2.0 - 0.5e-4),
        ];
        let one = pick_best(all.iter().map(|(c, v)| (c, *v)));
        let mut merged = Summary::new(SummaryShape::default());
        for a in &all {
            merged
                .merge(&Summary::of(SummaryShape::default(), [(&a.0, a.1)]))
                .unwrap();
        }
        assert_eq!(merged.best.best(), one);
        let zeros: Vec<(Configuration, f64)> = (0..50).map(|i| (config(i), 0.0)).collect();
        let z = Summary::of(SummaryShape::default(), zeros.iter().map(|(c, v)| (c, *v)));
        assert_eq!(z.best.best(), pick_best(zeros.iter().map(|(c, v)| (c, *v))));
        assert!(z.best.entries.len() <= 1);
    }
}
