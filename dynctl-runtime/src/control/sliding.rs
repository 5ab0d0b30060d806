//! Robust (sliding-mode) computed torque with a boundary layer.

use super::compensated::friction_compensated_law;
use super::gains::{check_nonnegative, check_positive};
use super::{Controller, JointReference};
use crate::model::friction::JointFriction;
use crate::nalgebra::SVector;
use crate::{Error, ErrorKind, RobotModel};

/// The gains of [`SlidingMode`], per joint: the surface `Λ`, the damping `K_D`, the switching
/// gain `K` and the boundary layer's half-width `φ`.
///
/// ```
/// use dynctl_runtime::control::SlidingModeGains;
/// use dynctl_runtime::nalgebra::SVector;
/// let g = SlidingModeGains::<2>::uniform(5.0, 10.0, 3.0, 0.05).unwrap();
/// assert_eq!(g.layer[1], 0.05);
/// assert!(SlidingModeGains::<2>::uniform(5.0, 10.0, 3.0, -1.0).is_err());
/// assert!(SlidingModeGains::<2>::uniform(0.0, 10.0, 3.0, 0.05).is_err()); // Λ = 0
/// assert!(SlidingModeGains::<2>::uniform(5.0, 10.0, 0.0, 0.05).is_err()); // K = 0
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlidingModeGains<const N: usize> {
    /// `Λ` (1/s): on the surface `s = ė + Λe = 0` the error decays at these rates.
    pub lambda: SVector<f64, N>,
    /// `K_D` (N·m·s/rad): linear damping on `s`.
    pub kd: SVector<f64, N>,
    /// `K` (N·m): the switching gain; it must exceed the model error `|Δᵢ|` it is to reject.
    pub switching: SVector<f64, N>,
    /// `φ` (rad/s): the boundary layer's half-width, `sat(s/φ)`; 0 is the discontinuous
    /// `sign(s)`.
    pub layer: SVector<f64, N>,
}

impl<const N: usize> SlidingModeGains<N> {
    /// Checks the gains: `Λ` and the switching gain `K` finite and > 0 (`Λᵢ = 0` leaves the
    /// position error free on the surface `s = 0`; `K = 0` rejects no model error), `K_D`
    /// and the layer `φ` finite and ≥ 0 (`K_D = 0` is Slotine's original law, which reaches
    /// the layer through `K` alone — [`SlidingMode::bound`] needs `K_D > 0`; `φ = 0` is the
    /// discontinuous `sign(s)`). An error names the gain, the axis and the value.
    pub fn new(
        lambda: SVector<f64, N>,
        kd: SVector<f64, N>,
        switching: SVector<f64, N>,
        layer: SVector<f64, N>,
    ) -> Result<Self, Error> {
        check_positive(&lambda, "Λ")?;
        check_nonnegative(&kd, "K_D")?;
        check_positive(&switching, "switching gain K")?;
        check_nonnegative(&layer, "boundary layer φ")?;
        Ok(SlidingModeGains {
            lambda,
            kd,
            switching,
            layer,
        })
    }

    /// The same value on every joint.
    pub fn uniform(lambda: f64, kd: f64, switching: f64, layer: f64) -> Result<Self, Error> {
        let r = SVector::repeat;
        Self::new(r(lambda), r(kd), r(switching), r(layer))
    }
}

/// The guaranteed error bound of [`SlidingMode::bound`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlidingModeBound<const N: usize> {
    /// `s̄`: `‖s(t)‖ ≤ s̄` for all t (started inside: `½ s₀ᵀ M s₀ ≤ V*`).
    pub sliding: f64,
    /// `s̄ / λᵢ`: `|eᵢ(t)| ≤ |eᵢ(0)| e^{−λᵢt} + s̄/λᵢ`.
    pub error: SVector<f64, N>,
}

