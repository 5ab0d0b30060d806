//! Weighted least squares on the base parameters and the joint friction.

use super::filter::SavitzkyGolay;
use super::linear::{condition_number, solve_normal};
use crate::model::friction::{Coulomb, FRICTION_PARAMETERS};
use crate::nalgebra::{DMatrix, DVector, SVector};
use crate::{BaseRegressorModel, Error, ErrorKind};
use alloc::vec::Vec;
use core::cmp::Ordering;

/// Measurements of a run: times (s, uniform when `qdd` is to be filtered), positions,
/// velocities, optionally accelerations, and the joint efforts. All the vectors have one
/// entry per sample.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Samples<const N: usize> {
    /// Sample times (s), increasing.
    pub t: Vec<f64>,
    /// Joint positions.
    pub q: Vec<SVector<f64, N>>,
    /// Joint velocities.
    pub qd: Vec<SVector<f64, N>>,
    /// Joint accelerations, if measured (else [`identify`] differentiates `qd`).
    pub qdd: Option<Vec<SVector<f64, N>>>,
    /// Joint efforts (N·m or N).
    pub tau: Vec<SVector<f64, N>>,
}

impl<const N: usize> Samples<N> {
    /// The number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The samples `range` of these (accelerations too, if measured).
    pub fn slice(&self, range: core::ops::Range<usize>) -> Samples<N> {
        Samples {
            t: self.t[range.clone()].to_vec(),
            q: self.q[range.clone()].to_vec(),
            qd: self.qd[range.clone()].to_vec(),
            qdd: self.qdd.as_ref().map(|a| a[range.clone()].to_vec()),
            tau: self.tau[range].to_vec(),
        }
    }

    /// Checks the lengths agree and the times increase.
    fn check(&self) -> Result<(), Error> {
        let n = self.t.len();
        let acc = self.qdd.as_ref().map_or(n, Vec::len);
        if self.q.len() != n || self.qd.len() != n || self.tau.len() != n || acc != n {
            return Err(fail(alloc::format!(
                "samples: {n} times but {} q, {} q̇, {acc} q̈ and {} τ",
                self.q.len(),
                self.qd.len(),
                self.tau.len()
            )));
        }
        if let Some(k) =
            (1..n).find(|&k| self.t[k].partial_cmp(&self.t[k - 1]) != Some(Ordering::Greater))
        {
            return Err(fail(alloc::format!(
                "samples: time {} at sample {k} does not follow {}",
                self.t[k],
                self.t[k - 1]
            )));
        }
        Ok(())
    }

    /// The samples with accelerations: as measured, or `q̈` by `filter` from `q̇` (the first
    /// and last `m` samples dropped). Fails for non-uniform times (beyond 1e-6 of the mean
    /// step) when filtering.
    pub fn with_accelerations(&self, filter: &SavitzkyGolay) -> Result<Samples<N>, Error> {
        self.check()?;
        if self.qdd.is_some() {
            return Ok(self.clone());
        }
        let (n, m) = (self.len(), filter.half_width());
        if n < 2 * m + 2 {
            return Err(fail(alloc::format!(
                "samples: {n} are too few to differentiate over {}",
                2 * m + 1
            )));
        }
        let h = (self.t[n - 1] - self.t[0]) / (n - 1) as f64;
        if let Some(k) = (1..n).find(|&k| ((self.t[k] - self.t[k - 1]) - h).abs() > UNIFORM * h) {
            return Err(fail(alloc::format!(
                "samples: step {} s before sample {k} differs from the mean {h} s; q̈ can only be \
                 filtered from uniform samples (or give q̈)",
                self.t[k] - self.t[k - 1]
            )));
        }
        let mut out = self.slice(m..n - m);
        out.qdd = Some(filter.differentiate(&self.qd, h));
        Ok(out)
    }
}

/// Uniform sampling: every step within this fraction of the mean step.
const UNIFORM: f64 = 1e-6;

/// A residual's standard deviation is at least this fraction of the joint's RMS effort, so
/// that noise-free data (zero residual) give finite weights.
const SIGMA_FLOOR: f64 = 1e-12;

fn fail(message: alloc::string::String) -> Error {
    Error::new(ErrorKind::Identification, message)
}

