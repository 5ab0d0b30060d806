//! Task-space laws on the tip: position only (`D = 3`) or full pose (`D = 6`).

use super::gains::{check_nonnegative, check_positive};
use super::integral::ErrorIntegral;
use super::linalg::{head, rows};
use super::{Controller, DampedPseudoInverse, OperationalSpace, PdGains, PidGains, TaskReference};
use crate::nalgebra::{IsometryMatrix3, SMatrix, SVector, UnitQuaternion, Vector3};
use crate::{Error, RobotModel};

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
pub(crate) fn desired_twist(r: &TaskReference) -> (SVector<f64, 6>, SVector<f64, 6>) {
    let stack = |a: &Vector3<f64>, b: &Vector3<f64>| {
        SVector::<f64, 6>::new(a[0], a[1], a[2], b[0], b[1], b[2])
    };
    (
        stack(&r.linear_velocity, &r.angular_velocity),
        stack(&r.linear_acceleration, &r.angular_acceleration),
    )
}

/// Compile-time check of the task dimension.
pub(crate) struct TaskDim<const D: usize>;
impl<const D: usize> TaskDim<D> {
    pub(crate) const VALID: () = assert!(D == 3 || D == 6, "task dimension D must be 3 or 6");
}

/// The task quantities at one state: `J_D`, `ẽ_D`, `ė̃_D` and the desired `ẋ_d`, `ẍ_d`
/// (first `D` rows).
pub(crate) struct TaskState<const D: usize, const N: usize> {
    pub(crate) j: SMatrix<f64, D, N>,
    pub(crate) e: SVector<f64, D>,
    pub(crate) ed: SVector<f64, D>,
    pub(crate) vel_d: SVector<f64, D>,
    pub(crate) acc_d: SVector<f64, D>,
}

/// The task quantities for the reference `r` at the tip pose `tip`, with the tip Jacobian
/// `jacobian` and the joint velocities `qd`.
pub(crate) fn task_state<const D: usize, const N: usize>(
    r: &TaskReference,
    tip: &IsometryMatrix3<f64>,
    jacobian: &SMatrix<f64, 6, N>,
    qd: &SVector<f64, N>,
) -> TaskState<D, N> {
    let (vd, ad) = desired_twist(r);
    TaskState {
        j: rows::<D, N>(jacobian),
        e: head::<D>(&task_error(r, tip)),
        ed: head::<D>(&(vd - jacobian * qd)),
        vel_d: head::<D>(&vd),
        acc_d: head::<D>(&ad),
    }
}

/// A joint-space posture for the redundant directions of a task-space law:
/// `u₀ = K_p (q_rest − q) − K_d q̇`, applied through the task's null-space projector so that it
/// does not disturb the task. It is a joint acceleration for
/// [`TaskComputedTorque`](super::TaskComputedTorque) (gains per unit inertia) and an effort
/// for the torque-level laws [`TaskPdGravity`], [`TaskPidGravity`] and
/// [`OperationalSpaceControl`](super::OperationalSpaceControl) (stiffness and damping in
/// N·m/rad and N·m·s/rad). Either way it comes to rest where `K_p (q_rest − q)` lies in the
/// range of `Jᵀ`: at the configuration closest to `q_rest` that the task allows.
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

/// Checks a joint damping: finite and ≥ 0 on every joint, and > 0 on every joint when the
/// arm is redundant (`N > D`), where it alone damps the self-motion.
fn check_joint_damping<const N: usize, const D: usize>(d: &SVector<f64, N>) -> Result<(), Error> {
    if N > D {
        check_positive(
            d,
            "joint damping D (a redundant arm's self-motion needs it)",
        )
    } else {
        check_nonnegative(d, "joint damping D")
    }
}

