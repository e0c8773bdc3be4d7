//! FC-surfaces (7.4.1–7.4.2): zero sets of the triple products `(w_i × w_j)·w_k`
//! of edge wrenches, of Type I (7.35)–(7.38) and Type II (7.39)–(7.46).

use super::GraspMap;
use serde::Serialize;

/// Whether an FC-surface involves two contacts (Type I) or three (Type II).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum FcSurfaceType {
    /// Two of the three wrenches come from one contact: `H_ij^n` (7.35)–(7.38).
    TypeI,
    /// One wrench from each of three contacts: `H_ijk^n` (7.39)–(7.46).
    TypeII,
}

/// One FC-surface `(w_a × w_b)·w_c = 0` of C_n, `a < b < c` 0-based columns of W.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize)]
pub struct FcSurface {
    /// The three 0-based columns of W (column `2i` and `2i+1` belong to contact `i`).
    pub columns: [usize; 3],
    /// The distinct 0-based contacts involved, increasing.
    pub contacts: Vec<usize>,
    /// Type I or II.
    pub kind: FcSurfaceType,
    /// The thesis equation whose pattern this surface instantiates, e.g. `"7.35"`.
    pub equation: &'static str,
}

impl FcSurface {
    /// The triple product `(w_a × w_b)·w_c` at the grasp of `w`; its zero set is the
    /// surface. Panics if `w` has fewer columns than the surface refers to.
    pub fn eval(&self, w: &GraspMap) -> f64 {
        let c = w.columns();
        let [a, b, k] = self.columns;
        c[a].cross(&c[b]).dot(&c[k])
    }
}

/// Every FC-surface of C_n, one per 3-subset of the 2n columns of W (7.4.1), in
/// lexicographic order of the columns. By the cyclic property of the triple product
/// the other orderings of a triple give the same surface.
pub fn fc_surfaces(n: usize) -> Vec<FcSurface> {
    let m = 2 * n;
    let mut out = Vec::new();
    for a in 0..m {
        for b in a + 1..m {
            for c in b + 1..m {
                let (ca, cb, cc) = (a / 2, b / 2, c / 2);
                let (kind, equation, contacts) = if ca == cb || cb == cc {
                    // Type I: contacts i < j; columns (2i-1, 2i, 2j-1|2j) or (2i-1|2i, 2j-1, 2j).
                    let eq = if ca == cb {
                        if c % 2 == 0 {
                            "7.35"
                        } else {
                            "7.36"
                        }
                    } else if a % 2 == 0 {
                        "7.37"
                    } else {
                        "7.38"
                    };
                    (FcSurfaceType::TypeI, eq, vec![ca, cc])
                } else {
                    let bits = (a % 2) * 4 + (b % 2) * 2 + (c % 2);
                    const EQ: [&str; 8] = [
                        "7.39", "7.40", "7.41", "7.42", "7.43", "7.44", "7.45", "7.46",
                    ];
                    (FcSurfaceType::TypeII, EQ[bits], vec![ca, cb, cc])
                };
                out.push(FcSurface {
                    columns: [a, b, c],
                    contacts,
                    kind,
                    equation,
                });
            }
        }
    }
    out
}

/// Eq. (7.47): `(4·C(n,2), 8·C(n,3), C(2n,3))` — the numbers of Type I and Type II
/// FC-surfaces of C_n and the total, which equals the sum.
pub fn fc_surface_count(n: u64) -> (u64, u64, u64) {
    let c2 = n * n.saturating_sub(1) / 2;
    let c3 = n * n.saturating_sub(1) * n.saturating_sub(2) / 6;
    let m = 2 * n;
    let c2n3 = m * m.saturating_sub(1) * m.saturating_sub(2) / 6;
    (4 * c2, 8 * c3, c2n3)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disk_type_i_surfaces_are_the_planes_7_49() {
        use crate::planar::{Disk, GraspMap};
        let d = Disk::new(1.5).unwrap();
        let mu: f64 = 0.3;
        let gap = std::f64::consts::PI - 2.0 * mu.atan();
        let surfaces = fc_surfaces(3);
        for (t2, t3) in [(0.3, 4.0), (1.7, 5.5), (2.2, 0.9)] {
            for sign in [1.0, -1.0] {
                let q = [(t2 + sign * gap).rem_euclid(std::f64::consts::TAU), t2, t3];
                let w = GraspMap::new(&d, &q, mu).unwrap();
                let on_12 = surfaces
                    .iter()
                    .filter(|f| f.kind == FcSurfaceType::TypeI && f.contacts == [0, 1])
                    .map(|f| f.eval(&w).abs())
                    .fold(f64::INFINITY, f64::min);
                assert!(on_12 < 1e-12, "q = {q:?}: {on_12}");
                // Off the plane, none of H_12's four surfaces vanishes.
                let w = GraspMap::new(&d, &[q[0] + 0.05, q[1], q[2]], mu).unwrap();
                assert!(surfaces
                    .iter()
                    .filter(|f| f.contacts == [0, 1])
                    .all(|f| f.eval(&w).abs() > 1e-4));
            }
        }
    }

    #[test]
    fn counts_match_7_47_and_the_enumeration() {
        for n in 2..=8usize {
            let (t1, t2, total) = fc_surface_count(n as u64);
            assert_eq!(t1 + t2, total, "n = {n}");
            let s = fc_surfaces(n);
            assert_eq!(s.len() as u64, total);
            assert_eq!(
                s.iter().filter(|f| f.kind == FcSurfaceType::TypeI).count() as u64,
                t1
            );
        }
        // Example 7.11: four FC-curves in C_2, of the patterns (7.35)–(7.38).
        let s = fc_surfaces(2);
        let eqs: Vec<_> = s.iter().map(|f| f.equation).collect();
        assert_eq!(eqs, ["7.35", "7.36", "7.37", "7.38"]);
        // Each Type II equation appears once per triple of contacts.
        let s3 = fc_surfaces(3);
        for eq in [
            "7.39", "7.40", "7.41", "7.42", "7.43", "7.44", "7.45", "7.46",
        ] {
            assert_eq!(s3.iter().filter(|f| f.equation == eq).count(), 1);
        }
    }
}
