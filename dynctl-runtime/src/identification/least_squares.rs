//! Weighted least squares on the base parameters and the joint friction.

use super::filter::{noise_gain, Butterworth, SavitzkyGolay};
use super::linear::least_squares;
use crate::model::friction::{Coulomb, FRICTION_PARAMETERS};
use crate::nalgebra::{DVector, SMatrix, SVector};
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

    /// The sampling step of these samples, which must be uniform up to jitter: the mean step
    /// `h = (t_last − t_0)/(n − 1)`, after checking that no step exceeds 1.5 median steps
    /// (a missing sample: a gap, an error naming it) and that every sample lies within
    /// `0.1 h` of the uniform grid `t_0 + k h` (treating jittered samples as uniform changes a signal `x` by `ẋ δt`:
    /// for `δt ≤ 0.1 h` = 100 µs at 1 kHz, 4e-4 rad/s on a velocity accelerating at
    /// 4 rad/s², below an encoder-differentiated velocity's noise).
    pub fn sampling_step(&self) -> Result<f64, Error> {
        self.check()?;
        let n = self.len();
        if n < 2 {
            return Err(fail(alloc::format!(
                "samples: {n} samples define no sampling step"
            )));
        }
        let mut steps: Vec<f64> = self.t.windows(2).map(|w| w[1] - w[0]).collect();
        steps.sort_by(f64::total_cmp);
        let median = steps[steps.len() / 2];
        if let Some(k) = (1..n).find(|&k| self.t[k] - self.t[k - 1] > GAP * median) {
            let step = self.t[k] - self.t[k - 1];
            return Err(fail(alloc::format!(
                "samples: a gap of {step} s before sample {k} (t = {} s), {:.1} median steps of \
                 {median} s: samples are missing; identify the parts on either side separately \
                 (Samples::slice)",
                self.t[k],
                step / median
            )));
        }
        let h = (self.t[n - 1] - self.t[0]) / (n - 1) as f64;
        if let Some(k) = (0..n).find(|&k| (self.t[k] - self.t[0] - k as f64 * h).abs() > JITTER * h)
        {
            return Err(fail(alloc::format!(
                "samples: sample {k} at t = {} s is {:.3e} s off the uniform grid of step {h} s \
                 (more than {JITTER} of a step): filtering needs uniformly sampled data (or give \
                 q̈ and no low-pass or decimation)",
                self.t[k],
                self.t[k] - self.t[0] - k as f64 * h
            )));
        }
        Ok(h)
    }

    /// The samples with accelerations: as measured, or `q̈` by `filter` from `q̇` (the first
    /// and last `m` samples dropped). Fails when filtering samples that are not uniform
    /// ([`sampling_step`](Self::sampling_step)).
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
        let h = self.sampling_step()?;
        let mut out = self.slice(m..n - m);
        out.qdd = Some(filter.differentiate(&self.qd, h));
        Ok(out)
    }

    /// The samples with the state `q`, `q̇` (and `q̈`, if measured) through the zero-phase
    /// low-pass `filter` (uniform samples, [`sampling_step`](Self::sampling_step)); `τ` as
    /// it was (see [`IdentificationOptions::low_pass`]).
    pub fn low_passed(&self, filter: &Butterworth) -> Result<Samples<N>, Error> {
        let h = self.sampling_step()?;
        Ok(Samples {
            t: self.t.clone(),
            q: filter.filter_vectors(&self.q, h)?,
            qd: filter.filter_vectors(&self.qd, h)?,
            qdd: match &self.qdd {
                Some(a) => Some(filter.filter_vectors(a, h)?),
                None => None,
            },
            tau: self.tau.clone(),
        })
    }
}

