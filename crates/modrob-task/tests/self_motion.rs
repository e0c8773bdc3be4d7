//! The best branch of a redundant robot is a local maximum of the TEC on its
//! self-motion manifold (`Branch::Best`, the refinement of `modrob_task::selfmotion`),
//! checked independently of the refinement: on a sample of the 4- and 5-DOF serial
//! R robots of Table 4.3 at the points of Tables 6.2 and 6.3, at every reached point
//! the TEC's gradient along the manifold at the chosen posture is below the
//! refinement's tolerance, and no posture on the manifold near it has a higher TEC.

use modrob_aim::Catalog;
use modrob_kinematics::{end_link_jacobian_6, solve_ik_from, Data, IkOptions, IkTarget, Model};
use modrob_task::acef::{Acef, Branch, WorkspaceCheck};
use modrob_task::preference::Preference;
use modrob_task::space::{Problem, Structure};
use modrob_task::task::{Criterion, TaskSpec};
use modrob_task::tolerance::REFINE_GRADIENT;
use nalgebra::{DMatrix, DVector};

/// How much higher (relative to the TEC, at least 1) a posture near the chosen one
/// may score before the chosen one is not a local maximum: with the gradient below
/// [`REFINE_GRADIENT`] a posture 0.1 rad away gains at most about 10⁻⁷ of the TEC
/// on a flat manifold; a refinement cut short leaves gradients of order 1 and gains
/// of order 10⁻² at the first neighbour.
const NEAR_EXCESS: f64 = 1e-6;

/// The gradient of this test's own central differences may exceed the
/// refinement's by their truncation error (both about 10⁻⁸ of the TEC): the bound
/// checked is this multiple of [`REFINE_GRADIENT`].
const GRADIENT_SLACK: f64 = 2.0;

/// The end link's manipulability `√det(JJᵀ)` on the position rows (the TEC of
/// the ACEF under `Criterion::Manipulability`) and that Jacobian.
fn tec(model: &Model, data: &mut Data, end: usize, q: &[f64]) -> (f64, DMatrix<f64>) {
    let j6 = end_link_jacobian_6(model, data, q, end).unwrap();
    let j = DMatrix::from_fn(3, q.len(), |r, c| j6[(r, c)]);
    ((&j * j.transpose()).determinant().max(0.0).sqrt(), j)
}

/// An orthonormal basis of the null space of `j` (3 × n): the right singular
/// vectors of its n − 3 least singular values.
fn null_basis(j: &DMatrix<f64>) -> Vec<DVector<f64>> {
    let n = j.ncols();
    let eig = (j.transpose() * j).symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    order[..n - 3]
        .iter()
        .map(|&i| eig.eigenvectors.column(i).into_owned())
        .collect()
}

/// The NIK from `q` onto the task point, to a residual far below the ACEF's.
fn pull(model: &Model, data: &mut Data, end: usize, x: &IkTarget, q: &[f64]) -> Option<Vec<f64>> {
    let o = IkOptions {
        max_iterations: 50,
        tolerance: 1e-12,
        restarts: 0,
        ..IkOptions::default()
    };
    let s = solve_ik_from(model, data, end, x, q, &o).unwrap();
    s.converged.then_some(s.angles)
}

