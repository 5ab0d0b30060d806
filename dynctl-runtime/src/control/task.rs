//! Task-space laws on the tip: position only (`D = 3`) or full pose (`D = 6`).

use super::linalg::{head, rows};
use super::{
    integral_bound, Controller, DampedPseudoInverse, ErrorIntegral, PdGains, PidGains,
    TaskReference,
};
use crate::nalgebra::{IsometryMatrix3, SMatrix, SVector, UnitQuaternion, Vector3};
use crate::RobotModel;

/// The orientation error `log(R_d Rᵀ)`: the rotation vector (axis × angle, angle in
/// `[0, π]`, base frame) of the rotation taking the actual orientation `actual` to `desired`.
/// Zero exactly when they agree; never a difference of Euler angles.
///
/// ```
/// use dynctl_runtime::control::orientation_error;
/// use dynctl_runtime::nalgebra::{UnitQuaternion, Vector3};
/// let r = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.2);
/// let rd = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.3) * r;
/// assert!((orientation_error(&rd, &r) - Vector3::new(0.0, 0.3, 0.0)).norm() < 1e-12);
/// ```
pub fn orientation_error(
    desired: &UnitQuaternion<f64>,
    actual: &UnitQuaternion<f64>,
) -> Vector3<f64> {
    (desired * actual.inverse()).scaled_axis()
}

/// The pose error `ẽ = [p_d − p; log(R_d Rᵀ)]` of the tip pose `tip` against `reference`.
pub fn task_error(reference: &TaskReference, tip: &IsometryMatrix3<f64>) -> SVector<f64, 6> {
    let ep = reference.position - tip.translation.vector;
    let eo = orientation_error(
        &reference.orientation,
        &UnitQuaternion::from_rotation_matrix(&tip.rotation),
    );
    SVector::<f64, 6>::new(ep[0], ep[1], ep[2], eo[0], eo[1], eo[2])
}

/// The desired twist `[ṗ_d; ω_d]` and its derivative.
fn desired_twist(r: &TaskReference) -> (SVector<f64, 6>, SVector<f64, 6>) {
    let stack = |a: &Vector3<f64>, b: &Vector3<f64>| {
        SVector::<f64, 6>::new(a[0], a[1], a[2], b[0], b[1], b[2])
    };
    (
        stack(&r.linear_velocity, &r.angular_velocity),
        stack(&r.linear_acceleration, &r.angular_acceleration),
    )
}

/// Compile-time check of the task dimension.
struct TaskDim<const D: usize>;
impl<const D: usize> TaskDim<D> {
    const VALID: () = assert!(D == 3 || D == 6, "task dimension D must be 3 or 6");
}

/// The task quantities at one state: `J_D`, `ẽ_D`, `ė̃_D`.
struct TaskState<const D: usize, const N: usize> {
    j: SMatrix<f64, D, N>,
    e: SVector<f64, D>,
    ed: SVector<f64, D>,
}

fn task_state<const D: usize, const N: usize>(
    r: &TaskReference,
    tip: &IsometryMatrix3<f64>,
    jacobian: &SMatrix<f64, 6, N>,
    qd: &SVector<f64, N>,
) -> TaskState<D, N> {
    let (vd, _) = desired_twist(r);
    TaskState {
        j: rows::<D, N>(jacobian),
        e: head::<D>(&task_error(r, tip)),
        ed: head::<D>(&(vd - jacobian * qd)),
    }
}

/// A joint-space posture for the redundant directions of a task-space law: the joint
/// acceleration (or, for the PD/PID laws, effort)
/// `u₀ = K_p (q_rest − q) − K_d q̇`, applied through the task's null-space projector so that it
/// does not disturb the task.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NullSpacePosture<const N: usize> {
    /// The preferred configuration.
    pub q_rest: SVector<f64, N>,
    /// The posture gains, per joint.
    pub gains: PdGains<N>,
}

impl<const N: usize> NullSpacePosture<N> {
    /// `u₀ = K_p (q_rest − q) − K_d q̇`.
    pub fn command(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        self.gains.kp.component_mul(&(self.q_rest - q)) - self.gains.kd.component_mul(qd)
    }
}

/// The null-space effort `(I − Jᵀ J⁺ᵀ) u₀` of a posture (zero without one).
fn null_space_effort<const D: usize, const N: usize>(
    posture: &Option<NullSpacePosture<N>>,
    pinv: &DampedPseudoInverse,
    j: &SMatrix<f64, D, N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> SVector<f64, N> {
    match posture {
        Some(p) => {
            let u0 = p.command(q, qd);
            let jp = pinv.inverse(j);
            u0 - j.transpose() * (jp.transpose() * u0)
        }
        None => SVector::zeros(),
    }
}

/// Task-space PD with gravity compensation: `τ = J_Dᵀ (K_p ẽ + K_d ė̃) + g(q)`, plus the
/// optional [`NullSpacePosture`] effort `(I − J_Dᵀ J_D⁺ᵀ) u₀` for redundant arms.
///
/// A set point is asymptotically stable where `J_D` has full row rank (the tip behaves like a
/// spring–damper `K_p`, `K_d`); gains are stiffnesses in N/m and N·m/rad.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskPdGravity<R, const N: usize, const D: usize> {
    /// The controller's model (uses `J`, the tip pose and `g`).
    pub model: R,
    /// The task gains, per task axis.
    pub gains: PdGains<D>,
    /// The posture for the redundant directions, if any.
    pub posture: Option<NullSpacePosture<N>>,
    /// The inverse used for the null-space projector.
    pub pseudo_inverse: DampedPseudoInverse,
}

