//! Zero-phase differentiation of sampled signals (Savitzky–Golay).

use crate::nalgebra::SVector;
use crate::{Error, ErrorKind};
use alloc::vec::Vec;

/// A central Savitzky–Golay differentiator: the derivative at sample `k` is the slope of the
/// least-squares line (equivalently parabola: the quadratic term does not change a central
/// slope) through samples `k − m … k + m`,
///
/// `ẋₖ ≈ Σⱼ₌₋ₘᵐ j xₖ₊ⱼ / (h Σⱼ j²)`, `Σⱼ₌₋ₘᵐ j² = m(m + 1)(2m + 1)/3`.
///
/// The kernel is antisymmetric, so its frequency response is purely imaginary,
/// `H(ω) = i G(ω)` with the real gain `G(ω) = 2 Σⱼ₌₁ᵐ j sin(jωh) / (h Σ j²)` (see
/// [`gain`](Self::gain)): no phase lag at any frequency (zero phase relative to the ideal
/// differentiator `iω`), a gain `G(ω)/ω = 1 − O((mωh)²)` at low frequencies and a low-pass
/// roll-off above `ω ≈ 1/(m h)` that keeps noise from being amplified like a plain
/// difference would. Exact for polynomials of degree ≤ 2. The first and last `m` samples
/// have no centred window and get no derivative.
///
/// ```
/// use dynctl_runtime::identification::SavitzkyGolay;
/// use dynctl_runtime::nalgebra::Vector1;
/// let f = SavitzkyGolay::new(3).unwrap();
/// let x: Vec<_> = (0..20).map(|k| Vector1::new((k as f64 * 0.1).powi(2))).collect();
/// let d = f.differentiate(&x, 0.1);
/// assert_eq!(d.len(), 20 - 2 * 3);
/// assert!((d[0][0] - 2.0 * 0.3).abs() < 1e-12); // d/dt t² at t = 0.3
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SavitzkyGolay {
    half_width: usize,
}

impl SavitzkyGolay {
    /// The differentiator over `2 m + 1` samples (`m = half_width ≥ 1`).
    pub fn new(half_width: usize) -> Result<Self, Error> {
        if half_width == 0 {
            return Err(Error::new(
                ErrorKind::Identification,
                "a Savitzky–Golay window needs a half-width of at least 1 sample",
            ));
        }
        Ok(SavitzkyGolay { half_width })
    }

    /// The half-width `m` (the samples lost at each end).
    pub fn half_width(&self) -> usize {
        self.half_width
    }

    fn denominator(&self) -> f64 {
        let m = self.half_width as f64;
        m * (m + 1.0) * (2.0 * m + 1.0) / 3.0
    }

    /// The derivative of uniformly sampled `x` (step `h` s) at samples `m … len − m − 1`
    /// (empty when there are fewer than `2m + 1` samples).
    pub fn differentiate<const N: usize>(
        &self,
        x: &[SVector<f64, N>],
        h: f64,
    ) -> Vec<SVector<f64, N>> {
        let m = self.half_width;
        if x.len() < 2 * m + 1 {
            return Vec::new();
        }
        let scale = 1.0 / (h * self.denominator());
        (m..x.len() - m)
            .map(|k| {
                let mut d = SVector::<f64, N>::zeros();
                for j in 1..=m {
                    d += (x[k + j] - x[k - j]) * j as f64;
                }
                d * scale
            })
            .collect()
    }

    /// The gain `G(ω)` of the differentiator at angular frequency `omega` for step `h`
    /// (the ideal differentiator's is `ω`).
    pub fn gain(&self, omega: f64, h: f64) -> f64 {
        let s: f64 = (1..=self.half_width)
            .map(|j| j as f64 * libm::sin(j as f64 * omega * h))
            .sum();
        2.0 * s / (h * self.denominator())
    }
}

/// Highest [`Butterworth`] order: its sections' quality factors reach 2.6 (order 8), and the
/// forward-backward pass doubles the roll-off anyway (order 8 falls as `f⁻¹⁶`).
const MAX_BUTTERWORTH_ORDER: usize = 8;
/// [`Butterworth::filter`] pads each end with this many periods of the cutoff (odd
/// reflection about the end sample), so the start-up transient of each pass dies out in the
/// padding: the slowest section decays as `e^{−ζ ω_c t}` with `ζ ≥ 0.19` (order 8), below 3 %
/// after three periods, and the steady-state start removes most of it already.
const PAD_PERIODS: f64 = 3.0;

/// [`Butterworth::settling`]: time constants of the slowest pole.
const SETTLING_TIME_CONSTANTS: f64 = 5.0;

