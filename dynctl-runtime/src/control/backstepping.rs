//! Backstepping (dual-loop) laws: a kinematic outer loop turns the position error into a
//! reference velocity `q̇_r`, a dynamic inner loop makes the joints track it.

use super::linalg::head;
use super::task::{task_state, TaskDim};
use super::{Controller, DampedPseudoInverse, JointReference, TaskReference};
use crate::nalgebra::SVector;
use crate::RobotModel;

/// The gains of a dual-loop law: the outer (kinematic) loop's rates `Λ` on `D` axes and the
/// inner (dynamic) loop's rates `K` on the `N` joints, both in 1/s.
///
/// ```
/// use dynctl_runtime::control::DualLoopGains;
/// let g = DualLoopGains::<3, 7>::uniform(5.0, 20.0);
/// assert_eq!((g.outer[2], g.inner[6]), (5.0, 20.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DualLoopGains<const D: usize, const N: usize> {
    /// `Λ`: the rate at which the outer loop asks the position error to decay.
    pub outer: SVector<f64, D>,
    /// `K`: the rate at which the inner loop removes the velocity error `q̇_r − q̇`.
    pub inner: SVector<f64, N>,
}

impl<const D: usize, const N: usize> DualLoopGains<D, N> {
    /// The same outer rate on every axis and the same inner rate on every joint.
    pub fn uniform(outer: f64, inner: f64) -> Self {
        DualLoopGains {
            outer: SVector::repeat(outer),
            inner: SVector::repeat(inner),
        }
    }
}

/// Joint-space backstepping: the outer loop asks for `q̇_r = q̇_d + Λ e`, the inner loop
/// tracks it, `τ = M(q)(q̈_r + K s) + n(q, q̇)` with `s = q̇_r − q̇` and `q̈_r = q̈_d + Λ ė`
/// (`e = q_d − q`, `ė = q̇_d − q̇`).
///
/// Stability (backstepping on the cascade `ė = −Λ e + s`, `ṡ = −K s`): on a perfect model
/// the velocity error decays as `s(t) = s₀ e^{−Kt}` and drives the position error through a
/// stable first-order filter, per joint
/// `e(t) = e₀ e^{−λt} + s₀ (e^{−λt} − e^{−kt}) / (k − λ)` (`(e₀ + s₀ t) e^{−λt}` for
/// `k = λ`), `s₀ = ė₀ + λ e₀`. A Lyapunov function of the cascade is
/// `V = ½ eᵀe + ½ c sᵀs`: `V̇ = −eᵀΛe + eᵀs − c sᵀK s < 0` for `4 c λᵢ kᵢ > 1`, so the
/// origin is globally exponentially stable. The closed loop equals
/// [`ComputedTorque`](super::ComputedTorque)'s with `K_d = Λ + K`, `K_p = K Λ`, but the outer
/// loop's `q̇_r` is an explicit velocity command (to limit, or to hand to a velocity-controlled
/// drive).
#[derive(Clone, Debug, PartialEq)]
pub struct Backstepping<R, const N: usize> {
    /// The controller's model of the robot.
    pub model: R,
    /// The outer and inner rates.
    pub gains: DualLoopGains<N, N>,
}

impl<R, const N: usize> Backstepping<R, N> {
    /// The law on `model` with `gains`.
    pub fn new(model: R, gains: DualLoopGains<N, N>) -> Self {
        Backstepping { model, gains }
    }

    /// The outer loop's reference velocity `q̇_r = q̇_d + Λ (q_d − q)`.
    pub fn reference_velocity(
        &self,
        q: &SVector<f64, N>,
        r: &JointReference<N>,
    ) -> SVector<f64, N> {
        r.vel + self.gains.outer.component_mul(&(r.pos - q))
    }
}

impl<R: RobotModel<N>, const N: usize> Controller<N> for Backstepping<R, N> {
    type Reference = JointReference<N>;

    fn torque(
        &mut self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &JointReference<N>,
    ) -> SVector<f64, N> {
        let terms = self.model.dynamics_terms(q, qd);
        let qd_r = self.reference_velocity(q, r);
        let qdd_r = r.acc + self.gains.outer.component_mul(&(r.vel - qd));
        let v = qdd_r + self.gains.inner.component_mul(&(qd_r - qd));
        terms.mass_matrix * v + terms.nonlinear_effects
    }
}

