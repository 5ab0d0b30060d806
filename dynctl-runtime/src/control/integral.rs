//! The error integral of the PID laws, with its two anti-windup mechanisms: a clamp on the
//! integral's effort and back-calculation from the saturated output.

use super::PidGains;
use crate::nalgebra::SVector;

/// An error integral `z = ∫e dt` with anti-windup, element by element.
///
/// Each update (at the controller's call times, backward rectangles) does
///
/// `z ← clamp(z + e·Δt + (1 − e^{−Δt/T_t}) · w / K_i, ±b)`,
///
/// - `w`: the back-calculation excess reported by [`track`](Self::track) after the previous
///   call (the effort the limiter removed, mapped to the integral's axes; zero when nothing
///   saturated), so that while the output is saturated the integral's effort `K_i z` relaxes
///   to the value the limiter lets through with time constant `T_t` instead of winding up.
///   The factor `1 − e^{−Δt/T_t}` is the exact solution of `K_i ż = w/T_t` over the step with
///   `w` held, stable for every step.
/// - `b = min(integral_limit, effort_limit) / |K_i|`: the integral alone never asks for more
///   than the gains' `integral_limit`, nor more than the actuator limit the limiter reported.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ErrorIntegral<const D: usize> {
    pub(crate) value: SVector<f64, D>,
    last_t: Option<f64>,
    /// The excess `w / K_i` waiting for the next update.
    pending: SVector<f64, D>,
    /// The effort limit of each axis reported by the limiter (∞ until one reports).
    effort_limit: SVector<f64, D>,
}

impl<const D: usize> ErrorIntegral<D> {
    pub(crate) fn new() -> Self {
        ErrorIntegral {
            value: SVector::zeros(),
            last_t: None,
            pending: SVector::zeros(),
            effort_limit: SVector::repeat(f64::INFINITY),
        }
    }

    /// Advances the integral to time `t` with the error `e`.
    pub(crate) fn update(&mut self, t: f64, e: &SVector<f64, D>, gains: &PidGains<D>) {
        let dt = self.last_t.map_or(0.0, |t0| (t - t0).max(0.0));
        self.last_t = Some(t);
        for i in 0..D {
            let (ki, tt) = (gains.ki[i], gains.tracking_time[i]);
            let relax = if tt > 0.0 {
                -libm::expm1(-dt / tt)
            } else {
                1.0 // T_t = 0: the excess is removed at once
            };
            let z = self.value[i] + e[i] * dt + relax * self.pending[i];
            let bound = if ki == 0.0 {
                f64::INFINITY
            } else {
                gains.integral_limit[i].min(self.effort_limit[i]) / ki.abs()
            };
            // max/min, not clamp: never a panic, whatever the limits hold.
            self.value[i] = z.max(-bound).min(bound);
        }
        self.pending = SVector::zeros();
    }

    /// Records the limiter's report for the next update: `excess` is the effort removed
    /// (applied − commanded) on the integral's axes, `effort_limit` the limit of each axis.
    pub(crate) fn track(
        &mut self,
        excess: &SVector<f64, D>,
        effort_limit: &SVector<f64, D>,
        gains: &PidGains<D>,
    ) {
        self.pending = excess.zip_map(&gains.ki, |w, k| if k == 0.0 { 0.0 } else { w / k });
        self.effort_limit = *effort_limit;
    }

    pub(crate) fn reset(&mut self) {
        let effort_limit = self.effort_limit;
        *self = Self::new();
        self.effort_limit = effort_limit;
    }
}
