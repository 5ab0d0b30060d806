//! Linearisation of the dynamics for LQR, MPC and estimation: state `x = (q, q̇)` (X = 2N),
//! input `u = τ`, `ẋ = f(x, u) = (q̇, q̈(q, q̇, τ))`.
//!
//! [`linearize`] gives the continuous `δẋ = A δx + B δu` at one state from a
//! [`DerivativeModel`]; [`Continuous::euler`] and [`Continuous::zoh`] discretise it (explicit
//! Euler, and the exact zero-order hold of the linear system, `A_d = e^{A h}`,
//! `B_d = ∫₀ʰ e^{A s} ds B`); [`linearize_along`] linearises at every point of a trajectory.
//! Nothing here allocates except [`linearize_along`]'s result.

use crate::nalgebra::{SMatrix, SVector};
use crate::{BatchScalar, DerivativeModel, Float, Real};
use alloc::vec::Vec;

/// Largest `‖A h‖₁` the Taylor series of [`Continuous::zoh`] is summed at; larger steps are
/// halved first and the result squared back (scaling and squaring).
const ZOH_NORM: f64 = 0.5;
/// Taylor terms: for `‖A h‖ ≤ 0.5` the remainder `0.5¹⁷/17!` is far below `f64` rounding.
const ZOH_TERMS: usize = 16;
/// At most this many halvings (bounds the loop for non-finite or huge `A h`).
const ZOH_MAX_HALVINGS: usize = 64;

/// The continuous linearisation `δẋ = A δx + B δu` (X = 2N).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Continuous<T: Float, const N: usize, const X: usize> {
    /// `A = [[0, I], [∂q̈/∂q, ∂q̈/∂q̇]]`, X × X.
    pub a: SMatrix<T, X, X>,
    /// `B = [[0], [M⁻¹]]`, X × N.
    pub b: SMatrix<T, X, N>,
}

/// A discrete linearisation `δx_{k+1} = A_d δx_k + B_d δu_k` for a step `h`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Discrete<T: Float, const N: usize, const X: usize> {
    /// `A_d`, X × X.
    pub a: SMatrix<T, X, X>,
    /// `B_d`, X × N.
    pub b: SMatrix<T, X, N>,
}

