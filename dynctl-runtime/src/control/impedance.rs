//! Impedance control in joint and task space (with or without a force/torque sensor) and
//! admittance control around an inner motion controller.

use super::linalg::head;
use super::passivity::{check_positive, ImpedanceGains, PadenPanja};
use super::task::{task_state, NullSpacePosture, TaskDim};
use super::{Controller, DampedPseudoInverse, JointReference, OperationalSpace, TaskReference};
use crate::nalgebra::{SVector, Vector3};
use crate::{Error, RobotModel};

/// A law that uses a force/torque sensor at the tip: [`measure`](Self::measure) hands it the
/// latest reading before [`Controller::torque`] (the simulator does it in
/// [`Simulator::run_with_sensor`](crate::sim::Simulator::run_with_sensor)).
pub trait ForceFeedback {
    /// The wrench `w = [f; n]` the environment exerts on the tip (N, N·m, base frame; `n`
    /// about the tip's origin): the sign of `M q̈ + n = τ + Jᵀ w`.
    fn measure(&mut self, wrench: &SVector<f64, 6>);
}

/// A limiter passes the reading on to the law it wraps.
impl<C: ForceFeedback, const N: usize> ForceFeedback for super::Saturated<C, N> {
    fn measure(&mut self, wrench: &SVector<f64, 6>) {
        self.inner.measure(wrench);
    }
}

/// Checks a desired inertia (finite, > 0).
fn check_inertia<const D: usize>(inertia: &SVector<f64, D>) -> Result<(), Error> {
    check_positive(inertia, "desired inertia")
}

/// Joint-space impedance: the joints answer an external torque `τ_ext` like the
/// mass–spring–damper `M_d ë + D ė + K e = −τ_ext` (`e = q_d − q`, so at rest
/// `q − q_d = K⁻¹ τ_ext`).
///
/// - Without a sensor ([`new`](Self::new)) the inertia is the robot's own, `M_d = M(q)`:
///   the law is [`PadenPanja`], `τ = M q̈_d + C q̇_d + g + K e + D ė`, closed loop
///   `M ë + (C + D) ė + K e = −τ_ext`. Passive: `V = ½ ėᵀMė + ½ eᵀKe`,
///   `V̇ = −ėᵀDė − ėᵀτ_ext`.
/// - With a sensor ([`with_inertia`](Self::with_inertia)) the inertia is shaped to the
///   diagonal `M_d`: `τ_ext = J(q)ᵀ w` from the measured tip wrench and
///   `τ = M (q̈_d + M_d⁻¹(K e + D ė + τ_ext)) + n − τ_ext`, so that `M q̈ + n = τ + τ_ext`
///   gives exactly `M_d ë + D ė + K e = −τ_ext`.
#[derive(Clone, Debug, PartialEq)]
pub struct JointImpedance<R, const N: usize> {
    law: PadenPanja<R, N>,
    inertia: Option<SVector<f64, N>>,
    measured: SVector<f64, 6>,
}

impl<R, const N: usize> JointImpedance<R, N> {
    /// The impedance `gains` with the robot's own inertia (no sensor).
    pub fn new(model: R, gains: ImpedanceGains<N>) -> Self {
        JointImpedance {
            law: PadenPanja::new(model, gains),
            inertia: None,
            measured: SVector::zeros(),
        }
    }

    /// The impedance `gains` with the desired inertia `inertia` (kg·m² or kg per joint,
    /// finite and > 0, else an error), which needs a sensor ([`ForceFeedback`]).
    pub fn with_inertia(
        model: R,
        gains: ImpedanceGains<N>,
        inertia: SVector<f64, N>,
    ) -> Result<Self, Error> {
        check_inertia(&inertia)?;
        Ok(JointImpedance {
            inertia: Some(inertia),
            ..Self::new(model, gains)
        })
    }

    /// The stiffness and damping.
    pub fn gains(&self) -> &ImpedanceGains<N> {
        &self.law.gains
    }
}

impl<R, const N: usize> ForceFeedback for JointImpedance<R, N> {
    /// Stored for the next evaluation; used only with a desired inertia.
    fn measure(&mut self, wrench: &SVector<f64, 6>) {
        self.measured = *wrench;
    }
}

impl<R: RobotModel<N>, const N: usize> Controller<N> for JointImpedance<R, N> {
    type Reference = JointReference<N>;

    fn torque(
        &mut self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &JointReference<N>,
    ) -> SVector<f64, N> {
        let Some(md) = &self.inertia else {
            return self.law.torque(t, q, qd, r);
        };
        let (m, g) = (&self.law.model, &self.law.gains);
        let tau_ext = m.jacobian(q).transpose() * self.measured;
        let spring = g.stiffness.component_mul(&(r.pos - q))
            + g.damping.component_mul(&(r.vel - qd))
            + tau_ext;
        m.mass_matrix(q) * (r.acc + spring.component_div(md)) + m.nonlinear_effects(q, qd) - tau_ext
    }
}

