//! Kinematic equivalence of AIMs (thesis 5.2): Def. 5.12 with the `(d, α)` pre-test
//! (5.40)–(5.41), the offset angles of (5.42)–(5.43) and the extended forward
//! kinematic map (5.34) with the end link's symmetric rotations.
//!
//! Two serial robots `A` (twists `ξ`) and `B` (twists `ζ`), each at its zero posture,
//! are kinematically equivalent when there are signs `s_i = ±1`, joint offsets `φ_i`
//! and a symmetric rotation `G` of `B`'s end link (about its own origin) with
//!
//! `f_A(θ) = f_B(s θ + φ) G` for every `θ` (5.35).
//!
//! By the product of exponentials this holds exactly when, at the posture `φ` of
//! `B`, its joint twists are `s_i ξ_i` (Def. 5.11, (5.31)) and its end link sits
//! where `A`'s does up to `G` (5.35 at `θ = 0`). The test follows 5.2.2: joint types
//! and `(d, α)` of successive axes first; then, axis by axis, the offset `φ_{i−1}`
//! that turns (or slides) `ζ_i` about `ζ_{i−1}` onto `±ξ_i` — the angle between the
//! axes' directions projected on the plane normal to `ζ_{i−1}` (5.42), or between
//! their feet when they are parallel (the case (5.43) covers); an axis collinear
//! with the previous one leaves the offset free and 0 is taken — and finally the
//! last offset and `G` from the end-link poses. Where two choices of sign fit, both
//! are followed.

use crate::error::KinematicsError;
use crate::model::{forward_kinematics, Data, Model};
use crate::ports::Motion;
use crate::se3::{angular, exp_twist, linear, transform_twist, Pose, Twist};
use crate::tolerance::{EQUIVALENCE, PARALLEL};
use modrob_aim::{Aim, Catalog};
use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};
use std::f64::consts::PI;

/// A serial robot at its zero posture: its joint twists in the base frame, base to
/// end, one per degree of freedom (the representative `ξ̄ = (A, 0)` of (5.32)), the
/// motions, the end link's initial pose `T_bk(0)` (5.33) and the end link's
/// symmetric rotations (5.34), as matrices in its own frame.
#[derive(Clone, Debug)]
pub struct SerialChain {
    /// Twists, base to end.
    pub twists: Vec<Twist>,
    /// Motion of each twist.
    pub motions: Vec<Motion>,
    /// Joint variable (index into the model's vector) of each twist.
    pub variables: Vec<usize>,
    /// `T_bk(0)`.
    pub end_pose: Pose,
    /// 0-based end link.
    pub end_link: usize,
    /// Symmetric rotations of the end link (identity first).
    pub end_symmetries: Vec<Matrix3<f64>>,
}

/// (5.32), (5.33): the serial chain of `model` at its zero posture. Errors when the
/// robot branches (Def. 5.12 is for serial robots, 5.2.1).
pub fn serial_chain(model: &Model, catalog: &Catalog) -> Result<SerialChain, KinematicsError> {
    let mut path = Vec::new();
    let mut link = model.base();
    loop {
        let ch = model.children(link);
        match ch.len() {
            0 => break,
            1 => {
                path.push(ch[0]);
                link = ch[0];
            }
            n => {
                return Err(KinematicsError::NotSerial {
                    link: link + 1,
                    children: n,
                    operation: "kinematic equivalence (Def. 5.12)",
                })
            }
        }
    }
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &vec![0.0; model.dof()])?;
    let (mut twists, mut motions, mut variables) = (Vec::new(), Vec::new(), Vec::new());
    for &l in &path {
        if let Some(d) = model.parent_dyad(l) {
            for (k, mo) in d.motions.iter().enumerate() {
                let c = d.first_variable + k;
                twists.push(data.twists.column(c).into_owned());
                motions.push(*mo);
                variables.push(c);
            }
        }
    }
    let end_symmetries = catalog
        .link(&model.link_types()[link])?
        .rotation_group()
        .rotations()
        .iter()
        .filter_map(|r| r.matrix)
        .collect();
    Ok(SerialChain {
        twists,
        motions,
        variables,
        end_pose: data.poses[link],
        end_link: link,
        end_symmetries,
    })
}

