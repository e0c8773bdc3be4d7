//! What the ACEF (6.4) needs of a robot, behind one small trait, so that one ACEF
//! evaluates both the thesis' robots (an AIM's serial chain over a catalog,
//! [`AimRobot`]) and assemblies of real modules from a CoBRA/Timor module database
//! ([`ModuleRobot`]): the joint variables and their starting box (the kinematics
//! crate's [`IkModel`]), the NIK of one end frame from one start, that frame's
//! Jacobian (5.69), where one is known, a sound reach bound ([`ReachBound`]), and,
//! where the task asks for them, whether a posture is collision-free and what share
//! of its joints' torque limits holding the task's load there takes
//! ([`crate::load`]); each robot carries the collision model and dynamics the task asks
//! for ([`crate::acef::Acef::aim_robot`], [`crate::acef::Acef::module_robot`]).

use crate::error::TaskError;
use crate::load::Holding;
use crate::reach::ReachBound;
use modrob_kinematics::assembly::AssemblyModel;
use modrob_kinematics::collision::{aim_clearance, check, CollisionData, CollisionModel};
use modrob_kinematics::ik::IkModel;
use modrob_kinematics::{
    end_link_jacobian_6, solve_ik_from, Data, IkOptions, IkSolution, IkTarget, KinematicsError,
    Model,
};
use nalgebra::Matrix6xX;

/// A serial robot as the ACEF evaluates it: one end frame whose origin (or pose)
/// the task points constrain, in the frame of the robot's base.
pub trait TaskRobot {
    /// The forward model the NIK iterates on (joint variables, start box, limits).
    type Ik: IkModel;
    /// The forward model.
    fn ik(&self) -> &Self::Ik;
    /// The NIK (5.3) of the end frame from `start` alone (`options.restarts` is not
    /// read), as [`solve_ik_from`] for an AIM.
    fn solve_from(
        &self,
        data: &mut Data,
        target: &IkTarget,
        start: &[f64],
        options: &IkOptions,
    ) -> Result<IkSolution, KinematicsError>;
    /// Eq. (5.69) of the end frame at `q`: rows 1–3 the velocity of its origin, rows
    /// 4–6 its angular velocity, both in the base frame.
    fn end_jacobian_6<'d>(
        &self,
        data: &'d mut Data,
        q: &[f64],
    ) -> Result<&'d Matrix6xX<f64>, KinematicsError>;
    /// A sound reach bound of the end frame's origin, if the robot has one (a chain
    /// of revolute joints); `None` turns the bound off.
    fn reach_bound(&self) -> Option<ReachBound>;
    /// Whether the posture `q` is free of self-collision and of the workcell's
    /// obstacles, by the robot's collision model; `true` for a robot that carries
    /// none (the ACEF asks only with `collision_free = true`, issue #22 item 5).
    fn collision_free(&self, data: &mut Data, q: &[f64]) -> Result<bool, KinematicsError> {
        let _ = (data, q);
        Ok(true)
    }
    /// The torque ratio `max_j |τ_j| / τ_max_j` of holding the task's load still at
    /// `q` ([`Holding::ratio`]); `None` for a robot that carries no dynamics (the
    /// ACEF asks only when the task has a `[load]` or `max_torque_ratio`).
    fn torque_ratio(&self, data: &mut Data, q: &[f64]) -> Result<Option<f64>, KinematicsError> {
        let _ = (data, q);
        Ok(None)
    }
}

/// A serial chain from an AIM's base (link 1) to its one end link, the robot of
/// Chapter 6.
#[derive(Debug)]
pub struct AimRobot {
    model: Model,
    end: usize,
    /// The bodies checked by [`TaskRobot::collision_free`], if any.
    collision: Option<CollisionModel>,
    /// The dynamics and load of [`TaskRobot::torque_ratio`], if any.
    holding: Option<Holding>,
}

impl AimRobot {
    /// The chain of `model` from its base to its one end link; errors when the model
    /// has several end links (not a serial chain from the base).
    pub fn new(model: Model) -> Result<Self, TaskError> {
        let ends: Vec<usize> = model
            .end_links()
            .into_iter()
            .filter(|&e| e != model.base())
            .collect();
        match ends[..] {
            [end] => Ok(AimRobot {
                model,
                end,
                collision: None,
                holding: None,
            }),
            _ => Err(TaskError::Structure(format!(
                "the robot has {} end links; a serial chain from the base has one",
                ends.len()
            ))),
        }
    }

    /// The kinematic model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The end link (0-based).
    pub fn end(&self) -> usize {
        self.end
    }

    /// The same robot with `collision` (built from its AIM and model, with the
    /// workcell's obstacles in its base frame) checked by
    /// [`TaskRobot::collision_free`].
    pub fn with_collisions(mut self, collision: CollisionModel) -> Self {
        self.collision = Some(collision);
        self
    }

