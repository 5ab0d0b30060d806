//! Infinite-horizon discrete LQR about an equilibrium, from a [`Discrete`] linearisation: the
//! discrete algebraic Riccati equation by the structured doubling algorithm, with the
//! stabilisability and detectability tests that decide whether it has a stabilising solution.

use super::{Controller, JointReference};
use crate::control::linearization::{state, Discrete};
use crate::nalgebra::allocator::Allocator;
use crate::nalgebra::{
    Complex, Const, DefaultAllocator, DimDiff, DimMin, DimSub, SMatrix, SVector, U1,
};
use crate::{Error, ErrorKind};
use alloc::format;

/// Doubling steps before [`lqr`] gives up. Step `k` covers a horizon of `2^k` Riccati steps
/// and the error shrinks as `ρ(A − BK)^{2^{k+1}}`, so a closed loop with `ρ ≤ 1 − 10⁻¹⁵`
/// converges in about 55; more only happens when the iteration stagnates.
const MAX_DOUBLINGS: usize = 80;
/// Convergence: the largest change of an entry of `P` in one doubling, relative to the
/// largest entry of `P`. Doubling converges quadratically, so the step after reaching
/// `√ε` lands at rounding; this leaves room for the rounding of `P` itself (X ε ‖P‖).
const CONVERGED: f64 = 1e-13;
/// A mode with `|λ| ≥ 1 − UNIT_CIRCLE_MARGIN` counts as not asymptotically stable in the
/// PBH tests: the computed eigenvalues of a defective block (a double integrator's double
/// eigenvalue 1) spread by about `√ε ≈ 1.5e-8`, and a decay this slow (`e^{−10⁻³ t}` at
/// 1 kHz) is no stability a controller may rely on.
const UNIT_CIRCLE_MARGIN: f64 = 1e-6;
/// PBH rank test: the mode is unreachable (unobservable) when the smallest singular value of
/// `[A − λI, B̂]` (`[A − λI; Ĉ]`), with `B̂` (`Ĉ`) scaled to unit norm, is below this
/// fraction of `max(‖A‖, 1)`. It is computed from the Gram matrix `σ² = λ_min(G)`, whose
/// rounding is about `X ε ‖A‖²`: `1e-6²` stays three orders above it, and an eigenvalue error
/// of `√ε` (defective modes) stays below it.
const PBH_TOLERANCE: f64 = 1e-6;
/// Symmetry of `Q` and `R`: `|Q_ij − Q_ji| ≤ SYMMETRY · max |Q|` (rounding in the caller's
/// construction, never a deliberate asymmetry).
const SYMMETRY: f64 = 1e-10;
/// Semi-definiteness of `Q`: its smallest eigenvalue at least `−PSD_TOLERANCE · max |Q|`
/// (a zero eigenvalue computes to a few ε below zero).
const PSD_TOLERANCE: f64 = 1e-12;

/// The LQR solution: the gain `K` (`δu = −K δx`), the cost-to-go `P` (`δxᵀ P δx`) and what
/// shows it is the stabilising solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LqrGain<const N: usize, const X: usize> {
    /// `K = (R + B_dᵀ P B_d)⁻¹ B_dᵀ P A_d`, N × X.
    pub k: SMatrix<f64, N, X>,
    /// The stabilising solution of the discrete algebraic Riccati equation, X × X.
    pub p: SMatrix<f64, X, X>,
    /// The doubling steps it took (step `k` covers a horizon of `2^k` Riccati steps).
    pub iterations: usize,
    /// The spectral radius `ρ(A_d − B_d K)` of the closed loop, below 1.
    pub spectral_radius: f64,
    /// The Riccati residual `max |Q + AᵀPA − AᵀPB K − P|` relative to `max(max |P|, max |Q|)`.
    pub residual: f64,
}

fn fail(message: alloc::string::String) -> Error {
    Error::new(ErrorKind::Control, message)
}

/// Checks that `m` (named `name`) is finite and symmetric.
fn check_symmetric<const X: usize>(m: &SMatrix<f64, X, X>, name: &str) -> Result<(), Error> {
    if let Some(k) = m.iter().position(|x| !x.is_finite()) {
        return Err(fail(format!(
            "LQR: {name}[({}, {})] = {} is not finite",
            k % X,
            k / X,
            m[k]
        )));
    }
    let scale = m.amax();
    for i in 0..X {
        for j in 0..i {
            if (m[(i, j)] - m[(j, i)]).abs() > SYMMETRY * scale {
                return Err(fail(format!(
                    "LQR: {name} is not symmetric: {name}[({i}, {j})] = {} but {name}[({j}, {i})] \
                     = {}",
                    m[(i, j)],
                    m[(j, i)]
                )));
            }
        }
    }
    Ok(())
}

