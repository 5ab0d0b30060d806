//! The Slotine–Li adaptive law on the base parameters.

use super::gains::check_positive;
use super::{Controller, JointReference};
use crate::model::friction::{JointFriction, FRICTION_PARAMETERS};
use crate::nalgebra::SVector;
use crate::{BaseRegressorModel, Error, ErrorKind};

/// The gains of the [`SlotineLi`] law: `Λ` and `K_D` per joint, the adaptation gain `Γ` per
/// base parameter (all diagonal).
///
/// ```
/// use dynctl_runtime::control::AdaptiveGains;
/// use dynctl_runtime::nalgebra::SVector;
/// let g = AdaptiveGains::<2, 3>::new(
///     SVector::repeat(5.0),
///     SVector::repeat(10.0),
///     SVector::repeat(0.5),
/// )
/// .unwrap();
/// assert_eq!(g.gamma[2], 0.5);
/// assert!(AdaptiveGains::<2, 3>::new(g.lambda, g.kd, SVector::repeat(0.0)).is_err());
/// assert!(AdaptiveGains::<2, 3>::new(SVector::zeros(), g.kd, g.gamma).is_err()); // Λ = 0
/// assert!(AdaptiveGains::<2, 3>::new(g.lambda, SVector::zeros(), g.gamma).is_err()); // K_D = 0
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveGains<const N: usize, const B: usize> {
    /// `Λ` (1/s): the sliding surface `s = ė + Λe` makes `e` decay at these rates once
    /// `s = 0`.
    pub lambda: SVector<f64, N>,
    /// `K_D` (N·m·s/rad): the damping on `s`.
    pub kd: SVector<f64, N>,
    /// `Γ`: the adaptation rate of each base parameter (its unit over N·m·rad).
    pub gamma: SVector<f64, B>,
}

impl<const N: usize, const B: usize> AdaptiveGains<N, B> {
    /// Checks the gains: `Λ`, `K_D` and `Γ` finite and > 0 — `Λ > 0` so that `s → 0` implies
    /// `e → 0` (with `Λᵢ = 0`, `s = ė` and the position error is free), `K_D > 0` so that
    /// `V̇ = −sᵀK_D s` is negative (with `K_D = 0`, `V̇ = 0` and nothing converges), `Γ > 0`
    /// because the Lyapunov function needs `Γ⁻¹`. An error names the gain, the axis and the
    /// value.
    pub fn new(
        lambda: SVector<f64, N>,
        kd: SVector<f64, N>,
        gamma: SVector<f64, B>,
    ) -> Result<Self, Error> {
        check_positive(&lambda, "Λ")?;
        check_positive(&kd, "K_D")?;
        if let Some(k) = gamma.iter().position(|g| !(g.is_finite() && *g > 0.0)) {
            return Err(Error::new(
                ErrorKind::Control,
                alloc::format!(
                    "adaptation gain Γ of base parameter {k} must be finite and > 0, got {}",
                    gamma[k]
                ),
            ));
        }
        Ok(AdaptiveGains { lambda, kd, gamma })
    }
}

