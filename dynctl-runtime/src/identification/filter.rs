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
