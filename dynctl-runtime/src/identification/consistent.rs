//! Physically consistent standard parameters for identified base parameters.
//!
//! The base parameters `π_b = K π` of a least-squares fit need not come from any physical
//! body: nothing keeps a mass positive or an inertia within its triangle inequalities, and a
//! simulation or a controller built on such a model can misbehave (a mass matrix that is not
//! positive definite). A body's parameters are physically consistent when its pseudo-inertia
//!
//! `J = [[Σ, h], [hᵀ, m]]`, `Σ = ½ tr(Ī) 1 − Ī` (Ī about the body origin, `h = m c`)
//!
//! is positive semi-definite (Wensing, Kim & Slotine 2017: `J ⪰ 0` ⇔ a non-negative mass
//! distribution has these moments up to second order).
//!
//! [`physically_consistent`] solves the convex problem
//!
//! `min_π ½ Σ_b w_b ((Kπ)_b − π̂_b)² + ½ μ ‖π − π₀‖²` subject to `J_j(π) ⪰ ε I` for every
//! body,
//!
//! with `w_b = (σ_min/σ_b)²` from the fit's standard deviations (well-determined base
//! parameters count more; the largest weight is 1), a prior `π₀` (e.g. the description's
//! CAD values) with a small weight `μ` choosing among the consistent `π` that fit equally
//! (the directions `K` does not see), and a margin `ε ≥ 0`. It runs accelerated projected
//! gradient descent (FISTA, with adaptive restart) in the pseudo-inertia coordinates, where the projection onto
//! `J ⪰ ε I` is exact (eigenvalues clipped at ε), with the fixed step `1/L`,
//! `L = 4 λ_max(Kᵀ W K + μ I)` (the map from `J` to π at most doubles lengths).
//!
//! What it guarantees: the returned parameters are consistent (every `J_j ⪰ ε I` to
//! rounding, the last step being the projection) whatever the iteration count; they are the
//! problem's optimum only as far as the iterations converged ([`Consistent::converged`],
//! [`Consistent::iterations`]; the objective decreases as `O(1/k²)`). If the identified
//! `π̂_b` is itself consistent (some physical π reproduces it) the fit term can reach zero;
//! otherwise [`Consistent::base`] differs from `π̂_b` where the data asked for the
//! unphysical.

use super::Identified;
use crate::algorithms::BODY_PARAMETERS;
use crate::nalgebra::{DMatrix, DVector, Matrix4};
use crate::{BaseParameters, Error, ErrorKind};
use alloc::vec::Vec;

/// The settings of [`physically_consistent`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConsistencyOptions {
    /// `ε`: the smallest eigenvalue allowed in each pseudo-inertia (SI; `J` mixes kg, kg·m
    /// and kg·m², so keep it well below the smallest inertia; 0 allows degenerate bodies).
    pub margin: f64,
    /// `μ`: the prior's weight, relative to the largest base-parameter weight (1).
    pub prior_weight: f64,
    /// The most iterations.
    pub iterations: usize,
    /// Convergence: the step's change of the pseudo-inertias below this fraction of their
    /// size (Frobenius norms).
    pub tolerance: f64,
}

impl Default for ConsistencyOptions {
    /// `ε = 0`, `μ = 1e-6`, 20 000 iterations, tolerance 1e-9.
    fn default() -> Self {
        ConsistencyOptions {
            margin: 0.0,
            prior_weight: 1e-6,
            iterations: 20_000,
            tolerance: 1e-9,
        }
    }
}

/// The outcome of [`physically_consistent`].
#[derive(Clone, Debug, PartialEq)]
pub struct Consistent {
    /// The standard parameters π (`10 N`, layout as in
    /// [`RegressorModel`](crate::RegressorModel)), every body consistent.
    pub parameters: Vec<f64>,
    /// Their base parameters `K π`.
    pub base: Vec<f64>,
    /// The smallest pseudo-inertia eigenvalue of each body.
    pub min_eigenvalues: Vec<f64>,
    /// The iterations run.
    pub iterations: usize,
    /// Whether the tolerance was met before the iteration limit.
    pub converged: bool,
}