/// Slotine–Li adaptive control on the base parameters `π_b` (B of them, see
/// [`BaseRegressorModel`]).
///
/// With `e = q_d − q`, `ė = q̇_d − q̇`:
/// - reference velocity `q̇_r = q̇_d + Λe`, `q̈_r = q̈_d + Λė`, sliding variable
///   `s = q̇_r − q̇ = ė + Λe`;
/// - effort `τ = Y_b(q, q̇, q̇_r, q̈_r) π̂_b + K_D s` with the Slotine–Li base regressor
///   ([`BaseRegressorModel::base_regressor_reference`]: `Y_b π_b = M q̈_r + C q̇_r + g`, `C`
///   the Christoffel matrix);
/// - adaptation `π̂̇_b = Γ Y_bᵀ s`, optionally followed by the projection on a box
///   ([`with_bounds`](Self::with_bounds)).
///
/// Stability: with `π̃ = π̂_b − π_b` the closed loop is `M ṡ + C s + K_D s = −Y_b π̃`, and
/// `V = ½ sᵀ M s + ½ π̃ᵀ Γ⁻¹ π̃` has `V̇ = sᵀ(M ṡ + ½ Ṁ s) + π̃ᵀ Γ⁻¹ π̂̇ =
/// −sᵀ K_D s + ½ sᵀ(Ṁ − 2C) s − sᵀ Y_b π̃ + π̃ᵀ Y_bᵀ s = −sᵀ K_D s ≤ 0` (`Ṁ − 2C` skew). So
/// `s` and `π̃` stay bounded, `s ∈ L²`, and by Barbalat `s → 0`, hence `e, ė → 0` for any
/// bounded desired motion with bounded `q̈_d`. The estimates converge to `π_b` only under
/// persistent excitation; they need not for the tracking to converge. The projection on a
/// box that contains the true `π_b` never increases `V` (with a diagonal `Γ` the clamp is the
/// closest point of the box in the `Γ⁻¹` metric), so the argument survives it.
///
/// The adaptation state is integrated inside the controller with the time the simulator (or
/// the real loop) passes: at each call, `π̂_b ← P(π̂_b + Δt Γ Y_bᵀ s)` with `Δt` the time since
/// the previous call (0 on the first call, after [`reset`](Controller::reset) and for a
/// non-increasing or non-finite time), `Y_b` and `s` of this call (backward rectangles), `P`
/// the optional projection; then the effort uses the updated `π̂_b`. The discretisation
/// perturbs `V̇` by `O(Δt)`; an update that is not finite (a NaN state) is skipped, so the
/// estimate is never lost.
///
/// The armature is not a base parameter: a plant with armature needs it in the description
/// and its `I_a q̈_r` is not compensated here (add it as a known term if the drives have one).
///
/// ```
/// use dynctl_runtime::control::{AdaptiveGains, Controller, SlotineLi};
/// use dynctl_runtime::nalgebra::{SVector, Vector2};
/// use dynctl_runtime::{model::examples, sim::Simulator};
/// use dynctl_runtime::{BaseRegressorModel, GenericModel, JointReference};
/// let robot = GenericModel::<2>::new(examples::planar_2r(), None).unwrap();
/// let model = robot.clone().with_base_parameters::<6>().unwrap();
/// let gains = AdaptiveGains::new(
///     Vector2::new(5.0, 5.0),
///     Vector2::new(20.0, 5.0),
///     SVector::repeat(5.0),
/// )
/// .unwrap();
/// let wrong = model.base_parameters() * 0.5;
/// let mut law = SlotineLi::new(model, gains, wrong).unwrap();
/// let reference = |t: f64| JointReference {
///     pos: Vector2::new(0.4 * t.sin(), 0.3 * (1.7 * t).sin()),
///     vel: Vector2::new(0.4 * t.cos(), 0.51 * (1.7 * t).cos()),
///     acc: Vector2::new(-0.4 * t.sin(), -0.867 * (1.7 * t).sin()),
/// };
/// let sim = Simulator::new(robot, 1e-3);
/// let rec = sim.run(&mut law, reference, &Vector2::zeros(), &Vector2::new(0.4, 0.51), 10.0).unwrap();
/// assert!(rec.max_error_after(8.0, 0..2) < 5e-3);
/// assert_ne!(law.estimate(), &wrong); // it adapted
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SlotineLi<R, const N: usize, const B: usize> {
    /// The controller's model: only its base regressor is used (kinematics, not parameters).
    pub model: R,
    /// `Λ`, `K_D`, `Γ`.
    pub gains: AdaptiveGains<N, B>,
    /// The friction model compensated, `τ += τ̂_f(q̇)` (none: [`new`](Self::new)).
    pub friction: Option<JointFriction<N>>,
    adaptive_friction: Option<AdaptiveFriction<N>>,
    bounds: Option<(SVector<f64, B>, SVector<f64, B>)>,
    initial: SVector<f64, B>,
    estimate: SVector<f64, B>,
    last_t: Option<f64>,
}

