//! Loop closure and mobility of a closed-loop sub-assembly (thesis 4.4, Example
//! 4.19, and the Conclusion's "mobility analysis of the closed chain and kinematic
//! constraints on closing the loop").
//!
//! A loop AIM (one cycle in its kinematic graph, [`Aim::validate_loops`]) is cut at
//! the joint that closes its cycle: the joint is re-attached to a copy of the link it
//! closed on, and the result is a tree, modelled by the one [`Model`] of this crate
//! (5.1.3) rooted at the original of that link. The loop closes at posture `q`
//! exactly when the product of exponentials round the loop is the identity,
//!
//! ```text
//! T_{v v'}(q) = Π_k e^{ξ̂_k θ_k} T_k(0) = I,
//! ```
//!
//! the pose (5.12) of the copy `v'` in the frame of `v` — an inverse-kinematics
//! problem with the identity as the target, solved by this crate's NIK (5.3) from
//! seeded starts ([`solve_ik_from`], [`Starts`]): deterministic for a seed.
//!
//! **Mobility.** At a closed posture the closure equations' Jacobian is the spatial
//! Jacobian (5.25) of the copy, `J = [ξ'_1 ⋯ ξ'_N]` (the joints' twists in the frame
//! of `v`): the loop's screw system. Its null space is the tangent space of the
//! manifold of closed postures where the rank is locally constant, so the manifold's
//! dimension is `N − rank J` at a regular posture; [`close_loop`] takes the least
//! singular of the distinct closed postures found (singular postures only raise
//! `N − rank`) and checks every null direction by continuation: a step along it,
//! projected back onto the closure by the NIK, must land a step's length away on
//! both sides (at an isolated singular posture — a shaky structure — it falls back).
//! The mobility reported is the number of confirmed directions; `N − rank` is kept
//! as the first-order mobility.
//!
//! **Grübler–Kutzbach.** The spatial count `M = 6(m − 1 − n) + Σ f_i` (m links,
//! n joints, f_i the joints' freedoms) assumes the loop's screw system has rank 6.
//! A planar loop (every rotation axis parallel, translations perpendicular to them)
//! or a spherical loop (every axis through one point) has rank 3 at most, and the
//! planar/spherical count `3(m − 1 − n) + Σ f_i` applies; Bennett's 4R linkage is
//! overconstrained in the spatial count without being either. [`LoopKind`] says which
//! the posture shows, and [`LoopClosure::matches_gruebler`] where the counts differ.

use crate::error::KinematicsError;
use crate::ik::{solve_ik_from, IkOptions, IkTarget, Starts};
use crate::jacobian::spatial_jacobian;
use crate::model::{Data, Model};
use crate::se3::{angular, linear, Pose};
use crate::tolerance;
use modrob_aim::{Aim, Catalog};
use nalgebra::{DMatrix, Matrix3, Vector3};

/// A loop AIM as the tree [`Model`] of the loop cut at its closing joint.
#[derive(Clone, Debug)]
pub struct LoopModel {
    model: Model,
    /// The link in `model` that is the copy of the root.
    copy: usize,
    /// The loop's closing joint (0-based AIM column).
    closing_joint: usize,
    links: usize,
    joints: usize,
    /// Σ f_i over the AIM's joints.
    freedoms: usize,
}

impl LoopModel {
    /// Builds the model of a single-loop AIM: validates it with one loop allowed
    /// ([`Aim::validate_loops`]), cuts it ([`Aim::cut_loops`]) and models the tree
    /// rooted at the link the closing joint closed on.
    pub fn new(aim: &Aim, catalog: &Catalog) -> Result<Self, KinematicsError> {
        aim.validate_loops(catalog, 1)?;
        let (cut, closing) = aim.cut_loops();
        let &[c] = closing.as_slice() else {
            return Err(KinematicsError::Loop {
                problem: "the kinematic graph is a tree: there is no loop to close".into(),
            });
        };
        let model = Model::new(&cut, catalog, c.original)?;
        let freedoms = aim
            .joint_types()
            .iter()
            .map(|j| catalog.joint(j).map(|t| t.kind.dof()))
            .sum::<Result<usize, _>>()?;
        Ok(LoopModel {
            model,
            copy: c.copy,
            closing_joint: c.joint,
            links: aim.link_count(),
            joints: aim.joint_count(),
            freedoms,
        })
    }

    /// The tree model of the cut loop (its last link is the copy).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The copy of the root in [`LoopModel::model`]: closure puts it on the root.
    pub fn copy(&self) -> usize {
        self.copy
    }

