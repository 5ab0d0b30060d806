//! Proportional–derivative(–integral) gains, per joint or per task axis.

use crate::nalgebra::SVector;
use crate::{Error, ErrorKind};

/// The 10–90 % rise time of the critically damped step response `1 − (1 + ωt)e^{−ωt}`,
/// times `ω`.
const CRITICAL_RISE_TIME_OMEGA: f64 = 3.357_908_561_477_818;

/// Diagonal PD gains for `D` axes (joints or task directions).
///
/// Applied to a unit mass (computed torque, where the model normalises the inertia), the
/// gains [`critically_damped`](Self::critically_damped) give the error dynamics
/// `ë + 2ω ė + ω² e = 0`. For laws without an inertia model (PD + gravity), scale them by the
/// axis' inertia with [`scaled`](Self::scaled).
///
/// The constructors validate what the laws' stability needs: a natural frequency, a rise
/// time or an inertia that is not finite and positive is an error
/// ([`ErrorKind::Control`]) naming it and its value (a negative `ω` would give a negative
/// damping, `t_r = 0` an infinite stiffness). The fields stay public for gains designed
/// otherwise (a posture that only damps has `K_p = 0`).
///
/// ```
/// use dynctl_runtime::control::PdGains;
/// let g = PdGains::<2>::critically_damped(10.0).unwrap();
/// assert_eq!((g.kp[0], g.kd[1]), (100.0, 20.0));
/// let r = PdGains::<2>::from_rise_time(0.3358).unwrap();
/// assert!((r.kp[0] - 100.0).abs() < 0.01);
/// assert!(PdGains::<2>::critically_damped(-5.0).is_err());
/// assert!(PdGains::<2>::from_rise_time(0.0).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdGains<const D: usize> {
    /// Stiffness `K_p` (per axis).
    pub kp: SVector<f64, D>,
    /// Damping `K_d` (per axis).
    pub kd: SVector<f64, D>,
}

impl<const D: usize> PdGains<D> {
    /// `K_p = ω²`, `K_d = 2ω` on every axis: critically damped at natural frequency `omega`
    /// (rad/s, finite and > 0, else an error).
    pub fn critically_damped(omega: f64) -> Result<Self, Error> {
        Self::critically_damped_per_axis(&SVector::repeat(omega))
    }

    /// `K_p = ωᵢ²`, `K_d = 2ωᵢ`, one natural frequency per axis (each finite and > 0, with a
    /// finite square; an error names the first axis that is not).
    pub fn critically_damped_per_axis(omega: &SVector<f64, D>) -> Result<Self, Error> {
        check_positive(omega, "natural frequency ω")?;
        let gains = PdGains {
            kp: omega.component_mul(omega),
            kd: omega * 2.0,
        };
        check_positive(&gains.kp, "stiffness K_p = ω²")?;
        Ok(gains)
    }

    /// Critically damped gains whose 10–90 % step rise time is `rise_time` seconds
    /// (`ω ≈ 3.358 / t_r`; `t_r` finite and > 0, with finite gains, else an error).
    pub fn from_rise_time(rise_time: f64) -> Result<Self, Error> {
        if !(rise_time.is_finite() && rise_time > 0.0) {
            return Err(Error::new(
                ErrorKind::Control,
                alloc::format!("rise time must be finite and > 0 s, got {rise_time}"),
            ));
        }
        Self::critically_damped(CRITICAL_RISE_TIME_OMEGA / rise_time)
    }

    /// The gains multiplied axis by axis by an effective inertia (e.g. the diagonal of
    /// `M(q)` at a typical configuration), so that an axis of inertia `mᵢ` keeps the natural
    /// frequency the unit-mass gains were designed for. An inertia that is not finite and
    /// > 0 is an error naming its axis.
    pub fn scaled(&self, inertia: &SVector<f64, D>) -> Result<Self, Error> {
        check_positive(inertia, "inertia")?;
        Ok(PdGains {
            kp: self.kp.component_mul(inertia),
            kd: self.kd.component_mul(inertia),
        })
    }
}