/// The pseudo-inertia of one body's parameters `[m, h_x, h_y, h_z, xx, xy, yy, xz, yz, zz]`.
fn pseudo_inertia(p: &[f64]) -> Matrix4<f64> {
    let [m, hx, hy, hz, xx, xy, yy, xz, yz, zz] =
        [p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9]];
    let half = 0.5 * (xx + yy + zz);
    Matrix4::new(
        half - xx,
        -xy,
        -xz,
        hx, //
        -xy,
        half - yy,
        -yz,
        hy, //
        -xz,
        -yz,
        half - zz,
        hz, //
        hx,
        hy,
        hz,
        m,
    )
}

/// The parameters of a pseudo-inertia (`Ī = tr(Σ) 1 − Σ`).
fn parameters_of(j: &Matrix4<f64>) -> [f64; BODY_PARAMETERS] {
    let tr = j[(0, 0)] + j[(1, 1)] + j[(2, 2)];
    [
        j[(3, 3)],
        j[(0, 3)],
        j[(1, 3)],
        j[(2, 3)],
        tr - j[(0, 0)],
        -j[(0, 1)],
        tr - j[(1, 1)],
        -j[(0, 2)],
        -j[(1, 2)],
        tr - j[(2, 2)],
    ]
}

/// The gradient with respect to `J` (Frobenius) of a function whose gradient with respect to
/// the body's parameters is `g`: the adjoint of [`parameters_of`].
fn gradient_in_j(g: &[f64]) -> Matrix4<f64> {
    let [gm, gx, gy, gz, gxx, gxy, gyy, gxz, gyz, gzz] =
        [g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], g[8], g[9]];
    let diag = gxx + gyy + gzz;
    Matrix4::new(
        diag - gxx,
        -0.5 * gxy,
        -0.5 * gxz,
        0.5 * gx, //
        -0.5 * gxy,
        diag - gyy,
        -0.5 * gyz,
        0.5 * gy, //
        -0.5 * gxz,
        -0.5 * gyz,
        diag - gzz,
        0.5 * gz, //
        0.5 * gx,
        0.5 * gy,
        0.5 * gz,
        gm,
    )
}

/// The closest (Frobenius) matrix to `j` with every eigenvalue ≥ `eps`.
fn project(j: &Matrix4<f64>, eps: f64) -> Matrix4<f64> {
    let sym = (j + j.transpose()) * 0.5;
    let e = sym.symmetric_eigen();
    let clipped = e.eigenvalues.map(|l| l.max(eps));
    let v = e.eigenvectors;
    v * Matrix4::from_diagonal(&clipped) * v.transpose()
}

fn fail(message: alloc::string::String) -> Error {
    Error::new(ErrorKind::Identification, message)
}

/// Finds physically consistent standard parameters whose base parameters fit the identified
/// ones (see the module docs for the problem, the method and what it guarantees). `base` is
/// the model's [`BaseParameters`] (e.g. `GenericBaseModel::base`, or
/// [`BaseParameters::of`] the description), `prior` the standard parameters π₀ to stay near
/// in the directions the data do not determine (`10 N` entries, e.g.
/// `RegressorModel::parameters`).
pub fn physically_consistent<const N: usize, const B: usize>(
    base: &BaseParameters,
    identified: &Identified<N, B>,
    prior: &[f64],
    opts: &ConsistencyOptions,
) -> Result<Consistent, Error> {
    let problem = Problem::new(base, identified, prior, opts)?;
    let start: Vec<Matrix4<f64>> = (0..N)
        .map(|j| {
            let body = &problem.prior.as_slice()[BODY_PARAMETERS * j..];
            project(&pseudo_inertia(body), opts.margin)
        })
        .collect();
    let (x, iterations, converged) = problem.fista(start, opts);
    let pi = problem.parameters(&x);
    Ok(Consistent {
        base: (&problem.k * &pi).as_slice().to_vec(),
        parameters: pi.as_slice().to_vec(),
        min_eigenvalues: x.iter().map(|j| j.symmetric_eigenvalues().min()).collect(),
        iterations,
        converged,
    })
}

/// The problem of [`physically_consistent`]: `K`, `W K`, `π̂_b`, `π₀`, `μ` and the step.
struct Problem {
    k: DMatrix<f64>,
    kw: DMatrix<f64>,
    target: DVector<f64>,
    prior: DVector<f64>,
    mu: f64,
    step: f64,
}