/// Checks a state cost `q` (named `name`): finite, symmetric, positive semi-definite.
pub(super) fn check_state_cost<const X: usize>(
    q: &SMatrix<f64, X, X>,
    name: &str,
) -> Result<(), Error>
where
    Const<X>: DimSub<U1>,
    DefaultAllocator: Allocator<Const<X>, DimDiff<Const<X>, U1>> + Allocator<DimDiff<Const<X>, U1>>,
{
    check_symmetric(q, name)?;
    let lowest = q.symmetric_eigenvalues().min();
    if lowest < -PSD_TOLERANCE * q.amax() {
        return Err(fail(format!(
            "LQR: {name} is not positive semi-definite: its smallest eigenvalue is {lowest:e}"
        )));
    }
    Ok(())
}

/// Checks an input cost `r`: finite, symmetric, positive definite (Cholesky succeeds).
pub(super) fn check_input_cost<const N: usize>(r: &SMatrix<f64, N, N>) -> Result<(), Error> {
    check_symmetric(r, "R")?;
    if r.cholesky().is_none() {
        return Err(fail(format!(
            "LQR: R is not positive definite (its Cholesky factorisation fails): {r}"
        )));
    }
    Ok(())
}

/// Checks that `A` and `B` of a linearisation are finite.
pub(super) fn check_system<const N: usize, const X: usize>(
    sys: &Discrete<f64, N, X>,
) -> Result<(), Error> {
    if sys.a.iter().chain(sys.b.iter()).all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(fail(format!(
            "LQR: the linearisation is not finite: A = {}, B = {}",
            sys.a, sys.b
        )))
    }
}

/// `K = (R + Bᵀ P B)⁻¹ Bᵀ P A`.
pub(super) fn gain<const N: usize, const X: usize>(
    a: &SMatrix<f64, X, X>,
    b: &SMatrix<f64, X, N>,
    p: &SMatrix<f64, X, X>,
    r: &SMatrix<f64, N, N>,
) -> Result<SMatrix<f64, N, X>, Error> {
    let s = r + b.transpose() * p * b;
    let chol = s.cholesky().ok_or_else(|| {
        fail(format!(
            "LQR: R + BᵀPB is not positive definite (P = {p}); R must be and P ⪰ 0"
        ))
    })?;
    Ok(chol.solve(&(b.transpose() * p * a)))
}

/// The spectral radius of `m`.
fn spectral_radius<const X: usize>(m: &SMatrix<f64, X, X>) -> f64
where
    Const<X>: DimSub<U1>,
    DefaultAllocator: Allocator<Const<X>, DimDiff<Const<X>, U1>> + Allocator<DimDiff<Const<X>, U1>>,
{
    m.complex_eigenvalues()
        .iter()
        .map(modulus)
        .fold(0.0, f64::max)
}

/// `|z|` (without `std`).
fn modulus(z: &Complex<f64>) -> f64 {
    libm::hypot(z.re, z.im)
}

/// The largest eigenvalue `λ` of `a` with `|λ| ≥ 1 − UNIT_CIRCLE_MARGIN` that the columns
/// of `b` do not reach (PBH: `[A − λI, B]` loses rank), with its relative singular value.
/// For detectability of `(A, C)`, pass `(Aᵀ, Cᵀ)`.
fn unreachable_mode<const X: usize, const C: usize>(
    a: &SMatrix<f64, X, X>,
    b: &SMatrix<f64, X, C>,
) -> Option<(Complex<f64>, f64)>
where
    Const<X>: DimSub<U1>,
    DefaultAllocator: Allocator<Const<X>, DimDiff<Const<X>, U1>> + Allocator<DimDiff<Const<X>, U1>>,
{
    let norm = b.norm();
    let b = if norm > 0.0 { b / norm } else { *b };
    let bc = b.map(|x| Complex::new(x, 0.0));
    let scale = a.norm().max(1.0);
    a.complex_eigenvalues()
        .iter()
        .filter(|l| modulus(l) >= 1.0 - UNIT_CIRCLE_MARGIN)
        .filter_map(|&l| {
            let m = a.map(|x| Complex::new(x, 0.0)) - SMatrix::<Complex<f64>, X, X>::identity() * l;
            // σ_min([A − λI, B̂])² = λ_min((A − λI)(A − λI)ᴴ + B̂B̂ᴴ).
            let g = m * m.adjoint() + bc * bc.adjoint();
            let sigma = libm::sqrt(g.symmetric_eigenvalues().min().max(0.0)) / scale;
            (sigma < PBH_TOLERANCE).then_some((l, sigma))
        })
        .max_by(|x, y| modulus(&x.0).total_cmp(&modulus(&y.0)))
}