/// Eqs. (5.40), (5.41): the skew angle `α ∈ [0, π]` and the signed shortest distance
/// `d` between two revolute (or helical) axes. For parallel axes (5.41) divides by
/// zero; `d` is then the distance between the lines.
///
/// ```
/// use modrob_kinematics::equivalence::axis_parameters;
/// use modrob_kinematics::se3::twist;
/// use nalgebra::Vector3;
/// // Two axes of Example 5.14's ξ̄₁: along −z at x = 0 and at x = −3.
/// let a = twist(Vector3::zeros(), -Vector3::z());
/// let b = twist(Vector3::new(0.0, -3.0, 0.0), -Vector3::z());
/// let (d, alpha) = axis_parameters(&a, &b);
/// assert!((d - 3.0).abs() < 1e-12 && alpha.abs() < 1e-12);
/// ```
pub fn axis_parameters(prev: &Twist, next: &Twist) -> (f64, f64) {
    let (v1, w1) = (linear(prev), angular(prev));
    let (v2, w2) = (linear(next), angular(next));
    let alpha = w1.cross(&w2).norm().atan2(w1.dot(&w2));
    let s = alpha.sin();
    if s.abs() > PARALLEL.sqrt() {
        (-(v1.dot(&w2) + v2.dot(&w1)) / s, alpha)
    } else {
        let (q1, q2) = (w1.cross(&v1), w2.cross(&v2));
        (((q2 - q1).cross(&w1)).norm(), alpha)
    }
}

/// The `(d, α)` pre-test of 5.2.2 for successive rotary axes, in a form that is the
/// same for both senses of every axis: `(|d|, min(α, π − α))` for each pair of
/// successive revolute or helical axes, `None` for pairs involving a translation.
pub fn pretest_signature(chain: &SerialChain) -> Vec<Option<(f64, f64)>> {
    chain
        .twists
        .windows(2)
        .zip(chain.motions.windows(2))
        .map(|(t, m)| {
            if matches!(m[0], Motion::Prismatic) || matches!(m[1], Motion::Prismatic) {
                None
            } else {
                let (d, a) = axis_parameters(&t[0], &t[1]);
                Some((d.abs(), a.min(PI - a)))
            }
        })
        .collect()
}

/// A proof of kinematic equivalence (Def. 5.12): `f_A(θ) = f_B(s θ + φ) G`.
#[derive(Clone, Debug, PartialEq)]
pub struct Equivalence {
    /// `s_i = ±1`, per degree of freedom, base to end.
    pub signs: Vec<f64>,
    /// `φ_i`, per degree of freedom, base to end.
    pub offsets: Vec<f64>,
    /// `G`: the symmetric rotation of `B`'s end link, in its frame (5.34).
    pub end_rotation: Matrix3<f64>,
}

fn same_motion(a: Motion, b: Motion) -> bool {
    match (a, b) {
        (Motion::Helical(p), Motion::Helical(q)) => (p - q).abs() < EQUIVALENCE,
        (x, y) => x == y,
    }
}

/// The motion `e^{χ̂ φ}` along twist `χ` as a pose.
fn motion(chi: &Twist, phi: f64) -> Pose {
    exp_twist(chi, phi)
}

/// The direction of a twist's line: `w` for a rotation or screw, `v` for a translation.
fn direction(t: &Twist, m: Motion) -> Vector3<f64> {
    match m {
        Motion::Prismatic => linear(t),
        _ => angular(t),
    }
}

fn signed_angle(a: &Vector3<f64>, b: &Vector3<f64>, axis: &Vector3<f64>) -> f64 {
    axis.dot(&a.cross(b)).atan2(a.dot(b))
}

/// Candidate offsets `φ` along `chi` (motion `mc`) that take `eta` onto `±target`
/// (5.42), (5.43).
fn offset_candidates(chi: &Twist, mc: Motion, eta: &Twist, target: &Twist, mt: Motion) -> Vec<f64> {
    let mut out = Vec::new();
    match mc {
        Motion::Prismatic => {
            let a = linear(chi);
            if matches!(mt, Motion::Prismatic) {
                out.push(0.0);
            } else {
                // Ad_{trans(φa)} (v, w) = (v + φ a × w, w).
                let aw = a.cross(&angular(eta));
                let n2 = aw.norm_squared();
                for s in [1.0, -1.0] {
                    if n2 < PARALLEL {
                        out.push(0.0);
                    } else {
                        out.push(aw.dot(&(linear(target) * s - linear(eta))) / n2);
                    }
                }
            }
        }
        _ => {
            let a = angular(chi);
            let c = a.cross(&linear(chi)) / a.norm_squared();
            let (ue, ut) = (direction(eta, mt), direction(target, mt));
            let proj = |u: Vector3<f64>| u - a * a.dot(&u);
            let pe = proj(ue);
            if pe.norm() > EQUIVALENCE.sqrt() {
                // (5.42): the angle between the directions' projections.
                for s in [1.0, -1.0] {
                    let pt = proj(ut * s);
                    if pt.norm() > EQUIVALENCE.sqrt() {
                        out.push(signed_angle(&pe, &pt, &a));
                    }
                }
            } else if matches!(mt, Motion::Prismatic) {
                out.push(0.0);
            } else {
                // Parallel axes: the angle between their feet on the rotation axis.
                let foot = |t: &Twist| {
                    let w = angular(t);
                    let q = w.cross(&linear(t)) / w.norm_squared();
                    proj(q - c)
                };
                let (fe, ft) = (foot(eta), foot(target));
                if fe.norm() < EQUIVALENCE.sqrt() || ft.norm() < EQUIVALENCE.sqrt() {
                    out.push(0.0);
                } else {
                    out.push(signed_angle(&fe, &ft, &a));
                }
            }
        }
    }
    out
}