/// Robust computed torque (Slotine's sliding-mode control with a boundary layer):
///
/// `τ = M̂(q) q̈_r + Ĉ(q, q̇) q̇_r + ĝ(q) + τ̂_f(q̇) + K_D s + K sat(s/φ)`
///
/// with `q̇_r = q̇_d + Λe`, `q̈_r = q̈_d + Λė`, `s = q̇_r − q̇ = ė + Λe` (`e = q_d − q`), the
/// hatted terms from the controller's (wrong) model, `τ̂_f` an optional friction model
/// ([`with_friction_compensation`](Self::with_friction_compensation)) and `sat` the unit
/// saturation per joint.
///
/// Robustness: let `Δ = (M q̈_r + C q̇_r + g + τ_f) − (M̂ q̈_r + Ĉ q̇_r + ĝ + τ̂_f)` be the model
/// error along the motion (parameters, friction, payload). The closed loop is
/// `M ṡ + C s = Δ − K_D s − K sat(s/φ)` and `V = ½ sᵀ M s` has (`Ṁ − 2C` skew)
/// `V̇ = Σᵢ sᵢ(Δᵢ − kᵢ sat(sᵢ/φᵢ)) − sᵀ K_D s`. If `|Δᵢ| ≤ ρᵢ ≤ kᵢ` then outside the layer
/// (`|sᵢ| ≥ φᵢ`) joint `i`'s term is ≤ 0, inside it is `≤ ρᵢ|sᵢ| − kᵢ sᵢ²/φᵢ ≤ ρᵢ²φᵢ/(4kᵢ)`,
/// so `V̇ ≤ −sᵀK_D s + c` with `c = Σ ρᵢ²φᵢ/(4kᵢ)`. With `m₋ ≤ eig M(q) ≤ m₊` on the
/// configurations visited and `k_D = min K_D > 0`, `V̇ < 0` whenever
/// `V > V* = m₊ c / (2 k_D)`; hence, started with `V ≤ V*`, `‖s‖ ≤ s̄ = √(2V*/m₋)` for all
/// time and each error, a first-order filter of `s`, stays within `s̄/λᵢ`
/// ([`bound`](Self::bound)). A wider layer raises the bound (∝ √φ) and lowers the chattering
/// of the discontinuous `K sign(s)`; with `φ → 0` and no `K_D`, `s` reaches 0 in finite time
/// in continuous time but a sampled controller chatters at the switching gain.
///
/// The premises of the bound: the law is evaluated in continuous time, the run starts inside
/// (`½ s₀ᵀ M s₀ ≤ V*`, e.g. on the reference), `|Δᵢ| ≤ ρᵢ` along the actual motion and the
/// inertia within `(m₋, m₊)`. A sampled law (zero-order hold, period `h`) is not covered:
/// each sample adds a kick of order `M⁻¹ K h` to `s`. On the planar 2R at 1 kHz (the test
/// `sampled_law_holds_the_bound_only_with_a_wide_enough_layer`) the sign law (`s̄ = 0`) chatters
/// at `‖s‖ ≈ 5e-2`, a layer `φ = 2e-3` is left (`|sᵢ| ≈ 4e-2`) while `‖s‖` stays within
/// `s̄`, and layers with a small sampled gain `K h / φ` (`≤ 0.33`) behave as in continuous time.
///
/// ```
/// use dynctl_runtime::control::{SlidingMode, SlidingModeGains};
/// use dynctl_runtime::nalgebra::Vector2;
/// use dynctl_runtime::{model::examples, sim::{PayloadExt, Simulator}};
/// use dynctl_runtime::{GenericModel, JointReference};
/// let nominal = GenericModel::<2>::new(examples::planar_2r(), None).unwrap();
/// let plant = GenericModel::<2>::new(examples::planar_2r().with_tip_payload(0.3).unwrap(), None).unwrap();
/// let gains = SlidingModeGains::uniform(5.0, 5.0, 8.0, 0.05).unwrap();
/// let mut law = SlidingMode::new(nominal, gains);
/// let set = JointReference::hold(Vector2::new(0.5, -0.3));
/// let rec = Simulator::new(plant, 1e-3).run(&mut law, |_| set, &Vector2::zeros(), &Vector2::zeros(), 10.0).unwrap();
/// // The unknown payload's gravity (≤ 0.3 kg · 9.81 m/s² · 1.9 m = 5.6 N·m) is within K: the
/// // error ends inside the layer, |s| = λ|e| < φ.
/// assert!(rec.final_error(0..2) < 0.05 / 5.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SlidingMode<R, const N: usize> {
    /// The controller's (nominal) model.
    pub model: R,
    /// `Λ`, `K_D`, `K`, `φ`.
    pub gains: SlidingModeGains<N>,
    /// The friction model compensated, `τ̂_f(q̇)` (none: [`new`](Self::new)).
    pub friction: Option<JointFriction<N>>,
}

