//! Property tests: the dense simplex against clarabel, the verdict against an
//! independent convex-hull test, invariance under rigid motions, and the exact
//! cones against the inscribed pyramids.

use super::*;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus,
    SupportedConeT::{NonnegativeConeT, ZeroConeT},
};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3, Vector6};
use proptest::prelude::*;

/// A random contact: position in a cube, normal pointing roughly at the origin
/// (so that about half the grasps are force closure), frame turned about it.
fn contact() -> impl Strategy<Value = Contact> {
    (
        prop::array::uniform3(-1.0f64..1.0),
        prop::array::uniform3(-0.9f64..0.9),
        0.0f64..std::f64::consts::TAU,
    )
        .prop_filter_map("degenerate normal", |(p, noise, phi)| {
            let p = Vector3::from(p);
            let n = -p + Vector3::from(noise);
            if n.norm() < 1e-3 || p.norm() < 1e-3 {
                return None;
            }
            Some(Contact::from_normal(p, n.normalize()).spun(phi))
        })
}

fn grasp(
    contacts: std::ops::RangeInclusive<usize>,
    sides: std::ops::RangeInclusive<usize>,
) -> impl Strategy<Value = Grasp> {
    (
        prop::collection::vec(contact(), contacts),
        0.05f64..1.0,
        sides,
    )
        .prop_map(|(cs, mu, m)| Grasp::new(mu, m, ContactModel::PointWithFriction, cs).unwrap())
}

fn rotation() -> impl Strategy<Value = Matrix3<f64>> {
    (prop::array::uniform3(-1.0f64..1.0), -3.0f64..3.0).prop_filter_map("axis", |(a, angle)| {
        let a = Vector3::from(a);
        (a.norm() > 1e-3)
            .then(|| *Rotation3::from_axis_angle(&Unit::new_normalize(a), angle).matrix())
    })
}

/// Independent test (no ray shooting): the origin is interior to H(W) iff W spans ℝ⁶
/// affinely and the origin is a convex combination with every weight positive, i.e.
/// max s subject to Σλ_j w_j = 0, Σλ_j = 1, λ_j ≥ s has s* > 0. Returns s*·N
/// (1 when the origin is the centroid), or `None` if clarabel does not solve it.
fn hull_margin(w: &[Vector6<f64>]) -> Option<f64> {
    let n = w.len();
    let (mut ri, mut ci, mut v) = (Vec::new(), Vec::new(), Vec::new());
    for (j, wj) in w.iter().enumerate() {
        for k in 0..6 {
            if wj[k] != 0.0 {
                ri.push(k);
                ci.push(j);
                v.push(wj[k]);
            }
        }
        ri.push(6);
        ci.push(j);
        v.push(1.0);
        ri.push(7 + j);
        ci.push(j);
        v.push(-1.0);
        ri.push(7 + j);
        ci.push(n);
        v.push(1.0);
    }
    let a = CscMatrix::new_from_triplets(7 + n, n + 1, ri, ci, v);
    let mut b = vec![0.0; 7 + n];
    b[6] = 1.0;
    let mut q = vec![0.0; n + 1];
    q[n] = -1.0;
    let p = CscMatrix::<f64>::zeros((n + 1, n + 1));
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .ok()?;
    let mut solver = DefaultSolver::new(
        &p,
        &q,
        &a,
        &b,
        &[ZeroConeT(7), NonnegativeConeT(n)],
        settings,
    )
    .ok()?;
    solver.solve();
    matches!(solver.solution.status, SolverStatus::Solved).then(|| solver.solution.x[n] * n as f64)
}