impl Problem {
    fn new<const N: usize, const B: usize>(
        base: &BaseParameters,
        identified: &Identified<N, B>,
        prior: &[f64],
        opts: &ConsistencyOptions,
    ) -> Result<Self, Error> {
        let p = BODY_PARAMETERS * N;
        if base.count() != B || base.map().len() != B * p || prior.len() != p {
            return Err(fail(alloc::format!(
                "physically_consistent: {B} base and {p} standard parameters expected, got {} \
                 base parameters and a prior of {}",
                base.count(),
                prior.len()
            )));
        }
        if !(opts.margin >= 0.0 && opts.prior_weight > 0.0 && opts.prior_weight.is_finite()) {
            return Err(fail(
                "physically_consistent: need a margin ≥ 0 and a prior weight > 0".into(),
            ));
        }
        let k = DMatrix::from_row_slice(B, p, base.map());
        let std = &identified.base_std;
        let sigma_min = std.iter().copied().fold(f64::INFINITY, f64::min);
        let w = DVector::from_fn(B, |b, _| match std[b] > 0.0 && sigma_min > 0.0 {
            true => (sigma_min / std[b]).powi(2),
            false => 1.0,
        });
        let kw = DMatrix::from_fn(B, p, |b, c| k[(b, c)] * w[b]);
        let hessian = k.transpose() * &kw + DMatrix::identity(p, p) * opts.prior_weight;
        let lipschitz = 4.0 * hessian.symmetric_eigenvalues().max();
        if !(lipschitz.is_finite() && lipschitz > 0.0) {
            return Err(fail(
                "physically_consistent: the base parameters or their σ are not finite".into(),
            ));
        }
        Ok(Problem {
            k,
            kw,
            target: DVector::from_fn(B, |b, _| identified.base[b]),
            prior: DVector::from_column_slice(prior),
            mu: opts.prior_weight,
            step: 1.0 / lipschitz,
        })
    }

    /// The standard parameters of the bodies' pseudo-inertias.
    fn parameters(&self, js: &[Matrix4<f64>]) -> DVector<f64> {
        DVector::from_iterator(self.prior.len(), js.iter().flat_map(parameters_of))
    }

    /// FISTA with adaptive restart from `start`: the final pseudo-inertias (each projected),
    /// the iterations run and whether the tolerance was met.
    fn fista(
        &self,
        start: Vec<Matrix4<f64>>,
        opts: &ConsistencyOptions,
    ) -> (Vec<Matrix4<f64>>, usize, bool) {
        let n = start.len();
        let (mut x, mut y) = (start.clone(), start);
        let mut momentum = 1.0f64;
        for it in 0..opts.iterations {
            let pi = self.parameters(&y);
            let grad = self.kw.transpose() * (&self.k * &pi - &self.target)
                + (&pi - &self.prior) * self.mu;
            let next: Vec<Matrix4<f64>> = (0..n)
                .map(|j| {
                    let g = gradient_in_j(&grad.as_slice()[BODY_PARAMETERS * j..]);
                    project(&(y[j] - g * self.step), opts.margin)
                })
                .collect();
            let change: f64 = next
                .iter()
                .zip(&x)
                .map(|(a, b)| (a - b).norm_squared())
                .sum();
            let size: f64 = next.iter().map(|a| a.norm_squared()).sum();
            // Adaptive restart (O'Donoghue & Candès): drop the momentum when it points uphill.
            let uphill: f64 = (0..n)
                .map(|j| (y[j] - next[j]).component_mul(&(next[j] - x[j])).sum())
                .sum();
            if uphill > 0.0 {
                momentum = 1.0;
            }
            let t = 0.5 * (1.0 + libm::sqrt(1.0 + 4.0 * momentum * momentum));
            let beta = (momentum - 1.0) / t;
            y = (0..n).map(|j| next[j] + (next[j] - x[j]) * beta).collect();
            (x, momentum) = (next, t);
            if libm::sqrt(change) <= opts.tolerance * libm::sqrt(size).max(f64::MIN_POSITIVE) {
                return (x, it + 1, true);
            }
        }
        (x, opts.iterations, false)
    }
}
