//! Joint-space laws.

use super::compensated::friction_compensated_law;
use super::integral::ErrorIntegral;
use super::{Controller, JointReference, PdGains, PidGains};
use crate::model::friction::JointFriction;
use crate::nalgebra::SVector;
use crate::RobotModel;

/// Open-loop inverse-dynamics feed-forward: `τ = M(q_d) q̈_d + n(q_d, q̇_d)`.
///
/// Reproduces the reference exactly on a perfect model started on it; without feedback, any
/// initial error, disturbance or model error is left uncorrected (and grows where the motion
/// is unstable, e.g. an arm held upright against gravity).
///
/// ```
/// use dynctl_runtime::control::{Controller, InverseDynamicsFeedforward, JointReference};
/// # use dynctl_runtime::{GenericModel, RobotModel, nalgebra::Vector1};
/// # let model = dynctl_runtime::model::examples::pendulum();
/// let robot = GenericModel::<1>::new(model, None).unwrap();
/// let mut ff = InverseDynamicsFeedforward::new(robot.clone());
/// let r = JointReference::hold(Vector1::new(0.3));
/// let tau = ff.torque(0.0, &Vector1::zeros(), &Vector1::zeros(), &r);
/// assert_eq!(tau, robot.gravity(&r.pos)); // holds q_d against gravity, wherever q is
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct InverseDynamicsFeedforward<R> {
    /// The controller's model of the robot.
    pub model: R,
}

impl<R> InverseDynamicsFeedforward<R> {
    /// The feed-forward law on `model`.
    pub fn new(model: R) -> Self {
        InverseDynamicsFeedforward { model }
    }
}

impl<R: RobotModel<N>, const N: usize> Controller<N> for InverseDynamicsFeedforward<R> {
    type Reference = JointReference<N>;

    fn torque(
        &mut self,
        _t: f64,
        _q: &SVector<f64, N>,
        _qd: &SVector<f64, N>,
        r: &JointReference<N>,
    ) -> SVector<f64, N> {
        self.model.inverse_dynamics(&r.pos, &r.vel, &r.acc)
    }
}

/// PD plus inverse-dynamics feed-forward:
/// `τ = M(q_d) q̈_d + n(q_d, q̇_d) + K_p e + K_d ė`, `e = q_d − q`, `ė = q̇_d − q̇`.
///
/// The model terms depend on the desired motion only, so they can be computed along the
/// trajectory ahead of time (or at a lower rate); the PD part corrects what the feed-forward
/// leaves: initial errors, disturbances, model error.
///
/// Stability: near the trajectory the error obeys, to first order,
/// `M(q_d) ë + (K_d + ∂τ/∂q̇) ė + (K_p + ∂τ/∂q) e = 0`, with the derivatives of the inverse
/// dynamics `τ(q, q̇, q̈_d)` along the desired motion; at a set point this is
/// `M(q_d) ë + K_d ė + (K_p + G) e = 0` with `G = ∂g/∂q (q_d)`: locally exponentially stable
/// whenever `K_p + G` is positive definite. For a set point the law is PD with constant
/// gravity compensation `g(q_d)`, globally asymptotically stable when `λ_min(K_p)` exceeds the
/// Lipschitz constant of `g` (Tomei 1991). Unlike [`ComputedTorque`] the gains act on the
/// real inertia, so scale them by it ([`PdGains::scaled`]).
#[derive(Clone, Debug, PartialEq)]
pub struct PdFeedforward<R, const N: usize> {
    /// The controller's model of the robot.
    pub model: R,
    /// The gains, per joint (stiffness N·m/rad, damping N·m·s/rad).
    pub gains: PdGains<N>,
    /// The friction model compensated, `τ += τ̂_f(q̇_d)` (none: [`new`](Self::new)).
    pub friction: Option<JointFriction<N>>,
}

friction_compensated_law! {
    PdFeedforward,
    PdGains,
    /// The same law plus the friction effort of `friction` at the desired velocity,
    /// `τ̂_f(q̇_d)` (a feed-forward like the model terms: no measured-velocity noise through the
    /// Coulomb sign). With the plant's friction model it cancels the friction the rigid-body
    /// terms leave out, up to `τ_f(q̇) − τ_f(q̇_d)`, which the PD part sees as a disturbance.
}

impl<R: RobotModel<N>, const N: usize> Controller<N> for PdFeedforward<R, N> {
    type Reference = JointReference<N>;

    fn torque(
        &mut self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &JointReference<N>,
    ) -> SVector<f64, N> {
        self.model.inverse_dynamics(&r.pos, &r.vel, &r.acc)
            + self.gains.kp.component_mul(&(r.pos - q))
            + self.gains.kd.component_mul(&(r.vel - qd))
            + JointFriction::effort_of(&self.friction, &r.vel)
    }
}

/// Joint PD with gravity compensation: `τ = K_p e + K_d ė + g(q)`, `e = q_d − q`,
/// `ė = q̇_d − q̇`.
///
/// Globally asymptotically stable for a set point on a perfect gravity model (Takegaki &
/// Arimoto); a constant disturbance `d` leaves the steady error `q − q_d = K_p⁻¹ d`.
#[derive(Clone, Debug, PartialEq)]
pub struct PdGravity<R, const N: usize> {
    /// The controller's model (only `g(q)` is used).
    pub model: R,
    /// The gains, per joint.
    pub gains: PdGains<N>,
    /// The friction model compensated, `τ += τ̂_f(q̇)` (none: [`new`](Self::new)).
    pub friction: Option<JointFriction<N>>,
}