/// What to identify and how.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdentificationOptions {
    /// Identify the friction `[F_v, F_c, τ_o]` of every joint too (3 N more unknowns).
    pub friction: bool,
    /// The Coulomb term's shape in the friction columns.
    pub coulomb: Coulomb,
    /// Weight each joint's equations by the inverse of its residual variance after an
    /// ordinary fit (Gautier's weighted least squares); else ordinary least squares.
    pub weighted: bool,
    /// The differentiator for `q̈` when the samples have none.
    pub filter: SavitzkyGolay,
}

impl Default for IdentificationOptions {
    /// Friction with `sign`, weighted, `q̈` over 2·10 + 1 samples.
    fn default() -> Self {
        IdentificationOptions {
            friction: true,
            coulomb: Coulomb::Sign,
            weighted: true,
            filter: SavitzkyGolay::new(10).expect("a positive half-width"),
        }
    }
}

/// An identified model: base parameters, friction and their standard deviations.
#[derive(Clone, Debug, PartialEq)]
pub struct Identified<const N: usize, const B: usize> {
    /// The estimated base parameters `π̂_b`.
    pub base: SVector<f64, B>,
    /// Their standard deviations `σ(π̂_b)`.
    pub base_std: SVector<f64, B>,
    /// The estimated friction `[F_v, F_c, τ_o]` of each joint (zeros when not identified).
    pub friction: [[f64; FRICTION_PARAMETERS]; N],
    /// Their standard deviations.
    pub friction_std: [[f64; FRICTION_PARAMETERS]; N],
    /// The Coulomb shape the friction was identified with.
    pub coulomb: Coulomb,
    /// Each joint's residual standard deviation (N·m), after the final fit.
    pub residual_std: SVector<f64, N>,
    /// The condition number of the stacked (unweighted) regressor `[Y_b  Y_f]`.
    pub condition: f64,
    /// The samples used (after the filter's ends were dropped).
    pub samples: usize,
}

impl<const N: usize, const B: usize> Identified<N, B> {
    /// The predicted efforts `Y_b(q, q̇, q̈) π̂_b + τ̂_f(q̇)`.
    pub fn predict<R: BaseRegressorModel<N, B>>(
        &self,
        model: &R,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        let f = |i: usize| {
            let [v, c, o] = self.friction[i];
            v * qd[i] + c * self.coulomb.factor(qd[i]) + o
        };
        model.base_regressor(q, qd, qdd) * self.base + SVector::from_fn(|i, _| f(i))
    }

    /// The RMS prediction error over the RMS effort on `samples` (with accelerations, e.g.
    /// [`Samples::with_accelerations`]), all joints together, in percent:
    /// `100 √(Σₖ ‖τ̂ₖ − τₖ‖² / Σₖ ‖τₖ‖²)`.
    pub fn relative_error<R: BaseRegressorModel<N, B>>(
        &self,
        model: &R,
        samples: &Samples<N>,
    ) -> Result<f64, Error> {
        samples.check()?;
        let qdd = samples
            .qdd
            .as_ref()
            .ok_or_else(|| fail("relative_error needs samples with q̈".into()))?;
        let (mut err, mut total) = (0.0, 0.0);
        for (k, a) in qdd.iter().enumerate().take(samples.len()) {
            let p = self.predict(model, &samples.q[k], &samples.qd[k], a);
            err += (p - samples.tau[k]).norm_squared();
            total += samples.tau[k].norm_squared();
        }
        Ok(100.0 * libm::sqrt(err / total))
    }
}

/// The stacked regressor rows `[Y_b  Y_f]`, row-major, `len · N` rows of `cols` entries.
fn rows<R: BaseRegressorModel<N, B>, const N: usize, const B: usize>(
    model: &R,
    s: &Samples<N>,
    qdd: &[SVector<f64, N>],
    opts: &IdentificationOptions,
    cols: usize,
) -> Vec<f64> {
    let mut out = alloc::vec![0.0; s.len() * N * cols];
    for k in 0..s.len() {
        let y = model.base_regressor(&s.q[k], &s.qd[k], &qdd[k]);
        for i in 0..N {
            let row = &mut out[(k * N + i) * cols..(k * N + i + 1) * cols];
            for b in 0..B {
                row[b] = y[(i, b)];
            }
            if opts.friction {
                let v = s.qd[k][i];
                let c = B + FRICTION_PARAMETERS * i;
                row[c..c + FRICTION_PARAMETERS].copy_from_slice(&[v, opts.coulomb.factor(v), 1.0]);
            }
        }
    }
    out
}