friction_compensated_law! {
    SlidingMode,
    SlidingModeGains,
    /// The same law plus the friction effort of `friction` at the measured velocity (what is
    /// left of the plant's friction is part of `Δ`).
}

impl<R, const N: usize> SlidingMode<R, N> {
    /// The sliding variable `s = ė + Λe`.
    pub fn sliding_variable(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &JointReference<N>,
    ) -> SVector<f64, N> {
        (r.vel - qd) + self.gains.lambda.component_mul(&(r.pos - q))
    }

    /// The guaranteed bound for a model error `|Δᵢ| ≤ rho[i]` along the motion and the
    /// plant's inertia eigenvalues within `inertia = (m₋, m₊)` (see the type's docs). Fails
    /// unless `rho ≤ K` (the switching gain must dominate), `m₊ ≥ m₋ > 0`, `min K_D > 0` and
    /// `Λ > 0`.
    pub fn bound(
        &self,
        rho: &SVector<f64, N>,
        inertia: (f64, f64),
    ) -> Result<SlidingModeBound<N>, Error> {
        let g = &self.gains;
        let fail = |m: alloc::string::String| Err(Error::new(ErrorKind::Control, m));
        if let Some(i) = (0..N).find(|&i| !(rho[i] >= 0.0 && rho[i] <= g.switching[i])) {
            return fail(alloc::format!(
                "joint {i}: the model error bound {} must be within [0, K = {}]",
                rho[i],
                g.switching[i]
            ));
        }
        let (lo, hi) = inertia;
        let kd = g.kd.min();
        if !(lo > 0.0 && hi >= lo && hi.is_finite() && kd > 0.0 && g.lambda.min() > 0.0) {
            return fail(alloc::format!(
                "the bound needs 0 < m₋ ≤ m₊ < ∞ (got {lo}, {hi}), K_D > 0 and Λ > 0"
            ));
        }
        let c: f64 = (0..N)
            .filter(|&i| g.switching[i] > 0.0)
            .map(|i| rho[i] * rho[i] * g.layer[i] / (4.0 * g.switching[i]))
            .sum();
        let v_star = hi * c / (2.0 * kd);
        let sliding = libm::sqrt(2.0 * v_star / lo);
        Ok(SlidingModeBound {
            sliding,
            error: g.lambda.map(|l| sliding / l),
        })
    }
}

/// `sat(x / φ)`, or `sign(x)` for `φ = 0` (0 at 0; NaN stays NaN through `sat`, 0 through `sign`).
fn saturation(x: f64, phi: f64) -> f64 {
    if phi > 0.0 {
        (x / phi).clamp(-1.0, 1.0)
    } else if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl<R: RobotModel<N>, const N: usize> Controller<N> for SlidingMode<R, N> {
    type Reference = JointReference<N>;

    fn torque(
        &mut self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &JointReference<N>,
    ) -> SVector<f64, N> {
        let g = &self.gains;
        let qd_r = r.vel + g.lambda.component_mul(&(r.pos - q));
        let qdd_r = r.acc + g.lambda.component_mul(&(r.vel - qd));
        let s = qd_r - qd;
        let m = &self.model;
        let switching = SVector::from_fn(|i, _| g.switching[i] * saturation(s[i], g.layer[i]));
        m.mass_matrix(q) * qdd_r
            + m.coriolis_matrix(q, qd) * qd_r
            + m.gravity(q)
            + JointFriction::effort_of(&self.friction, qd)
            + g.kd.component_mul(&s)
            + switching
    }
}