/// `Q^{1/2}` of a positive semi-definite `q` (negative rounding eigenvalues as zero).
fn square_root<const X: usize>(q: &SMatrix<f64, X, X>) -> SMatrix<f64, X, X>
where
    Const<X>: DimSub<U1>,
    DefaultAllocator: Allocator<Const<X>, DimDiff<Const<X>, U1>> + Allocator<DimDiff<Const<X>, U1>>,
{
    let e = q.symmetric_eigen();
    let root = e.eigenvalues.map(|l| libm::sqrt(l.max(0.0)));
    e.eigenvectors * SMatrix::from_diagonal(&root) * e.eigenvectors.transpose()
}

/// The PBH tests: `(A, B)` stabilisable and `(A, Q^{1/2})` detectable, or an error naming
/// which fails and the mode.
fn check_stabilisable_detectable<const N: usize, const X: usize>(
    sys: &Discrete<f64, N, X>,
    q: &SMatrix<f64, X, X>,
) -> Result<(), Error>
where
    Const<X>: DimSub<U1>,
    DefaultAllocator: Allocator<Const<X>, DimDiff<Const<X>, U1>> + Allocator<DimDiff<Const<X>, U1>>,
{
    let mode = |l: Complex<f64>| format!("λ = {:.6}{:+.6}i (|λ| = {:.6})", l.re, l.im, modulus(&l));
    if let Some((l, sigma)) = unreachable_mode(&sys.a, &sys.b) {
        return Err(fail(format!(
            "LQR: (A, B) is not stabilisable: the mode {} is not reached by the inputs (PBH: \
             σ_min[A − λI, B] = {sigma:.1e} relative); no gain stabilises it",
            mode(l)
        )));
    }
    if let Some((l, sigma)) = unreachable_mode(&sys.a.transpose(), &square_root(q)) {
        return Err(fail(format!(
            "LQR: (A, Q^½) is not detectable: the mode {} is not seen by the state cost Q \
             (PBH: σ_min[A − λI; Q^½] = {sigma:.1e} relative); weight the states of that mode in Q",
            mode(l)
        )));
    }
    Ok(())
}

/// The stabilising solution of `P = Q + Aᵀ P (I + G P)⁻¹ A`, `G = B R⁻¹ Bᵀ`, by the
/// structured doubling algorithm (Chu, Fan & Lin 2005): from `A₀ = A`, `G₀ = G`, `H₀ = Q`,
///
/// `W = I + G_k H_k`, `A_{k+1} = A_k W⁻¹ A_k`, `G_{k+1} = G_k + A_k W⁻¹ G_k A_kᵀ`,
/// `H_{k+1} = H_k + A_kᵀ H_k W⁻¹ A_k`;
///
/// `H_k` is the cost-to-go of a horizon of `2^k` steps and converges quadratically to `P`.
/// Returns `P` and the steps taken.
fn doubling<const X: usize>(
    a: &SMatrix<f64, X, X>,
    g: &SMatrix<f64, X, X>,
    q: &SMatrix<f64, X, X>,
) -> Result<(SMatrix<f64, X, X>, usize), Error>
where
    Const<X>: DimMin<Const<X>, Output = Const<X>>,
{
    let (mut ak, mut gk, mut hk) = (*a, *g, *q);
    for k in 1..=MAX_DOUBLINGS {
        let w = SMatrix::<f64, X, X>::identity() + gk * hk;
        let lu = w.lu();
        let (Some(wa), Some(wg)) = (lu.solve(&ak), lu.solve(&gk)) else {
            return Err(fail(format!(
                "LQR: the doubling iteration met a singular I + G H at step {k}"
            )));
        };
        let h_next = hk + ak.transpose() * hk * wa;
        let g_next = gk + ak * wg * ak.transpose();
        ak *= wa;
        gk = (g_next + g_next.transpose()) * 0.5;
        let h_next = (h_next + h_next.transpose()) * 0.5;
        if !h_next.iter().chain(gk.iter()).all(|x| x.is_finite()) {
            return Err(fail(format!(
                "LQR: the doubling iteration diverged at step {k}"
            )));
        }
        let change = (h_next - hk).amax();
        hk = h_next;
        if change <= CONVERGED * hk.amax() {
            return Ok((hk, k));
        }
    }
    Err(fail(format!(
        "LQR: the doubling iteration did not converge in {MAX_DOUBLINGS} steps (a closed-loop \
         mode on the unit circle)"
    )))
}

