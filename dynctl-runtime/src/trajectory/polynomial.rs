//! Cubic and quintic polynomials between two joint states, and the quintic time scaling.

use super::{check_duration, check_finite_terms, JointReference, Trajectory};
use crate::nalgebra::SVector;
use crate::Error;

/// A polynomial `p(t) = Σₖ cₖ tᵏ` (degree ≤ 5, one per joint) on `[0, T]`.
///
/// - [`cubic`](Self::cubic) meets the positions and velocities of both ends (the accelerations
///   are the cubic's own: `p̈(0) = 2c₂`, `p̈(T) = 2c₂ + 6c₃T`);
/// - [`quintic`](Self::quintic) meets positions, velocities and accelerations of both ends.
///
/// Inside `[0, T]` a sample is the polynomial's value and derivatives (at `t = T` exactly the
/// end state, with the cubic's own end acceleration `2c₂ + 6c₃T`). Outside it the trajectory
/// *holds* the nearer end: a held position has zero velocity and acceleration, so before 0 it
/// gives `(p₀, 0, 0)` and after `T` it gives `(p₁, 0, 0)`, whatever the boundary velocities
/// and accelerations were (a controller tracking it past its end is asked to stay still).
///
/// ```
/// use dynctl_runtime::nalgebra::Vector2;
/// use dynctl_runtime::trajectory::{JointReference, Polynomial, Trajectory};
///
/// let a = JointReference::hold(Vector2::new(0.0, 1.0));
/// let b = JointReference::hold(Vector2::new(1.0, -1.0));
/// let p = Polynomial::quintic(&a, &b, 2.0).unwrap();
/// let mid = p.sample(1.0);
/// assert!((mid.pos - Vector2::new(0.5, 0.0)).norm() < 1e-12); // symmetric profile
/// assert_eq!(p.sample(5.0).pos, b.pos); // holds the end
/// assert!(Polynomial::quintic(&a, &b, 1e-70).is_err()); // 1/T⁵ overflows
/// // A cubic ends with its own acceleration, but holding the end asks for none.
/// let c = Polynomial::cubic(&a, &b, 2.0).unwrap();
/// assert!(c.sample(2.0).acc.norm() > 1.0);
/// assert_eq!(c.sample(2.5), dynctl_runtime::JointReference::hold(b.pos));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polynomial<const N: usize> {
    coeffs: [SVector<f64, N>; 6],
    duration: f64,
    /// The exact end state, returned at `t = T` (free of round-off).
    end: JointReference<N>,
}

impl<const N: usize> Polynomial<N> {
    /// The cubic from `start` to `end` in `duration` seconds (positions and velocities;
    /// accelerations ignored; a duration that is not finite and > 0, or so short that a
    /// coefficient is not finite, is an error):
    /// `c₀ = p₀, c₁ = v₀, c₂ = (3h − (2v₀ + v₁)T)/T², c₃ = (−2h + (v₀ + v₁)T)/T³`, `h = p₁ − p₀`.
    pub fn cubic(
        start: &JointReference<N>,
        end: &JointReference<N>,
        duration: f64,
    ) -> Result<Self, Error> {
        check_duration(duration)?;
        let t = duration;
        let h = end.pos - start.pos;
        let c2 = (h * 3.0 - (start.vel * 2.0 + end.vel) * t) / (t * t);
        let c3 = (h * -2.0 + (start.vel + end.vel) * t) / (t * t * t);
        let z = SVector::zeros();
        let end = JointReference {
            pos: end.pos,
            vel: end.vel,
            acc: c2 * 2.0 + c3 * (6.0 * t),
        };
        check_finite_terms(c2.iter().chain(&c3).chain(&end.acc), duration)?;
        Ok(Polynomial {
            coeffs: [start.pos, start.vel, c2, c3, z, z],
            duration,
            end,
        })
    }