/// The offset `φ` with `e^{χ̂ φ} = x`, if there is one.
fn offset_of(chi: &Twist, mc: Motion, x: &Pose) -> Option<f64> {
    let phi = match mc {
        Motion::Prismatic => linear(chi).dot(&x.translation.vector) / linear(chi).norm_squared(),
        _ => {
            let a = angular(chi);
            let r = x.rotation.matrix();
            let vee = Vector3::new(
                r[(2, 1)] - r[(1, 2)],
                r[(0, 2)] - r[(2, 0)],
                r[(1, 0)] - r[(0, 1)],
            ) * 0.5;
            (a.dot(&vee)).atan2((r.trace() - 1.0) * 0.5)
        }
    };
    let m = motion(chi, phi);
    ((m.to_homogeneous() - x.to_homogeneous()).norm() < EQUIVALENCE * 10.0).then_some(phi)
}

fn search(
    a: &SerialChain,
    b: &SerialChain,
    i: usize,
    e: Pose,
    signs: &mut Vec<f64>,
    offsets: &mut Vec<f64>,
) -> Option<Equivalence> {
    let k = a.twists.len();
    if i == k {
        // Last offset and the end-link symmetry (5.34), (5.35) at θ = 0.
        let chi = transform_twist(&e, &b.twists[k - 1]);
        let tb = e * b.end_pose;
        for g in &b.end_symmetries {
            let gp = Pose::from_parts(
                Translation3::identity(),
                Rotation3::from_matrix_unchecked(*g),
            );
            let x = a.end_pose * gp.inverse() * tb.inverse();
            if let Some(phi) = offset_of(&chi, b.motions[k - 1], &x) {
                let mut offs = offsets.clone();
                offs.push(phi);
                return Some(Equivalence {
                    signs: signs.clone(),
                    offsets: offs,
                    end_rotation: *g,
                });
            }
        }
        return None;
    }
    let candidates: Vec<f64> = if i == 0 {
        vec![]
    } else {
        let chi = transform_twist(&e, &b.twists[i - 1]);
        let eta = transform_twist(&e, &b.twists[i]);
        offset_candidates(&chi, b.motions[i - 1], &eta, &a.twists[i], a.motions[i])
    };
    let tries: Vec<Option<f64>> = if i == 0 {
        vec![None]
    } else {
        candidates.into_iter().map(Some).collect()
    };
    for phi in tries {
        let e2 = match phi {
            Some(p) => e * motion(&b.twists[i - 1], p),
            None => e,
        };
        let eta = transform_twist(&e2, &b.twists[i]);
        for s in [1.0, -1.0] {
            if (eta * s - a.twists[i]).norm() < EQUIVALENCE {
                if let Some(p) = phi {
                    offsets.push(p);
                }
                signs.push(s);
                if let Some(found) = search(a, b, i + 1, e2, signs, offsets) {
                    return Some(found);
                }
                signs.pop();
                if phi.is_some() {
                    offsets.pop();
                }
            }
        }
    }
    None
}