/// A step longer than this many median steps is a gap (at least one sample missing).
const GAP: f64 = 1.5;
/// Jitter: every sample within this fraction of the mean step of the uniform grid (see
/// [`Samples::sampling_step`]).
const JITTER: f64 = 0.1;
/// The parallel filter of [`IdentificationOptions::decimation`]: Butterworth of this order
/// at [`DECIMATION_CUTOFF`] of the decimated Nyquist frequency, run forward and backward:
/// the decimated Nyquist frequency is attenuated to `1/(1 + 1.25⁸) = 0.14` and twice it to
/// `3e-4`, while the band below half the cutoff passes within `1 − 2⁻⁸`.
const DECIMATION_ORDER: usize = 4;
/// The parallel filter's cutoff as a fraction of the decimated Nyquist frequency `1/(2Dh)`
/// (as Gautier, and Matlab's `decimate`).
const DECIMATION_CUTOFF: f64 = 0.8;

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
    /// A zero-phase low-pass applied to the measured state `q`, `q̇` (and a measured `q̈`)
    /// before `q̈` is differentiated and the regressor formed (Gautier: removes the
    /// measurement noise that would enter the regressor and bias the estimate); its
    /// settling at each end is dropped. Its cutoff must lie well above the excitation's
    /// band (where it is flat: 10× its highest harmonic keeps the order-4 gain within
    /// `1e-8` of one) and below the Nyquist frequency. `None`: no low-pass. The efforts are
    /// filtered only together with the regressor ([`decimation`](Self::decimation)):
    /// low-passing `τ` alone would break `τ = Y π` wherever the regressor has content above
    /// the cutoff (the Coulomb column `sign(q̇)` jumps).
    pub low_pass: Option<Butterworth>,
    /// Decimation by this factor (1: none): the regressor's columns and `τ` both go through
    /// the same zero-phase parallel filter (Butterworth of order 4 at 0.8 of the decimated
    /// Nyquist frequency; `τ = Y π` stays exact because π is constant and the filter
    /// linear), its settling at each end is dropped and every `decimation`-th sample is
    /// kept (Gautier & Khalil's parallel filtering).
    pub decimation: usize,
}