impl<R, const N: usize, const D: usize> TaskPdGravity<R, N, D> {
    /// The law on `model` with `gains`, no posture.
    pub fn new(model: R, gains: PdGains<D>) -> Self {
        let () = TaskDim::<D>::VALID;
        TaskPdGravity {
            model,
            gains,
            posture: None,
            pseudo_inverse: Default::default(),
        }
    }

    /// The same law with a null-space posture.
    pub fn with_posture(mut self, posture: NullSpacePosture<N>) -> Self {
        self.posture = Some(posture);
        self
    }
}

impl<R: RobotModel<N>, const N: usize, const D: usize> Controller<N> for TaskPdGravity<R, N, D> {
    type Reference = TaskReference;

    fn torque(
        &mut self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &TaskReference,
    ) -> SVector<f64, N> {
        let tip = self.model.forward_kinematics(q);
        let jac = self.model.jacobian(q);
        let s = task_state::<D, N>(r, &tip, &jac, qd);
        let f = self.gains.kp.component_mul(&s.e) + self.gains.kd.component_mul(&s.ed);
        s.j.transpose() * f
            + self.model.gravity(q)
            + null_space_effort(&self.posture, &self.pseudo_inverse, &s.j, q, qd)
    }
}

/// Task-space PID with gravity compensation:
/// `τ = J_Dᵀ (K_p ẽ + K_i z + K_d ė̃) + g(q)` with `ż = ẽ` clamped so that
/// `|K_i z| ≤` [`integral_limit`](PidGains::integral_limit), plus the optional posture
/// effort. The integral is advanced as in [`PidGravity`](super::PidGravity).
#[derive(Clone, Debug, PartialEq)]
pub struct TaskPidGravity<R, const N: usize, const D: usize> {
    /// The controller's model (uses `J`, the tip pose and `g`).
    pub model: R,
    /// The task gains, per task axis.
    pub gains: PidGains<D>,
    /// The posture for the redundant directions, if any.
    pub posture: Option<NullSpacePosture<N>>,
    /// The inverse used for the null-space projector.
    pub pseudo_inverse: DampedPseudoInverse,
    integral: ErrorIntegral<D>,
}

impl<R, const N: usize, const D: usize> TaskPidGravity<R, N, D> {
    /// The law on `model` with `gains`, no posture, integral zero.
    pub fn new(model: R, gains: PidGains<D>) -> Self {
        let () = TaskDim::<D>::VALID;
        TaskPidGravity {
            model,
            gains,
            posture: None,
            pseudo_inverse: Default::default(),
            integral: ErrorIntegral::new(),
        }
    }

    /// The same law with a null-space posture.
    pub fn with_posture(mut self, posture: NullSpacePosture<N>) -> Self {
        self.posture = Some(posture);
        self
    }

    /// The current task-error integral `z = ∫ẽ dt`.
    pub fn integral(&self) -> &SVector<f64, D> {
        &self.integral.value
    }
}

impl<R: RobotModel<N>, const N: usize, const D: usize> Controller<N> for TaskPidGravity<R, N, D> {
    type Reference = TaskReference;

    fn torque(
        &mut self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &TaskReference,
    ) -> SVector<f64, N> {
        let tip = self.model.forward_kinematics(q);
        let jac = self.model.jacobian(q);
        let s = task_state::<D, N>(r, &tip, &jac, qd);
        let g = &self.gains;
        self.integral
            .update(t, &s.e, &integral_bound(&g.ki, &g.integral_limit));
        let f = g.kp.component_mul(&s.e)
            + g.ki.component_mul(&self.integral.value)
            + g.kd.component_mul(&s.ed);
        s.j.transpose() * f
            + self.model.gravity(q)
            + null_space_effort(&self.posture, &self.pseudo_inverse, &s.j, q, qd)
    }

    fn reset(&mut self) {
        self.integral.reset();
    }
}

/// Task-space computed torque (resolved acceleration):
/// `q̈* = J_D⁺ (ẍ_d − J̇q̇ + K_d ė̃ + K_p ẽ) + (I − J_D⁺ J_D) u₀`, `τ = M(q) q̈* + n(q, q̇)`,
/// with `J_D⁺` the [`DampedPseudoInverse`] (exact away from singularities, damped near them)
/// and `u₀` the optional [`NullSpacePosture`] acceleration for redundant arms.
///
/// On a perfect model with `J_D` of full row rank the task error obeys
/// `ë̃ + K_d ė̃ + K_p ẽ = 0` (to first order in the orientation error, whose derivative is
/// `ω_d − ω` only near zero), so it converges in position and orientation. All terms come
/// from one [`RobotModel::dynamics_terms`] call.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskComputedTorque<R, const N: usize, const D: usize> {
    /// The controller's model of the robot.
    pub model: R,
    /// The gains of the linearised task error dynamics, per task axis.
    pub gains: PdGains<D>,
    /// The posture for the redundant directions, if any.
    pub posture: Option<NullSpacePosture<N>>,
    /// The inverse `J_D⁺`.
    pub pseudo_inverse: DampedPseudoInverse,
}

impl<R, const N: usize, const D: usize> TaskComputedTorque<R, N, D> {
    /// The law on `model` with `gains`, no posture.
    pub fn new(model: R, gains: PdGains<D>) -> Self {
        let () = TaskDim::<D>::VALID;
        TaskComputedTorque {
            model,
            gains,
            posture: None,
            pseudo_inverse: Default::default(),
        }
    }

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
}

impl<R: RobotModel<N>, const N: usize, const D: usize> Controller<N>
    for TaskComputedTorque<R, N, D>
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
        let s = task_state::<D, N>(r, &terms.tip_pose, &terms.jacobian, qd);
        let (_, acc_d) = desired_twist(r);
        let a = head::<D>(&(acc_d - terms.jacobian_dot_qdot))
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