/// Def. 5.12 for two serial chains: `Some(proof)` when `A ~ B`, `None` otherwise.
pub fn chains_equivalent(a: &SerialChain, b: &SerialChain) -> Option<Equivalence> {
    if a.twists.len() != b.twists.len()
        || a.motions
            .iter()
            .zip(&b.motions)
            .any(|(x, y)| !same_motion(*x, *y))
    {
        return None;
    }
    if a.twists.is_empty() {
        return b
            .end_symmetries
            .iter()
            .find(|g| {
                (a.end_pose.rotation.matrix() - b.end_pose.rotation.matrix() * **g).norm()
                    < EQUIVALENCE
                    && (a.end_pose.translation.vector - b.end_pose.translation.vector).norm()
                        < EQUIVALENCE
            })
            .map(|g| Equivalence {
                signs: vec![],
                offsets: vec![],
                end_rotation: *g,
            });
    }
    let (sa, sb) = (pretest_signature(a), pretest_signature(b));
    let differ = sa.iter().zip(&sb).any(|(x, y)| match (x, y) {
        (Some((d1, a1)), Some((d2, a2))) => {
            (d1 - d2).abs() > EQUIVALENCE || (a1 - a2).abs() > EQUIVALENCE
        }
        (None, None) => false,
        _ => true,
    });
    if differ {
        return None;
    }
    search(a, b, 0, Pose::identity(), &mut Vec::new(), &mut Vec::new())
}

/// Def. 5.12: whether the serial robots `a` and `b` (models with their bases) are
/// kinematically equivalent, with the signs, offsets and end-link rotation that show
/// it. Errors when either robot branches.
pub fn kinematically_equivalent(
    a: &Model,
    b: &Model,
    catalog: &Catalog,
) -> Result<Option<Equivalence>, KinematicsError> {
    let (ca, cb) = (serial_chain(a, catalog)?, serial_chain(b, catalog)?);
    Ok(chains_equivalent(&ca, &cb))
}

/// Independent check of an equivalence (5.35): the largest difference between
/// `f_A(θ)` and `f_B(sθ + φ) G` (4×4 matrix norm) over `samples` seeded random
/// postures.
pub fn check_equivalence(
    a: &Model,
    b: &Model,
    catalog: &Catalog,
    eq: &Equivalence,
    samples: usize,
    seed: u64,
) -> Result<f64, KinematicsError> {
    use rand::SeedableRng;
    let (ca, cb) = (serial_chain(a, catalog)?, serial_chain(b, catalog)?);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (mut da, mut db) = (Data::new(a), Data::new(b));
    let g = Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_matrix_unchecked(eq.end_rotation),
    );
    let mut worst: f64 = 0.0;
    for _ in 0..samples {
        let mut qa = vec![0.0; a.dof()];
        let mut qb = vec![0.0; b.dof()];
        for (i, (&va, &vb)) in ca.variables.iter().zip(&cb.variables).enumerate() {
            let t = crate::sample::half_open(&mut rng, -PI, PI);
            qa[va] = t;
            qb[vb] = eq.signs[i] * t + eq.offsets[i];
        }
        forward_kinematics(a, &mut da, &qa)?;
        forward_kinematics(b, &mut db, &qb)?;
        let diff =
            da.poses[ca.end_link].to_homogeneous() - (db.poses[cb.end_link] * g).to_homogeneous();
        worst = worst.max(diff.norm());
    }
    Ok(worst)
}

/// The kinematic equivalence classes (Def. 5.12) of `aims`, each robot rooted at
/// link `base` (0-based): a partition of `0..aims.len()` into classes, each class in
/// increasing order, classes ordered by their first member. Robots are first
/// bucketed by joint motions and `(d, α)` signature (5.40)–(5.41), then compared
/// within a bucket.
///
/// When some robot branches, all are compared as trees ([`trees_equivalent`]),
/// bucketed by their motions and number of end links.
///
/// Errors name the first AIM that cannot be modelled.
pub fn kinematic_classes(
    aims: &[Aim],
    catalog: &Catalog,
    base: usize,
) -> Result<Vec<Vec<usize>>, KinematicsError> {
    let mut models = Vec::with_capacity(aims.len());
    for aim in aims {
        models.push(Model::new(aim, catalog, base)?);
    }
    if models
        .iter()
        .any(|m| (0..m.link_count()).any(|l| m.children(l).len() > 1))
    {
        return tree_classes(&models, catalog);
    }
    let mut chains = Vec::with_capacity(aims.len());
    for model in &models {
        chains.push(serial_chain(model, catalog)?);
    }
    Ok(chain_classes(&chains))
}