impl<R, const N: usize, const B: usize> SlotineLi<R, N, B> {
    /// The law on `model` with `gains`, starting from the estimate `initial` (every entry
    /// finite, else an error).
    pub fn new(
        model: R,
        gains: AdaptiveGains<N, B>,
        initial: SVector<f64, B>,
    ) -> Result<Self, Error> {
        if let Some(k) = initial.iter().position(|x| !x.is_finite()) {
            return Err(Error::new(
                ErrorKind::Control,
                alloc::format!("initial estimate of base parameter {k} is not finite"),
            ));
        }
        Ok(SlotineLi {
            model,
            gains,
            friction: None,
            adaptive_friction: None,
            bounds: None,
            initial,
            estimate: initial,
            last_t: None,
        })
    }

    /// The same law with the estimates projected on the box `lower ≤ π̂_b ≤ upper` after each
    /// update (bounds may be infinite; `lower ≤ upper`, no NaN, and the initial estimate inside,
    /// else an error). The box must contain the true parameters for the stability argument.
    pub fn with_bounds(
        mut self,
        lower: SVector<f64, B>,
        upper: SVector<f64, B>,
    ) -> Result<Self, Error> {
        for k in 0..B {
            let (lo, hi, x) = (lower[k], upper[k], self.initial[k]);
            if lo.is_nan() || hi.is_nan() || lo > hi {
                return Err(Error::new(
                    ErrorKind::Control,
                    alloc::format!("bounds of base parameter {k}: [{lo}, {hi}] is not an interval"),
                ));
            }
            if !(lo..=hi).contains(&x) {
                return Err(Error::new(
                    ErrorKind::Control,
                    alloc::format!(
                        "initial estimate {x} of base parameter {k} is outside its bounds [{lo}, {hi}]"
                    ),
                ));
            }
        }
        self.bounds = Some((lower, upper));
        Ok(self)
    }

    /// The same law plus the friction effort of `friction` at the measured velocity,
    /// `τ̂_f(q̇)`. With the plant's friction model it cancels the friction exactly and the
    /// stability argument is unchanged; a friction error acts as a disturbance on `s` (to
    /// adapt the friction instead: [`with_friction_adaptation`](Self::with_friction_adaptation)).
    pub fn with_friction_compensation(mut self, friction: JointFriction<N>) -> Self {
        self.friction = Some(friction);
        self
    }

    /// The same law with the joint friction adapted too, from `initial` (its Coulomb shape is
    /// kept): `τ += Y_f(q̇) π̂_f`, `π̂̇_f = Γ_f Y_fᵀ s` with the friction regressor row
    /// `[q̇ᵢ, c(q̇ᵢ), 1]` of each joint and the gains `gamma = [γ_v, γ_c, γ_o]` (each finite and
    /// positive, else an error) on every joint. The Lyapunov function gains `½ π̃_fᵀ Γ_f⁻¹ π̃_f`, and
    /// `V̇ = −sᵀK_D s` still (the plant's friction is `Y_f π_f` when its Coulomb shape is this
    /// one). Use it instead of [`with_friction_compensation`](Self::with_friction_compensation)
    /// (with both, both efforts are added).
    pub fn with_friction_adaptation(
        mut self,
        initial: JointFriction<N>,
        gamma: [f64; FRICTION_PARAMETERS],
    ) -> Result<Self, Error> {
        let coefficients = initial
            .actuators
            .iter()
            .flat_map(|a| [a.viscous, a.coulomb, a.offset]);
        if !gamma.iter().all(|g| g.is_finite() && *g > 0.0)
            || !coefficients.clone().all(f64::is_finite)
        {
            return Err(Error::new(
                ErrorKind::Control,
                alloc::format!(
                    "friction adaptation needs finite initial coefficients and gains > 0, got \
                     gains {gamma:?}"
                ),
            ));
        }
        self.adaptive_friction = Some(AdaptiveFriction {
            estimate: initial,
            initial,
            gamma,
        });
        Ok(self)
    }

    /// The adapted friction model, when the friction is adapted.
    pub fn friction_estimate(&self) -> Option<&JointFriction<N>> {
        self.adaptive_friction.as_ref().map(|f| &f.estimate)
    }

