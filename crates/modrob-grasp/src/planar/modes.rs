//! Force-closure contact modes (7.4.3): FCGRASPID, and the FC-m sets and gait
//! transition regions of C_3 on a grid (7.4.4).

use super::curve::{check_friction, check_grasp, PlanarCurve};
use super::grasp_map::{fc_subset, fc_unit, unit_edge_wrenches, EdgeWrenches};
use super::PlanarError;
use rayon::prelude::*;
use serde::Serialize;

/// The most contacts [`fc_grasp_id`] accepts (it visits every subset).
pub const MAX_FINGERS: usize = 16;

/// The FCGRASPID procedure (7.4.3.2) on per-contact unit edge wrenches: bit masks of
/// the FC-contacts, smallest first. Empty when the whole grasp is not FC.
pub(crate) fn fcgraspid_masks(ws: &[EdgeWrenches]) -> Vec<u32> {
    let n = ws.len();
    let all = if n >= 32 { u32::MAX } else { (1u32 << n) - 1 };
    let mut list: Vec<u32> = Vec::new();
    if !fc_subset(ws, all) {
        return list;
    }
    for k in 2..n {
        // Line 7: the k-subsets that contain no FC-contact found so far.
        let candidates: Vec<u32> = (1..=all)
            .filter(|m| m.count_ones() as usize == k)
            .filter(|&m| list.iter().all(|&f| f & m != f))
            .collect();
        for m in candidates {
            if fc_subset(ws, m) {
                list.push(m);
            }
        }
    }
    if list.is_empty() {
        list.push(all);
    }
    list
}

fn mask_to_set(m: u32) -> Vec<usize> {
    (0..32).filter(|i| m & (1 << i) != 0).collect()
}

/// FCGRASPID (7.4.3.2, Prop. 7.13): which subsets of the fingers of `q` form FC-m
/// contacts — force closure by themselves, with no force-closure proper subset.
///
/// Returns the 0-based finger sets, by size and then lexicographically; empty when
/// `q` is not force closure; `[[0, …, n−1]]` for an FC-n grasp. At most
/// [`MAX_FINGERS`] contacts.
///
/// ```
/// use modrob_grasp::planar::{Disk, fc_grasp_id};
/// let d = Disk::new(1.0).unwrap();
/// // Fingers 1 and 3 are nearly opposite: an FC-2 contact; finger 2 is free.
/// assert_eq!(fc_grasp_id(&d, &[0.0, 1.0, 3.1], 0.3).unwrap(), vec![vec![0, 2]]);
/// // 120° apart: no pair closes, all three do (FC-3).
/// assert_eq!(fc_grasp_id(&d, &[0.0, 2.0944, 4.1888], 0.3).unwrap(), vec![vec![0, 1, 2]]);
/// ```
pub fn fc_grasp_id<C: PlanarCurve + ?Sized>(
    curve: &C,
    q: &[f64],
    mu: f64,
) -> Result<Vec<Vec<usize>>, PlanarError> {
    let mu = check_friction(mu)?;
    if q.len() > MAX_FINGERS {
        return Err(PlanarError::TooManyContacts {
            what: "FCGRASPID",
            max: MAX_FINGERS,
            got: q.len(),
        });
    }
    let q = check_grasp(curve, q)?;
    let ws: Vec<EdgeWrenches> = q
        .iter()
        .map(|&u| unit_edge_wrenches(curve, u, mu))
        .collect();
    let mut sets: Vec<Vec<usize>> = fcgraspid_masks(&ws).into_iter().map(mask_to_set).collect();
    sets.sort_by(|a, b| a.len().cmp(&b.len()).then_with(|| a.cmp(b)));
    Ok(sets)
}

/// Cell code bit: fingers 1 and 2 form an FC-2 contact (the set F¹²).
pub const F12: u8 = 1;
/// Cell code bit: fingers 1 and 3 form an FC-2 contact.
pub const F13: u8 = 2;
/// Cell code bit: fingers 2 and 3 form an FC-2 contact.
pub const F23: u8 = 4;
/// Cell code bit: the three fingers form an FC-3 contact (F¹²³).
pub const F123: u8 = 8;
/// Cell code: the grasp lies on a diagonal Δ_ij, outside C_3.
pub const OUTSIDE: u8 = 0x80;