fn run(g: &Grasp, scaling: WrenchScaling, solver: LpSolver) -> Report {
    force_closure(g, Options { scaling, solver }).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn dense_simplex_agrees_with_clarabel(g in grasp(2..=5, 3..=24), scaling in prop_oneof![Just(WrenchScaling::Unit), Just(WrenchScaling::Raw)], random_t in prop::array::uniform6(-1.0f64..1.0), use_random_t: bool) {
        // LPs of the form (2): the columns a_j = w_j − P of a random grasp, t either
        // −P (the test's own LP) or a random direction.
        let mut w = Vec::new();
        primitive_wrenches(&g, scaling, &mut w);
        let p = centroid(&w);
        let cols: Vec<Vector6<f64>> = w.iter().map(|x| x - p).collect();
        let t = if use_random_t { Vector6::from(random_t) } else { -p };
        prop_assume!(t.norm() > 1e-6);
        let t = t / t.norm();
        let dense = simplex::solve_ray_lp(&cols, &t);
        let ipm = conic::solve_ray_lp_clarabel(&cols, &t);
        let rank = affine_rank(&w, &p);
        match (dense, ipm) {
            (simplex::DenseOutcome::Optimal { z, x, .. }, Ok(conic::ConicOutcome::Optimal { z: zc, .. })) => {
                prop_assert!((z - zc).abs() <= 1e-6 * z.abs().max(1.0), "dense {z} clarabel {zc}");
                // x is feasible for (2).
                for a in &cols {
                    prop_assert!(a.dot(&x) <= 1.0 + 1e-7);
                }
                prop_assert_eq!(rank, 6);
            }
            (simplex::DenseOutcome::Unbounded { .. }, Ok(conic::ConicOutcome::Unbounded)) => {}
            (simplex::DenseOutcome::RankDeficient, _) | (simplex::DenseOutcome::Unbounded { .. }, _) if rank < 6 => {}
            (d, c) => prop_assert!(false, "dense {d:?} vs clarabel {c:?} (rank {rank})"),
        }
    }

    #[test]
    fn verdict_agrees_with_independent_hull_test(g in grasp(2..=5, 3..=16)) {
        let r = run(&g, WrenchScaling::Raw, LpSolver::Dense);
        let mut w = Vec::new();
        primitive_wrenches(&g, WrenchScaling::Raw, &mut w);
        let rank = affine_rank(&w, &centroid(&w));
        let margin = hull_margin(&w);
        prop_assume!(margin.is_some());
        let margin = margin.unwrap();
        // Skip grasps within numerical reach of the boundary.
        prop_assume!(margin.abs() > 1e-5);
        if let Some(z) = r.z_max {
            prop_assume!((z - 1.0).abs() > 1e-6);
        }
        let independent = rank == 6 && margin > 0.0;
        prop_assert_eq!(r.force_closure, independent, "z = {:?}, margin = {}, rank = {}, reason = {:?}", r.z_max, margin, rank, r.reason);
        // The unit-wrench verdict is the same (erratum 13).
        prop_assert_eq!(run(&g, WrenchScaling::Unit, LpSolver::Dense).force_closure, independent);
    }

    #[test]
    fn invariant_under_rigid_motions(g in grasp(3..=5, 3..=20), rot in rotation(), shift in prop::array::uniform3(-3.0f64..3.0)) {
        let shift = Vector3::from(shift);
        let moved = g.transformed(&rot, &shift);
        let turned = g.transformed(&rot, &Vector3::zeros());
        let raw = run(&g, WrenchScaling::Raw, LpSolver::Dense);
        let raw_moved = run(&moved, WrenchScaling::Raw, LpSolver::Dense);
        // Raw wrenches move by the (linear) adjoint map, which keeps ratios along the
        // ray: z_max itself is invariant.
        match (raw.z_max, raw_moved.z_max) {
            (Some(a), Some(b)) => {
                prop_assume!((a - 1.0).abs() > 1e-6);
                prop_assert!((a - b).abs() <= 1e-6 * a.max(1.0), "{a} vs {b}");
            }
            (a, b) => prop_assert_eq!(a.is_none(), b.is_none(), "{:?} vs {:?}", raw, raw_moved),
        }
        prop_assert_eq!(raw.force_closure, raw_moved.force_closure);
        // Unit wrenches: lengths change under translation, so only the verdict is
        // invariant; a pure rotation keeps z_max too.
        let unit = run(&g, WrenchScaling::Unit, LpSolver::Dense);
        prop_assert_eq!(unit.force_closure, run(&moved, WrenchScaling::Unit, LpSolver::Dense).force_closure);
        if let (Some(a), Some(b)) = (unit.z_max, run(&turned, WrenchScaling::Unit, LpSolver::Dense).z_max) {
            prop_assert!((a - b).abs() <= 1e-6 * a.max(1.0), "{a} vs {b}");
        }
    }

    #[test]
    fn pyramid_force_closure_implies_exact_force_closure(g in grasp(2..=4, 3..=12)) {
        let pyramid = run(&g, WrenchScaling::Raw, LpSolver::Dense);
        let exact = force_closure_exact(&g).unwrap();
        if pyramid.force_closure {
            prop_assert!(exact.force_closure, "{pyramid:?} vs {exact:?}");
        }
        if let (Some(zp), Some(ze)) = (pyramid.z_max, exact.z_max) {
            prop_assert!(ze <= zp + 1e-6 * zp.max(1.0), "exact {ze} > pyramid {zp}");
            // The pyramid contains the cone of friction μ cos(π/m).
            let inner = g.with_mu(g.mu() * (std::f64::consts::PI / g.sides() as f64).cos()).unwrap();
            if let Some(zi) = force_closure_exact(&inner).unwrap().z_max {
                prop_assert!(zp <= zi + 1e-6 * zi.max(1.0), "pyramid {zp} > inner exact {zi}");
            }
        }
    }

    #[test]
    fn cone_ipm_agrees_with_clarabel(g in grasp(3..=5, 3..=3), soft in prop::option::of(0.0f64..0.3)) {
        // The dedicated interior-point method of the exact-cone test against clarabel
        // on the same SOCP, point contacts and soft fingers.
        let g = match soft {
            Some(gamma) => Grasp::new(g.mu(), 3, ContactModel::SoftFinger { gamma }, g.contacts().to_vec()).unwrap(),
            None => g,
        };
        let p = raw_centroid(&g);
        let mut w = Vec::new();
        primitive_wrenches(&g, WrenchScaling::Raw, &mut w);
        prop_assume!(affine_rank(&w, &p) == 6 && p.norm() > 1e-6);
        let t = -p / p.norm();
        let mut rows = Vec::new();
        conic::exact_cone_rows(&g, &p, &mut rows);
        let mut ipm = socp::ExactConeIpm::new();
        for r in &rows {
            ipm.push_cone(*r);
        }
        let ours = ipm.solve(&t);
        let theirs = conic::solve_exact_cone_clarabel(&g, &p, &t);
        match (ours, theirs) {
            (socp::SocpOutcome::Optimal { z, x, .. }, Ok(conic::ConicOutcome::Optimal { z: zc, .. })) => {
                prop_assert!((z - zc).abs() <= tolerance::SOCP_CLARABEL_AGREEMENT * zc.abs().max(1.0), "ipm {z} clarabel {zc}");
                // x is feasible: every cone constraint holds up to the solver tolerance.
                for r in &rows {
                    let s0 = 1.0 - r[0].dot(&x);
                    let rim = r[1].dot(&x).hypot(r[2].dot(&x));
                    prop_assert!(rim <= s0 + 1e-7 * x.norm().max(1.0), "{rim} > {s0}");
                }
            }
            (ours, theirs) => prop_assert!(false, "ipm {ours:?} vs clarabel {theirs:?}"),
        }
    }
}