/// The null-space effort `Nᵀ τ₀ = (I − J_Dᵀ J̄ᵀ) τ₀` of a posture (zero without one), with
/// the dynamically consistent `J̄ = M⁻¹ J_Dᵀ Λ` of [`OperationalSpace`] (so the posture never
/// accelerates the task, unlike the kinematic projector `I − J_Dᵀ J_D⁺ᵀ`).
fn null_space_effort<R: RobotModel<N>, const D: usize, const N: usize>(
    model: &R,
    posture: &Option<NullSpacePosture<N>>,
    damping: &DampedPseudoInverse,
    j: &SMatrix<f64, D, N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> SVector<f64, N> {
    let Some(p) = posture else {
        return SVector::zeros();
    };
    match OperationalSpace::new(&model.mass_matrix(q), j, damping) {
        Some(os) => os.null_space_torque(&p.command(q, qd)),
        None => SVector::repeat(f64::NAN), // M not positive definite: no consistent projector
    }
}

/// Task-space PD with gravity compensation and joint damping (Takegaki and Arimoto):
/// `τ = J_Dᵀ (K_p ẽ + K_d ė̃) + g(q) − D q̇`, plus the optional [`NullSpacePosture`] effort
/// `Nᵀ τ₀ = (I − J_Dᵀ J̄ᵀ) τ₀` for redundant arms, with `τ₀ = K_p (q_rest − q) − K_d q̇`
/// (stiffnesses in N·m/rad) and the dynamically consistent `J̄ = M⁻¹ J_Dᵀ Λ` of
/// [`OperationalSpace`].
///
/// Stability, for a position set point (`D = 3`, `ẋ_d = 0`) on a perfect gravity model and
/// without a posture: `V = ½ q̇ᵀ M q̇ + ½ ẽᵀ K_p ẽ` gives `V̇ = −q̇ᵀ (J_Dᵀ K_d J_D + D) q̇`.
/// The task damping `J_Dᵀ K_d J_D` alone is only semi-definite when `N > D`: it leaves the
/// self-motion (`q̇ ∈ null J_D`) undamped, so a redundant arm started with a self-motion
/// keeps it. With the joint damping `D > 0` (diagonal, N·m·s/rad) `V̇ < 0` for every
/// `q̇ ≠ 0`, and LaSalle's principle gives `q̇ → 0`, and then `J_Dᵀ K_p ẽ = 0`, i.e. `ẽ → 0`
/// where `J_D` has full row rank along the motion. What is asymptotically stable is the
/// *set* `{q̇ = 0, x(q) = x_d}` (the self-motion manifold at rest): the arm stops at some
/// configuration on it, each of them stable but none attractive on its own (the posture
/// picks one; its torque is not covered by this `V`, it is a local, tested property). For
/// `N = D` the set is the isolated configuration and `D = 0` is allowed (`J_D` of full rank
/// makes `J_Dᵀ K_d J_D` definite). For the full pose (`D = 6`) the orientation error is the
/// rotation vector, and the argument holds to first order in it. The tip behaves like a
/// spring–damper `K_p`, `K_d` (N/m and N·m/rad), plus the share of `D` it feels. The posture
/// torque produces no task acceleration (`J M⁻¹ Nᵀ = 0`), so it moves the arm in the null
/// space without pushing the tip. `M` is evaluated only when there is a posture.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskPdGravity<R, const N: usize, const D: usize> {
    /// The controller's model (uses `J`, the tip pose and `g`; `M` with a posture).
    pub model: R,
    /// The task gains, per task axis.
    pub gains: PdGains<D>,
    /// The joint damping `D` (N·m·s/rad, per joint), checked by [`new`](Self::new).
    pub joint_damping: SVector<f64, N>,
    /// The posture for the redundant directions, if any.
    pub posture: Option<NullSpacePosture<N>>,
    /// The damping of the projector's `Λ` near singularities.
    pub damping: DampedPseudoInverse,
}

impl<R, const N: usize, const D: usize> TaskPdGravity<R, N, D> {
    /// The law on `model` with the task `gains` and the `joint_damping` `D`, no posture. `D`
    /// must be finite and ≥ 0, and > 0 on every joint of a redundant arm (`N > D`: the task
    /// damping leaves the self-motion free, see the type's docs); an error names the joint.
    pub fn new(model: R, gains: PdGains<D>, joint_damping: SVector<f64, N>) -> Result<Self, Error> {
        let () = TaskDim::<D>::VALID;
        check_joint_damping::<N, D>(&joint_damping)?;
        Ok(TaskPdGravity {
            model,
            gains,
            joint_damping,
            posture: None,
            damping: Default::default(),
        })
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
        s.j.transpose() * f + self.model.gravity(q) - self.joint_damping.component_mul(qd)
            + null_space_effort(&self.model, &self.posture, &self.damping, &s.j, q, qd)
    }
}