/// Diagonal PID gains for `D` axes, with the integral's anti-windup settings.
///
/// Anti-windup (see [`PidGravity`](super::PidGravity)) has two parts: the integral's own
/// effort is clamped to `|K_i ∫e| ≤ integral_limit` (and, under a limiter such as
/// [`Saturated`](super::Saturated), to the actuator limit, which is the sensible default: the
/// constructors leave `integral_limit` infinite), and while the output saturates the integral
/// is pulled back by back-calculation with time constant `tracking_time` (Åström and
/// Hägglund's `T_t = √(T_i T_d) = √(K_d / K_i)`, or `T_i = K_p / K_i` without derivative).
///
/// ```
/// use dynctl_runtime::control::PidGains;
/// use dynctl_runtime::nalgebra::SVector;
/// let g = PidGains::<1>::critically_damped(2.0).unwrap();
/// // (s + 2)³ = s³ + 6 s² + 12 s + 8
/// assert_eq!((g.kd[0], g.kp[0], g.ki[0]), (6.0, 12.0, 8.0));
/// assert!((g.tracking_time[0] - (6.0f64 / 8.0).sqrt()).abs() < 1e-15);
/// assert!(g.with_integral_limit(&SVector::repeat(f64::NAN)).is_err());
/// assert!(PidGains::<1>::critically_damped(0.0).is_err());
/// let no_damping = PidGains::<1>::new(SVector::repeat(1.0), SVector::repeat(1.0), SVector::zeros());
/// assert!(no_damping.unwrap_err().to_string().contains("K_d"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidGains<const D: usize> {
    /// Stiffness `K_p`.
    pub kp: SVector<f64, D>,
    /// Integral gain `K_i`.
    pub ki: SVector<f64, D>,
    /// Damping `K_d`.
    pub kd: SVector<f64, D>,
    /// The largest effort (or wrench component) the integral term may contribute,
    /// `|K_i ∫e| ≤ integral_limit` (the integral is clamped, not just its output); infinite
    /// from the constructors, so that only the actuator limit bounds it.
    pub integral_limit: SVector<f64, D>,
    /// The back-calculation time constant `T_t` (s) with which a saturated output unwinds the
    /// integral (0: at once; ∞: never).
    pub tracking_time: SVector<f64, D>,
}

/// Åström and Hägglund's tracking time `T_t = √(T_i T_d)` of one axis (`T_i = K_p/K_i`,
/// `T_d = K_d/K_p`), or `T_i` without derivative action; ∞ without integral action.
fn default_tracking_time(kp: f64, ki: f64, kd: f64) -> f64 {
    if ki == 0.0 {
        f64::INFINITY
    } else if kd != 0.0 {
        libm::sqrt((kd / ki).abs())
    } else {
        (kp / ki).abs()
    }
}

/// Checks that every entry of `v` is finite and > 0, naming `what`, the axis and the value
/// otherwise.
pub(crate) fn check_positive<const D: usize>(v: &SVector<f64, D>, what: &str) -> Result<(), Error> {
    match v.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
        None => Ok(()),
        Some(i) => Err(Error::new(
            ErrorKind::Control,
            alloc::format!("{what} of axis {i} must be finite and > 0, got {}", v[i]),
        )),
    }
}

/// Checks that every entry of `v` is finite and ≥ 0, naming `what`, the axis and the value
/// otherwise.
pub(crate) fn check_nonnegative<const D: usize>(
    v: &SVector<f64, D>,
    what: &str,
) -> Result<(), Error> {
    match v.iter().position(|x| !(x.is_finite() && *x >= 0.0)) {
        None => Ok(()),
        Some(i) => Err(Error::new(
            ErrorKind::Control,
            alloc::format!("{what} of axis {i} must be finite and ≥ 0, got {}", v[i]),
        )),
    }
}