    /// The quintic from `start` to `end` in `duration` seconds, meeting positions, velocities
    /// and accelerations at both ends (a duration that is not finite and > 0, or so short that
    /// a coefficient is not finite — `1/T⁵` overflows below `T ≈ 1e-62` s — is an error): with
    /// `h = p₁ − p₀`,
    /// `c₃ = (20h − (8v₁ + 12v₀)T − (3a₀ − a₁)T²) / 2T³`,
    /// `c₄ = (−30h + (14v₁ + 16v₀)T + (3a₀ − 2a₁)T²) / 2T⁴`,
    /// `c₅ = (12h − 6(v₁ + v₀)T + (a₁ − a₀)T²) / 2T⁵`.
    pub fn quintic(
        start: &JointReference<N>,
        end: &JointReference<N>,
        duration: f64,
    ) -> Result<Self, Error> {
        check_duration(duration)?;
        let t = duration;
        let (t2, t3) = (t * t, t * t * t);
        let (p0, v0, a0) = (start.pos, start.vel, start.acc);
        let (v1, a1) = (end.vel, end.acc);
        let h = end.pos - p0;
        let c3 = (h * 20.0 - (v1 * 8.0 + v0 * 12.0) * t - (a0 * 3.0 - a1) * t2) / (2.0 * t3);
        let c4 =
            (h * -30.0 + (v1 * 14.0 + v0 * 16.0) * t + (a0 * 3.0 - a1 * 2.0) * t2) / (2.0 * t3 * t);
        let c5 = (h * 12.0 - (v1 + v0) * (6.0 * t) + (a1 - a0) * t2) / (2.0 * t3 * t2);
        check_finite_terms(c3.iter().chain(&c4).chain(&c5), duration)?;
        let end = JointReference {
            pos: end.pos,
            vel: v1,
            acc: a1,
        };
        Ok(Polynomial {
            coeffs: [p0, v0, a0 * 0.5, c3, c4, c5],
            duration,
            end,
        })
    }

    /// The coefficients `c₀ … c₅` (unused high orders are zero).
    pub fn coefficients(&self) -> &[SVector<f64, N>; 6] {
        &self.coeffs
    }
}

impl<const N: usize> Trajectory for Polynomial<N> {
    type Output = JointReference<N>;

    fn sample(&self, t: f64) -> JointReference<N> {
        // Held ends: (p, 0, 0). NaN falls through to the polynomial (and stays NaN).
        if t > self.duration {
            return JointReference::hold(self.end.pos);
        }
        if t == self.duration {
            return self.end;
        }
        if t < 0.0 {
            return JointReference::hold(self.coeffs[0]);
        }
        let c = &self.coeffs;
        // Horner: p = c0 + t(c1 + t(c2 + …)), p' and p'' likewise.
        let pos = c[0] + (c[1] + (c[2] + (c[3] + (c[4] + c[5] * t) * t) * t) * t) * t;
        let vel = c[1] + (c[2] * 2.0 + (c[3] * 3.0 + (c[4] * 4.0 + c[5] * (5.0 * t)) * t) * t) * t;
        let acc = c[2] * 2.0 + (c[3] * 6.0 + (c[4] * 12.0 + c[5] * (20.0 * t)) * t) * t;
        JointReference { pos, vel, acc }
    }

    fn duration(&self) -> f64 {
        self.duration
    }
}

/// The quintic time scaling `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`, `τ = t/T` clamped to `[0, 1]`: rises
/// from 0 to 1 with zero velocity and acceleration at both ends.
///
/// ```
/// use dynctl_runtime::trajectory::QuinticScaling;
/// let s = QuinticScaling::new(2.0).unwrap();
/// assert_eq!(s.eval(0.0), (0.0, 0.0, 0.0));
/// assert_eq!(s.eval(1.0).0, 0.5);
/// assert_eq!(s.eval(3.0), (1.0, 0.0, 0.0));
/// assert!(QuinticScaling::new(1e-200).is_err()); // 1/T² overflows
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuinticScaling {
    duration: f64,
}

impl QuinticScaling {
    /// The scaling over `duration` seconds: finite and > 0, and long enough that the
    /// acceleration's factor `1/T²` is finite (below `T ≈ 1e-154` s it overflows), else an
    /// error.
    pub fn new(duration: f64) -> Result<Self, Error> {
        check_duration(duration)?;
        check_finite_terms(&[180.0 / (duration * duration)], duration)?;
        Ok(QuinticScaling { duration })
    }

    /// `(s, ṡ, s̈)` at time `t`.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let d = self.duration;
        let x = (t / d).clamp(0.0, 1.0);
        let x2 = x * x;
        let s = x2 * x * (10.0 + x * (-15.0 + 6.0 * x));
        let sd = x2 * (30.0 + x * (-60.0 + 30.0 * x)) / d;
        let sdd = x * (60.0 + x * (-180.0 + 120.0 * x)) / (d * d);
        (s, sd, sdd)
    }

    /// The duration `T` (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }
}