/// The null-space effort `Nᵀ (u₀ + n)` of a posture (zero without one).
pub(crate) fn posture_effort<const D: usize, const N: usize>(
    os: &OperationalSpace<D, N>,
    posture: &Option<NullSpacePosture<N>>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    n: &SVector<f64, N>,
) -> SVector<f64, N> {
    match posture {
        Some(p) => os.null_space_torque(&(p.command(q, qd) + n)),
        None => SVector::zeros(),
    }
}

/// Task-space (Cartesian) impedance on the first `D` rows of the tip (`D = 3`: position,
/// `D = 6`: pose): the tip answers an external wrench `w` like
/// `M_d ë + D ė + K e = −w_D` (`e = ẽ` the task error of [`task_error`](super::task_error),
/// so at rest `p − p_d = K⁻¹ f`), in the operational-space form of [`OperationalSpace`]
/// (`Λ`, `n_μ`, `J̄`):
///
/// - without a sensor ([`new`](Self::new)) the inertia is the robot's own, `M_d = Λ(q)`:
///   `F = Λ ẍ_d + n_μ + K e + D ė`, closed loop `Λ ë + D ė + K e = −w_D`;
/// - with a sensor ([`with_inertia`](Self::with_inertia)), shaped to the diagonal `M_d`:
///   `F = Λ (ẍ_d + M_d⁻¹(K e + D ė + w_D)) + n_μ − w_D`, closed loop exactly
///   `M_d ë + D ė + K e = −w_D` (Siciliano et al., *Robotics*, §9.3);
///
/// then `τ = J_Dᵀ F + Nᵀ (u₀ + n)` with the optional [`NullSpacePosture`] `u₀` through the
/// dynamically consistent projector (which `Jᵀ w` does not excite: `Nᵀ J_Dᵀ = 0`). The
/// orientation rows hold to first order in the rotation error. Non-finite states give NaN
/// efforts.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskImpedance<R, const N: usize, const D: usize> {
    /// The controller's model of the robot.
    pub model: R,
    /// `K`, `D` per task axis.
    pub gains: ImpedanceGains<D>,
    /// The desired inertia `M_d` (with a sensor), or `None` for the robot's own `Λ`.
    pub inertia: Option<SVector<f64, D>>,
    /// The posture for the redundant directions, if any.
    pub posture: Option<NullSpacePosture<N>>,
    /// The damping of `Λ` near singularities.
    pub damping: DampedPseudoInverse,
    measured: SVector<f64, 6>,
}

impl<R, const N: usize, const D: usize> TaskImpedance<R, N, D> {
    /// The impedance `gains` with the robot's own task inertia (no sensor), no posture.
    pub fn new(model: R, gains: ImpedanceGains<D>) -> Self {
        let () = TaskDim::<D>::VALID;
        TaskImpedance {
            model,
            gains,
            inertia: None,
            posture: None,
            damping: Default::default(),
            measured: SVector::zeros(),
        }
    }

    /// The impedance `gains` with the desired inertia `inertia` (kg or kg·m² per axis,
    /// finite and > 0, else an error), which needs a sensor ([`ForceFeedback`]).
    pub fn with_inertia(
        model: R,
        gains: ImpedanceGains<D>,
        inertia: SVector<f64, D>,
    ) -> Result<Self, Error> {
        check_inertia(&inertia)?;
        Ok(TaskImpedance {
            inertia: Some(inertia),
            ..Self::new(model, gains)
        })
    }

    /// The same law with a null-space posture.
    pub fn with_posture(mut self, posture: NullSpacePosture<N>) -> Self {
        self.posture = Some(posture);
        self
    }
}

impl<R, const N: usize, const D: usize> ForceFeedback for TaskImpedance<R, N, D> {
    /// Stored for the next evaluation; used only with a desired inertia.
    fn measure(&mut self, wrench: &SVector<f64, 6>) {
        self.measured = *wrench;
    }
}

impl<R: RobotModel<N>, const N: usize, const D: usize> Controller<N> for TaskImpedance<R, N, D> {
    type Reference = TaskReference;

    fn torque(
        &mut self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &TaskReference,
    ) -> SVector<f64, N> {
        let terms = self.model.dynamics_terms(q, qd);
        let Some(os) = OperationalSpace::<D, N>::from_terms(&terms, &self.damping) else {
            return SVector::repeat(f64::NAN); // a model whose M is not positive definite
        };
        let s = task_state::<D, N>(r, &terms.tip_pose, &terms.jacobian, qd);
        let n = &terms.nonlinear_effects;
        let mu = os.bias(n, &head::<D>(&terms.jacobian_dot_qdot));
        let g = &self.gains;
        let spring = g.stiffness.component_mul(&s.e) + g.damping.component_mul(&s.ed);
        let f = match &self.inertia {
            None => os.inertia * s.acc_d + spring + mu,
            Some(md) => {
                let w = head::<D>(&self.measured);
                os.inertia * (s.acc_d + (spring + w).component_div(md)) + mu - w
            }
        };
        os.jacobian.transpose() * f + posture_effort(&os, &self.posture, q, qd, n)
    }
}