/// A zero-phase Butterworth low-pass filter: the digital Butterworth of order `n` and cutoff
/// `f_c` (bilinear transform, pre-warped so the cutoff is exact), run forward and then
/// backward over the signal (`filtfilt`): the phase cancels, the magnitude is squared,
///
/// `|H(f)|² = 1 / (1 + (tan(π f h) / tan(π f_c h))^{2n})`,
///
/// flat below the cutoff (`1 − (f/f_c)^{2n}`), `1/2` at it (−6 dB), falling as `f^{−2n}`.
/// The ends are padded by odd reflection and each pass starts in its steady state, so the
/// output has as many samples as the input and no start-up transient from a smooth signal;
/// content above the cutoff at the first or last sample (noise) still leaves a transient of
/// its own size there, which dies out within [`settling`](Self::settling) samples (callers
/// such as [`identify`](super::identify) drop them).
///
/// ```
/// use dynctl_runtime::identification::Butterworth;
/// let f = Butterworth::new(4, 10.0).unwrap();
/// assert!((f.gain(10.0, 1e-3) - 0.5).abs() < 1e-12);
/// let h = 1e-3;
/// let x: Vec<f64> = (0..2000).map(|k| (6.0 * k as f64 * h).sin() + (2000.0 * k as f64 * h).sin()).collect();
/// let y = f.filter(&x, h).unwrap();
/// // The 1 Hz component passes unchanged and in phase, the 318 Hz one is gone: to 1e-6 in
/// // the middle; near the ends its reflection leaves a transient of its own size that has
/// // decayed below 1 % after `settling` samples.
/// let worst = |r: std::ops::Range<usize>| r.map(|k| (y[k] - (6.0 * k as f64 * h).sin()).abs()).fold(0.0, f64::max);
/// assert!(worst(400..1400) < 1e-6);
/// let e = f.settling(h);
/// assert!(worst(e..2000 - e) < 1e-2 && worst(1950..2000) > 1e-2);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Butterworth {
    order: usize,
    cutoff: f64,
}

/// One second-order section `(b0, b1, b2, a1, a2)` (a first-order one has `b2 = a2 = 0`).
type Section = [f64; 5];

impl Butterworth {
    /// The filter of order `order` (1 to 8) with cutoff `cutoff` Hz (finite, positive).
    pub fn new(order: usize, cutoff: f64) -> Result<Self, Error> {
        if !(1..=MAX_BUTTERWORTH_ORDER).contains(&order) {
            return Err(fail(alloc::format!(
                "a Butterworth filter's order must be 1 to {MAX_BUTTERWORTH_ORDER}, got {order}"
            )));
        }
        if !(cutoff.is_finite() && cutoff > 0.0) {
            return Err(fail(alloc::format!(
                "a Butterworth filter's cutoff must be a positive frequency (Hz), got {cutoff}"
            )));
        }
        Ok(Butterworth { order, cutoff })
    }

    /// The order `n`.
    pub fn order(&self) -> usize {
        self.order
    }

    /// The cutoff `f_c` (Hz).
    pub fn cutoff(&self) -> f64 {
        self.cutoff
    }

    /// The samples at each end within which a transient decays to `e⁻⁵` (0.7 %): five time
    /// constants `1/(ζ ω_c)` of the least damped pole, `ζ = sin(π/2n)`.
    pub fn settling(&self, h: f64) -> usize {
        let zeta = libm::sin(core::f64::consts::PI / (2 * self.order) as f64);
        let omega = 2.0 * core::f64::consts::PI * self.cutoff;
        libm::ceil(SETTLING_TIME_CONSTANTS / (zeta * omega * h)) as usize
    }

    /// The zero-phase gain `|H(f)|²` at `f` Hz for the step `h` s (see the type's doc).
    pub fn gain(&self, f: f64, h: f64) -> f64 {
        let w = libm::tan(core::f64::consts::PI * f * h)
            / libm::tan(core::f64::consts::PI * self.cutoff * h);
        1.0 / (1.0 + libm::pow(w * w, self.order as f64))
    }