/// The cell code of a three-finger grasp from the pair verdicts and, when no pair
/// closes, the three-finger test: FCGRASPID's answer as bits.
#[inline]
fn code3(p12: bool, p13: bool, p23: bool, ws: [&EdgeWrenches; 3]) -> u8 {
    let c = ((p12 as u8) * F12) | ((p13 as u8) * F13) | ((p23 as u8) * F23);
    if c != 0 {
        return c;
    }
    let cols = [ws[0][0], ws[0][1], ws[1][0], ws[1][1], ws[2][0], ws[2][1]];
    if fc_unit(&cols) {
        F123
    } else {
        0
    }
}

/// Grid parameters `u_i = lo + (i + ½)(hi − lo)/n` (cell centres).
fn grid_params<C: PlanarCurve + ?Sized>(curve: &C, n: usize) -> Vec<f64> {
    let (lo, hi) = curve.domain();
    let h = (hi - lo) / n as f64;
    (0..n).map(|i| lo + (i as f64 + 0.5) * h).collect()
}

/// The most cells per axis of a grid of C_2 (or of a slice of C_3).
pub const MAX_GRID_2: usize = 4096;
/// The most cells per axis of a grid of all of C_3 (512³ codes take 128 MiB).
pub const MAX_GRID_3: usize = 512;

fn check_grid_max(n: usize, max: usize) -> Result<(), PlanarError> {
    if (2..=max).contains(&n) {
        Ok(())
    } else {
        Err(PlanarError::InvalidOption {
            what: "grid size",
            reason: format!("must be between 2 and {max} cells per axis, got {n}"),
        })
    }
}

pub(crate) fn check_grid(n: usize) -> Result<(), PlanarError> {
    check_grid_max(n, MAX_GRID_2)
}

/// The checked friction coefficient and the cell centres ([`grid_params`]) of a
/// grid of `n` cells per axis, at most `max`: the inputs of every grid of cells.
pub(crate) fn checked_grid<C: PlanarCurve + ?Sized>(
    curve: &C,
    mu: f64,
    n: usize,
    max: usize,
) -> Result<(f64, Vec<f64>), PlanarError> {
    let mu = check_friction(mu)?;
    check_grid_max(n, max)?;
    Ok((mu, grid_params(curve, n)))
}

/// FC-2 verdicts of all pairs of grid parameters (row-major n × n, false on the diagonal).
fn pair_table(ws: &[EdgeWrenches]) -> Vec<bool> {
    let n = ws.len();
    (0..n * n)
        .into_par_iter()
        .map(|ij| {
            let (i, j) = (ij / n, ij % n);
            i != j && fc_unit(&[ws[i][0], ws[i][1], ws[j][0], ws[j][1]])
        })
        .collect()
}

/// The contact modes of every grasp of a regular grid of C_3 (7.4.4, Example 7.14).
///
/// Cell `(i, j, k)` holds the grasp `(u_i, u_j, u_k)` at cell centres; its code is a
/// union of [`F12`], [`F13`], [`F23`] (the FC-2 sets it lies in), or [`F123`] (FC-3),
/// or 0 (not force closure), or [`OUTSIDE`] (two equal parameters).
#[derive(Debug, Clone)]
pub struct ModeGrid3 {
    params: Vec<f64>,
    codes: Vec<u8>,
}

/// Shares of the cells of a grid of C_3 in each FC set (fractions of the cells in C_3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeShares {
    /// Grasps in at least one FC-2 set.
    pub fc2: f64,
    /// Grasps in the FC-3 set.
    pub fc3: f64,
    /// Grasps in two or more FC-2 sets: the 2-finger gait transition regions.
    pub gait_transition: f64,
    /// Grasps that are not force closure.
    pub not_fc: f64,
    /// Grasps in F¹², F¹³ and F²³ respectively.
    pub pairs: [f64; 3],
}