/// Task-space PID with gravity compensation and joint damping:
/// `τ = J_Dᵀ (K_p ẽ + K_i z + K_d ė̃) + g(q) − D q̇` with `ż = ẽ`, plus the optional posture
/// effort of [`TaskPdGravity`]. The integral is advanced as in [`PidGravity`](super::PidGravity).
/// The joint damping `D` plays the part it plays in [`TaskPdGravity`]: on a redundant arm it
/// is what damps the self-motion, so `new` requires it > 0 there.
///
/// Anti-windup under a limiter ([`Saturated`](super::Saturated)): the joint torque the limiter
/// removed, `w_τ = τ_applied − τ_cmd`, is mapped to the task wrench `w = J_D⁺ᵀ w_τ` (the
/// least-squares wrench with `J_Dᵀ w = w_τ`, damped pseudo-inverse) and the integral is pulled
/// back by it as in [`PidGravity`](super::PidGravity): `K_i ż = K_i ẽ + w / T_t`.
/// `|K_i z| ≤` [`integral_limit`](PidGains::integral_limit) bounds the integral's wrench.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskPidGravity<R, const N: usize, const D: usize> {
    /// The controller's model (uses `J`, the tip pose and `g`; `M` with a posture).
    pub model: R,
    /// The task gains, per task axis.
    pub gains: PidGains<D>,
    /// The joint damping `D` (N·m·s/rad, per joint), checked by [`new`](Self::new).
    pub joint_damping: SVector<f64, N>,
    /// The posture for the redundant directions, if any.
    pub posture: Option<NullSpacePosture<N>>,
    /// The damping of the projector's `Λ` and of the anti-windup's `J_D⁺` near
    /// singularities.
    pub damping: DampedPseudoInverse,
    integral: ErrorIntegral<D>,
    /// `J_D` at the last call, to map a limiter's report to the task axes.
    last_jacobian: SMatrix<f64, D, N>,
}

impl<R, const N: usize, const D: usize> TaskPidGravity<R, N, D> {
    /// The law on `model` with the task `gains` and the `joint_damping` `D` (checked as in
    /// [`TaskPdGravity::new`]), no posture, integral zero.
    pub fn new(
        model: R,
        gains: PidGains<D>,
        joint_damping: SVector<f64, N>,
    ) -> Result<Self, Error> {
        let () = TaskDim::<D>::VALID;
        check_joint_damping::<N, D>(&joint_damping)?;
        Ok(TaskPidGravity {
            model,
            gains,
            joint_damping,
            posture: None,
            damping: Default::default(),
            integral: ErrorIntegral::new(),
            last_jacobian: SMatrix::zeros(),
        })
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
        self.integral.update(t, &s.e, g);
        self.last_jacobian = s.j;
        let f = g.kp.component_mul(&s.e)
            + g.ki.component_mul(&self.integral.value)
            + g.kd.component_mul(&s.ed);
        s.j.transpose() * f + self.model.gravity(q) - self.joint_damping.component_mul(qd)
            + null_space_effort(&self.model, &self.posture, &self.damping, &s.j, q, qd)
    }

    fn reset(&mut self) {
        self.integral.reset();
    }

    fn effort_limited(
        &mut self,
        commanded: &SVector<f64, N>,
        applied: &SVector<f64, N>,
        _limit: &SVector<f64, N>,
    ) {
        let excess = applied - commanded;
        let wrench = if excess.iter().all(|w| *w == 0.0) {
            SVector::<f64, D>::zeros()
        } else {
            self.damping.inverse(&self.last_jacobian).transpose() * excess
        };
        // Joint limits bound no task axis by themselves: only the gains' integral limit.
        self.integral
            .track(&wrench, &SVector::repeat(f64::INFINITY), &self.gains);
    }
}