/// Solves the infinite-horizon discrete LQR for `sys`: the gain `K` minimising
/// `Σₖ δxₖᵀ Q δxₖ + δuₖᵀ R δuₖ` under `δu = −K δx`, from the stabilising solution `P` of the
/// discrete algebraic Riccati equation
///
/// `P = Q + Aᵀ P A − Aᵀ P B (R + Bᵀ P B)⁻¹ Bᵀ P A`
///
/// by the structured doubling algorithm (quadratic convergence: tens of steps even at
/// `h = 1 ms`, where Riccati iteration needs thousands). `q` is X × X, symmetric and positive
/// semi-definite, `r` N × N, symmetric and positive definite.
///
/// Checks first that a stabilising solution exists (PBH tests on every mode with `|λ| ≥ 1`:
/// `(A, B)` stabilisable and `(A, Q^{1/2})` detectable) and afterwards that the result
/// stabilises, `ρ(A − BK) < 1` ([`LqrGain::spectral_radius`]).
///
/// Fails (`ErrorKind::Control`, the message naming what) for non-finite `A`, `B`, a `Q` or
/// `R` that is not symmetric, `Q` not positive semi-definite, `R` not positive definite, an
/// unstabilisable pair or an undetectable cost (naming the mode), or a doubling iteration
/// that does not converge. Allocation-free (`SMatrix` throughout).
///
/// ```
/// use dynctl_runtime::control::lqr;
/// use dynctl_runtime::linearization::Discrete;
/// use dynctl_runtime::nalgebra::{Matrix1, Matrix2, Vector2};
///
/// // A double integrator at 1 kHz: cost on position only is detectable through the dynamics.
/// let h = 1e-3;
/// let sys = Discrete::<f64, 1, 2> {
///     a: Matrix2::new(1.0, h, 0.0, 1.0),
///     b: Vector2::new(h * h / 2.0, h),
/// };
/// let sol = lqr(&sys, &Matrix2::new(1.0, 0.0, 0.0, 0.0), &Matrix1::new(1.0)).unwrap();
/// assert!(sol.spectral_radius < 1.0 && sol.residual < 1e-10 && sol.iterations < 30);
/// // No state cost: the marginal modes (λ = 1, a free mass) are not seen, an error.
/// let err = lqr(&sys, &Matrix2::zeros(), &Matrix1::new(1.0)).unwrap_err();
/// assert!(err.to_string().contains("not detectable"), "{err}");
/// ```
pub fn lqr<const N: usize, const X: usize>(
    sys: &Discrete<f64, N, X>,
    q: &SMatrix<f64, X, X>,
    r: &SMatrix<f64, N, N>,
) -> Result<LqrGain<N, X>, Error>
where
    Const<X>: DimSub<U1> + DimMin<Const<X>, Output = Const<X>>,
    DefaultAllocator: Allocator<Const<X>, DimDiff<Const<X>, U1>> + Allocator<DimDiff<Const<X>, U1>>,
{
    check_system(sys)?;
    check_state_cost(q, "Q")?;
    check_input_cost(r)?;
    check_stabilisable_detectable(sys, q)?;
    let (a, b) = (sys.a, sys.b);
    let chol = r.cholesky().expect("checked positive definite");
    let g = b * chol.solve(&b.transpose());
    let (p, iterations) = doubling(&a, &((g + g.transpose()) * 0.5), q)?;
    let k = gain(&a, &b, &p, r)?;
    let rho = spectral_radius(&(a - b * k));
    if rho.is_nan() || rho >= 1.0 {
        return Err(fail(format!(
            "LQR: the Riccati solution does not stabilise: ρ(A − BK) = {rho:.9} (a mode within \
             {UNIT_CIRCLE_MARGIN:e} of the unit circle?)"
        )));
    }
    let res = q + a.transpose() * p * a - a.transpose() * p * b * k - p;
    Ok(LqrGain {
        k,
        p,
        iterations,
        spectral_radius: rho,
        residual: res.amax() / p.amax().max(q.amax()).max(f64::MIN_POSITIVE),
    })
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