    /// The joint that closes the loop (0-based AIM column).
    pub fn closing_joint(&self) -> usize {
        self.closing_joint
    }

    /// Joint variables (Σ f_i).
    pub fn dof(&self) -> usize {
        self.freedoms
    }

    /// The spatial Grübler–Kutzbach count `6(m − 1 − n) + Σ f_i` of the loop's
    /// own `m` links and `n` joints (one link held: the mechanism's mobility).
    pub fn gruebler_spatial(&self) -> i64 {
        6 * (self.links as i64 - 1 - self.joints as i64) + self.freedoms as i64
    }

    /// The planar (and spherical) Grübler–Kutzbach count `3(m − 1 − n) + Σ f_i`.
    pub fn gruebler_planar(&self) -> i64 {
        3 * (self.links as i64 - 1 - self.joints as i64) + self.freedoms as i64
    }

    /// The closure residual at `q` and the closure Jacobian (the copy's spatial
    /// Jacobian, 6 × N).
    pub fn closure_jacobian(
        &self,
        data: &mut Data,
        q: &[f64],
    ) -> Result<(Pose, DMatrix<f64>), KinematicsError> {
        let j = spatial_jacobian(&self.model, data, q, self.copy)?;
        let j = DMatrix::from_column_slice(6, j.ncols(), j.as_slice());
        Ok((data.poses[self.copy], j))
    }
}

/// Numerical parameters of [`close_loop`]; [`Default`] takes [`tolerance`]'s.
#[derive(Clone, Debug)]
pub struct ClosureOptions {
    /// Seeded starts of the closure solve (the zero posture first).
    pub starts: usize,
    /// Seed of the starts.
    pub seed: u64,
    /// Closed when the residual `|T_{vv'} − I|` (the NIK's pose residual) is below.
    pub tolerance: f64,
    /// NIK iterations per start.
    pub max_iterations: usize,
}

impl Default for ClosureOptions {
    fn default() -> Self {
        ClosureOptions {
            starts: tolerance::CLOSURE_STARTS,
            seed: 0,
            tolerance: tolerance::CLOSURE_TOLERANCE,
            max_iterations: tolerance::CLOSURE_ITERATIONS,
        }
    }
}

/// What the closed postures' joint axes show (at the least singular one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoopKind {
    /// Every rotation axis parallel, every translation perpendicular to them.
    Planar,
    /// Only rotations, every axis through one point.
    Spherical,
    /// Neither.
    Spatial,
}

impl LoopKind {
    /// `planar`, `spherical` or `spatial`.
    pub fn as_str(self) -> &'static str {
        match self {
            LoopKind::Planar => "planar",
            LoopKind::Spherical => "spherical",
            LoopKind::Spatial => "spatial",
        }
    }
}

/// One closed posture.
#[derive(Clone, Debug)]
pub struct ClosedPosture {
    /// Joint values in AIM column order (rotations in (−π, π]).
    pub angles: Vec<f64>,
    /// The closure residual there.
    pub residual: f64,
    /// The rank of the closure Jacobian there.
    pub rank: usize,
}

/// The closure and mobility of one loop ([`close_loop`]).
#[derive(Clone, Debug)]
pub struct LoopClosure {
    /// The distinct closed postures found (none: not assemblable from these
    /// starts), least singular first.
    pub postures: Vec<ClosedPosture>,
    /// The mechanism's mobility, the dimension of the manifold of closed postures
    /// at the least singular one found: the null directions of the closure
    /// Jacobian there along which the continuation (module docs) stays on the
    /// manifold (0: a rigid structure); `None` when the loop does not close.
    pub mobility: Option<usize>,
    /// `N − rank` there: the first-order (infinitesimal) mobility, above
    /// [`LoopClosure::mobility`] at a singular posture that does not move (a
    /// shaky structure).
    pub first_order_mobility: Option<usize>,
    /// Whether every null direction was confirmed (`mobility` equals
    /// `first_order_mobility`); `false` when the loop does not close.
    pub mobility_verified: bool,
    /// The rank of the loop's screw system at that posture.
    pub rank: Option<usize>,
    /// The axes' arrangement at that posture.
    pub kind: Option<LoopKind>,
    /// `6(m − 1 − n) + Σ f_i`.
    pub gruebler_spatial: i64,
    /// `3(m − 1 − n) + Σ f_i`.
    pub gruebler_planar: i64,
}

impl LoopClosure {
    /// Whether a closed posture was found.
    pub fn closes(&self) -> bool {
        !self.postures.is_empty()
    }