impl ModeGrid3 {
    /// Classifies the `n³` grasps of the grid (in parallel, by rayon).
    pub fn compute<C: PlanarCurve + ?Sized>(
        curve: &C,
        mu: f64,
        n: usize,
    ) -> Result<Self, PlanarError> {
        let (mu, params) = checked_grid(curve, mu, n, MAX_GRID_3)?;
        let ws: Vec<EdgeWrenches> = params
            .iter()
            .map(|&u| unit_edge_wrenches(curve, u, mu))
            .collect();
        let pairs = pair_table(&ws);
        let mut codes = vec![0u8; n * n * n];
        codes
            .par_chunks_mut(n * n)
            .enumerate()
            .for_each(|(i, plane)| {
                for j in 0..n {
                    for k in 0..n {
                        plane[j * n + k] = if i == j || j == k || i == k {
                            OUTSIDE
                        } else {
                            code3(
                                pairs[i * n + j],
                                pairs[i * n + k],
                                pairs[j * n + k],
                                [&ws[i], &ws[j], &ws[k]],
                            )
                        };
                    }
                }
            });
        Ok(ModeGrid3 { params, codes })
    }
    /// Cells per axis.
    pub fn size(&self) -> usize {
        self.params.len()
    }
    /// The grid parameters (cell centres).
    pub fn params(&self) -> &[f64] {
        &self.params
    }
    /// The code of cell `(i, j, k)`.
    pub fn code(&self, i: usize, j: usize, k: usize) -> u8 {
        let n = self.params.len();
        self.codes[(i * n + j) * n + k]
    }
    /// The shares of the FC sets over the cells in C_3.
    pub fn shares(&self) -> ModeShares {
        shares_of(&self.codes)
    }
}

fn shares_of(codes: &[u8]) -> ModeShares {
    let mut count = [0usize; 7];
    let mut inside = 0usize;
    for &c in codes {
        if c == OUTSIDE {
            continue;
        }
        inside += 1;
        let pairs = (c & (F12 | F13 | F23)).count_ones();
        count[0] += (pairs >= 1) as usize;
        count[1] += (c == F123) as usize;
        count[2] += (pairs >= 2) as usize;
        count[3] += (c == 0) as usize;
        count[4] += (c & F12 != 0) as usize;
        count[5] += (c & F13 != 0) as usize;
        count[6] += (c & F23 != 0) as usize;
    }
    let f = |k: usize| {
        if inside == 0 {
            0.0
        } else {
            count[k] as f64 / inside as f64
        }
    };
    ModeShares {
        fc2: f(0),
        fc3: f(1),
        gait_transition: f(2),
        not_fc: f(3),
        pairs: [f(4), f(5), f(6)],
    }
}

/// A θ₃-slice of C_3 (Fig. 7.12): the codes of the grasps `(u_i, u_j, u₃)` for a
/// fixed third contact `u₃`, on an n × n grid of cell centres.
#[derive(Debug, Clone)]
pub struct ModeSlice {
    /// The fixed third contact.
    pub u3: f64,
    /// The grid parameters of the first two contacts.
    pub params: Vec<f64>,
    /// Row-major codes, `codes[i * n + j]` for `(u_i, u_j)`, as in [`ModeGrid3`].
    pub codes: Vec<u8>,
}

