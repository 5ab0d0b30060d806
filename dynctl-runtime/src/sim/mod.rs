//! A fixed-step simulator: a plant [`RobotModel`], a [`Controller`] at its own rate, optional
//! disturbance torques, and a [`Record`] of the run (CSV; SVG plots with the `plot` feature).
//!
//! The plant and the controller hold separate model instances, so model mismatch is a matter
//! of giving them different models (e.g. [`PayloadExt::with_tip_payload`] on the plant's).
//!
//! ```
//! use dynctl_runtime::control::{ComputedTorque, PdGains};
//! use dynctl_runtime::nalgebra::Vector2;
//! use dynctl_runtime::{model::examples, sim::Simulator};
//! use dynctl_runtime::trajectory::{Polynomial, Trajectory};
//! use dynctl_runtime::{GenericModel, JointReference};
//!
//! let robot = GenericModel::<2>::new(examples::planar_2r(), None).unwrap();
//! let traj = Polynomial::quintic(
//!     &JointReference::hold(Vector2::new(0.0, 0.0)),
//!     &JointReference::hold(Vector2::new(1.0, -0.5)),
//!     1.0,
//! )
//! .unwrap();
//! let mut ctrl = ComputedTorque::new(robot.clone(), PdGains::critically_damped(20.0).unwrap());
//! let sim = Simulator::new(robot, 1e-3).with_control_period(2e-3);
//! let rec = sim
//!     .run(&mut ctrl, |t| traj.sample(t), &Vector2::new(0.05, 0.0), &Vector2::zeros(), 1.5)
//!     .unwrap();
//! assert!(rec.max_error(0..2) < 0.06 && rec.final_error(0..2) < 1e-3);
//! ```

mod contact;
mod floating;
mod interaction;
mod payload;
#[cfg(feature = "plot")]
pub mod plot;
mod record;

pub use contact::{CompliantContact, ContactModel, ContactReport, Contacts, Plane, RigidContact};
pub use contact::{CONTACT_DAMPING_RATIO, CONTACT_FREQUENCY, DEFAULT_FRICTION, SLIP_VELOCITY};
pub use contact::{RIGID_ITERATIONS, RIGID_STABILISATION, RIGID_TOLERANCE};
pub use floating::{ContactRun, FloatingSample, FloatingSimulator};
pub use interaction::{AtFrame, CompliantWall, Environment, Push, Site, Tip};
pub use payload::PayloadExt;
pub use record::{ContactRecord, Record};

use crate::control::{task_error, Controller, JointReference, TaskJointReference, TaskReference};
use crate::model::friction::{Coulomb, JointFriction};
use crate::model::Actuator;
use crate::nalgebra::{IsometryMatrix3, SVector, Vector3};
use crate::RobotModel;
use crate::{Error, ErrorKind};

/// Relative slack when dividing times into steps: a duration or a control period that is a
/// whole number of steps up to floating-point rounding (e.g. `0.3 / 0.1`) counts as whole.
const STEP_ROUNDING: f64 = 1e-9;

/// How the simulator integrates `q̈ = FD(q, q̇, τ)` over one step `h`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    /// Classical fourth-order Runge–Kutta on `(q, q̇)`.
    Rk4,
    /// Semi-implicit Euler: `q̇ ← q̇ + h q̈(q, q̇)`, then `q ← q + h q̇`. First order, one
    /// evaluation per step. It is symplectic only in canonical coordinates `(q, p)` with a
    /// separable Hamiltonian; in `(q, q̇)` with a configuration-dependent `M(q)` (any arm but
    /// a chain of prismatic joints) it is not, so its energy error is first order in the
    /// step, not bounded (see the test `semi_implicit_euler_energy_error_is_first_order`).
    SemiImplicitEuler,
}

/// When the controller is evaluated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ControlMode {
    /// Sampled control: every `period` seconds (a whole number of steps), the controller
    /// reads the state and its effort is held constant until the next sample.
    ZeroOrderHold {
        /// Control period (s).
        period: f64,
    },
    /// The continuous-time law: the controller is evaluated at every integrator stage (for
    /// checking a law against its theory; stateful laws then see the stage times).
    Continuous,
}

/// A reference whose tracking error the simulator can record.
pub trait TrackingReference<const N: usize> {
    /// The number of error components.
    const ERROR_LEN: usize;