/// Admittance control: an outer loop turns the measured force into a compliant reference
/// for an inner motion controller (any task-space law, e.g.
/// [`OperationalSpaceControl`](super::OperationalSpaceControl)). The offset `x_c` of the
/// reference's position obeys the desired mass–spring–damper driven by the measured force
/// `f` (the first three entries of the wrench):
///
/// `M_d ẍ_c + D ẋ_c + K x_c = f`,
///
/// and the inner law tracks `p_d + x_c` (velocity `ṗ_d + ẋ_c`, acceleration `p̈_d + ẍ_c`; the
/// orientation unchanged). With a stiff inner loop the tip follows `x_c`: the robot yields
/// to a push like the desired mass–spring–damper (at rest `p − p_d = K⁻¹ f`), however heavy
/// it is. The inner loop's own stiffness (`Λ K_p` for
/// [`OperationalSpaceControl`](super::OperationalSpaceControl)) is in series with `K`: the
/// tip's compliance is `K⁻¹ + (Λ K_p)⁻¹`, so keep the inner loop much stiffer (the test uses
/// 150 rad/s inside 8–12 rad/s). The offset is integrated inside the law with the time between calls
/// (semi-implicit Euler; 0 on the first call, after [`reset`](Controller::reset), or for a
/// non-increasing time), a step that is not finite is skipped.
#[derive(Clone, Debug, PartialEq)]
pub struct Admittance<C> {
    /// The inner motion controller.
    pub inner: C,
    /// `K`, `D` of the outer loop (N/m, N·s/m).
    pub gains: ImpedanceGains<3>,
    /// `M_d` (kg).
    pub inertia: Vector3<f64>,
    offset: Vector3<f64>,
    rate: Vector3<f64>,
    acceleration: Vector3<f64>,
    measured: Vector3<f64>,
    last_t: Option<f64>,
}

impl<C> Admittance<C> {
    /// The outer loop `gains` and `inertia` (each finite and > 0, else an error) around
    /// `inner`, starting at zero offset.
    pub fn new(inner: C, gains: ImpedanceGains<3>, inertia: Vector3<f64>) -> Result<Self, Error> {
        check_inertia(&inertia)?;
        Ok(Admittance {
            inner,
            gains,
            inertia,
            offset: Vector3::zeros(),
            rate: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            measured: Vector3::zeros(),
            last_t: None,
        })
    }

    /// The compliant offset `x_c` (m) and its rate `ẋ_c` (m/s).
    pub fn offset(&self) -> (&Vector3<f64>, &Vector3<f64>) {
        (&self.offset, &self.rate)
    }

    /// Advances `(x_c, ẋ_c)` to time `t`.
    fn advance(&mut self, t: f64) {
        let dt = match self.last_t {
            Some(t0) if t > t0 && t.is_finite() => t - t0,
            _ => 0.0,
        };
        if t.is_finite() {
            self.last_t = Some(t);
        }
        let g = &self.gains;
        let acc = (self.measured
            - g.damping.component_mul(&self.rate)
            - g.stiffness.component_mul(&self.offset))
        .component_div(&self.inertia);
        let rate = self.rate + acc * dt;
        let offset = self.offset + rate * dt;
        if acc
            .iter()
            .chain(rate.iter())
            .chain(offset.iter())
            .all(|x| x.is_finite())
        {
            (self.acceleration, self.rate, self.offset) = (acc, rate, offset);
        }
    }
}

impl<C> ForceFeedback for Admittance<C> {
    fn measure(&mut self, wrench: &SVector<f64, 6>) {
        self.measured = Vector3::new(wrench[0], wrench[1], wrench[2]);
    }
}

impl<C: Controller<N, Reference = TaskReference>, const N: usize> Controller<N> for Admittance<C> {
    type Reference = TaskReference;

    fn torque(
        &mut self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &TaskReference,
    ) -> SVector<f64, N> {
        self.advance(t);
        let compliant = TaskReference {
            position: r.position + self.offset,
            linear_velocity: r.linear_velocity + self.rate,
            linear_acceleration: r.linear_acceleration + self.acceleration,
            ..*r
        };
        self.inner.torque(t, q, qd, &compliant)
    }

    /// Zero offset and the inner law reset.
    fn reset(&mut self) {
        self.offset = Vector3::zeros();
        self.rate = Vector3::zeros();
        self.acceleration = Vector3::zeros();
        self.last_t = None;
        self.inner.reset();
    }

    fn effort_limited(
        &mut self,
        commanded: &SVector<f64, N>,
        applied: &SVector<f64, N>,
        limit: &SVector<f64, N>,
    ) {
        self.inner.effort_limited(commanded, applied, limit);
    }
}