    /// The Grübler–Kutzbach count that fits the loop's kind: planar/spherical for
    /// those kinds, spatial otherwise; `None` when the loop does not close.
    pub fn gruebler(&self) -> Option<i64> {
        self.kind.map(|k| match k {
            LoopKind::Planar | LoopKind::Spherical => self.gruebler_planar,
            LoopKind::Spatial => self.gruebler_spatial,
        })
    }

    /// Whether the measured mobility equals the spatial count clamped at 0 (a
    /// negative count predicts a rigid, usually unassemblable, structure).
    pub fn matches_gruebler(&self) -> Option<bool> {
        self.mobility
            .map(|m| m as i64 == self.gruebler_spatial.max(0))
    }
}

/// The singular values of `j` (6 × N, by SVD, largest first; `min(6, N)` of
/// them, padded with zeros to N) and the eigenvectors of `jᵀj` ordered by
/// decreasing eigenvalue (the columns of the returned matrix): from column
/// `rank` on, a basis of the null space.
fn spectrum(j: &DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
    let mut s: Vec<f64> = j
        .clone()
        .svd(false, false)
        .singular_values
        .iter()
        .copied()
        .collect();
    s.sort_by(|a, b| b.total_cmp(a));
    s.resize(j.ncols(), 0.0);
    let eig = (j.transpose() * j).symmetric_eigen();
    let mut idx: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    idx.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let v = DMatrix::from_fn(j.ncols(), idx.len(), |r, c| eig.eigenvectors[(r, idx[c])]);
    (s, v)
}

fn rank_of(s: &[f64]) -> usize {
    let scale = s.first().copied().unwrap_or(0.0).max(1.0);
    s.iter()
        .filter(|&&x| x > tolerance::CLOSURE_RANK * scale)
        .count()
}

/// The largest difference of two postures, rotations compared modulo 2π.
fn distance(model: &Model, a: &[f64], b: &[f64]) -> f64 {
    let mut d: f64 = 0.0;
    for dy in model.dyads() {
        for (k, mo) in dy.motions.iter().enumerate() {
            let v = dy.first_variable + k;
            let mut x = a[v] - b[v];
            if !matches!(mo, crate::ports::Motion::Prismatic) {
                x = x.rem_euclid(std::f64::consts::TAU);
                x = x.min(std::f64::consts::TAU - x);
            }
            d = d.max(x.abs());
        }
    }
    d
}

/// The arrangement of the loop's joint screws `j` (spatial twists, columns).
fn kind_of(j: &DMatrix<f64>) -> LoopKind {
    let tol = tolerance::CLOSURE_GEOMETRY;
    let mut axes = vec![];
    let mut slides = vec![];
    for c in 0..j.ncols() {
        let xi = crate::se3::twist(
            Vector3::new(j[(0, c)], j[(1, c)], j[(2, c)]),
            Vector3::new(j[(3, c)], j[(4, c)], j[(5, c)]),
        );
        let (v, w) = (linear(&xi), angular(&xi));
        if w.norm() > tol {
            let a = w / w.norm();
            axes.push((a, a.cross(&(v / w.norm())), v.dot(&w).abs() > tol));
        } else if v.norm() > tol {
            slides.push(v / v.norm());
        }
    }
    let Some(&(a0, _, _)) = axes.first() else {
        return LoopKind::Spatial;
    };
    if axes.iter().all(|(a, _, _)| a.cross(&a0).norm() < tol)
        && slides.iter().all(|s| s.dot(&a0).abs() < tol)
    {
        return LoopKind::Planar;
    }
    if slides.is_empty() && axes.iter().all(|a| !a.2) {
        // The point nearest every axis, by least squares.
        let mut m = Matrix3::zeros();
        let mut rhs = Vector3::zeros();
        for (a, p, _) in &axes {
            let proj = Matrix3::identity() - a * a.transpose();
            m += proj;
            rhs += proj * p;
        }
        if let Some(x) = m.try_inverse().map(|mi| mi * rhs) {
            let far = axes
                .iter()
                .map(|(a, p, _)| ((x - p) - a * a.dot(&(x - p))).norm())
                .fold(0.0, f64::max);
            if far < tol * (1.0 + x.norm()) {
                return LoopKind::Spherical;
            }
        }
    }
    LoopKind::Spatial
}

