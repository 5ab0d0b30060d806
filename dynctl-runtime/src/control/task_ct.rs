//! Task-space computed torque (resolved acceleration), linearised at the measured or at the
//! desired joint state.

use super::linalg::head;
use super::task::{task_state, NullSpacePosture, TaskDim};
use super::{Controller, DampedPseudoInverse, PdGains, TaskReference};
use crate::nalgebra::SVector;
use crate::trajectory::TaskJointReference;
use crate::{DynamicsTerms, RobotModel};
use core::marker::PhantomData;

/// [`TaskComputedTorque`] evaluates `J` and `J̇q̇` at the measured state `(q, q̇)` (the
/// default); its reference is a [`TaskReference`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct AtMeasuredState;

/// [`TaskComputedTorque`] evaluates `J` and `J̇q̇` at the desired joint state `(q_d, q̇_d)`
/// (the lecture's option: both can then be computed along the trajectory ahead of time); its
/// reference is a [`TaskJointReference`], which carries that state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct AtDesiredState;

/// Task-space computed torque (resolved acceleration):
/// `q̈* = J_D⁺ (ẍ_d − J̇q̇ + K_d ė̃ + K_p ẽ) + (I − J_D⁺ J_D) u₀`, `τ = M(q) q̈* + n(q, q̇)`,
/// with `J_D⁺` the [`DampedPseudoInverse`] (exact away from singularities, damped near them)
/// and `u₀` the optional [`NullSpacePosture`] acceleration for redundant arms.
///
/// On a perfect model with `J_D` of full row rank the task error obeys
/// `ë̃ + K_d ė̃ + K_p ẽ = 0`: exactly for the position (so with
/// [`PdGains::critically_damped`] it is `e(t) = (e₀ + (ė₀ + ωe₀)t) e^{−ωt}`), to first order
/// in the orientation error, whose derivative is `ω_d − ω` only near zero. All terms come from
/// one [`RobotModel::dynamics_terms`] call.
///
/// The posture acts at the acceleration level through the kinematic projector
/// `I − J_D⁺ J_D`: `J_D (I − J_D⁺ J_D) = 0` for the exact pseudo-inverse, so it never
/// disturbs the task (any right inverse would do here; the torque-level laws
/// [`TaskPdGravity`](super::TaskPdGravity), [`TaskPidGravity`](super::TaskPidGravity) and
/// [`OperationalSpaceControl`](super::OperationalSpaceControl) need the dynamically
/// consistent `J̄` instead). Near a singularity, where `J_D⁺` is damped, the task and the
/// posture are no longer exactly decoupled.
///
/// [`at_desired_state`](Self::at_desired_state) switches to `J(q_d)` and `J̇(q_d, q̇_d) q̇_d`
/// (and `ė̃ = ẋ_d − J(q_d) q̇`): identical on the trajectory, and a first-order approximation
/// of the law near it.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskComputedTorque<R, const N: usize, const D: usize, L = AtMeasuredState> {
    /// The controller's model of the robot.
    pub model: R,
    /// The gains of the linearised task error dynamics, per task axis.
    pub gains: PdGains<D>,
    /// The posture for the redundant directions, if any.
    pub posture: Option<NullSpacePosture<N>>,
    /// The inverse `J_D⁺`.
    pub pseudo_inverse: DampedPseudoInverse,
    linearisation: PhantomData<L>,
}

impl<R, const N: usize, const D: usize> TaskComputedTorque<R, N, D> {
    /// The law on `model` with `gains`, no posture, `J` at the measured state.
    pub fn new(model: R, gains: PdGains<D>) -> Self {
        let () = TaskDim::<D>::VALID;
        TaskComputedTorque {
            model,
            gains,
            posture: None,
            pseudo_inverse: Default::default(),
            linearisation: PhantomData,
        }
    }

    /// The same law with `J` and `J̇q̇` evaluated at the desired joint state; it then tracks
    /// [`TaskJointReference`]s.
    pub fn at_desired_state(self) -> TaskComputedTorque<R, N, D, AtDesiredState> {
        TaskComputedTorque {
            model: self.model,
            gains: self.gains,
            posture: self.posture,
            pseudo_inverse: self.pseudo_inverse,
            linearisation: PhantomData,
        }
    }
}

impl<R, const N: usize, const D: usize, L> TaskComputedTorque<R, N, D, L> {
    /// The same law with a null-space posture.
    pub fn with_posture(mut self, posture: NullSpacePosture<N>) -> Self {
        self.posture = Some(posture);
        self
    }

    /// The same law with another damped inverse.
    pub fn with_pseudo_inverse(mut self, pseudo_inverse: DampedPseudoInverse) -> Self {
        self.pseudo_inverse = pseudo_inverse;
        self
    }

    /// The law on `terms` (`M`, `n` and the tip pose at the measured state; `J`, `J̇q̇` where
    /// the linearisation takes them).
    fn resolved(
        &self,
        terms: &DynamicsTerms<f64, N>,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &TaskReference,
    ) -> SVector<f64, N> {
        let s = task_state::<D, N>(r, &terms.tip_pose, &terms.jacobian, qd);
        let a = s.acc_d - head::<D>(&terms.jacobian_dot_qdot)
            + self.gains.kd.component_mul(&s.ed)
            + self.gains.kp.component_mul(&s.e);
        let jp = self.pseudo_inverse.inverse(&s.j);
        let mut qdd = jp * a;
        if let Some(p) = &self.posture {
            let u0 = p.command(q, qd);
            qdd += u0 - jp * (s.j * u0);
        }
        terms.mass_matrix * qdd + terms.nonlinear_effects
    }
}

impl<R: RobotModel<N>, const N: usize, const D: usize> Controller<N>
    for TaskComputedTorque<R, N, D, AtMeasuredState>
{
    type Reference = TaskReference;

    fn torque(
        &mut self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &TaskReference,
    ) -> SVector<f64, N> {
        let terms = self.model.dynamics_terms(q, qd);
        self.resolved(&terms, q, qd, r)
    }
}

impl<R: RobotModel<N>, const N: usize, const D: usize> Controller<N>
    for TaskComputedTorque<R, N, D, AtDesiredState>
{
    type Reference = TaskJointReference<N>;

    fn torque(
        &mut self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &TaskJointReference<N>,
    ) -> SVector<f64, N> {
        let mut terms = self.model.dynamics_terms(q, qd);
        terms.jacobian = self.model.jacobian(&r.joint.pos);
        terms.jacobian_dot_qdot = self.model.jacobian_dot_qdot(&r.joint.pos, &r.joint.vel);
        self.resolved(&terms, q, qd, &r.task)
    }
}