/// The kinematic equivalence classes (Def. 5.12) of serial chains: a partition of
/// `0..chains.len()` into classes, each in increasing order, classes ordered by
/// their first member. Chains are first bucketed by joint motions and `(d, α)`
/// signature (5.40)–(5.41), then compared within a bucket
/// ([`chains_equivalent`]).
pub fn chain_classes(chains: &[SerialChain]) -> Vec<Vec<usize>> {
    let mut parent: Vec<usize> = (0..chains.len()).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    // Bucket key: motions and the rounded pre-test signature.
    let key = |c: &SerialChain| -> Vec<i64> {
        let mut k: Vec<i64> = c.motions.iter().map(motion_code).collect();
        for s in pretest_signature(c) {
            match s {
                None => k.push(i64::MIN),
                Some((d, a)) => {
                    k.push((d * 1e5).round() as i64);
                    k.push((a * 1e5).round() as i64);
                }
            }
        }
        k
    };
    let mut buckets: std::collections::BTreeMap<Vec<i64>, Vec<usize>> = Default::default();
    for (i, c) in chains.iter().enumerate() {
        buckets.entry(key(c)).or_default().push(i);
    }
    for members in buckets.values() {
        for (x, &i) in members.iter().enumerate() {
            for &j in &members[x + 1..] {
                let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                if ri != rj && chains_equivalent(&chains[i], &chains[j]).is_some() {
                    parent[ri.max(rj)] = ri.min(rj);
                }
            }
        }
    }
    let mut classes: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for i in 0..chains.len() {
        let r = find(&mut parent, i);
        classes.entry(r).or_default().push(i);
    }
    let mut out: Vec<Vec<usize>> = classes.into_values().collect();
    out.sort_by_key(|c| c[0]);
    out
}

/// (5.32), (5.33) for a serial assembly of real modules: the joint twists of `model`
/// at joint position 0 in its world frame (`basePose`'s), base to TCP (the columns
/// of [`AssemblyModel::spatial_jacobian`], rows `(v, w)`), their motions, and the
/// TCP's pose as the end pose, with no symmetric rotation but the identity (a
/// module's free connector is keyed). Joint limits are left out, as Def. 5.12
/// leaves them. Errors when a joint is not between the base and the TCP (the
/// assembly branches).
///
/// [`AssemblyModel::spatial_jacobian`]: crate::assembly::AssemblyModel::spatial_jacobian
pub fn assembly_chain(model: &crate::assembly::AssemblyModel) -> Result<SerialChain, String> {
    use crate::assembly::NodeKind;
    let zero = vec![0.0; model.dof()];
    let poses = model.forward(&zero).map_err(|e| e.to_string())?;
    let j = model.spatial_jacobian(&zero).map_err(|e| e.to_string())?;
    let mut on_path = Vec::new();
    let mut at = Some(model.tcp);
    while let Some(i) = at {
        if let NodeKind::Joint { variable, kind, .. } = model.nodes[i].kind {
            on_path.push((variable, kind));
        }
        at = model.nodes[i].parent;
    }
    if on_path.len() != model.dof() {
        return Err(format!(
            "{} of the assembly's {} joints are not between the base and the TCP: kinematic equivalence (Def. 5.12) is for serial robots",
            model.dof() - on_path.len(),
            model.dof()
        ));
    }
    on_path.reverse();
    Ok(SerialChain {
        twists: on_path
            .iter()
            .map(|&(v, _)| Twist::from_iterator((0..6).map(|r| j[(r, v)])))
            .collect(),
        motions: on_path
            .iter()
            .map(|&(_, k)| match k {
                modrob_aim::JointKind::Prismatic => Motion::Prismatic,
                _ => Motion::Revolute,
            })
            .collect(),
        variables: on_path.iter().map(|&(v, _)| v).collect(),
        end_pose: poses[model.tcp],
        end_link: model.tcp,
        end_symmetries: vec![Matrix3::identity()],
    })
}

/// A tree robot at its zero posture, as the extension of Def. 5.12 to trees needs:
/// every degree of freedom's twist in the base frame (5.25), its motion and its place
/// in the tree of degrees of freedom (the previous degree of freedom on the path
/// from the base), and every end link's pose `T_bk(0)` (5.33) and symmetric
/// rotations (5.34).
#[derive(Clone, Debug)]
pub struct TreeChain {
    /// Twist of each joint variable, in the base frame at the zero posture.
    pub twists: Vec<Twist>,
    /// Motion of each joint variable.
    pub motions: Vec<Motion>,
    /// For each joint variable, its successors in the tree of degrees of freedom.
    pub children: Vec<Vec<usize>>,
    /// The joint variables that start at the base.
    pub roots: Vec<usize>,
    /// For each joint variable that ends at an end link: that end link.
    pub ends: Vec<Option<ChainEnd>>,
}

