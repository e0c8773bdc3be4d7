//! Jacobians of tree robots (5.1.3, 5.3.1): the spatial Jacobian (5.25)–(5.27), the
//! body Jacobian (5.62) and the end-link Jacobian (5.69)–(5.71), for any link of a
//! tree. Columns follow the joint variables (AIM column order); a column of a joint
//! not on the path from the base to the chosen link is zero. Each function runs
//! [`forward_kinematics`] first, writes the result into `data.jacobian` and
//! returns it; none allocates.

use crate::error::KinematicsError;
use crate::model::{forward_kinematics, Data, Model};
use crate::se3::{angular, linear, transform_twist_inverse, twist};
use nalgebra::Matrix6xX;

/// Eqs. (5.25), (5.26): the spatial Jacobian `J^s = (ξ_b^1 … ξ_b^n)` of link `end`
/// (0-based): the base-frame twists of the joints between the base and `end`, so
/// that `ξ_ee = J^s θ̇` (5.27).
pub fn spatial_jacobian<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    end: usize,
) -> Result<&'d Matrix6xX<f64>, KinematicsError> {
    model.check_link(end)?;
    forward_kinematics(model, data, q)?;
    data.jacobian.fill(0.0);
    for &c in model.support(end) {
        let col = data.twists.fixed_view::<6, 1>(0, c).into_owned();
        data.jacobian.fixed_view_mut::<6, 1>(0, c).copy_from(&col);
    }
    Ok(&data.jacobian)
}

/// Eq. (5.62): the body Jacobian `J^b = Ad_{g_we}⁻¹ J^s` of link `end`, its columns
/// the joint twists written in the end link's frame (so that `V_e^b = J^b θ̇`, (5.63)).
pub fn body_jacobian<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    end: usize,
) -> Result<&'d Matrix6xX<f64>, KinematicsError> {
    model.check_link(end)?;
    forward_kinematics(model, data, q)?;
    let g = data.poses[end];
    data.jacobian.fill(0.0);
    for &c in model.support(end) {
        let xi = data.twists.fixed_view::<6, 1>(0, c).into_owned();
        let xb = transform_twist_inverse(&g, &xi);
        data.jacobian.fixed_view_mut::<6, 1>(0, c).copy_from(&xb);
    }
    Ok(&data.jacobian)
}

/// Eq. (5.69): `J^E = [[I, −S(p_we)], [0, I]] J^s` of link `end`: rows 1–3 the
/// velocity of the end link's origin, rows 4–6 its angular velocity, both in the base
/// frame. Its first three rows are the end-link Jacobian `J^e = J_1^E` (5.70), (5.71),
/// see [`end_link_jacobian`].
pub fn end_link_jacobian_6<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    end: usize,
) -> Result<&'d Matrix6xX<f64>, KinematicsError> {
    model.check_link(end)?;
    forward_kinematics(model, data, q)?;
    fill_end_link_jacobian(model, data, end);
    Ok(&data.jacobian)
}

/// Eqs. (5.70), (5.71): the end-link Jacobian `J^e` (3 × n) of link `end`, relating
/// joint rates to the velocity of the origin of its frame: `v = J^e θ̇`. Returned as
/// the first three rows of `data.jacobian` (a view; rows 4–6 hold `J_2^E`).
pub fn end_link_jacobian<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    end: usize,
) -> Result<
    nalgebra::MatrixView<'d, f64, nalgebra::U3, nalgebra::Dyn, nalgebra::U1, nalgebra::U6>,
    KinematicsError,
> {
    end_link_jacobian_6(model, data, q, end)?;
    Ok(data.jacobian.fixed_rows::<3>(0))
}

/// (5.69) on the twists already in `data` (after forward kinematics).
pub(crate) fn fill_end_link_jacobian(model: &Model, data: &mut Data, end: usize) {
    let p = data.poses[end].translation.vector;
    data.jacobian.fill(0.0);
    for &c in model.support(end) {
        end_link_column(data, c, &p);
    }
}

/// Column `c` of (5.69) for an end link at `p`, from the twist in `data`: the
/// velocity of the point `p` and the angular velocity, `(v − p × w, w)`; written into
/// `data.jacobian` and returned.
pub(crate) fn end_link_column(
    data: &mut Data,
    c: usize,
    p: &nalgebra::Vector3<f64>,
) -> nalgebra::Vector6<f64> {
    let xi = data.twists.fixed_view::<6, 1>(0, c).into_owned();
    let (v, w) = (linear(&xi), angular(&xi));
    let col = twist(v - p.cross(&w), w);
    data.jacobian.fixed_view_mut::<6, 1>(0, c).copy_from(&col);
    col
}