/// `(Σ wᵢ φᵢφᵢᵀ, Σ wᵢ φᵢ τᵢ)` over the rows, row `r` weighted by joint `r mod N`'s weight.
fn normal_equations<const N: usize>(
    rows: &[f64],
    tau: &[SVector<f64, N>],
    weights: &SVector<f64, N>,
    cols: usize,
) -> (DMatrix<f64>, DVector<f64>) {
    let mut a = DMatrix::zeros(cols, cols);
    let mut b = DVector::zeros(cols);
    for (r, phi) in rows.chunks_exact(cols).enumerate() {
        let (k, i) = (r / N, r % N);
        let w = weights[i];
        for p in 0..cols {
            let wp = w * phi[p];
            if wp == 0.0 {
                continue;
            }
            b[p] += wp * tau[k][i];
            for q in p..cols {
                a[(p, q)] += wp * phi[q];
            }
        }
    }
    for p in 0..cols {
        for q in 0..p {
            a[(p, q)] = a[(q, p)];
        }
    }
    (a, b)
}

/// Each joint's residual sum of squares `Σₖ rₖᵢ²` of the fit `x` and its mean square effort.
fn residual_squares<const N: usize>(
    rows: &[f64],
    tau: &[SVector<f64, N>],
    x: &DVector<f64>,
    cols: usize,
) -> (SVector<f64, N>, SVector<f64, N>) {
    let mut sq = SVector::<f64, N>::zeros();
    let mut scale = SVector::<f64, N>::zeros();
    for (r, phi) in rows.chunks_exact(cols).enumerate() {
        let (k, i) = (r / N, r % N);
        let pred: f64 = phi.iter().zip(x.iter()).map(|(a, b)| a * b).sum();
        sq[i] += (tau[k][i] - pred).powi(2);
        scale[i] += tau[k][i].powi(2);
    }
    (sq, scale / tau.len().max(1) as f64)
}

/// The weight `1/σ²` of a joint with residual standard deviation `σ` (1 for a joint whose
/// efforts and residuals are all zero, where no scale exists).
fn weight(sigma: f64) -> f64 {
    let w = 1.0 / (sigma * sigma);
    if w.is_finite() {
        w
    } else {
        1.0
    }
}

/// Each joint's residual standard deviation `√(Σ rᵢ²/n)`, floored at [`SIGMA_FLOOR`] of its
/// RMS effort.
fn residual_std<const N: usize>(
    (sq, mean_square): &(SVector<f64, N>, SVector<f64, N>),
    samples: usize,
) -> SVector<f64, N> {
    let n = samples.max(1) as f64;
    SVector::from_fn(|i, _| libm::sqrt(sq[i] / n).max(SIGMA_FLOOR * libm::sqrt(mean_square[i])))
}

