//! Joint friction: viscous, Coulomb and a constant offset, per joint (the [`Actuator`]).
//!
//! Sign convention: `τ_f = F_v q̇ + F_c sign(q̇) + τ_o` is the effort the actuator spends on
//! friction, so the measured effort is `τ = M q̈ + C q̇ + g + τ_f` and the plant moves by
//! `M q̈ = τ − C q̇ − g − τ_f`. Friction is kept out of the rigid-body functions (they stay
//! Pinocchio's); it has its own effort and regressor columns here and in
//! [`RegressorModel`](crate::RegressorModel).
//!
//! `sign` is discontinuous at `q̇ = 0`; [`Coulomb::Smooth`] replaces it by `tanh(q̇ / v_s)`
//! (within 1 % of `sign` for `|q̇| > 2.65 v_s`), which keeps a fixed-step integrator from
//! chattering around rest.

use crate::model::Actuator;
use crate::nalgebra::{SMatrix, SVector};
use crate::{Error, ErrorKind, Float, Real};

/// The friction parameters of one joint, in this order: `[F_v, F_c, τ_o]`.
pub const FRICTION_PARAMETERS: usize = 3;

/// How the Coulomb term depends on the velocity.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Coulomb {
    /// `sign(q̇)`, with `sign(0) = 0` (and 0 for a NaN velocity).
    #[default]
    Sign,
    /// `tanh(q̇ / v_s)` with the transition velocity `v_s > 0` (rad/s or m/s). Build it with
    /// [`Coulomb::smooth`] (which checks `v_s`); [`JointFriction::new`] and the simulator's
    /// `with_friction` reject a `v_s` that is not finite and > 0.
    Smooth {
        /// The transition velocity `v_s`.
        velocity: f64,
    },
}

impl Coulomb {
    /// `tanh(q̇ / v_s)`; a transition velocity that is not finite and > 0 is an error (it
    /// used to become `sign` silently).
    pub fn smooth(velocity: f64) -> Result<Self, Error> {
        Coulomb::Smooth { velocity }.validated()
    }

    /// `self` if it defines a Coulomb term: `Sign`, or `Smooth` with `v_s` finite and > 0;
    /// otherwise an error naming `v_s`.
    pub fn validated(self) -> Result<Self, Error> {
        match self {
            Coulomb::Smooth { velocity } if !(velocity.is_finite() && velocity > 0.0) => {
                Err(Error::new(
                    ErrorKind::Model,
                    alloc::format!(
                        "Coulomb::Smooth: the transition velocity v_s must be finite and > 0, \
                         got {velocity}"
                    ),
                ))
            }
            c => Ok(c),
        }
    }

    /// The Coulomb factor at velocity `qd`: `sign(qd)` or `tanh(qd / v_s)`; NaN for a
    /// `Smooth` whose `v_s` is not finite and > 0 (never `sign` in its place; the
    /// constructors reject it, see [`validated`](Self::validated)).
    pub fn factor<T: Float>(self, qd: T) -> T {
        match self {
            Coulomb::Smooth { velocity } if velocity.is_finite() && velocity > 0.0 => {
                (qd / nalgebra::convert::<f64, T>(velocity)).tanh()
            }
            Coulomb::Smooth { .. } => nalgebra::convert::<f64, T>(f64::NAN),
            _ if qd > <T as Real>::zero() => <T as Real>::one(),
            _ if qd < <T as Real>::zero() => -<T as Real>::one(),
            _ => <T as Real>::zero(),
        }
    }
}

/// A joint friction model: each joint's coefficients and the Coulomb term's shape. The
/// simulated plant's friction ([`Simulator::with_friction`](crate::Simulator::with_friction))
/// and the compensation of the model-based control laws (their `with_friction_compensation`).
///
/// ```
/// use dynctl_runtime::friction::{Coulomb, JointFriction};
/// use dynctl_runtime::{nalgebra::Vector1, Actuator};
/// let a = Actuator { armature: 0.0, viscous: 0.5, coulomb: 0.2, offset: 0.1 };
/// let f = JointFriction::new([a], Coulomb::Sign).unwrap();
/// assert_eq!(f.effort(&Vector1::new(2.0))[0], 0.5 * 2.0 + 0.2 + 0.1);
/// assert!(JointFriction::new([a], Coulomb::Smooth { velocity: 0.0 }).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointFriction<const N: usize> {
    /// Each joint's coefficients (the armature is not used here: it belongs in the mass
    /// matrix).
    pub actuators: [Actuator; N],
    /// The Coulomb term's shape ([`Coulomb::Smooth`] keeps a fixed-step integrator from
    /// chattering at rest).
    pub coulomb: Coulomb,
}

impl<const N: usize> JointFriction<N> {
    /// The friction of `actuators` (e.g. `RegressorModel::actuators` of a description) with
    /// the Coulomb term `coulomb` (checked: [`Coulomb::validated`]).
    pub fn new(actuators: [Actuator; N], coulomb: Coulomb) -> Result<Self, Error> {
        Ok(JointFriction {
            actuators,
            coulomb: coulomb.validated()?,
        })
    }

    /// The friction effort at velocities `qd` ([`effort`]).
    pub fn effort(&self, qd: &SVector<f64, N>) -> SVector<f64, N> {
        effort(&self.actuators, qd, self.coulomb)
    }

    /// The effort of an optional model: zero without one.
    pub(crate) fn effort_of(model: &Option<Self>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        model.as_ref().map_or_else(SVector::zeros, |f| f.effort(qd))
    }
}

/// The friction effort `τ_f,i = F_v,i q̇ᵢ + F_c,i c(q̇ᵢ) + τ_o,i` of every joint (`c` the
/// Coulomb factor).
pub fn effort<T: Float, const N: usize>(
    actuators: &[Actuator; N],
    qd: &SVector<T, N>,
    coulomb: Coulomb,
) -> SVector<T, N> {
    let c = |x: f64| nalgebra::convert::<f64, T>(x);
    SVector::from_fn(|i, _| {
        let a = &actuators[i];
        c(a.viscous) * qd[i] + c(a.coulomb) * coulomb.factor(qd[i]) + c(a.offset)
    })
}

/// The friction regressor, N × F with `F = 3 N` (a compile error otherwise): row `i` holds
/// `[q̇ᵢ, c(q̇ᵢ), 1]` in columns `3 i .. 3 i + 3`, the rest 0.
pub fn regressor<T: Float, const N: usize, const F: usize>(
    qd: &SVector<T, N>,
    coulomb: Coulomb,
) -> SMatrix<T, N, F> {
    const { assert!(F == FRICTION_PARAMETERS * N, "F must be 3 N") };
    let mut y = SMatrix::<T, N, F>::zeros();
    for i in 0..N {
        let k = FRICTION_PARAMETERS * i;
        y[(i, k)] = qd[i];
        y[(i, k + 1)] = coulomb.factor(qd[i]);
        y[(i, k + 2)] = <T as Real>::one();
    }
    y
}
