//! Hybrid force/motion control in the operational-space formulation (Khatib).

use super::impedance::{posture_effort, ForceFeedback};
use super::linalg::head;
use super::passivity::check_positive;
use super::task::{task_state, NullSpacePosture, TaskDim};
use super::{Controller, DampedPseudoInverse, OperationalSpace, TaskReference};
use crate::nalgebra::{IsometryMatrix3, SVector, Vector3};
use crate::sim::TrackingReference;
use crate::{Error, ErrorKind, RobotModel};

/// What a hybrid law tracks: a motion and, along the force-controlled axes, the force the
/// tip applies to the environment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HybridReference<const D: usize> {
    /// The desired motion (its force-controlled components are ignored).
    pub motion: TaskReference,
    /// The force (and moment) `f_d` the tip applies to the environment, base-frame task axes
    /// (N, N·m; its motion-controlled components are ignored). The environment's wrench on
    /// the tip is then `w = −f_d` at equilibrium.
    pub force: SVector<f64, D>,
}

impl<const N: usize, const D: usize> TrackingReference<N> for HybridReference<D> {
    const ERROR_LEN: usize = 6;

    /// The motion's task error (all six components, force axes included).
    fn tracking_error(
        &self,
        q: &SVector<f64, N>,
        tip: impl FnOnce() -> IsometryMatrix3<f64>,
        out: &mut [f64],
    ) {
        <TaskReference as TrackingReference<N>>::tracking_error(&self.motion, q, tip, out);
    }

    fn desired_tip_position(&self) -> Option<Vector3<f64>> {
        Some(self.motion.position)
    }
}

/// The gains of [`HybridForceMotion`], per task axis, each finite and > 0: the motion loop's
/// `K_p` (1/s²) and `K_d` (1/s) per unit task inertia, and the force loop's `K_f`
/// ((m/s²)/N: the acceleration asked per newton of force error) and velocity damping `K_v`
/// (1/s). Against a surface of stiffness `k_e` the force loop has natural frequency
/// `√(k_e K_f)` and damping ratio `K_v / (2√(k_e K_f))`.
///
/// ```
/// use dynctl_runtime::control::HybridGains;
/// use dynctl_runtime::nalgebra::Vector3;
/// let ok = Vector3::repeat(1.0);
/// assert!(HybridGains::new(ok * 400.0, ok * 40.0, ok * 0.1, ok * 50.0).is_ok());
/// assert!(HybridGains::new(ok, ok, Vector3::new(0.1, 0.0, 0.1), ok).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HybridGains<const D: usize> {
    /// Motion stiffness `K_p`.
    pub kp: SVector<f64, D>,
    /// Motion damping `K_d`.
    pub kd: SVector<f64, D>,
    /// Force-error gain `K_f`.
    pub kf: SVector<f64, D>,
    /// Velocity damping along the force axes `K_v`.
    pub kv: SVector<f64, D>,
}

impl<const D: usize> HybridGains<D> {
    /// The gains, each finite and > 0 (else an error naming the gain and axis).
    pub fn new(
        kp: SVector<f64, D>,
        kd: SVector<f64, D>,
        kf: SVector<f64, D>,
        kv: SVector<f64, D>,
    ) -> Result<Self, Error> {
        check_positive(&kp, "hybrid motion K_p")?;
        check_positive(&kd, "hybrid motion K_d")?;
        check_positive(&kf, "hybrid force K_f")?;
        check_positive(&kv, "hybrid force K_v")?;
        Ok(HybridGains { kp, kd, kf, kv })
    }
}

