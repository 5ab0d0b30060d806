//! Actuator limits: a wrapper clamping any law's efforts and reporting the clamp back to it.

use super::gains::check_limits;
use super::Controller;
use crate::model::Model;
use crate::nalgebra::SVector;
use crate::{Error, ErrorKind, RobotModel};

/// A controller whose efforts are clamped to `[−limit, limit]`, joint by joint:
/// `τ = clamp(τ_inner, −τ_max, τ_max)`, with anti-windup, and a safe output when the inner
/// law fails.
///
/// After every call it reports the clamp to the inner law through
/// [`Controller::effort_limited`], so that laws with an integral ([`PidGravity`],
/// [`TaskPidGravity`]) stop it winding up while the output saturates.
///
/// A non-finite command (NaN or ±∞ on any joint — the laws' failure signal, e.g. for a NaN
/// measurement or an `M` that cannot be factored) is never forwarded: the whole output is
/// then **zero effort** on every joint, and the call is recorded
/// ([`output_substituted`](Self::output_substituted),
/// [`substitutions`](Self::substitutions); plain fields, no allocation). Zero rather than a
/// hold of the last finite command: zero effort is the one command that puts no energy into
/// the arm (the drives do no work), whereas a held command was computed for a state the arm
/// has since left and keeps pushing; and the wrapper has no model to compute `g(q)` — the
/// measurement itself may be what is NaN. The caller decides what comes next (brakes, a
/// supervisor); the inner law is not told of a clamp on that call (its report would be NaN).
///
/// [`PidGravity`]: super::PidGravity
/// [`TaskPidGravity`]: super::TaskPidGravity
///
/// ```
/// use dynctl_runtime::control::{Controller, Saturated};
/// use dynctl_runtime::nalgebra::Vector2;
///
/// struct Constant;
/// impl Controller<2> for Constant {
///     type Reference = ();
///     fn torque(&mut self, _: f64, _: &Vector2<f64>, _: &Vector2<f64>, _: &()) -> Vector2<f64> {
///         Vector2::new(10.0, -0.5)
///     }
/// }
/// let mut c = Saturated::new(Constant, Vector2::new(2.0, 2.0)).unwrap();
/// let tau = c.torque(0.0, &Vector2::zeros(), &Vector2::zeros(), &());
/// assert_eq!(tau, Vector2::new(2.0, -0.5));
/// assert!(Saturated::new(Constant, Vector2::new(-1.0, 2.0)).is_err());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Saturated<C, const N: usize> {
    /// The law whose output is clamped.
    pub inner: C,
    limit: SVector<f64, N>,
    /// The inner law's last output, for passing on an outer limiter's report (zero after a
    /// non-finite one).
    commanded: SVector<f64, N>,
    /// Whether the last call's command was non-finite (and zero was applied).
    substituted: bool,
    /// How many calls had a non-finite command since construction.
    substitutions: u64,
}

impl<C, const N: usize> Saturated<C, N> {
    /// Clamps `inner` to `±limit` (each entry ≥ 0, `f64::INFINITY` for none). A negative or
    /// NaN entry is an error naming the joint's index.
    pub fn new(inner: C, limit: SVector<f64, N>) -> Result<Self, Error> {
        check_limits(&limit, "effort limit")?;
        Ok(Saturated {
            inner,
            limit,
            commanded: SVector::zeros(),
            substituted: false,
            substitutions: 0,
        })
    }

    /// Clamps `inner` to the effort limits the description `model` gives for the joints of
    /// `robot` (the model the controller uses, whose [`RobotModel::joint_names`] give the
    /// order of `τ`), matched by joint name. A joint without a limit is unlimited; a joint
    /// `model` does not have, or a negative or NaN limit, is an error naming it.
    pub fn from_effort_limits<R: RobotModel<N>>(
        inner: C,
        robot: &R,
        model: &Model,
    ) -> Result<Self, Error> {
        let names = robot.joint_names();
        let mut limit = SVector::repeat(f64::INFINITY);
        for (i, name) in names.iter().enumerate() {
            let joint = model
                .joints
                .iter()
                .find(|j| j.name == *name)
                .ok_or_else(|| {
                    Error::new(
                        ErrorKind::Control,
                        alloc::format!("model `{}` has no joint `{name}`", model.name),
                    )
                })?;
            if let Some(l) = joint.limits {
                if l.effort.is_nan() || l.effort < 0.0 {
                    return Err(Error::new(
                        ErrorKind::Control,
                        alloc::format!(
                            "model `{}`, joint `{name}`: effort limit must be ≥ 0, got {}",
                            model.name,
                            l.effort
                        ),
                    ));
                }
                limit[i] = l.effort;
            }
        }
        Self::new(inner, limit)
    }

    /// The effort limit of each joint.
    pub fn limit(&self) -> &SVector<f64, N> {
        &self.limit
    }

    /// Whether the last [`torque`](Controller::torque) call's command was not finite, so that
    /// zero effort was applied instead.
    pub fn output_substituted(&self) -> bool {
        self.substituted
    }

    /// How many calls since construction had a non-finite command (replaced by zero effort);
    /// [`reset`](Controller::reset) does not clear it.
    pub fn substitutions(&self) -> u64 {
        self.substitutions
    }
}

impl<C: Controller<N>, const N: usize> Controller<N> for Saturated<C, N> {
    type Reference = C::Reference;

    fn torque(
        &mut self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        reference: &Self::Reference,
    ) -> SVector<f64, N> {
        let commanded = self.inner.torque(t, q, qd, reference);
        self.substituted = !commanded.iter().all(|x| x.is_finite());
        if self.substituted {
            self.substitutions += 1;
            self.commanded = SVector::zeros();
            return SVector::zeros(); // the safe output, see the type's docs
        }
        // The limits are validated (≥ 0, no NaN), so clamp cannot panic.
        let applied = commanded.zip_map(&self.limit, |x, l| x.clamp(-l, l));
        self.inner.effort_limited(&commanded, &applied, &self.limit);
        self.commanded = commanded;
        applied
    }

    /// An outer limiter's report: passed on as the whole clamp from the inner law's output
    /// to what the outer limiter applied, with the tighter of both limits.
    fn effort_limited(
        &mut self,
        _commanded: &SVector<f64, N>,
        applied: &SVector<f64, N>,
        limit: &SVector<f64, N>,
    ) {
        self.inner
            .effort_limited(&self.commanded, applied, &limit.inf(&self.limit));
    }

    fn reset(&mut self) {
        self.inner.reset();
    }
}