/// The state `x = (q, q̇)` of a model with N joints (X = 2N; other X is a compile error).
pub fn state<T: Float, const N: usize, const X: usize>(
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> SVector<T, X> {
    const { assert!(X == 2 * N, "X must be 2 N") };
    SVector::from_fn(|i, _| if i < N { q[i] } else { qd[i - N] })
}

/// `A` and `B` of `model` at the state `(q, q̇)` and input `τ` (any point, not only an
/// equilibrium: the affine term `f(x̄, ū)` is the caller's, e.g. `forward_dynamics`).
///
/// ```
/// use dynctl_runtime::linearization::linearize;
/// use dynctl_runtime::nalgebra::Vector1;
/// use dynctl_runtime::{model::examples, GenericModel};
///
/// // The pendulum upright (q = π/2): q̈ = (τ − m g l_c cos q) / I₀, so ∂q̈/∂q = m g l_c / I₀.
/// let pendulum = GenericModel::<1>::new(examples::pendulum(), None).unwrap();
/// let up = Vector1::new(std::f64::consts::FRAC_PI_2);
/// let (zero, i0) = (Vector1::zeros(), 0.1 + 1.0 * 0.5 * 0.5);
/// let lin = linearize::<f64, 1, 2, _>(&pendulum, &up, &zero, &zero);
/// assert!((lin.a[(1, 0)] - 1.0 * 9.81 * 0.5 / i0).abs() < 1e-12);
/// assert!((lin.b[(1, 0)] - 1.0 / i0).abs() < 1e-12);
/// let step = lin.euler(0.01);
/// assert_eq!(step.a[(0, 1)], 0.01);
/// ```
pub fn linearize<T: Float, const N: usize, const X: usize, R: DerivativeModel<N>>(
    model: &R,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    tau: &SVector<T, N>,
) -> Continuous<T, N, X> {
    const { assert!(X == 2 * N, "X must be 2 N") };
    let (dq, dqd, minv) = model.forward_dynamics_derivatives(q, qd, tau);
    assemble(&dq, &dqd, &minv)
}

/// `A = [0 I; ∂q̈/∂q ∂q̈/∂q̇]`, `B = [0; M⁻¹]` from the forward dynamics derivatives.
fn assemble<T: Float, const N: usize, const X: usize>(
    dq: &SMatrix<T, N, N>,
    dqd: &SMatrix<T, N, N>,
    minv: &SMatrix<T, N, N>,
) -> Continuous<T, N, X> {
    let mut a = SMatrix::<T, X, X>::zeros();
    let mut b = SMatrix::<T, X, N>::zeros();
    for i in 0..N {
        // d/dt q = q̇
        a[(i, N + i)] = <T as Real>::one();
        for j in 0..N {
            a[(N + i, j)] = dq[(i, j)];
            a[(N + i, N + j)] = dqd[(i, j)];
            b[(N + i, j)] = minv[(i, j)];
        }
    }
    Continuous { a, b }
}

/// [`linearize`] at every `(q, q̇, τ)` of `points` (a nominal trajectory, for time-varying
/// LQR or MPC). The derivatives of all points come from one
/// [`forward_dynamics_derivatives_batch`](DerivativeModel::forward_dynamics_derivatives_batch)
/// call (the points packed into SIMD lanes), so the scalar is `f64` or `f32`.
pub fn linearize_along<T, const N: usize, const X: usize, R: DerivativeModel<N>>(
    model: &R,
    points: &[(SVector<T, N>, SVector<T, N>, SVector<T, N>)],
) -> Vec<Continuous<T, N, X>>
where
    T: Float + BatchScalar,
{
    const { assert!(X == 2 * N, "X must be 2 N") };
    let (q, (qd, tau)): (Vec<_>, (Vec<_>, Vec<_>)) =
        points.iter().map(|(q, qd, tau)| (*q, (*qd, *tau))).unzip();
    let zero = SMatrix::<T, N, N>::zeros();
    let mut d = alloc::vec![(zero, zero, zero); points.len()];
    model
        .forward_dynamics_derivatives_batch(&q, &qd, &tau, &mut d)
        .expect("the three slices come from the same points");
    d.iter()
        .map(|(dq, dqd, minv)| assemble(dq, dqd, minv))
        .collect()
}

impl<T: Float, const N: usize, const X: usize> Continuous<T, N, X> {
    /// Explicit Euler: `A_d = I + A h`, `B_d = B h`.
    pub fn euler(&self, h: T) -> Discrete<T, N, X> {
        Discrete {
            a: SMatrix::identity() + self.a * h,
            b: self.b * h,
        }
    }

    /// The zero-order hold of the linear system: `A_d = e^{A h}`, `B_d = Γ B` with
    /// `Γ = ∫₀ʰ e^{A s} ds`, by scaling and squaring the pair `(e^{A t}, Γ(t))`:
    /// Taylor series at `t = h / 2^s` (`‖A t‖₁ ≤ 0.5`), then `s` doublings
    /// `Γ(2t) = Γ(t) + e^{A t} Γ(t)`, `e^{2At} = (e^{A t})²`.
    pub fn zoh(&self, h: T) -> Discrete<T, N, X> {
        let norm = (0..X)
            .map(|j| {
                self.a
                    .column(j)
                    .iter()
                    .fold(<T as Real>::zero(), |s, x| s + x.abs())
            })
            .fold(<T as Real>::zero(), |m, x| if x > m { x } else { m });
        let (mut t, mut halvings) = (h, 0);
        while norm * t.abs() > <T as Real>::from_f64(ZOH_NORM) && halvings < ZOH_MAX_HALVINGS {
            t *= <T as Real>::from_f64(0.5);
            halvings += 1;
        }
        // e^{At} = Σ (At)^k / k! ;  Γ = t Σ (At)^k / (k+1)!
        let at = self.a * t;
        let mut term = SMatrix::<T, X, X>::identity();
        let mut phi = term;
        let mut gamma = term * t;
        for k in 1..=ZOH_TERMS {
            term = term * at * <T as Real>::from_f64(1.0 / k as f64);
            phi += term;
            gamma += term * (t * <T as Real>::from_f64(1.0 / (k + 1) as f64));
        }
        for _ in 0..halvings {
            gamma += phi * gamma;
            phi *= phi;
        }
        Discrete {
            a: phi,
            b: gamma * self.b,
        }
    }
}