impl ModeSlice {
    /// Classifies the slice `u₃ = u3` (which must lie in the curve's domain).
    pub fn compute<C: PlanarCurve + ?Sized>(
        curve: &C,
        mu: f64,
        u3: f64,
        n: usize,
    ) -> Result<Self, PlanarError> {
        let (mu, params) = checked_grid(curve, mu, n, MAX_GRID_2)?;
        let u3 = curve.check_contact(3, u3)?;
        let ws: Vec<EdgeWrenches> = params
            .iter()
            .map(|&u| unit_edge_wrenches(curve, u, mu))
            .collect();
        let w3 = unit_edge_wrenches(curve, u3, mu);
        let pairs = pair_table(&ws);
        // Halves and a scaled norm: no overflow or underflow at any size.
        let p3 = curve.point(u3) / 2.0;
        let eps = super::tolerance::COINCIDENT * curve.size() / 2.0;
        let near3: Vec<bool> = params
            .iter()
            .map(|&u| super::curve::norm(curve.point(u) / 2.0 - p3) <= eps)
            .collect();
        let with3: Vec<bool> = ws
            .iter()
            .map(|w| fc_unit(&[w[0], w[1], w3[0], w3[1]]))
            .collect();
        let codes = (0..n * n)
            .into_par_iter()
            .map(|ij| {
                let (i, j) = (ij / n, ij % n);
                if i == j || near3[i] || near3[j] {
                    OUTSIDE
                } else {
                    code3(pairs[ij], with3[i], with3[j], [&ws[i], &ws[j], &w3])
                }
            })
            .collect();
        Ok(ModeSlice { u3, params, codes })
    }
    /// The shares of the FC sets over the slice's cells in C_3.
    pub fn shares(&self) -> ModeShares {
        shares_of(&self.codes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planar::{force_closure, Disk, Ellipse};
    use std::f64::consts::PI;

    #[test]
    fn slices_and_grids_do_not_depend_on_the_scale() {
        let one = Disk::new(1.0).unwrap();
        let slice = ModeSlice::compute(&one, 0.3, 0.0, 40).unwrap().shares();
        let grid = ModeGrid3::compute(&one, 0.3, 16).unwrap().shares();
        assert!(slice.not_fc > 0.0 && slice.fc2 > 0.0);
        for r in [1e-300, 1e-20, 1e20, 1e300] {
            let d = Disk::new(r).unwrap();
            // (Was: every cell of a tiny disk's slice "outside C_3", all shares 0.)
            assert_eq!(
                ModeSlice::compute(&d, 0.3, 0.0, 40).unwrap().shares(),
                slice,
                "r = {r}"
            );
            assert_eq!(
                ModeGrid3::compute(&d, 0.3, 16).unwrap().shares(),
                grid,
                "r = {r}"
            );
        }
    }

    #[test]
    fn grid_codes_are_fcgraspid() {
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let g = ModeGrid3::compute(&e, 0.3, 12).unwrap();
        let p = g.params().to_vec();
        for i in 0..12 {
            for j in 0..12 {
                for k in 0..12 {
                    let c = g.code(i, j, k);
                    if i == j || j == k || i == k {
                        assert_eq!(c, OUTSIDE);
                        continue;
                    }
                    let sets = fc_grasp_id(&e, &[p[i], p[j], p[k]], 0.3).unwrap();
                    let mut expect = 0u8;
                    for s in &sets {
                        expect |= match s.as_slice() {
                            [0, 1] => F12,
                            [0, 2] => F13,
                            [1, 2] => F23,
                            [0, 1, 2] => F123,
                            other => panic!("unexpected set {other:?}"),
                        };
                    }
                    assert_eq!(c, expect);
                    assert_eq!(c != 0, force_closure(&e, &[p[i], p[j], p[k]], 0.3).unwrap());
                }
            }
        }
    }

    #[test]
    fn slice_agrees_with_grid() {
        let d = Disk::new(1.0).unwrap();
        let g = ModeGrid3::compute(&d, 0.3, 16).unwrap();
        let s = ModeSlice::compute(&d, 0.3, g.params()[5], 16).unwrap();
        for i in 0..16 {
            for j in 0..16 {
                assert_eq!(s.codes[i * 16 + j], g.code(i, j, 5));
            }
        }
    }

    #[test]
    fn friction_trend_of_fig_7_13() {
        // FC-2 sets grow and FC-3 shrinks with μ, and vanishes for large μ.
        let d = Disk::new(1.0).unwrap();
        let mut last = (0.0, 1.0);
        for mu in [0.1, 0.3, 0.5, 0.8, 1.2] {
            let s = ModeGrid3::compute(&d, mu, 48).unwrap().shares();
            assert!(s.fc2 > last.0 && s.fc3 <= last.1, "μ = {mu}: {s:?}");
            last = (s.fc2, s.fc3);
        }
        assert_eq!(last.1, 0.0);
        assert!(ModeGrid3::compute(&d, 0.3, 48).unwrap().shares().fc3 > 0.0);
    }

    #[test]
    fn fcgraspid_on_more_fingers() {
        let d = Disk::new(1.0).unwrap();
        // Two opposite pairs: two FC-2 contacts, each pair alone.
        let sets = fc_grasp_id(&d, &[0.0, PI / 2.0, PI, 1.5 * PI], 0.3).unwrap();
        assert_eq!(sets, vec![vec![0, 2], vec![1, 3]]);
        // Six fingers, all in an arc of less than π: not force closure at all.
        let q: Vec<f64> = (0..6).map(|i| 0.5 * i as f64).collect();
        assert!(fc_grasp_id(&d, &q, 0.3).unwrap().is_empty());
        assert!(fc_grasp_id(&d, &[0.0; 17], 0.3).is_err());
        // Prop. 7.13: no FC-contact ever needs more than six fingers.
        let q: Vec<f64> = (0..8).map(|i| i as f64 * 2.0 * PI / 8.0 + 0.1).collect();
        for s in fc_grasp_id(&d, &q, 0.05).unwrap() {
            assert!(s.len() <= 6);
        }
    }
}