    /// The same robot holding a load by `holding` (built from its model and the
    /// catalog's masses and limits), read by [`TaskRobot::torque_ratio`].
    pub fn with_holding(mut self, holding: Holding) -> Self {
        self.holding = Some(holding);
        self
    }
}

impl TaskRobot for AimRobot {
    type Ik = Model;
    fn ik(&self) -> &Model {
        &self.model
    }
    fn solve_from(
        &self,
        data: &mut Data,
        target: &IkTarget,
        start: &[f64],
        options: &IkOptions,
    ) -> Result<IkSolution, KinematicsError> {
        solve_ik_from(&self.model, data, self.end, target, start, options)
    }
    fn end_jacobian_6<'d>(
        &self,
        data: &'d mut Data,
        q: &[f64],
    ) -> Result<&'d Matrix6xX<f64>, KinematicsError> {
        end_link_jacobian_6(&self.model, data, q, self.end)
    }
    fn reach_bound(&self) -> Option<ReachBound> {
        ReachBound::new(&self.model, self.end)
    }
    fn collision_free(&self, data: &mut Data, q: &[f64]) -> Result<bool, KinematicsError> {
        let Some(cm) = &self.collision else {
            return Ok(true);
        };
        let mut cdata = CollisionData::new(cm);
        Ok(aim_clearance(&self.model, data, cm, &mut cdata, q)?.collision_free)
    }
    fn torque_ratio(&self, data: &mut Data, q: &[f64]) -> Result<Option<f64>, KinematicsError> {
        let Some(h) = &self.holding else {
            return Ok(None);
        };
        end_link_jacobian_6(&self.model, data, q, self.end)?;
        Ok(Some(h.ratio(
            q,
            &data.jacobian,
            &data.poses[self.end].rotation,
        )?))
    }
}

/// An assembly of real modules as the ACEF evaluates it: its end frame is the TCP
/// (the last module's free connector), its NIK keeps the joints within their
/// position limits ([`AssemblyModel::solve_ik`]), and its reach bound ignores the
/// limits (so it only rules out points no joint values reach). Where the task asks
/// for them it carries its bodies' collision model, the workcell's obstacles in its
/// base frame, and its dynamics from the database's masses and torque limits. Its
/// base frame is the world frame of its `basePose`: build it at the identity (as
/// [`crate::acef::Acef::module_robot`] does) and let the ACEF's `base_pose` place it
/// among the task points.
#[derive(Debug)]
pub struct ModuleRobot {
    model: AssemblyModel,
    collision: Option<CollisionModel>,
    holding: Option<Holding>,
}

impl ModuleRobot {
    /// The assembly alone (no collision model, no dynamics).
    pub fn new(model: AssemblyModel) -> Self {
        ModuleRobot {
            model,
            collision: None,
            holding: None,
        }
    }

    /// The kinematic model.
    pub fn model(&self) -> &AssemblyModel {
        &self.model
    }

    /// The same robot with `collision` (from
    /// [`CollisionModel::from_assembly`], obstacles in the base frame) checked by
    /// [`TaskRobot::collision_free`].
    pub fn with_collisions(mut self, collision: CollisionModel) -> Self {
        self.collision = Some(collision);
        self
    }

    /// The same robot holding a load by `holding`, read by
    /// [`TaskRobot::torque_ratio`].
    pub fn with_holding(mut self, holding: Holding) -> Self {
        self.holding = Some(holding);
        self
    }
}

impl TaskRobot for ModuleRobot {
    type Ik = AssemblyModel;
    fn ik(&self) -> &AssemblyModel {
        &self.model
    }
    fn solve_from(
        &self,
        data: &mut Data,
        target: &IkTarget,
        start: &[f64],
        options: &IkOptions,
    ) -> Result<IkSolution, KinematicsError> {
        let once = IkOptions {
            restarts: 0,
            ..options.clone()
        };
        self.model.solve_ik(data, target, Some(start), &once)
    }
    fn end_jacobian_6<'d>(
        &self,
        data: &'d mut Data,
        q: &[f64],
    ) -> Result<&'d Matrix6xX<f64>, KinematicsError> {
        self.model.tcp_jacobian_6(data, q)
    }
    fn reach_bound(&self) -> Option<ReachBound> {
        ReachBound::of_assembly(&self.model)
    }
    fn collision_free(&self, data: &mut Data, q: &[f64]) -> Result<bool, KinematicsError> {
        let Some(cm) = &self.collision else {
            return Ok(true);
        };
        self.model.forward_data(data, q)?;
        let mut cdata = CollisionData::new(cm);
        Ok(check(cm, &mut cdata, &data.poses)?.collision_free())
    }
    fn torque_ratio(&self, data: &mut Data, q: &[f64]) -> Result<Option<f64>, KinematicsError> {
        let Some(h) = &self.holding else {
            return Ok(None);
        };
        self.model.tcp_jacobian_6(data, q)?;
        Ok(Some(h.ratio(
            q,
            &data.jacobian,
            &data.poses[self.model.tcp].rotation,
        )?))
    }
}