/// An end link of a [`TreeChain`].
#[derive(Clone, Debug)]
pub struct ChainEnd {
    /// The 0-based link.
    pub link: usize,
    /// Its pose `T_bk(0)` at the zero posture (5.33).
    pub pose: Pose,
    /// Its symmetric rotations (5.34), identity first.
    pub symmetries: Vec<Matrix3<f64>>,
}

/// (5.32)–(5.34) for a tree: the [`TreeChain`] of `model`.
pub fn tree_chain(model: &Model, catalog: &Catalog) -> Result<TreeChain, KinematicsError> {
    let n = model.dof();
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &vec![0.0; n])?;
    let twists = (0..n).map(|c| data.twists.column(c).into_owned()).collect();
    let mut motions = vec![Motion::Revolute; n];
    let mut children = vec![Vec::new(); n];
    let mut roots = Vec::new();
    let mut ends = vec![None; n];
    for d in model.dyads() {
        let first = d.first_variable;
        let last = first + d.motions.len() - 1;
        for (k, mo) in d.motions.iter().enumerate() {
            motions[first + k] = *mo;
            if k > 0 {
                children[first + k - 1].push(first + k);
            }
        }
        match model.parent_dyad(d.predecessor) {
            Some(p) => children[p.first_variable + p.motions.len() - 1].push(first),
            None => roots.push(first),
        }
        if model.children(d.successor).is_empty() {
            let symmetries = catalog
                .link(&model.link_types()[d.successor])?
                .rotation_group()
                .rotations()
                .iter()
                .filter_map(|r| r.matrix)
                .collect();
            ends[last] = Some(ChainEnd {
                link: d.successor,
                pose: data.poses[d.successor],
                symmetries,
            });
        }
    }
    Ok(TreeChain {
        twists,
        motions,
        children,
        roots,
        ends,
    })
}

/// A proof of kinematic equivalence of two tree robots (Def. 5.12 extended to trees):
/// a one-to-one map of `A`'s joint variables onto `B`'s that keeps the tree of
/// degrees of freedom, with signs and offsets, such that every end link `k` of `A`
/// satisfies `f_A^k(θ) = f_B^{k'}(sθ + φ) G_k` (5.35) for all `θ`, `k'` the end link
/// of `B` it maps to and `G_k` one of `k'`'s symmetric rotations.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeEquivalence {
    /// For each joint variable of `A`, the joint variable of `B` it maps to.
    pub variables: Vec<usize>,
    /// `s_i = ±1` for each joint variable of `A`.
    pub signs: Vec<f64>,
    /// `φ_i`, added to `B`'s variable `variables[i]`.
    pub offsets: Vec<f64>,
    /// `(end link of A, end link of B, G)` for every end link of `A` (0-based).
    pub end_rotations: Vec<(usize, usize, Matrix3<f64>)>,
}

/// Work of the tree search: `A`'s variable `a` is matched to `B`'s `b`, which sits
/// at `E` (the motions of the offsets of its ancestors); its own offset and its
/// successors are still to be found.
type Pending = (usize, usize, Pose);

struct TreeState {
    variables: Vec<Option<usize>>,
    signs: Vec<f64>,
    offsets: Vec<f64>,
    ends: Vec<(usize, usize, Matrix3<f64>)>,
}

/// The bijections of `0..n` (n ≤ 6 for the thesis' modules), as index vectors.
fn permutations(n: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut p: Vec<usize> = (0..n).collect();
    fn go(k: usize, p: &mut [usize], out: &mut Vec<Vec<usize>>) {
        if k == p.len() {
            out.push(p.to_vec());
            return;
        }
        for i in k..p.len() {
            p.swap(k, i);
            go(k + 1, p, out);
            p.swap(k, i);
        }
    }
    go(0, &mut p, &mut out);
    out
}