impl Default for IdentificationOptions {
    /// Friction with `sign`, weighted, `q̈` over 2·10 + 1 samples, no low-pass, no
    /// decimation.
    fn default() -> Self {
        IdentificationOptions {
            friction: true,
            coulomb: Coulomb::Sign,
            weighted: true,
            filter: SavitzkyGolay::new(10).expect("a positive half-width"),
            low_pass: None,
            decimation: 1,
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
    /// Each joint's residual standard deviation (N·m), after the final fit, on the
    /// processed (filtered, decimated) data.
    pub residual_std: SVector<f64, N>,
    /// The condition number of the stacked (unweighted) regressor `[Y_b  Y_f]`.
    pub condition: f64,
    /// The samples used (after the differentiator's ends were dropped, and decimation).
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
    let n = s.len();
    let mut out = alloc::vec![0.0; n * N * cols];
    // All samples' Y_b at once, packed into lanes (lengths were checked with the samples).
    let mut ys = alloc::vec![SMatrix::<f64, N, B>::zeros(); n];
    model
        .base_regressor_batch(&s.q[..n], &s.qd[..n], &qdd[..n], &mut ys)
        .expect("the samples' slices were checked to have one entry per sample");
    for (k, y) in ys.iter().enumerate() {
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

/// Each joint's residual sum of squares `Σₖ rₖᵢ²` of the fit `x` and its mean square effort
/// (`tau` one entry per row, rows `k N + i`).
fn residual_squares<const N: usize>(
    rows: &[f64],
    tau: &[f64],
    x: &DVector<f64>,
    cols: usize,
) -> (SVector<f64, N>, SVector<f64, N>) {
    let mut sq = SVector::<f64, N>::zeros();
    let mut scale = SVector::<f64, N>::zeros();
    for (r, phi) in rows.chunks_exact(cols).enumerate() {
        let i = r % N;
        let pred: f64 = phi.iter().zip(x.iter()).map(|(a, b)| a * b).sum();
        sq[i] += (tau[r] - pred).powi(2);
        scale[i] += tau[r].powi(2);
    }
    (sq, scale / (tau.len() / N).max(1) as f64)
}

/// Gautier's parallel filtering and decimation by `factor`: each column of each joint's
/// regressor rows and each joint's `τ` through the same zero-phase `filter`, then every
/// `factor`-th sample kept. Returns the decimated rows and efforts.
fn decimate<const N: usize>(
    (rows, tau): (&[f64], &[f64]),
    cols: usize,
    factor: usize,
    filter: &Butterworth,
    h: f64,
) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let samples = tau.len() / N;
    let kept = samples.div_ceil(factor);
    let mut out_rows = alloc::vec![0.0; kept * N * cols];
    let mut out_tau = alloc::vec![0.0; kept * N];
    let mut signal = alloc::vec![0.0; samples];
    for i in 0..N {
        for c in 0..=cols {
            // Column c of joint i's rows (c = cols: τ).
            for (k, v) in signal.iter_mut().enumerate() {
                let r = k * N + i;
                *v = if c < cols { rows[r * cols + c] } else { tau[r] };
            }
            for (j, v) in filter
                .filter(&signal, h)?
                .into_iter()
                .step_by(factor)
                .enumerate()
            {
                let r = j * N + i;
                if c < cols {
                    out_rows[r * cols + c] = v;
                } else {
                    out_tau[r] = v;
                }
            }
        }
    }
    Ok((out_rows, out_tau))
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

/// `samples` without `e` samples at each end (a filter's settling), or an error if none
/// would remain.
fn trim<const N: usize>(samples: &Samples<N>, e: usize) -> Result<Samples<N>, Error> {
    let n = samples.len();
    if n <= 2 * e {
        return Err(fail(alloc::format!(
            "identification: {n} samples are too few for the low-pass's {e} settling samples at \
             each end"
        )));
    }
    Ok(samples.slice(e..n - e))
}

/// The processed equations: the regressor rows `[Y_b  Y_f]` (row-major, rows `k N + i`),
/// the efforts (one per row), the samples they come from and the noise ratio `ρ` of the
/// filters on `τ` (see [`identify`]).
struct Equations {
    rows: Vec<f64>,
    tau: Vec<f64>,
    samples: usize,
    noise_ratio: f64,
}

/// Low-pass, differentiation, the regressor, parallel filtering and decimation, as the
/// options say.
fn equations<R, const N: usize, const B: usize>(
    model: &R,
    samples: &Samples<N>,
    opts: &IdentificationOptions,
    cols: usize,
) -> Result<Equations, Error>
where
    R: BaseRegressorModel<N, B>,
{
    if opts.decimation == 0 {
        return Err(fail(
            "identification: the decimation factor must be at least 1".into(),
        ));
    }
    let mut chain = Vec::new();
    let s = match &opts.low_pass {
        Some(f) => {
            let e = f.settling(samples.sampling_step()?);
            trim(&samples.low_passed(f)?, e)?
        }
        None => samples.clone(),
    };
    let s = s.with_accelerations(&opts.filter)?;
    let qdd = s.qdd.as_deref().unwrap_or_default();
    let mut rows = rows(model, &s, qdd, opts, cols);
    let mut tau: Vec<f64> = s.tau.iter().flat_map(|t| t.iter().copied()).collect();
    let mut used = s.len();
    if opts.decimation > 1 {
        let h = s.sampling_step()?;
        let parallel = Butterworth::new(
            DECIMATION_ORDER,
            DECIMATION_CUTOFF * 0.5 / (opts.decimation as f64 * h),
        )?;
        chain.push(parallel);
        (rows, tau) = decimate::<N>((&rows, &tau), cols, opts.decimation, &parallel, h)?;
        // Drop the parallel filter's end transients (in decimated samples).
        let e = parallel.settling(h).div_ceil(opts.decimation);
        let kept = tau.len() / N;
        if kept <= 2 * e {
            return Err(fail(alloc::format!(
                "identification: {kept} decimated samples are too few for the parallel filter's \
                 {e} settling samples at each end"
            )));
        }
        rows = rows[e * N * cols..(kept - e) * N * cols].to_vec();
        tau = tau[e * N..(kept - e) * N].to_vec();
        used = kept - 2 * e;
    }
    // ρ = D Σ gₖ²: white noise of variance σ² on τ leaves a decimated residual of variance
    // σ² Σ gₖ² whose spectrum at the excitation's low frequencies is that of white noise of
    // variance σ²/D.
    let noise_ratio = if chain.is_empty() {
        1.0
    } else {
        opts.decimation as f64 * noise_gain(&chain, samples.sampling_step()?)?
    };
    Ok(Equations {
        rows,
        tau,
        samples: used,
        noise_ratio,
    })
}

/// Identifies the base parameters (and, with [`IdentificationOptions::friction`], the
/// friction) of `model` from `samples` by weighted least squares.
///
/// Each sample gives N equations `τ = Y_b(q, q̇, q̈) π_b + Y_f(q̇) π_f`. The processing, as
/// the options say: the zero-phase [`low_pass`](IdentificationOptions::low_pass) of `q`,
/// `q̇`, `τ`; `q̈` measured, or by the zero-phase [`SavitzkyGolay`] differentiator from `q̇`;
/// the regressor; the parallel filter and [`decimation`](IdentificationOptions::decimation)
/// of the regressor and `τ`. An ordinary fit gives each joint's residual variance `σᵢ²`;
/// the weighted fit then solves `min Σ (τᵢ − φᵢᵀx)²/σᵢ²` (Gautier & Khalil's weighting:
/// joints with noisier efforts count less). Both by Householder QR of the column-scaled
/// stacked regressor (never the normal equations, which square its condition number).
///
/// The standard deviations are the square roots of the diagonal of `σ_w² (Φᵀ W Φ)⁻¹` with
/// `σ_w²` the weighted residual variance per degree of freedom (`rows − unknowns`) divided
/// by the filters' noise ratio `ρ = D Σ gₖ²` (`g` the impulse response of the filters on
/// `τ`, `D` the decimation; `ρ = 1` without filters): filtered noise is correlated from
/// sample to sample, and at the excitation's frequencies (where the filters are flat and
/// the regressor lives) it acts as white noise of `1/ρ` times its variance. That is the
/// usual estimate for independent zero-mean effort noise, which shrinks as `1/√samples`;
/// noise on `q`, `q̇` is covered to the extent the low-pass removes it from the regressor.
///
/// Fails when the samples are inconsistent (lengths, times), not uniform where filtering
/// needs them to be ([`Samples::sampling_step`]: a gap or jitter beyond a tenth of a step),
/// too few (fewer equations than unknowns) or do not excite every unknown (the scaled
/// regressor is numerically rank-deficient: choose a richer excitation, or drop the friction
/// columns).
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
    let cols = B + if opts.friction {
        FRICTION_PARAMETERS * N
    } else {
        0
    };
    let eq = equations::<R, N, B>(model, samples, opts, cols)?;
    let equations = eq.tau.len();
    if equations <= cols {
        return Err(fail(alloc::format!(
            "identification: {equations} equations for {cols} unknowns; record more samples"
        )));
    }
    let not_excited = || {
        fail(alloc::format!(
            "identification: the data do not excite every unknown (the stacked regressor is \
             numerically rank-deficient); use a richer excitation{}",
            if opts.friction {
                " or identify without friction"
            } else {
                ""
            }
        ))
    };
    let ones = SVector::<f64, N>::repeat(1.0);
    let ordinary = least_squares(&eq.rows, &eq.tau, |_| 1.0, cols).ok_or_else(not_excited)?;
    let (condition, mut fit) = (ordinary.condition, ordinary);
    let mut res = residual_squares::<N>(&eq.rows, &eq.tau, &fit.x, cols);
    let mut w = ones;
    if opts.weighted {
        w = residual_std(&res, eq.samples).map(weight);
        fit = least_squares(&eq.rows, &eq.tau, |r| w[r % N], cols).ok_or_else(not_excited)?;
        res = residual_squares::<N>(&eq.rows, &eq.tau, &fit.x, cols);
    }
    // σ_w²: the weighted residual sum of squares per degree of freedom, as white noise.
    let sw2 = w.dot(&res.0) / (equations - cols) as f64 / eq.noise_ratio;
    let std = |k: usize| libm::sqrt((sw2 * fit.inverse_diagonal[k]).max(0.0));
    let x = &fit.x;
    let mut out = Identified {
        base: SVector::from_fn(|k, _| x[k]),
        base_std: SVector::from_fn(|k, _| std(k)),
        friction: [[0.0; FRICTION_PARAMETERS]; N],
        friction_std: [[0.0; FRICTION_PARAMETERS]; N],
        coulomb: opts.coulomb,
        residual_std: residual_std(&res, eq.samples),
        condition,
        samples: eq.samples,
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