    /// Writes the tracking error at joint positions `q` into `out` (`ERROR_LEN` entries);
    /// `tip` gives the plant's tip pose when the error needs it.
    fn tracking_error(
        &self,
        q: &SVector<f64, N>,
        tip: impl FnOnce() -> IsometryMatrix3<f64>,
        out: &mut [f64],
    );

    /// The desired joint positions, for references that have them.
    fn desired_positions(&self) -> Option<SVector<f64, N>> {
        None
    }

    /// The desired tip position (m, base frame), for references that have one.
    fn desired_tip_position(&self) -> Option<Vector3<f64>> {
        None
    }
}

impl<const N: usize> TrackingReference<N> for JointReference<N> {
    const ERROR_LEN: usize = N;

    /// `e = q_d − q`.
    fn tracking_error(
        &self,
        q: &SVector<f64, N>,
        _tip: impl FnOnce() -> IsometryMatrix3<f64>,
        out: &mut [f64],
    ) {
        for (o, e) in out.iter_mut().zip((self.pos - q).iter()) {
            *o = *e;
        }
    }

    fn desired_positions(&self) -> Option<SVector<f64, N>> {
        Some(self.pos)
    }
}

impl<const N: usize> TrackingReference<N> for TaskReference {
    const ERROR_LEN: usize = 6;

    /// `ẽ = [p_d − p; log(R_d Rᵀ)]` (m, then rad).
    fn tracking_error(
        &self,
        _q: &SVector<f64, N>,
        tip: impl FnOnce() -> IsometryMatrix3<f64>,
        out: &mut [f64],
    ) {
        out.copy_from_slice(task_error(self, &tip()).as_slice());
    }

    fn desired_tip_position(&self) -> Option<Vector3<f64>> {
        Some(self.position)
    }
}

impl<const N: usize> TrackingReference<N> for TaskJointReference<N> {
    const ERROR_LEN: usize = 6;

    /// The task error of [`task`](TaskJointReference::task).
    fn tracking_error(
        &self,
        q: &SVector<f64, N>,
        tip: impl FnOnce() -> IsometryMatrix3<f64>,
        out: &mut [f64],
    ) {
        <TaskReference as TrackingReference<N>>::tracking_error(&self.task, q, tip, out);
    }

    fn desired_positions(&self) -> Option<SVector<f64, N>> {
        Some(self.joint.pos)
    }

    fn desired_tip_position(&self) -> Option<Vector3<f64>> {
        Some(self.task.position)
    }
}

/// The configuration space a step moves on: `plus(q, δ)` moves `q` along the tangent vector δ
/// (`q + δ` for joints, `q ⊕ δ` on a free-flying base), `rate(δ, v)` is the rate of δ at
/// velocity v in the chart `δ ↦ plus(q, δ)` (`v` itself on a vector space; the inverse
/// differential of the exponential map on a Lie group).
struct Chart<P, R> {
    plus: P,
    rate: R,
}

/// One step of `integrator` over `(t, t + h)` from `(q, v)` with `a1 = q̈(t, q, v)` known;
/// `stage(t, q, v)` is the acceleration at a later stage. RK4 is Runge–Kutta–Munthe-Kaas:
/// the stages live in the chart's tangent space at `q`, `q₁ = q ⊕ (k₁ + 2k₂ + 2k₃ + k₄) h/6`
/// with `kᵢ = rate(δᵢ, vᵢ)`, fourth order on a vector space and on the free flyer's SE(3).
fn integration_step<Q, V>(
    integrator: Integrator,
    (t, h): (f64, f64),
    (q, v): (&Q, &V),
    a1: V,
    mut stage: impl FnMut(f64, &Q, &V) -> V,
    chart: Chart<impl Fn(&Q, &V) -> Q, impl Fn(&V, &V) -> V>,
) -> (Q, V)
where
    V: Copy + core::ops::Add<Output = V> + core::ops::Mul<f64, Output = V>,
{
    let (v, plus, rate) = (*v, chart.plus, chart.rate);
    match integrator {
        Integrator::SemiImplicitEuler => {
            let v1 = v + a1 * h;
            (plus(q, &(v1 * h)), v1)
        }
        Integrator::Rk4 => {
            let (d2, v2) = (v * (0.5 * h), v + a1 * (0.5 * h));
            let a2 = stage(t + 0.5 * h, &plus(q, &d2), &v2);
            let k2 = rate(&d2, &v2);
            let (d3, v3) = (k2 * (0.5 * h), v + a2 * (0.5 * h));
            let a3 = stage(t + 0.5 * h, &plus(q, &d3), &v3);
            let k3 = rate(&d3, &v3);
            let (d4, v4) = (k3 * h, v + a3 * h);
            let a4 = stage(t + h, &plus(q, &d4), &v4);
            let k4 = rate(&d4, &v4);
            (
                plus(q, &((v + (k2 + k3) * 2.0 + k4) * (h / 6.0))),
                v + (a1 + (a2 + a3) * 2.0 + a4) * (h / 6.0),
            )
        }
    }
}