/// Matches `A`'s variables `ca` to `B`'s `cb` (some bijection) with `B` at `e`: each
/// `Ad_e ζ` must be `±ξ` (5.31); on success pushes the pending work and records the
/// map and signs, then continues the search.
fn match_children(
    a: &TreeChain,
    b: &TreeChain,
    ca: &[usize],
    cb: &[usize],
    e: &Pose,
    pending: &mut Vec<Pending>,
    st: &mut TreeState,
) -> bool {
    if ca.len() != cb.len() {
        return false;
    }
    for perm in permutations(ca.len()) {
        let mut signs = Vec::with_capacity(ca.len());
        let ok = ca.iter().zip(&perm).all(|(&x, &pi)| {
            let y = cb[pi];
            if !same_motion(a.motions[x], b.motions[y])
                || a.ends[x].is_some() != b.ends[y].is_some()
                || a.children[x].len() != b.children[y].len()
            {
                return false;
            }
            let eta = transform_twist(e, &b.twists[y]);
            match [1.0, -1.0]
                .into_iter()
                .find(|s| (eta * *s - a.twists[x]).norm() < EQUIVALENCE)
            {
                Some(s) => {
                    signs.push(s);
                    true
                }
                None => false,
            }
        });
        if !ok {
            continue;
        }
        let mark = pending.len();
        for ((&x, &pi), &s) in ca.iter().zip(&perm).zip(&signs) {
            st.variables[x] = Some(cb[pi]);
            st.signs[x] = s;
            pending.push((x, cb[pi], *e));
        }
        if tree_search(a, b, pending, st) {
            return true;
        }
        pending.truncate(mark);
        for &x in ca {
            st.variables[x] = None;
        }
    }
    false
}

fn tree_search(
    a: &TreeChain,
    b: &TreeChain,
    pending: &mut Vec<Pending>,
    st: &mut TreeState,
) -> bool {
    let Some((x, y, e)) = pending.pop() else {
        return true;
    };
    let chi = transform_twist(&e, &b.twists[y]);
    let found = if let (
        Some(ChainEnd {
            link: la, pose: ta, ..
        }),
        Some(ChainEnd {
            link: lb,
            pose: tb,
            symmetries: syms,
        }),
    ) = (&a.ends[x], &b.ends[y])
    {
        // An end link: the offset and G from the end-link poses (5.34), (5.35).
        let tb = e * tb;
        let mut found = false;
        for g in syms {
            let gp = Pose::from_parts(
                Translation3::identity(),
                Rotation3::from_matrix_unchecked(*g),
            );
            let t = *ta * gp.inverse() * tb.inverse();
            if let Some(phi) = offset_of(&chi, b.motions[y], &t) {
                st.offsets[x] = phi;
                st.ends.push((*la, *lb, *g));
                if tree_search(a, b, pending, st) {
                    found = true;
                    break;
                }
                st.ends.pop();
            }
        }
        found
    } else if a.children[x].is_empty() {
        // Neither an end link nor followed by anything: cannot happen in a tree
        // model; nothing to match.
        st.offsets[x] = 0.0;
        tree_search(a, b, pending, st)
    } else {
        // The offset of y: the candidates (5.42), (5.43) of every pair of successors
        // (one successor's axis may be collinear with y's and leave the offset free,
        // another fix it); then all successors matched under each.
        let (ca, cb) = (&a.children[x], &b.children[y]);
        let mut candidates: Vec<f64> = Vec::new();
        for &xa in ca {
            for &yb in cb {
                let eta = transform_twist(&e, &b.twists[yb]);
                for phi in offset_candidates(&chi, b.motions[y], &eta, &a.twists[xa], a.motions[xa])
                {
                    if !candidates.iter().any(|c| (c - phi).abs() < EQUIVALENCE) {
                        candidates.push(phi);
                    }
                }
            }
        }
        let mut found = false;
        for phi in candidates {
            let e2 = e * motion(&b.twists[y], phi);
            st.offsets[x] = phi;
            if match_children(a, b, ca, cb, &e2, pending, st) {
                found = true;
                break;
            }
        }
        found
    };
    if !found {
        pending.push((x, y, e));
    }
    found
}

/// Def. 5.12 extended to tree robots (5.2.1: "it can be extended for a more general
/// tree-structure modular robot"): `Some(proof)` when there is a one-to-one map of
/// joint variables keeping the tree of degrees of freedom, with signs and offsets,
/// under which every end link of `a` moves as the corresponding end link of `b` up
/// to one of its symmetric rotations (5.34), (5.35); `None` otherwise. Serial robots
/// are the special case of one end link ([`chains_equivalent`]).
pub fn trees_equivalent(a: &TreeChain, b: &TreeChain) -> Option<TreeEquivalence> {
    let n = a.twists.len();
    if n != b.twists.len() || a.ends.iter().flatten().count() != b.ends.iter().flatten().count() {
        return None;
    }
    let mut st = TreeState {
        variables: vec![None; n],
        signs: vec![1.0; n],
        offsets: vec![0.0; n],
        ends: Vec::new(),
    };
    let mut pending = Vec::new();
    if !match_children(
        a,
        b,
        &a.roots,
        &b.roots,
        &Pose::identity(),
        &mut pending,
        &mut st,
    ) {
        return None;
    }
    Some(TreeEquivalence {
        variables: st
            .variables
            .iter()
            .map(|v| v.unwrap_or(usize::MAX))
            .collect(),
        signs: st.signs,
        offsets: st.offsets,
        end_rotations: st.ends,
    })
}

