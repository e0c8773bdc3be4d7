//! The load a task asks its robot to hold (issue #22 item 5, 6.2 extended): gravity
//! and a payload at the end frame, the joint torques that hold them at a posture, and
//! the *torque ratio* `max_j |τ_j| / τ_max_j` read from them — at most 1 when every
//! joint is within its torque (or force) limit, its complement the torque margin.
//!
//! The torques are the generalized gravity of the robot's own bodies
//! ([`modrob_kinematics::generalized_gravity`] on its [`DynamicsModel`]) plus the
//! payload's ([`add_payload_torques`], through the end frame's Jacobian (5.69)):
//! what the joints must exert to keep the robot still at a task point. The task file
//! gives them under `[load]`; `[workspace_check] max_torque_ratio` turns them into a
//! requirement on every posture the ACEF accepts ([`crate::acef::WorkspaceCheck`]),
//! and `modrob evaluate` reports the ratio of every chosen posture.

use modrob_kinematics::dynamics::{add_payload_torques, DynamicsData, DynamicsModel, Payload};
use modrob_kinematics::{generalized_gravity, KinematicsError, Pose};
use nalgebra::{Matrix6xX, Rotation3, Vector3};

/// Gravity and the payload of a task, in the world frame of its task points.
#[derive(Clone, Debug, PartialEq)]
pub struct Load {
    /// Gravity in the world frame (default `(0, 0, −9.81)`).
    pub gravity: Vector3<f64>,
    /// The payload at the end frame (default none).
    pub payload: Payload,
}

impl Default for Load {
    fn default() -> Self {
        Load {
            gravity: Vector3::new(0.0, 0.0, -9.81),
            payload: Payload::none(),
        }
    }
}

/// A robot's means of holding a [`Load`]: its dynamics (bodies, masses, torque
/// limits) and the load with gravity turned into the robot's base frame.
#[derive(Clone, Debug)]
pub struct Holding {
    dynamics: DynamicsModel,
    /// Gravity in the robot's base frame.
    gravity: Vector3<f64>,
    payload: Payload,
}

impl Holding {
    /// `load` held by the robot of `dynamics` whose base stands at `base_pose` in the
    /// world frame of the load's gravity.
    pub fn new(dynamics: DynamicsModel, load: &Load, base_pose: &Pose) -> Self {
        Holding {
            dynamics,
            gravity: base_pose.rotation.inverse() * load.gravity,
            payload: load.payload.clone(),
        }
    }

    /// The joint forces that hold the robot and its payload still at `q`, by joint
    /// variable, given the end frame's Jacobian `j6` (5.69) and orientation
    /// `end_rotation` at `q`, both in the base frame.
    pub fn torques(
        &self,
        q: &[f64],
        j6: &Matrix6xX<f64>,
        end_rotation: &Rotation3<f64>,
    ) -> Result<Vec<f64>, KinematicsError> {
        let mut data = DynamicsData::new(&self.dynamics);
        let mut tau = generalized_gravity(&self.dynamics, &mut data, q, &self.gravity)?.to_vec();
        add_payload_torques(j6, end_rotation, &self.payload, &self.gravity, &mut tau);
        Ok(tau)
    }

    /// The torque ratio at `q` ([`DynamicsModel::torque_ratio`] of
    /// [`Holding::torques`]).
    pub fn ratio(
        &self,
        q: &[f64],
        j6: &Matrix6xX<f64>,
        end_rotation: &Rotation3<f64>,
    ) -> Result<f64, KinematicsError> {
        Ok(self
            .dynamics
            .torque_ratio(&self.torques(q, j6, end_rotation)?))
    }

    /// The robot's dynamics.
    pub fn dynamics(&self) -> &DynamicsModel {
        &self.dynamics
    }
}