proptest! {
    // Each case runs a dozen tests (every μ or γ, or every scale): fewer cases.
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    #[test]
    fn verdict_is_invariant_under_scaling(g in grasp(3..=5, 3..=16), e in -20i32..=20, shift in prop::array::uniform3(-1e3f64..1e3)) {
        // The grasp scaled by 10^e and moved by 10^e · shift: the same grasp in
        // other units, so the same verdict; raw z_max is even the same number.
        let k = 10f64.powi(e);
        let scaled = Grasp::new(
            g.mu(),
            g.sides(),
            g.model(),
            g.contacts()
                .iter()
                .map(|c| Contact { position: (c.position + Vector3::from(shift)) * k, frame: c.frame })
                .collect(),
        )
        .unwrap();
        let raw = run(&g, WrenchScaling::Raw, LpSolver::Dense);
        if let Some(z) = raw.z_max {
            prop_assume!((z - 1.0).abs() > 1e-6);
        }
        let raw_scaled = run(&scaled, WrenchScaling::Raw, LpSolver::Dense);
        prop_assert_eq!(raw.force_closure, raw_scaled.force_closure, "{:?} vs {:?}", raw, raw_scaled);
        if let (Some(a), Some(b)) = (raw.z_max, raw_scaled.z_max) {
            prop_assert!((a - b).abs() <= 1e-6 * a.max(1.0), "{a} vs {b}");
        }
        for scaling in [WrenchScaling::Unit, WrenchScaling::Raw] {
            prop_assert_eq!(run(&scaled, scaling, LpSolver::Dense).force_closure, raw.force_closure, "{:?}", scaling);
        }
        let (exact, exact_scaled) = (force_closure_exact(&g).unwrap(), force_closure_exact(&scaled).unwrap());
        if let Some(z) = exact.z_max {
            prop_assume!((z - 1.0).abs() > 1e-6);
        }
        prop_assert_eq!(exact.force_closure, exact_scaled.force_closure, "{:?} vs {:?}", exact, exact_scaled);
    }

    #[test]
    fn verdict_is_monotone_in_mu(g in grasp(2..=4, 3..=12), soft in prop::option::of(0.0f64..0.3)) {
        // More friction never removes force closure, up to μ = 1e300 and beyond, for
        // unit and raw pyramids and exact cones, point contacts and soft fingers.
        let g = match soft {
            Some(gamma) => Grasp::new(g.mu(), g.sides(), ContactModel::SoftFinger { gamma }, g.contacts().to_vec()).unwrap(),
            None => g,
        };
        for kind in 0..3 {
            let mut closed_at = None;
            for mu in [g.mu(), 1.0, 3.0, 30.0, 1e3, 1e6, 1e9, 1e100, 1e154, 1e200, 1e300, f64::MAX] {
                let h = g.with_mu(mu).unwrap();
                let r = match kind {
                    0 => run(&h, WrenchScaling::Unit, LpSolver::Dense),
                    1 => run(&h, WrenchScaling::Raw, LpSolver::Dense),
                    _ => force_closure_exact(&h).unwrap_or_else(|e| panic!("mu = {mu}, {h:?}: {e}")),
                };
                prop_assert!(r.centroid.iter().all(|x| x.is_finite()), "mu = {mu}: {r:?}");
                if let Some(z) = r.z_max {
                    prop_assert!(z.is_finite());
                }
                match closed_at {
                    Some(m) => prop_assert!(r.force_closure, "kind {kind}: FC at mu = {m}, not at {mu}: {r:?}"),
                    None if r.force_closure => closed_at = Some(mu),
                    None => {}
                }
            }
        }
    }

    #[test]
    fn verdict_is_monotone_in_gamma(g in grasp(2..=3, 3..=8)) {
        // More torsional friction never removes force closure either.
        for exact in [false, true] {
            let mut closed_at = None;
            for gamma in [0.0, 0.05, 0.3, 3.0, 1e3, 1e6, 1e100, 1e200, f64::MAX] {
                let h = Grasp::new(g.mu(), g.sides(), ContactModel::SoftFinger { gamma }, g.contacts().to_vec()).unwrap();
                let r = if exact { force_closure_exact(&h).unwrap() } else { run(&h, WrenchScaling::Unit, LpSolver::Dense) };
                match closed_at {
                    Some(m) => prop_assert!(r.force_closure, "exact {exact}: FC at gamma = {m}, not at {gamma}: {r:?}"),
                    None if r.force_closure => closed_at = Some(gamma),
                    None => {}
                }
            }
        }
    }
}