friction_compensated_law! {
    PdGravity,
    PdGains,
    /// The same law plus the friction effort of `friction` at the measured velocity,
    /// `τ̂_f(q̇)`: with the plant's friction model it cancels the friction the rigid-body terms
    /// leave out.
}

impl<R: RobotModel<N>, const N: usize> Controller<N> for PdGravity<R, N> {
    type Reference = JointReference<N>;

    fn torque(
        &mut self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &JointReference<N>,
    ) -> SVector<f64, N> {
        let e = r.pos - q;
        let ed = r.vel - qd;
        self.gains.kp.component_mul(&e)
            + self.gains.kd.component_mul(&ed)
            + self.model.gravity(q)
            + JointFriction::effort_of(&self.friction, qd)
    }
}

/// Joint PID with gravity compensation: `τ = K_p e + K_i z + K_d ė + g(q)` with the integral
/// `ż = e`.
///
/// The integral is advanced by backward rectangles, `z ← z + e(t)(t − t_prev)`, at each call
/// (nothing on the first call or after [`reset`](Controller::reset)). The integral removes
/// the steady error that a constant disturbance or a gravity-model error leaves under
/// [`PdGravity`]: at rest, `K_i z` equals the missing effort.
///
/// Anti-windup, when wrapped in a limiter such as [`Saturated`](super::Saturated) (which
/// reports every clamp through [`Controller::effort_limited`]):
/// - *back-calculation*: while joint `i`'s output is clamped by `w_i = τ_applied − τ_cmd`,
///   the integral is pulled back, `K_i ż = K_i e + w/T_t`, with the tracking time
///   [`tracking_time`](PidGains::tracking_time) (`T_t = √(K_d/K_i)` by default), so the
///   integral's effort settles where the output just reaches the limit instead of growing
///   for as long as the error lasts;
/// - *clamping*: `|K_i z| ≤ min(`[`integral_limit`](PidGains::integral_limit)`, τ_max)`.
///
/// Without a limiter the integral is clamped by `integral_limit` alone (infinite by default:
/// an unlimited actuator cannot wind up).
#[derive(Clone, Debug, PartialEq)]
pub struct PidGravity<R, const N: usize> {
    /// The controller's model (only `g(q)` is used).
    pub model: R,
    /// The gains, per joint.
    pub gains: PidGains<N>,
    integral: ErrorIntegral<N>,
}

impl<R, const N: usize> PidGravity<R, N> {
    /// The law on `model` with `gains`, integral zero.
    pub fn new(model: R, gains: PidGains<N>) -> Self {
        PidGravity {
            model,
            gains,
            integral: ErrorIntegral::new(),
        }
    }

    /// The current error integral `z = ∫e dt`.
    pub fn integral(&self) -> &SVector<f64, N> {
        &self.integral.value
    }
}

impl<R: RobotModel<N>, const N: usize> Controller<N> for PidGravity<R, N> {
    type Reference = JointReference<N>;

    fn torque(
        &mut self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &JointReference<N>,
    ) -> SVector<f64, N> {
        let e = r.pos - q;
        let ed = r.vel - qd;
        let g = &self.gains;
        self.integral.update(t, &e, g);
        g.kp.component_mul(&e)
            + g.ki.component_mul(&self.integral.value)
            + g.kd.component_mul(&ed)
            + self.model.gravity(q)
    }

    fn reset(&mut self) {
        self.integral.reset();
    }

    fn effort_limited(
        &mut self,
        commanded: &SVector<f64, N>,
        applied: &SVector<f64, N>,
        limit: &SVector<f64, N>,
    ) {
        self.integral
            .track(&(applied - commanded), limit, &self.gains);
    }
}

/// Joint computed torque (inverse-dynamics feedback linearisation):
/// `τ = M(q)(q̈_d + K_d ė + K_p e) + n(q, q̇)`.
///
/// On a perfect model the closed loop is `ë + K_d ė + K_p e = 0` for every joint, so with
/// [`PdGains::critically_damped`] the error is `e(t) = (e₀ + (ė₀ + ωe₀)t) e^{−ωt}`. `M` and
/// `n` come from one [`RobotModel::dynamics_terms`] call.
#[derive(Clone, Debug, PartialEq)]
pub struct ComputedTorque<R, const N: usize> {
    /// The controller's model of the robot.
    pub model: R,
    /// The gains of the linearised error dynamics (per unit inertia).
    pub gains: PdGains<N>,
    /// The friction model compensated, `τ += τ̂_f(q̇)` (none: [`new`](Self::new)).
    pub friction: Option<JointFriction<N>>,
}

friction_compensated_law! {
    ComputedTorque,
    PdGains,
    /// The same law plus the friction effort of `friction` at the measured velocity,
    /// `τ̂_f(q̇)`: with the plant's friction model it cancels the friction the rigid-body terms
    /// leave out.
}

impl<R: RobotModel<N>, const N: usize> Controller<N> for ComputedTorque<R, N> {
    type Reference = JointReference<N>;

    fn torque(
        &mut self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &JointReference<N>,
    ) -> SVector<f64, N> {
        let terms = self.model.dynamics_terms(q, qd);
        let v = r.acc
            + self.gains.kd.component_mul(&(r.vel - qd))
            + self.gains.kp.component_mul(&(r.pos - q));
        terms.mass_matrix * v
            + terms.nonlinear_effects
            + JointFriction::effort_of(&self.friction, qd)
    }
}