/// Hybrid force/motion control in the operational-space formulation (Khatib's "unified
/// approach", 1987), in its dynamically consistent form with the measured wrench
/// compensated. A selection `Ω = diag(σ)` (σᵢ = 1: axis i is motion-controlled, 0: force-
/// controlled, base-frame task axes) and its complement `Ω̃ = I − Ω` split the task:
///
/// `F = Λ (Ω a_m + Ω̃ a_f) + n_μ − w_D`, `τ = J_Dᵀ F + Nᵀ(u₀ + n)`,
///
/// with the motion loop `a_m = ẍ_d + K_d ė + K_p e` (that of
/// [`OperationalSpaceControl`](super::OperationalSpaceControl)), the force loop
/// `a_f = K_f (f_d − f) − K_v ẋ` (`f = −w_D` the force the tip applies, from the sensor;
/// `ẋ = J_D q̇`), `Λ`, `n_μ` and the dynamically consistent `Nᵀ` of [`OperationalSpace`],
/// and the optional [`NullSpacePosture`] `u₀`.
///
/// Closed loop on a perfect model: `Λ ẍ + n_μ = F + w` gives exactly
/// `ẍ = Ω a_m + Ω̃ a_f` — both commands pass through `Λ` and the contact wrench is
/// cancelled, so neither subspace disturbs the other (Khatib's original adds `Ω̃ f_d`
/// without `Λ`, which makes a force error accelerate the motion axes through the
/// off-diagonal terms of `Λ⁻¹`, in free flight before contact above all). The motion axes
/// obey `ë + K_d ė + K_p e = 0`. Along a force axis, against a surface of stiffness `k_e`
/// (`f = k_e δ`), `f̈ + K_v ḟ + k_e K_f f = k_e K_f f_d`: at rest `f = f_d` exactly, for any
/// `k_e > 0` (no integral needed: at rest `a_f = 0`), with natural frequency `√(k_e K_f)`;
/// in free space the tip approaches at `K_f f_d / K_v`.
#[derive(Clone, Debug, PartialEq)]
pub struct HybridForceMotion<R, const N: usize, const D: usize> {
    /// The controller's model of the robot.
    pub model: R,
    /// The gains per task axis.
    pub gains: HybridGains<D>,
    /// `σᵢ`: `true` for a motion-controlled axis, `false` for a force-controlled one.
    pub motion_axes: [bool; D],
    /// The posture for the redundant directions, if any.
    pub posture: Option<NullSpacePosture<N>>,
    /// The damping of `Λ` near singularities.
    pub damping: DampedPseudoInverse,
    measured: SVector<f64, 6>,
}

impl<R, const N: usize, const D: usize> HybridForceMotion<R, N, D> {
    /// The law on `model` with `gains` and the selection `motion_axes`; at least one axis
    /// must be force-controlled (else it is [`OperationalSpaceControl`]: an error).
    ///
    /// [`OperationalSpaceControl`]: super::OperationalSpaceControl
    pub fn new(model: R, gains: HybridGains<D>, motion_axes: [bool; D]) -> Result<Self, Error> {
        let () = TaskDim::<D>::VALID;
        if motion_axes.iter().all(|m| *m) {
            return Err(Error::new(
                ErrorKind::Control,
                "hybrid force/motion control needs at least one force-controlled axis \
                 (every σᵢ is motion); use OperationalSpaceControl",
            ));
        }
        Ok(HybridForceMotion {
            model,
            gains,
            motion_axes,
            posture: None,
            damping: Default::default(),
            measured: SVector::zeros(),
        })
    }

    /// The same law with a null-space posture.
    pub fn with_posture(mut self, posture: NullSpacePosture<N>) -> Self {
        self.posture = Some(posture);
        self
    }

    /// `Ω` as a 0/1 vector.
    fn selection(&self) -> SVector<f64, D> {
        SVector::from_fn(|i, _| if self.motion_axes[i] { 1.0 } else { 0.0 })
    }
}

impl<R, const N: usize, const D: usize> ForceFeedback for HybridForceMotion<R, N, D> {
    fn measure(&mut self, wrench: &SVector<f64, 6>) {
        self.measured = *wrench;
    }
}

impl<R: RobotModel<N>, const N: usize, const D: usize> Controller<N>
    for HybridForceMotion<R, N, D>
{
    type Reference = HybridReference<D>;

    fn torque(
        &mut self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &HybridReference<D>,
    ) -> SVector<f64, N> {
        let terms = self.model.dynamics_terms(q, qd);
        let Some(os) = OperationalSpace::<D, N>::from_terms(&terms, &self.damping) else {
            return SVector::repeat(f64::NAN); // a model whose M is not positive definite
        };
        let s = task_state::<D, N>(&r.motion, &terms.tip_pose, &terms.jacobian, qd);
        let n = &terms.nonlinear_effects;
        let mu = os.bias(n, &head::<D>(&terms.jacobian_dot_qdot));
        let g = &self.gains;
        let omega = self.selection();
        let free = SVector::<f64, D>::repeat(1.0) - omega;
        let a_m = s.acc_d + g.kd.component_mul(&s.ed) + g.kp.component_mul(&s.e);
        let applied = -head::<D>(&self.measured);
        let a_f = g.kf.component_mul(&(r.force - applied)) - g.kv.component_mul(&(s.j * qd));
        let f = os.inertia * (omega.component_mul(&a_m) + free.component_mul(&a_f)) + mu
            - head::<D>(&self.measured);
        os.jacobian.transpose() * f + posture_effort(&os, &self.posture, q, qd, n)
    }
}