/// Identifies the base parameters (and, with [`IdentificationOptions::friction`], the
/// friction) of `model` from `samples` by weighted least squares.
///
/// Each sample gives N equations `τ = Y_b(q, q̇, q̈) π_b + Y_f(q̇) π_f` (`q̈` measured, or by
/// the options' zero-phase [`SavitzkyGolay`] differentiator from `q̇`). An ordinary fit gives
/// each joint's residual variance `σᵢ²`; the weighted fit then solves
/// `min Σ (τᵢ − φᵢᵀx)²/σᵢ²` (Gautier & Khalil's weighting: joints with noisier efforts count
/// less). The standard deviations are the square roots of the diagonal of
/// `σ_w² (Φᵀ W Φ)⁻¹` with `σ_w²` the weighted residual variance per degree of freedom
/// (`rows − unknowns`): the usual estimate for independent zero-mean noise, which shrinks as
/// `1/√samples`.
///
/// Fails when the samples are inconsistent (lengths, times), too few (fewer equations than
/// unknowns) or do not excite every unknown (the scaled normal matrix is singular: choose a
/// richer excitation, or drop the friction columns).
///
/// ```
/// use dynctl_runtime::identification::{identify, ExcitationLimits, FourierTrajectory, IdentificationOptions, Samples};
/// use dynctl_runtime::nalgebra::SVector;
/// use dynctl_runtime::{model::examples, BaseRegressorModel, GenericModel, RobotModel};
/// let robot = GenericModel::<2>::new(examples::planar_2r(), None).unwrap();
/// let model = robot.with_base_parameters::<6>().unwrap();
/// let r = SVector::repeat;
/// let limits = ExcitationLimits::new(r(-1.0), r(1.0), r(1.5), r(4.0)).unwrap();
/// let traj = FourierTrajectory::random(&limits, 0.6, 4, 7).unwrap();
/// let mut s = Samples::default();
/// let mut acc = Vec::new();
/// for k in 0..500 {
///     let x = traj.sample(k as f64 * 0.02);
///     s.t.push(k as f64 * 0.02);
///     (s.q.push(x.pos), s.qd.push(x.vel), acc.push(x.acc));
///     s.tau.push(model.inverse_dynamics(&x.pos, &x.vel, &x.acc));
/// }
/// s.qdd = Some(acc); // measured: no differentiation
/// let opts = IdentificationOptions { friction: false, ..Default::default() };
/// let id = identify(&model, &s, &opts).unwrap();
/// assert!((id.base - model.base_parameters()).norm() < 1e-9);
/// ```
pub fn identify<R, const N: usize, const B: usize>(
    model: &R,
    samples: &Samples<N>,
    opts: &IdentificationOptions,
) -> Result<Identified<N, B>, Error>
where
    R: BaseRegressorModel<N, B>,
{
    let s = samples.with_accelerations(&opts.filter)?;
    let qdd = s.qdd.as_deref().unwrap_or_default();
    let cols = B + if opts.friction {
        FRICTION_PARAMETERS * N
    } else {
        0
    };
    let equations = s.len() * N;
    if equations <= cols {
        return Err(fail(alloc::format!(
            "identification: {equations} equations for {cols} unknowns; record more samples"
        )));
    }
    let phi = rows(model, &s, qdd, opts, cols);
    let ones = SVector::<f64, N>::repeat(1.0);
    let (a, b) = normal_equations(&phi, &s.tau, &ones, cols);
    let condition = libm::sqrt(condition_number(&a));
    let not_excited = || {
        fail(alloc::format!(
            "identification: the data do not excite every unknown (the stacked regressor's \
             condition number is {condition:.3e}); use a richer excitation{}",
            if opts.friction {
                " or identify without friction"
            } else {
                ""
            }
        ))
    };
    let (mut x, mut inv) = solve_normal(&a, &b).ok_or_else(not_excited)?;
    let mut res = residual_squares(&phi, &s.tau, &x, cols);
    let mut w = ones;
    if opts.weighted {
        w = residual_std(&res, s.len()).map(weight);
        let (aw, bw) = normal_equations(&phi, &s.tau, &w, cols);
        (x, inv) = solve_normal(&aw, &bw).ok_or_else(not_excited)?;
        res = residual_squares(&phi, &s.tau, &x, cols);
    }
    // σ_w²: the weighted residual sum of squares per degree of freedom.
    let sw2 = w.dot(&res.0) / (equations - cols) as f64;
    let std = |k: usize| libm::sqrt((sw2 * inv[(k, k)]).max(0.0));
    let mut out = Identified {
        base: SVector::from_fn(|k, _| x[k]),
        base_std: SVector::from_fn(|k, _| std(k)),
        friction: [[0.0; FRICTION_PARAMETERS]; N],
        friction_std: [[0.0; FRICTION_PARAMETERS]; N],
        coulomb: opts.coulomb,
        residual_std: residual_std(&res, s.len()),
        condition,
        samples: s.len(),
    };
    if opts.friction {
        for i in 0..N {
            for j in 0..FRICTION_PARAMETERS {
                let k = B + FRICTION_PARAMETERS * i + j;
                out.friction[i][j] = x[k];
                out.friction_std[i][j] = std(k);
            }
        }
    }
    Ok(out)
}