/// Closes the loop from `options.starts` seeded starts and measures its mobility
/// (module docs): the distinct closed postures, `N − rank` at the least singular,
/// its check by continuation, the kind of loop and the Grübler–Kutzbach counts.
pub fn close_loop(
    lm: &LoopModel,
    options: &ClosureOptions,
) -> Result<LoopClosure, KinematicsError> {
    let model = &lm.model;
    let mut data = Data::new(model);
    let target = IkTarget::Pose(Pose::identity());
    let ik = IkOptions {
        max_iterations: options.max_iterations,
        tolerance: options.tolerance,
        restarts: 0,
        seed: options.seed,
        ..IkOptions::default()
    };
    let mut found: Vec<ClosedPosture> = vec![];
    let mut q = vec![0.0; model.dof()];
    let mut starts = Starts::new(model, None, options.seed);
    for _ in 0..options.starts {
        starts.next_into(&mut q);
        let s = solve_ik_from(model, &mut data, lm.copy, &target, &q, &ik)?;
        if !s.converged {
            continue;
        }
        if found
            .iter()
            .any(|p| distance(model, &p.angles, &s.angles) < tolerance::CLOSURE_DISTINCT)
        {
            continue;
        }
        let (_, j) = lm.closure_jacobian(&mut data, &s.angles)?;
        let (sv, _) = spectrum(&j);
        found.push(ClosedPosture {
            angles: s.angles,
            residual: s.residual,
            rank: rank_of(&sv),
        });
    }
    // Least singular first (highest rank), then in the order found.
    found.sort_by_key(|p| std::cmp::Reverse(p.rank));
    let n = model.dof();
    let (mut mobility, mut first_order, mut verified, mut rank, mut kind) =
        (None, None, false, None, None);
    if let Some(best) = found.first() {
        let (_, j) = lm.closure_jacobian(&mut data, &best.angles)?;
        let (sv, v) = spectrum(&j);
        let r = rank_of(&sv);
        rank = Some(r);
        kind = Some(kind_of(&j));
        // Count the null directions along which a step, projected back onto the
        // closure, stays a step's length away on both sides.
        let h = tolerance::CLOSURE_STEP;
        let mut confirmed = 0;
        for c in r..n {
            let mut both = true;
            for sign in [1.0, -1.0] {
                let start: Vec<f64> = (0..n)
                    .map(|i| best.angles[i] + sign * h * v[(i, c)])
                    .collect();
                let s = solve_ik_from(model, &mut data, lm.copy, &target, &start, &ik)?;
                // A unit null vector moves some joint by h/√n at least.
                if !s.converged
                    || distance(model, &s.angles, &best.angles) < 0.5 * h / (n as f64).sqrt()
                {
                    both = false;
                }
            }
            confirmed += usize::from(both);
        }
        verified = confirmed == n - r;
        mobility = Some(confirmed);
        first_order = Some(n - r);
    }
    Ok(LoopClosure {
        postures: found,
        mobility,
        first_order_mobility: first_order,
        mobility_verified: verified,
        rank,
        kind,
        gruebler_spatial: lm.gruebler_spatial(),
        gruebler_planar: lm.gruebler_planar(),
    })
}

/// A catalog (TOML) of one link type `BEN` whose two joint axes are `a = 2` apart
/// along their common normal at a twist of 60°, the feet of the common normal half
/// a JointLength outside the port faces so that consecutive links meet with no
/// offset, and one R joint of length 1: four `BEN` in a ring satisfy Bennett's
/// conditions (opposite links equal, `a / sin α` equal, zero offsets), a spatial
/// 4R loop with one degree of freedom where Grübler–Kutzbach counts −2.
pub const BENNETT_CATALOG: &str = r#"
[[joint]]
name = "R"
kind = "revolute"
length = 1.0

[[link]]
name = "BEN"
ports = [
  { position = [0.0, 0.0, 0.5], normal = [0.0, 0.0, -1.0] },
  { position = [2.0, 0.4330127018922193, -0.25], normal = [0.0, -0.8660254037844386, 0.5] },
]
"#;

/// [`close_loop`] for every AIM of `aims` (each a single loop), in parallel, in
/// list order: the same answers as one by one.
pub fn close_loops(
    aims: &[Aim],
    catalog: &Catalog,
    options: &ClosureOptions,
) -> Result<Vec<LoopClosure>, KinematicsError> {
    use rayon::prelude::*;
    aims.par_iter()
        .map(|a| close_loop(&LoopModel::new(a, catalog)?, options))
        .collect()
}

/// How many loops of a list close, and with which mobility and kind.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LoopTally {
    /// Loops tallied.
    pub loops: usize,
    /// Loops with no closed posture found.
    pub not_assemblable: usize,
    /// Closing loops by (mobility, kind): how many.
    pub by_mobility: std::collections::BTreeMap<(usize, &'static str), usize>,
    /// Closing loops more mobile to first order than by continuation (shaky at
    /// the posture examined).
    pub unverified: usize,
    /// Closing loops whose mobility exceeds the spatial Grübler–Kutzbach count
    /// (clamped at 0): overconstrained for the spatial formula.
    pub overconstrained: usize,
}