/// The check of the module documentation on every `stride`-th configuration of
/// the `dof`-DOF space with the points of `task`; returns the points checked and
/// those left out as reached only within the check's tolerance.
fn check_space(dof: usize, stride: usize, task: &TaskSpec) -> (usize, usize) {
    let c = Catalog::thesis();
    let acef = Acef::new(
        &c,
        task.clone(),
        Criterion::Manipulability,
        Preference::builtin(&["different-ends"]).unwrap(),
        WorkspaceCheck {
            branch: Branch::Best,
            ..WorkspaceCheck::default()
        },
    )
    .unwrap();
    let space = Problem::new(acef, &Structure::serial_r(dof)).unwrap();
    let (mut checked, mut boundary) = (0, 0);
    for cfg in space.configurations().iter().step_by(stride) {
        let aim = space.aim(cfg).unwrap();
        let e = space.acef().evaluate(&aim).unwrap();
        let model = Model::new(&aim, &c, 0).unwrap();
        let end = model.link_count() - 1;
        let mut data = Data::new(&model);
        for (i, p) in e.points.iter().enumerate() {
            if !p.reached() {
                continue;
            }
            let x = IkTarget::Position(task.points()[i].position());
            let q0 = &p.angles;
            let (t0, j) = tec(&model, &mut data, end, q0);
            assert!(
                (t0 - p.value).abs() <= 1e-9 * t0.max(1.0),
                "{cfg:?} point {}: TEC {t0} at the chosen posture, reported {}",
                i + 1,
                p.value
            );
            let scale = t0.max(1.0);
            // The gradient along the manifold (central differences on the tangents).
            let basis = null_basis(&j);
            let h = 1e-5;
            let g: f64 = basis
                .iter()
                .map(|v| {
                    let at = |s: f64, data: &mut Data| {
                        let q: Vec<f64> = q0.iter().zip(v.iter()).map(|(a, b)| a + s * b).collect();
                        tec(&model, data, end, &q).0
                    };
                    let d = (at(h, &mut data) - at(-h, &mut data)) / (2.0 * h);
                    d * d
                })
                .sum::<f64>()
                .sqrt();
            assert!(
                g <= GRADIENT_SLACK * REFINE_GRADIENT * scale,
                "{cfg:?} point {}: the TEC {t0} has gradient {g:e} along the self-motion manifold at the chosen branch {q0:?}",
                i + 1
            );
            // Postures on the manifold near it.
            let mut near: Vec<Vec<f64>> = Vec::new();
            if basis.len() == 1 {
                // The 1-D manifold traced both ways by pulled steps of 0.01 rad.
                for sign in [1.0, -1.0] {
                    let mut q = q0.clone();
                    let mut dir = basis[0].clone() * sign;
                    for _ in 0..10 {
                        let probe: Vec<f64> = q
                            .iter()
                            .zip(dir.iter())
                            .map(|(a, b)| a + 0.01 * b)
                            .collect();
                        let Some(next) = pull(&model, &mut data, end, &x, &probe) else {
                            break;
                        };
                        let v = null_basis(&tec(&model, &mut data, end, &next).1).remove(0);
                        dir = if v.dot(&dir) < 0.0 { -v } else { v };
                        q = next;
                        near.push(q.clone());
                    }
                }
            } else {
                // A disc of the 2-D manifold: radii 0.003–0.1 rad, 12 directions.
                for r in [0.003, 0.01, 0.03, 0.1] {
                    for k in 0..12 {
                        let a = std::f64::consts::TAU * k as f64 / 12.0;
                        let probe: Vec<f64> = (0..q0.len())
                            .map(|c| q0[c] + r * (a.cos() * basis[0][c] + a.sin() * basis[1][c]))
                            .collect();
                        near.extend(pull(&model, &mut data, end, &x, &probe));
                    }
                }
            }
            if pull(&model, &mut data, end, &x, q0).is_none() {
                // Reached only within the check's tolerance (the point lies on the
                // workspace's boundary, the NIK stalls above 1e-12 at a singular
                // posture): no manifold to trace.
                boundary += 1;
                continue;
            }
            assert!(
                near.len() >= 8,
                "{cfg:?} point {}: the manifold was not traced",
                i + 1
            );
            for q in &near {
                let t = tec(&model, &mut data, end, q).0;
                assert!(
                    t <= t0 + NEAR_EXCESS * scale,
                    "{cfg:?} point {}: the chosen branch's TEC {t0} at {q0:?}, {t} at {q:?} near it on the manifold",
                    i + 1
                );
            }
            checked += 1;
        }
    }
    (checked, boundary)
}

#[test]
fn the_best_branch_of_a_redundant_robot_is_a_local_maximum_on_its_self_motion_manifold() {
    let mut checked = Vec::new();
    for task in [TaskSpec::table_6_2(), TaskSpec::table_6_3()] {
        checked.push(check_space(4, 23, &task));
        checked.push(check_space(5, 301, &task));
    }
    assert!(
        checked.iter().all(|&(n, b)| n >= 10 && b * 10 <= n),
        "reached points checked and left out on the workspace's boundary (4-DOF and 5-DOF, Tables 6.2 and 6.3): {checked:?}"
    );
    eprintln!("checked, on the boundary: {checked:?}");
}