/// A fixed-step simulation of the plant `P` with `N` joints.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulator<P, const N: usize> {
    /// The simulated robot (the truth; controllers hold their own model).
    pub plant: P,
    /// Integration step `h` (s).
    pub dt: f64,
    /// The integration scheme.
    pub integrator: Integrator,
    /// When the controller runs.
    pub control: ControlMode,
    /// Joint friction of the plant, when it has some ([`with_friction`](Self::with_friction)).
    pub friction: Option<PlantFriction<N>>,
}

/// Friction in the simulated plant: the joint torque that moves it is the controller's (and
/// the disturbance's) minus the friction effort of [`crate::model::friction::effort`].
pub type PlantFriction<const N: usize> = JointFriction<N>;

impl<P: RobotModel<N>, const N: usize> Simulator<P, N> {
    /// RK4 with step `dt`, the controller sampled at every step.
    pub fn new(plant: P, dt: f64) -> Self {
        Simulator {
            plant,
            dt,
            integrator: Integrator::Rk4,
            control: ControlMode::ZeroOrderHold { period: dt },
            friction: None,
        }
    }

    /// The same simulator with joint friction in the plant: `M q̈ = τ − C q̇ − g − τ_f(q̇)`
    /// (e.g. the description's, `RegressorModel::actuators`). A `Coulomb::Smooth` whose
    /// transition velocity is not finite and > 0 is an error ([`Coulomb::validated`]).
    pub fn with_friction(
        mut self,
        actuators: [Actuator; N],
        coulomb: Coulomb,
    ) -> Result<Self, Error> {
        let coulomb = coulomb.validated()?;
        self.friction = Some(PlantFriction { actuators, coulomb });
        Ok(self)
    }

    /// The same simulator with the controller sampled every `period` seconds (zero-order
    /// hold; a whole number of steps).
    pub fn with_control_period(mut self, period: f64) -> Self {
        self.control = ControlMode::ZeroOrderHold { period };
        self
    }

    /// The same simulator with another control mode.
    pub fn with_control(mut self, control: ControlMode) -> Self {
        self.control = control;
        self
    }

    /// The same simulator with another integrator.
    pub fn with_integrator(mut self, integrator: Integrator) -> Self {
        self.integrator = integrator;
        self
    }

    /// One step of length [`dt`](Self::dt) from `(q, q̇)` at time `t` under the effort
    /// `effort(t, q, q̇)` (evaluated at each stage of the integrator); `tau0` is its value at
    /// the step's start, already known to the caller.
    fn advance(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau0: &SVector<f64, N>,
        effort: &mut impl FnMut(f64, &SVector<f64, N>, &SVector<f64, N>) -> SVector<f64, N>,
    ) -> (SVector<f64, N>, SVector<f64, N>) {
        let h = self.dt;
        let fd = |q: &SVector<f64, N>, v: &SVector<f64, N>, tau: &SVector<f64, N>| match &self
            .friction
        {
            Some(f) => {
                let tau = tau - f.effort(v);
                self.plant.forward_dynamics(q, v, &tau)
            }
            None => self.plant.forward_dynamics(q, v, tau),
        };
        let a1 = fd(q, qd, tau0);
        let stage = |t, q: &SVector<f64, N>, v: &SVector<f64, N>| fd(q, v, &effort(t, q, v));
        let chart = Chart {
            plus: |q: &SVector<f64, N>, d: &SVector<f64, N>| q + d,
            rate: |_: &SVector<f64, N>, v: &SVector<f64, N>| *v,
        };
        integration_step(self.integrator, (t, h), (q, qd), a1, stage, chart)
    }