/// Checks that every entry of `v` is ≥ 0 or +∞ (no NaN), naming `what` otherwise.
pub(crate) fn check_limits<const D: usize>(v: &SVector<f64, D>, what: &str) -> Result<(), Error> {
    match v.iter().position(|x| x.is_nan() || *x < 0.0) {
        None => Ok(()),
        Some(i) => Err(Error::new(
            ErrorKind::Control,
            alloc::format!("{what} of axis {i} must be ≥ 0 (or infinite), got {}", v[i]),
        )),
    }
}

impl<const D: usize> PidGains<D> {
    /// `K_p`, `K_i`, `K_d` per axis; no integral limit, the default tracking time. `K_p` and
    /// `K_d` must be finite and > 0 (without damping the closed loop of an inertia is not
    /// asymptotically stable), `K_i` finite and ≥ 0 (0: no integral action); an error names
    /// the gain, the axis and the value.
    pub fn new(
        kp: SVector<f64, D>,
        ki: SVector<f64, D>,
        kd: SVector<f64, D>,
    ) -> Result<Self, Error> {
        check_positive(&kp, "K_p")?;
        check_nonnegative(&ki, "K_i")?;
        check_positive(&kd, "K_d")?;
        let tracking_time = SVector::from_fn(|i, _| default_tracking_time(kp[i], ki[i], kd[i]));
        Ok(PidGains {
            kp,
            ki,
            kd,
            integral_limit: SVector::repeat(f64::INFINITY),
            tracking_time,
        })
    }

    /// A triple pole at `−ω` on a unit mass: `s³ + K_d s² + K_p s + K_i = (s + ω)³`, i.e.
    /// `K_d = 3ω`, `K_p = 3ω²`, `K_i = ω³`; no integral limit. `ω` finite and > 0 (with
    /// finite gains), else an error.
    pub fn critically_damped(omega: f64) -> Result<Self, Error> {
        check_positive(&SVector::<f64, 1>::new(omega), "natural frequency ω")?;
        let w = SVector::repeat(omega);
        Self::new(w * (3.0 * omega), w * (omega * omega), w * 3.0)
    }

    /// PD gains plus an integral gain `ki` (finite, ≥ 0); no integral limit. The PD part is
    /// checked as in [`new`](Self::new).
    pub fn from_pd(pd: &PdGains<D>, ki: &SVector<f64, D>) -> Result<Self, Error> {
        Self::new(pd.kp, *ki, pd.kd)
    }

    /// The same gains with the integral's contribution clamped to `±limit` (each ≥ 0 or ∞;
    /// an error names a negative or NaN entry).
    pub fn with_integral_limit(mut self, limit: &SVector<f64, D>) -> Result<Self, Error> {
        check_limits(limit, "integral limit")?;
        self.integral_limit = *limit;
        Ok(self)
    }

    /// The same gains with another back-calculation time constant (s, each ≥ 0 or ∞).
    pub fn with_tracking_time(mut self, tracking_time: &SVector<f64, D>) -> Result<Self, Error> {
        check_limits(tracking_time, "tracking time")?;
        self.tracking_time = *tracking_time;
        Ok(self)
    }

    /// All gains multiplied axis by axis by an effective inertia (see [`PdGains::scaled`]);
    /// the limits and time constants are unchanged.
    /// An inertia that is not finite and > 0 is an error naming its axis.
    pub fn scaled(&self, inertia: &SVector<f64, D>) -> Result<Self, Error> {
        check_positive(inertia, "inertia")?;
        Ok(PidGains {
            kp: self.kp.component_mul(inertia),
            ki: self.ki.component_mul(inertia),
            kd: self.kd.component_mul(inertia),
            ..*self
        })
    }

    /// The proportional and derivative part.
    pub fn pd(&self) -> PdGains<D> {
        PdGains {
            kp: self.kp,
            kd: self.kd,
        }
    }
}
