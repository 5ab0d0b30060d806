//! Trapezoidal velocity profiles (linear segments with parabolic blends, LSPB).

use super::{JointReference, Trajectory};
use crate::nalgebra::SVector;
use crate::{Error, ErrorKind};

/// The time-optimal rest-to-rest motion over a distance `h ≥ 0` under `|ṡ| ≤ v`, `|s̈| ≤ a`:
/// accelerate at `a` for `t_b`, cruise at `v_p`, decelerate at `a`. With `h ≥ v²/a` it is a
/// trapezoid, `t_b = v/a`, `v_p = v`, `T = h/v + v/a`; below it a triangle,
/// `t_b = √(h/a)`, `v_p = a t_b`, `T = 2 t_b`. Either way `∫₀ᵀ ṡ dt = v_p (T − t_b) = h`.
///
/// ```
/// use dynctl_runtime::trajectory::Lspb;
/// let p = Lspb::new(1.0, 0.5, 2.0).unwrap(); // trapezoid: 1 ≥ 0.5²/2
/// assert!((p.duration() - (1.0 / 0.5 + 0.5 / 2.0)).abs() < 1e-15);
/// assert_eq!((p.peak_velocity(), p.position(p.duration())), (0.5, 1.0));
/// let tri = Lspb::new(0.05, 0.5, 2.0).unwrap();
/// assert!((tri.peak_velocity() - (0.05f64 * 2.0).sqrt()).abs() < 1e-15);
/// assert!(Lspb::new(1.0, 0.0, 2.0).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lspb {
    distance: f64,
    acceleration: f64,
    blend: f64,
    peak: f64,
    duration: f64,
}

impl Lspb {
    /// The profile over `distance` (≥ 0) with the limits `velocity`, `acceleration` (> 0),
    /// all finite; else an error.
    pub fn new(distance: f64, velocity: f64, acceleration: f64) -> Result<Self, Error> {
        let ok = distance.is_finite()
            && distance >= 0.0
            && velocity.is_finite()
            && velocity > 0.0
            && acceleration.is_finite()
            && acceleration > 0.0;
        if !ok {
            return Err(Error::new(
                ErrorKind::Trajectory,
                alloc::format!(
                    "trapezoidal profile: distance {distance} ≥ 0, velocity limit {velocity} > 0 \
                     and acceleration limit {acceleration} > 0 must be finite"
                ),
            ));
        }
        let (blend, peak) = if distance * acceleration >= velocity * velocity {
            (velocity / acceleration, velocity)
        } else {
            let tb = libm::sqrt(distance / acceleration);
            (tb, acceleration * tb)
        };
        let duration = if peak > 0.0 {
            distance / peak + blend
        } else {
            0.0
        };
        Ok(Lspb {
            distance,
            acceleration,
            blend,
            peak,
            duration,
        })
    }

    /// The motion's duration `T` (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The blend (acceleration) time `t_b` (s).
    pub fn blend_time(&self) -> f64 {
        self.blend
    }

    /// The cruise velocity `v_p`.
    pub fn peak_velocity(&self) -> f64 {
        self.peak
    }

    /// `(s, ṡ, s̈)` at time `t` (held at rest outside `[0, T]`).
    pub fn sample(&self, t: f64) -> (f64, f64, f64) {
        let (a, tb, big_t) = (self.acceleration, self.blend, self.duration);
        if t.is_nan() || t <= 0.0 {
            (0.0, 0.0, 0.0)
        } else if t >= big_t {
            (self.distance, 0.0, 0.0)
        } else if t < tb {
            (0.5 * a * t * t, a * t, a)
        } else if t <= big_t - tb {
            (self.peak * (t - 0.5 * tb), self.peak, 0.0)
        } else {
            let r = big_t - t;
            (self.distance - 0.5 * a * r * r, a * r, -a)
        }
    }

    /// `s(t)`.
    pub fn position(&self, t: f64) -> f64 {
        self.sample(t).0
    }
}

/// A synchronised trapezoidal joint motion from `start` to `end` at rest: one [`Lspb`] on the
/// path parameter `s ∈ [0, 1]` of the straight line `q = q₀ + s (q₁ − q₀)`, with the limits
/// `v_s = minᵢ vᵢ/|Δqᵢ|`, `a_s = minᵢ aᵢ/|Δqᵢ|`: every joint starts and stops together, the
/// slowest joint reaches its velocity (or, for a short move, acceleration) limit and none
/// exceeds its own. The time-optimal motion along that line.
///
/// ```
/// use dynctl_runtime::nalgebra::Vector2;
/// use dynctl_runtime::trajectory::{Trajectory, Trapezoidal};
/// let v = Vector2::new(1.0, 1.0);
/// let a = Vector2::new(4.0, 4.0);
/// let t = Trapezoidal::new(&Vector2::zeros(), &Vector2::new(2.0, -0.5), &v, &a).unwrap();
/// assert!((t.duration() - (2.0 / 1.0 + 1.0 / 4.0)).abs() < 1e-12); // joint 0 is the slowest
/// assert!((t.sample(1.0).vel - Vector2::new(1.0, -0.25)).norm() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trapezoidal<const N: usize> {
    start: SVector<f64, N>,
    delta: SVector<f64, N>,
    profile: Lspb,
}

impl<const N: usize> Trapezoidal<N> {
    /// The motion from `start` to `end` (finite) under the per-joint limits `velocity` and
    /// `acceleration` (finite and > 0); else an error.
    pub fn new(
        start: &SVector<f64, N>,
        end: &SVector<f64, N>,
        velocity: &SVector<f64, N>,
        acceleration: &SVector<f64, N>,
    ) -> Result<Self, Error> {
        check_limits(velocity, acceleration)?;
        let delta = end - start;
        if !delta.iter().all(|d| d.is_finite()) {
            return Err(Error::new(
                ErrorKind::Trajectory,
                "trapezoidal motion: start and end must be finite",
            ));
        }
        let ratio = |lim: &SVector<f64, N>| {
            (0..N)
                .filter(|&i| delta[i] != 0.0)
                .map(|i| lim[i] / delta[i].abs())
                .fold(f64::INFINITY, f64::min)
        };
        let (vs, as_) = (ratio(velocity), ratio(acceleration));
        let profile = if vs.is_finite() {
            Lspb::new(1.0, vs, as_)?
        } else {
            Lspb::new(0.0, 1.0, 1.0)? // no motion
        };
        Ok(Trapezoidal {
            start: *start,
            delta,
            profile,
        })
    }

    /// The profile of the path parameter.
    pub fn profile(&self) -> &Lspb {
        &self.profile
    }
}

/// Checks per-joint velocity and acceleration limits: finite and > 0.
pub(crate) fn check_limits<const N: usize>(
    velocity: &SVector<f64, N>,
    acceleration: &SVector<f64, N>,
) -> Result<(), Error> {
    for (what, lim) in [("velocity", velocity), ("acceleration", acceleration)] {
        if let Some(i) = lim.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
            return Err(Error::new(
                ErrorKind::Trajectory,
                alloc::format!(
                    "{what} limit of joint {i} must be finite and > 0, got {}",
                    lim[i]
                ),
            ));
        }
    }
    Ok(())
}

impl<const N: usize> Trajectory for Trapezoidal<N> {
    type Output = JointReference<N>;

    fn sample(&self, t: f64) -> JointReference<N> {
        let (s, sd, sdd) = self.profile.sample(t);
        JointReference {
            pos: self.start + self.delta * s,
            vel: self.delta * sd,
            acc: self.delta * sdd,
        }
    }

    fn duration(&self) -> f64 {
        self.profile.duration()
    }
}