    /// One step under a constant effort `tau` (s, from time `t`): the state after `dt`.
    pub fn step(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
    ) -> (SVector<f64, N>, SVector<f64, N>) {
        self.advance(t, q, qd, tau, &mut |_, _, _| *tau)
    }

    /// Simulates `duration` seconds from `(q0, qd0)` at `t = 0`, the controller tracking
    /// `reference(t)`. See [`run_with_disturbance`](Self::run_with_disturbance).
    pub fn run<C, F>(
        &self,
        controller: &mut C,
        reference: F,
        q0: &SVector<f64, N>,
        qd0: &SVector<f64, N>,
        duration: f64,
    ) -> Result<Record<N>, Error>
    where
        C: Controller<N>,
        C::Reference: TrackingReference<N>,
        F: FnMut(f64) -> C::Reference,
    {
        self.run_with_disturbance(
            controller,
            reference,
            |_, _, _| SVector::zeros(),
            q0,
            qd0,
            duration,
        )
    }

    /// Simulates `duration` seconds from `(q0, qd0)` at `t = 0`: the plant receives the
    /// controller's effort plus `disturbance(t, q, q̇)` (evaluated at every integrator stage).
    ///
    /// The record holds one sample per controller evaluation (per step in
    /// [`ControlMode::Continuous`]) plus the final state: the time, the plant's state, the
    /// desired positions, the controller's effort (without the disturbance) and the tracking
    /// error. Fails for a non-positive step or a control period that is not a whole number of
    /// steps.
    pub fn run_with_disturbance<C, F, W>(
        &self,
        controller: &mut C,
        mut reference: F,
        mut disturbance: W,
        q0: &SVector<f64, N>,
        qd0: &SVector<f64, N>,
        duration: f64,
    ) -> Result<Record<N>, Error>
    where
        C: Controller<N>,
        C::Reference: TrackingReference<N>,
        F: FnMut(f64) -> C::Reference,
        W: FnMut(f64, &SVector<f64, N>, &SVector<f64, N>) -> SVector<f64, N>,
    {
        let h = self.dt;
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::new(
                ErrorKind::Sim,
                alloc::format!("simulation step must be positive, got {h}"),
            ));
        }
        if !(duration.is_finite() && duration >= 0.0) {
            return Err(Error::new(
                ErrorKind::Sim,
                alloc::format!(
                    "simulation duration must be finite and non-negative, got {duration}"
                ),
            ));
        }
        let every = match self.control {
            ControlMode::Continuous => None,
            ControlMode::ZeroOrderHold { period } => {
                let k = libm::round(period / h);
                if !(k >= 1.0 && (k * h - period).abs() <= STEP_ROUNDING * period) {
                    return Err(Error::new(
                        ErrorKind::Sim,
                        alloc::format!(
                            "control period {period} s is not a whole number of {h} s steps"
                        ),
                    ));
                }
                Some(k as usize)
            }
        };
        let steps = libm::ceil(duration / h - STEP_ROUNDING).max(0.0) as usize;
        let mut rec = Record::new(<C::Reference as TrackingReference<N>>::ERROR_LEN);
        rec.joint_names = self
            .plant
            .joint_names()
            .iter()
            .map(|n| (*n).into())
            .collect();
        let (mut q, mut qd) = (*q0, *qd0);
        let mut r = reference(0.0);
        let mut tau = SVector::<f64, N>::zeros();
        for k in 0..=steps {
            let t = k as f64 * h;
            let sample = every.is_none_or(|e| k % e == 0);
            if sample {
                r = reference(t);
                tau = controller.torque(t, &q, &qd, &r);
            }
            if !sample && k == steps {
                r = reference(t);
            }
            if sample || k == steps {
                rec.push(t, &q, &qd, &tau, &r, || self.plant.forward_kinematics(&q));
            }
            if k == steps {
                break;
            }
            let tau0 = tau + disturbance(t, &q, &qd);
            let next = match every {
                Some(_) => {
                    let held = tau;
                    self.advance(t, &q, &qd, &tau0, &mut |t, q, qd| {
                        held + disturbance(t, q, qd)
                    })
                }
                None => self.advance(t, &q, &qd, &tau0, &mut |t, q, qd| {
                    let r = reference(t);
                    controller.torque(t, q, qd, &r) + disturbance(t, q, qd)
                }),
            };
            (q, qd) = next;
        }
        Ok(rec)
    }
}