    /// The current estimate `π̂_b`.
    pub fn estimate(&self) -> &SVector<f64, B> {
        &self.estimate
    }

    /// The reference velocity and acceleration `(q̇_r, q̈_r)` and the sliding variable `s`.
    pub fn reference(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &JointReference<N>,
    ) -> (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>) {
        let l = &self.gains.lambda;
        let qd_r = r.vel + l.component_mul(&(r.pos - q));
        let qdd_r = r.acc + l.component_mul(&(r.vel - qd));
        (qd_r, qdd_r, qd_r - qd)
    }

    /// The time since the previous call (0 on the first, for a non-increasing or a
    /// non-finite time).
    fn elapsed(&mut self, t: f64) -> f64 {
        let dt = match self.last_t {
            Some(t0) if t > t0 && t.is_finite() => t - t0,
            _ => 0.0,
        };
        if t.is_finite() {
            self.last_t = Some(t);
        }
        dt
    }

    /// `π̂_b ← P(π̂_b + Δt Γ step)` unless the result is not finite.
    fn adapt(&mut self, dt: f64, step: &SVector<f64, B>) {
        let mut next = self.estimate + self.gains.gamma.component_mul(step) * dt;
        if let Some((lo, hi)) = &self.bounds {
            for k in 0..B {
                // max/min, not clamp: never a panic.
                next[k] = next[k].max(lo[k]).min(hi[k]);
            }
        }
        if next.iter().all(|x| x.is_finite()) {
            self.estimate = next;
        }
    }
}

/// The adapted friction of [`SlotineLi::with_friction_adaptation`].
#[derive(Clone, Copy, Debug, PartialEq)]
struct AdaptiveFriction<const N: usize> {
    estimate: JointFriction<N>,
    initial: JointFriction<N>,
    gamma: [f64; FRICTION_PARAMETERS],
}

impl<const N: usize> AdaptiveFriction<N> {
    /// `π̂_f,i ← π̂_f,i + Δt Γ_f [q̇ᵢ, c(q̇ᵢ), 1]ᵀ sᵢ` per joint (skipped if not finite).
    fn adapt(&mut self, dt: f64, qd: &SVector<f64, N>, s: &SVector<f64, N>) {
        let c = self.estimate.coulomb;
        let mut next = self.estimate;
        for (i, a) in next.actuators.iter_mut().enumerate() {
            let [gv, gc, go] = self.gamma;
            a.viscous += dt * gv * qd[i] * s[i];
            a.coulomb += dt * gc * c.factor(qd[i]) * s[i];
            a.offset += dt * go * s[i];
        }
        let finite = next
            .actuators
            .iter()
            .all(|a| a.viscous.is_finite() && a.coulomb.is_finite() && a.offset.is_finite());
        if finite {
            self.estimate = next;
        }
    }
}

impl<R: BaseRegressorModel<N, B>, const N: usize, const B: usize> Controller<N>
    for SlotineLi<R, N, B>
{
    type Reference = JointReference<N>;

    fn torque(
        &mut self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &JointReference<N>,
    ) -> SVector<f64, N> {
        let (qd_r, qdd_r, s) = self.reference(q, qd, r);
        let y = self.model.base_regressor_reference(q, qd, &qd_r, &qdd_r);
        let dt = self.elapsed(t);
        self.adapt(dt, &(y.transpose() * s));
        let adapted = match &mut self.adaptive_friction {
            Some(f) => {
                f.adapt(dt, qd, &s);
                f.estimate.effort(qd)
            }
            None => SVector::zeros(),
        };
        y * self.estimate
            + self.gains.kd.component_mul(&s)
            + JointFriction::effort_of(&self.friction, qd)
            + adapted
    }

    /// Back to the initial estimates; the next call does not adapt.
    fn reset(&mut self) {
        self.estimate = self.initial;
        if let Some(f) = &mut self.adaptive_friction {
            f.estimate = f.initial;
        }
        self.last_t = None;
    }
}
