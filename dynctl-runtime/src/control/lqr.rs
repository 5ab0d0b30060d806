//! Infinite-horizon discrete LQR about an equilibrium, from a [`Discrete`] linearisation.

use super::{Controller, JointReference};
use crate::control::linearization::{state, Discrete};
use crate::nalgebra::{SMatrix, SVector};
use crate::{Error, ErrorKind};

/// Riccati iterations before [`lqr`] gives up.
const MAX_ITERATIONS: usize = 100_000;
/// Convergence: the largest change of an entry of `P` relative to the largest entry.
const CONVERGED: f64 = 1e-12;

/// The LQR solution: the gain `K` (`δu = −K δx`) and the cost-to-go `P` (`δxᵀ P δx`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LqrGain<const N: usize, const X: usize> {
    /// `K = (R + B_dᵀ P B_d)⁻¹ B_dᵀ P A_d`, N × X.
    pub k: SMatrix<f64, N, X>,
    /// The stabilising solution of the discrete algebraic Riccati equation, X × X.
    pub p: SMatrix<f64, X, X>,
    /// The Riccati iterations it took.
    pub iterations: usize,
}

/// Solves the infinite-horizon discrete LQR for `sys` with state cost `q` (X × X, positive
/// semi-definite) and input cost `r` (N × N, positive definite) by Riccati iteration from
/// `P = Q`: `P ← Q + Aᵀ P A − Aᵀ P B (R + Bᵀ P B)⁻¹ Bᵀ P A`.
///
/// Fails (`ErrorKind::Control`) when `R + BᵀPB` is singular, the iteration diverges or is not
/// finite, or it has not converged after 100 000 iterations (an unstabilisable pair).
pub fn lqr<const N: usize, const X: usize>(
    sys: &Discrete<f64, N, X>,
    q: &SMatrix<f64, X, X>,
    r: &SMatrix<f64, N, N>,
) -> Result<LqrGain<N, X>, Error> {
    let (a, b) = (sys.a, sys.b);
    let mut p = *q;
    for iterations in 1..=MAX_ITERATIONS {
        let k = gain(&a, &b, &p, r)?;
        // Joseph form: (A − BK)ᵀ P (A − BK) + Q + Kᵀ R K keeps P symmetric and positive.
        let closed = a - b * k;
        let next = closed.transpose() * p * closed + q + k.transpose() * r * k;
        if !next.iter().all(|x| x.is_finite()) {
            return Err(Error::new(
                ErrorKind::Control,
                "LQR: the Riccati iteration diverged",
            ));
        }
        let change = (next - p).amax();
        p = next;
        if change <= CONVERGED * p.amax().max(1.0) {
            let k = gain(&a, &b, &p, r)?;
            return Ok(LqrGain { k, p, iterations });
        }
    }
    Err(Error::new(
        ErrorKind::Control,
        "LQR: the Riccati iteration did not converge (is (A, B) stabilisable?)",
    ))
}

/// `K = (R + Bᵀ P B)⁻¹ Bᵀ P A`.
fn gain<const N: usize, const X: usize>(
    a: &SMatrix<f64, X, X>,
    b: &SMatrix<f64, X, N>,
    p: &SMatrix<f64, X, X>,
    r: &SMatrix<f64, N, N>,
) -> Result<SMatrix<f64, N, X>, Error> {
    let s = r + b.transpose() * p * b;
    let chol = s.cholesky().ok_or_else(|| {
        Error::new(
            ErrorKind::Control,
            "LQR: R + BᵀPB is not positive definite (R must be)",
        )
    })?;
    Ok(chol.solve(&(b.transpose() * p * a)))
}

/// The LQR law about an equilibrium `(x*, τ*)`: `τ = τ* − K (x − x*)`, `x = (q, q̇)`, `x*`
/// from the reference's position and velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lqr<const N: usize, const X: usize> {
    gain: SMatrix<f64, N, X>,
    effort: SVector<f64, N>,
}

impl<const N: usize, const X: usize> Lqr<N, X> {
    /// The law with gain `gain` and the equilibrium effort `effort` (e.g. `g(q*)`).
    pub fn new(gain: SMatrix<f64, N, X>, effort: SVector<f64, N>) -> Self {
        Lqr { gain, effort }
    }

    /// The gain `K`.
    pub fn gain(&self) -> &SMatrix<f64, N, X> {
        &self.gain
    }
}

impl<const N: usize, const X: usize> Controller<N> for Lqr<N, X> {
    type Reference = JointReference<N>;

    fn torque(
        &mut self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        reference: &JointReference<N>,
    ) -> SVector<f64, N> {
        let dx = state::<f64, N, X>(q, qd) - state::<f64, N, X>(&reference.pos, &reference.vel);
        self.effort - self.gain * dx
    }
}