/// A velocity-level posture for the redundant directions of [`TaskBackstepping`]:
/// `q̇₀ = K₀ (q_rest − q)`, added to the reference velocity through the null-space projector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityPosture<const N: usize> {
    /// The preferred configuration.
    pub q_rest: SVector<f64, N>,
    /// `K₀`, per joint (1/s).
    pub rate: SVector<f64, N>,
}

/// Task-space backstepping (dual loop): a kinematic outer loop on the tip pose feeding a
/// dynamic inner loop on the joints.
///
/// - Outer: `ν = ẋ_d + Λ ẽ` (the task velocity that makes `ẽ` decay at the rates `Λ`),
///   resolved through the damped inverse, `q̇_r = J_D⁺ ν + (I − J_D⁺ J_D) q̇₀` with the
///   optional [`VelocityPosture`] `q̇₀`.
/// - Its derivative in the task directions: `q̈_r = J_D⁺ (ẍ_d + Λ ė̃ − J̇q̇) − (I − J_D⁺ J_D) K₀ q̇`.
/// - Inner: `τ = M(q) (q̈_r + K (q̇_r − q̇)) + n(q, q̇)`.
///
/// Stability: on a perfect model with `J_D` of full row rank (so `J_D J_D⁺ = I`,
/// `J_D (I − J_D⁺ J_D) = 0`) and one inner rate `k` on every joint, the task velocity error
/// `σ = ν − J_D q̇ = ė̃ + Λ ẽ` obeys `σ̇ = −k σ` and the pose error `ė̃ = −Λ ẽ + σ`: the same
/// triangular cascade as [`Backstepping`], so per task axis
/// `ẽ(t) = e₀ e^{−λt} + σ₀ (e^{−λt} − e^{−kt}) / (k − λ)` — exactly for the position, to first
/// order in the orientation error. The posture never enters the task directions; in the null
/// space the joints track `q̇₀`, so they settle where the posture error is orthogonal to the
/// null space. With different inner rates per joint the task loop is still stable near the
/// trajectory but no longer decoupled.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskBackstepping<R, const N: usize, const D: usize> {
    /// The controller's model of the robot.
    pub model: R,
    /// The outer rates `Λ` (per task axis) and inner rates `K` (per joint).
    pub gains: DualLoopGains<D, N>,
    /// The posture for the redundant directions, if any.
    pub posture: Option<VelocityPosture<N>>,
    /// The inverse `J_D⁺` of the outer loop.
    pub pseudo_inverse: DampedPseudoInverse,
}

impl<R, const N: usize, const D: usize> TaskBackstepping<R, N, D> {
    /// The law on `model` with `gains`, no posture.
    pub fn new(model: R, gains: DualLoopGains<D, N>) -> Self {
        let () = TaskDim::<D>::VALID;
        TaskBackstepping {
            model,
            gains,
            posture: None,
            pseudo_inverse: Default::default(),
        }
    }

    /// The same law with a velocity-level null-space posture.
    pub fn with_posture(mut self, posture: VelocityPosture<N>) -> Self {
        self.posture = Some(posture);
        self
    }
}

impl<R: RobotModel<N>, const N: usize, const D: usize> Controller<N> for TaskBackstepping<R, N, D> {
    type Reference = TaskReference;

    fn torque(
        &mut self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &TaskReference,
    ) -> SVector<f64, N> {
        let terms = self.model.dynamics_terms(q, qd);
        let s = task_state::<D, N>(r, &terms.tip_pose, &terms.jacobian, qd);
        let lambda = &self.gains.outer;
        let jp = self.pseudo_inverse.inverse(&s.j);
        let nu = s.vel_d + lambda.component_mul(&s.e); // ẋ_d + Λ ẽ
        let a = s.acc_d + lambda.component_mul(&s.ed) - head::<D>(&terms.jacobian_dot_qdot);
        let mut qd_r = jp * nu;
        let mut qdd_r = jp * a;
        if let Some(p) = &self.posture {
            let null = |u: SVector<f64, N>| u - jp * (s.j * u);
            qd_r += null(p.rate.component_mul(&(p.q_rest - q)));
            qdd_r -= null(p.rate.component_mul(qd));
        }
        let v = qdd_r + self.gains.inner.component_mul(&(qd_r - qd));
        terms.mass_matrix * v + terms.nonlinear_effects
    }
}