/// [`trees_equivalent`] for two models (serial or branching), with their bases.
pub fn tree_equivalent(
    a: &Model,
    b: &Model,
    catalog: &Catalog,
) -> Result<Option<TreeEquivalence>, KinematicsError> {
    Ok(trees_equivalent(
        &tree_chain(a, catalog)?,
        &tree_chain(b, catalog)?,
    ))
}

/// Independent check of a tree equivalence (5.35): the largest difference between
/// `f_A^k(θ)` and `f_B^{k'}(sθ + φ) G_k` (4×4 matrix norm) over all end links and
/// `samples` seeded random postures.
pub fn check_tree_equivalence(
    a: &Model,
    b: &Model,
    eq: &TreeEquivalence,
    samples: usize,
    seed: u64,
) -> Result<f64, KinematicsError> {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (mut da, mut db) = (Data::new(a), Data::new(b));
    let mut worst: f64 = 0.0;
    for _ in 0..samples {
        let qa: Vec<f64> = (0..a.dof())
            .map(|_| crate::sample::half_open(&mut rng, -PI, PI))
            .collect();
        let mut qb = vec![0.0; b.dof()];
        for (i, &v) in eq.variables.iter().enumerate() {
            let slot = qb.get_mut(v).ok_or(KinematicsError::WrongDof {
                found: v + 1,
                expected: b.dof(),
                joints: b.joint_count(),
            })?;
            *slot = eq.signs[i] * qa[i] + eq.offsets[i];
        }
        forward_kinematics(a, &mut da, &qa)?;
        forward_kinematics(b, &mut db, &qb)?;
        for (la, lb, g) in &eq.end_rotations {
            let gp = Pose::from_parts(
                Translation3::identity(),
                Rotation3::from_matrix_unchecked(*g),
            );
            let diff = da.poses[*la].to_homogeneous() - (db.poses[*lb] * gp).to_homogeneous();
            worst = worst.max(diff.norm());
        }
    }
    Ok(worst)
}

/// A bucket code of a joint variable's motion for the class searches: revolute 0,
/// prismatic 1, helical `2 + pitch` in millionths (equal pitches share a bucket).
fn motion_code(m: &Motion) -> i64 {
    match m {
        Motion::Revolute => 0,
        Motion::Prismatic => 1,
        Motion::Helical(p) => 2 + (p * 1e6).round() as i64,
    }
}

/// [`kinematic_classes`] for robots of which some branch: pairwise
/// [`trees_equivalent`] within buckets of equal motions and number of end links.
fn tree_classes(models: &[Model], catalog: &Catalog) -> Result<Vec<Vec<usize>>, KinematicsError> {
    let mut chains = Vec::with_capacity(models.len());
    for m in models {
        chains.push(tree_chain(m, catalog)?);
    }
    let key = |c: &TreeChain| -> Vec<i64> {
        let mut k: Vec<i64> = c.motions.iter().map(motion_code).collect();
        k.sort_unstable();
        k.push(c.ends.iter().flatten().count() as i64);
        k
    };
    let mut buckets: std::collections::BTreeMap<Vec<i64>, Vec<usize>> = Default::default();
    for (i, c) in chains.iter().enumerate() {
        buckets.entry(key(c)).or_default().push(i);
    }
    let mut class_of: Vec<usize> = (0..models.len()).collect();
    for members in buckets.values() {
        let mut reps: Vec<usize> = Vec::new();
        for &i in members {
            // Equivalence is an equivalence relation: compare with one member of
            // each class found so far.
            match reps
                .iter()
                .find(|&&r| trees_equivalent(&chains[i], &chains[r]).is_some())
            {
                Some(&r) => class_of[i] = r,
                None => reps.push(i),
            }
        }
    }
    let mut classes: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for (i, &r) in class_of.iter().enumerate() {
        classes.entry(r).or_default().push(i);
    }
    let mut out: Vec<Vec<usize>> = classes.into_values().collect();
    out.sort_by_key(|c| c[0]);
    Ok(out)
}