impl LoopTally {
    /// The tally of `closures`.
    pub fn of(closures: &[LoopClosure]) -> Self {
        let mut t = LoopTally {
            loops: closures.len(),
            ..LoopTally::default()
        };
        for c in closures {
            match (c.mobility, c.kind) {
                (Some(m), Some(k)) => {
                    *t.by_mobility.entry((m, k.as_str())).or_default() += 1;
                    if !c.mobility_verified {
                        t.unverified += 1;
                    }
                    if m as i64 > c.gruebler_spatial.max(0) {
                        t.overconstrained += 1;
                    }
                }
                _ => t.not_assemblable += 1,
            }
        }
        t
    }

    /// Closing loops of mobility at least 1 (mechanisms).
    pub fn mobile(&self) -> usize {
        self.by_mobility
            .iter()
            .filter(|((m, _), _)| *m > 0)
            .map(|(_, n)| n)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn closure(text: &str) -> LoopClosure {
        let c = Catalog::thesis();
        let aim = Aim::parse(text).unwrap();
        close_loop(
            &LoopModel::new(&aim, &c).unwrap(),
            &ClosureOptions::default(),
        )
        .unwrap()
    }

    #[test]
    fn a_rhombus_of_prisms_is_a_planar_four_bar() {
        // Every prism joined on ports 1 and 2 of one side face: four parallel axes,
        // a rhombus of side PortSeparation = 3.
        let r = closure("2 0 0 1 L\n1 2 0 0 L\n0 1 2 0 L\n0 0 1 2 L\nR R R R 0");
        assert!(r.closes());
        assert_eq!(r.kind, Some(LoopKind::Planar));
        assert_eq!(
            (r.mobility, r.gruebler_spatial, r.gruebler_planar),
            (Some(1), -2, 1)
        );
        assert!(r.mobility_verified);
        assert_eq!(r.matches_gruebler(), Some(false));
        for p in &r.postures {
            assert!(p.residual < 1e-9);
        }
    }

    #[test]
    fn bennett_loops_are_overconstrained_and_mobile() {
        let c = Catalog::from_toml_str(BENNETT_CATALOG, "bennett.toml").unwrap();
        let names = |s: &str| vec![s.to_string(); 4];
        let e =
            modrob_aim::loops::LoopEnumeration::new(&c, &names("BEN"), &names("R"), None).unwrap();
        let aims: Vec<Aim> = e.iter().collect();
        assert_eq!(aims.len(), 4);
        let closures = close_loops(&aims, &c, &ClosureOptions::default()).unwrap();
        for r in &closures {
            // Spatial (neither planar nor spherical), one degree of freedom where
            // Grübler–Kutzbach counts −2: Bennett's linkage.
            assert_eq!(r.kind, Some(LoopKind::Spatial));
            assert_eq!((r.mobility, r.first_order_mobility), (Some(1), Some(1)));
            assert_eq!(r.gruebler_spatial, -2);
            assert_eq!(r.rank, Some(3));
        }
        let t = LoopTally::of(&closures);
        assert_eq!(
            (t.mobile(), t.overconstrained, t.not_assemblable),
            (4, 4, 0)
        );
    }

    #[test]
    fn a_square_of_turns_is_shaky_not_mobile() {
        // Ports 1 and 3 (adjacent faces, one end): the loop closes at the zero
        // posture only, where its Jacobian loses a rank that no motion follows.
        let r = closure("3 0 0 1 L\n1 3 0 0 L\n0 1 3 0 L\n0 0 1 3 L\nR R R R 0");
        assert!(r.closes());
        assert_eq!((r.mobility, r.first_order_mobility), (Some(0), Some(1)));
        assert!(!r.mobility_verified);
    }

    #[test]
    fn most_prism_loops_do_not_close() {
        // A triangle of prisms: spatial count −3, and no closed posture.
        let r = closure("2 0 1 L\n1 2 0 L\n0 1 2 L\nR R R 0");
        assert!(!r.closes());
        assert_eq!((r.mobility, r.kind, r.gruebler()), (None, None, None));
    }

    #[test]
    fn trees_have_no_loop() {
        let c = Catalog::thesis();
        let aim = Aim::parse("1 L\n2 L\nR 0").unwrap();
        assert!(matches!(
            LoopModel::new(&aim, &c),
            Err(KinematicsError::Loop { .. })
        ));
    }
}