    /// The sections at step `h`: `K = tan(π f_c h)`; pole pair `k` (at `φ_k` from the
    /// negative real axis) has `Q_k = 1 / (2 cos φ_k)`, `φ_k = (2k + 1)π / 2n` for even `n`,
    /// `(k + 1)π / n` for odd `n`, whose real pole is a first-order section.
    fn sections(&self, h: f64) -> Result<Vec<Section>, Error> {
        let nyquist = 0.5 / h;
        if !(h.is_finite() && h > 0.0 && self.cutoff < nyquist) {
            return Err(fail(alloc::format!(
                "a {} Hz low-pass needs a sampling step below {} s, got {h} s (Nyquist {nyquist} Hz)",
                self.cutoff,
                0.5 / self.cutoff
            )));
        }
        let k = libm::tan(core::f64::consts::PI * self.cutoff * h);
        let n = self.order;
        let mut out: Vec<Section> = (0..n / 2)
            .map(|i| {
                let angle = (2 * i + 1 + n % 2) as f64 * core::f64::consts::PI / (2 * n) as f64;
                let q = 1.0 / (2.0 * libm::cos(angle));
                let norm = 1.0 / (1.0 + k / q + k * k);
                let b0 = k * k * norm;
                [
                    b0,
                    2.0 * b0,
                    b0,
                    2.0 * (k * k - 1.0) * norm,
                    (1.0 - k / q + k * k) * norm,
                ]
            })
            .collect();
        if n % 2 == 1 {
            out.push([
                k / (1.0 + k),
                k / (1.0 + k),
                0.0,
                (k - 1.0) / (k + 1.0),
                0.0,
            ]);
        }
        Ok(out)
    }

    /// The zero-phase filtered `x` (uniform step `h` s), as many samples as `x`. Fails when
    /// the cutoff is not below the Nyquist frequency `1/2h`.
    pub fn filter(&self, x: &[f64], h: f64) -> Result<Vec<f64>, Error> {
        let sections = self.sections(h)?;
        let n = x.len();
        if n < 2 {
            return Ok(x.to_vec());
        }
        let pad = (libm::ceil(PAD_PERIODS / (self.cutoff * h)) as usize).min(n - 1);
        // Odd reflection: 2x₀ − x_j before, 2x_{n−1} − x_{n−1−j} after.
        let mut y: Vec<f64> = (1..=pad).rev().map(|j| 2.0 * x[0] - x[j]).collect();
        y.extend_from_slice(x);
        y.extend((1..=pad).map(|j| 2.0 * x[n - 1] - x[n - 1 - j]));
        for _ in 0..2 {
            for s in &sections {
                run_section(s, &mut y);
            }
            y.reverse();
        }
        Ok(y[pad..pad + n].to_vec())
    }

    /// [`filter`](Self::filter) applied to each component of the vectors `x`.
    pub fn filter_vectors<const N: usize>(
        &self,
        x: &[SVector<f64, N>],
        h: f64,
    ) -> Result<Vec<SVector<f64, N>>, Error> {
        let mut out = x.to_vec();
        for i in 0..N {
            let column: Vec<f64> = x.iter().map(|v| v[i]).collect();
            for (o, y) in out.iter_mut().zip(self.filter(&column, h)?) {
                o[i] = y;
            }
        }
        Ok(out)
    }

    /// The noise gain `Σₖ gₖ²` of the zero-phase filter (`g` its impulse response) at step
    /// `h`: the variance of filtered white noise over the variance of the noise.
    pub fn noise_gain(&self, h: f64) -> Result<f64, Error> {
        noise_gain(&[*self], h)
    }
}

/// The noise gain `Σₖ gₖ²` of `filters` applied one after the other at step `h` (the impulse
/// response `g` over a window of four paddings of each filter, where it has died out).
pub(crate) fn noise_gain(filters: &[Butterworth], h: f64) -> Result<f64, Error> {
    let half: f64 = filters
        .iter()
        .map(|f| 4.0 * PAD_PERIODS / (f.cutoff * h))
        .sum();
    let half = libm::ceil(half) as usize + 1;
    let mut g = alloc::vec![0.0; 2 * half + 1];
    g[half] = 1.0;
    for f in filters {
        g = f.filter(&g, h)?;
    }
    Ok(g.iter().map(|x| x * x).sum())
}

/// Runs one section over `y` in place (direct form II transposed), starting in the steady
/// state of a constant input `y[0]` (the DC gain is 1).
fn run_section(&[b0, b1, b2, a1, a2]: &Section, y: &mut [f64]) {
    let u = y[0];
    let mut z2 = (b2 - a2) * u;
    let mut z1 = (b1 - a1) * u + z2;
    for v in y.iter_mut() {
        let x = *v;
        let out = b0 * x + z1;
        z1 = b1 * x - a1 * out + z2;
        z2 = b2 * x - a2 * out;
        *v = out;
    }
}

fn fail(message: alloc::string::String) -> Error {
    Error::new(ErrorKind::Identification, message)
}
