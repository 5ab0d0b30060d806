//! Excitation trajectories: finite Fourier series within joint limits, scored by the
//! condition number of the stacked base regressor, and a simple optimiser for them.

use super::linear::condition_number;
use crate::nalgebra::{DMatrix, SVector};
use crate::seeded::SplitMix;
use crate::{BaseRegressorModel, Error, ErrorKind, JointReference};
use alloc::vec::Vec;

/// The limits an excitation trajectory must respect, per joint: positions within
/// `[lower, upper]`, `|q̇| ≤ velocity`, `|q̈| ≤ acceleration`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExcitationLimits<const N: usize> {
    /// Lowest position (rad or m).
    pub lower: SVector<f64, N>,
    /// Highest position.
    pub upper: SVector<f64, N>,
    /// Largest speed (rad/s or m/s).
    pub velocity: SVector<f64, N>,
    /// Largest acceleration (rad/s² or m/s²).
    pub acceleration: SVector<f64, N>,
}

impl<const N: usize> ExcitationLimits<N> {
    /// Checks the limits: finite, `lower < upper`, speed and acceleration > 0.
    pub fn new(
        lower: SVector<f64, N>,
        upper: SVector<f64, N>,
        velocity: SVector<f64, N>,
        acceleration: SVector<f64, N>,
    ) -> Result<Self, Error> {
        for i in 0..N {
            let ok = lower[i].is_finite()
                && upper[i].is_finite()
                && lower[i] < upper[i]
                && velocity[i].is_finite()
                && velocity[i] > 0.0
                && acceleration[i].is_finite()
                && acceleration[i] > 0.0;
            if !ok {
                return Err(Error::new(
                    ErrorKind::Identification,
                    alloc::format!(
                        "excitation limits of joint {i}: need finite lower < upper and speed, \
                         acceleration > 0 (got [{}, {}], {}, {})",
                        lower[i],
                        upper[i],
                        velocity[i],
                        acceleration[i]
                    ),
                ));
            }
        }
        Ok(ExcitationLimits {
            lower,
            upper,
            velocity,
            acceleration,
        })
    }
}

/// A finite Fourier series per joint (Swevers et al.), periodic with period `T = 2π/ω_f`:
///
/// `qᵢ(t) = cᵢ + Σₗ₌₁ᴸ (aᵢₗ/(ω_f l)) sin(ω_f l t) − (bᵢₗ/(ω_f l)) cos(ω_f l t)`,
///
/// so `q̇ᵢ = Σ aᵢₗ cos(ω_f l t) + bᵢₗ sin(ω_f l t)` and
/// `q̈ᵢ = Σ ω_f l (−aᵢₗ sin(ω_f l t) + bᵢₗ cos(ω_f l t))`. Every harmonic is bounded by
/// `rᵢₗ = √(aᵢₗ² + bᵢₗ²)`, which gives the conservative bounds
/// `|qᵢ − cᵢ| ≤ Σ rᵢₗ/(ω_f l)`, `|q̇ᵢ| ≤ Σ rᵢₗ`, `|q̈ᵢ| ≤ Σ ω_f l rᵢₗ`
/// ([`fit_to_limits`](Self::fit_to_limits) uses them, so a fitted trajectory is within its
/// limits at every instant, not only at samples). Unlike the [`Trajectory`](crate::Trajectory)
/// polynomials it has no rest state: it repeats for every `t`.
#[derive(Clone, Debug, PartialEq)]
pub struct FourierTrajectory<const N: usize> {
    /// The fundamental frequency `ω_f` (rad/s).
    pub omega: f64,
    /// The centre `c` of each joint's motion.
    pub center: SVector<f64, N>,
    /// `aᵢₗ`: joint `i`'s sine coefficients, `a[i][l − 1]` (rad/s).
    pub a: Vec<Vec<f64>>,
    /// `bᵢₗ`, like `a`.
    pub b: Vec<Vec<f64>>,
}

impl<const N: usize> FourierTrajectory<N> {
    /// A series of `harmonics` terms at fundamental `omega` around `center` with all
    /// coefficients drawn uniformly from `[−1, 1]` by the seeded generator, then fitted to
    /// `limits` (centred in them). Fails for no harmonics or a non-positive `omega`.
    pub fn random(
        limits: &ExcitationLimits<N>,
        omega: f64,
        harmonics: usize,
        seed: u64,
    ) -> Result<Self, Error> {
        if harmonics == 0 || !(omega.is_finite() && omega > 0.0) {
            return Err(Error::new(
                ErrorKind::Identification,
                alloc::format!(
                    "an excitation needs ≥ 1 harmonic and ω_f > 0 (got {harmonics}, {omega})"
                ),
            ));
        }
        let mut rng = SplitMix(seed);
        let mut coefficients = || -> Vec<Vec<f64>> {
            (0..N)
                .map(|_| (0..harmonics).map(|_| rng.uniform(-1.0, 1.0)).collect())
                .collect()
        };
        let (a, b) = (coefficients(), coefficients());
        let mut traj = FourierTrajectory {
            omega,
            center: (limits.lower + limits.upper) * 0.5,
            a,
            b,
        };
        traj.fit_to_limits(limits);
        Ok(traj)
    }

    /// The period `2π/ω_f` (s).
    pub fn period(&self) -> f64 {
        core::f64::consts::TAU / self.omega
    }

    /// The desired state at time `t` (periodic).
    pub fn sample(&self, t: f64) -> JointReference<N> {
        let mut r = JointReference::hold(self.center);
        for i in 0..N {
            for (l, (a, b)) in self.a[i].iter().zip(&self.b[i]).enumerate() {
                let w = self.omega * (l + 1) as f64;
                let (s, c) = libm::sincos(w * t);
                r.pos[i] += (a * s - b * c) / w;
                r.vel[i] += a * c + b * s;
                r.acc[i] += w * (b * c - a * s);
            }
        }
        r
    }

    /// The conservative bounds `(|q − c|, |q̇|, |q̈|)` of each joint (see the type's docs).
    pub fn bounds(&self) -> (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>) {
        let mut out = (SVector::zeros(), SVector::zeros(), SVector::zeros());
        for i in 0..N {
            for (l, (a, b)) in self.a[i].iter().zip(&self.b[i]).enumerate() {
                let w = self.omega * (l + 1) as f64;
                let r = libm::hypot(*a, *b);
                out.0[i] += r / w;
                out.1[i] += r;
                out.2[i] += w * r;
            }
        }
        out
    }

    /// Centres every joint in its range and scales its coefficients so that the tightest of
    /// its three bounds meets its limit exactly: the largest motion of this shape that the
    /// limits allow. A joint with all coefficients zero stays at the centre.
    pub fn fit_to_limits(&mut self, limits: &ExcitationLimits<N>) {
        self.center = (limits.lower + limits.upper) * 0.5;
        let (p, v, a) = self.bounds();
        for i in 0..N {
            let half = 0.5 * (limits.upper[i] - limits.lower[i]);
            let k = (half / p[i])
                .min(limits.velocity[i] / v[i])
                .min(limits.acceleration[i] / a[i]);
            if k.is_finite() {
                self.a[i].iter_mut().for_each(|x| *x *= k);
                self.b[i].iter_mut().for_each(|x| *x *= k);
            }
        }
    }

    /// Whether the conservative bounds are within `limits` (to a relative 1e-9 of each
    /// limit, for the rounding of [`fit_to_limits`](Self::fit_to_limits)).
    pub fn within(&self, limits: &ExcitationLimits<N>) -> bool {
        const ROUNDING: f64 = 1e-9;
        let (p, v, a) = self.bounds();
        (0..N).all(|i| {
            let slack = ROUNDING * (limits.upper[i] - limits.lower[i]);
            self.center[i] - p[i] >= limits.lower[i] - slack
                && self.center[i] + p[i] <= limits.upper[i] + slack
                && v[i] <= limits.velocity[i] * (1.0 + ROUNDING)
                && a[i] <= limits.acceleration[i] * (1.0 + ROUNDING)
        })
    }
}

/// The base regressor stacked over `samples` instants evenly spread over one period of
/// `traj` (`samples · N` rows, B columns).
pub fn stacked_base_regressor<R, const N: usize, const B: usize>(
    model: &R,
    traj: &FourierTrajectory<N>,
    samples: usize,
) -> DMatrix<f64>
where
    R: BaseRegressorModel<N, B>,
{
    let mut w = DMatrix::zeros(samples * N, B);
    let dt = traj.period() / samples.max(1) as f64;
    for k in 0..samples {
        let r = traj.sample(k as f64 * dt);
        let y = model.base_regressor(&r.pos, &r.vel, &r.acc);
        w.view_mut((k * N, 0), (N, B)).copy_from(&y);
    }
    w
}

/// The condition number of the base regressor stacked over `samples` instants of one period
/// (largest over smallest singular value; ∞ if some base parameter is not excited).
pub fn excitation_condition<R, const N: usize, const B: usize>(
    model: &R,
    traj: &FourierTrajectory<N>,
    samples: usize,
) -> f64
where
    R: BaseRegressorModel<N, B>,
{
    let w = stacked_base_regressor::<R, N, B>(model, traj, samples);
    condition_number(&(w.transpose() * &w)).sqrt()
}

/// The optimiser's first step, relative to the RMS coefficient.
const FIRST_STEP: f64 = 0.3;
/// The step's growth after a success and shrinkage after a failure (the one-fifth rule's
/// usual factors: it balances at about one success in five).
const STEP_UP: f64 = 1.5;
const STEP_DOWN: f64 = 0.9;

/// A (1+1) evolution strategy on the Fourier coefficients: from `start`, `iterations` times
/// perturb every coefficient by a seeded Gaussian-like step (relative to the coefficient
/// scale), refit to `limits` and keep the candidate if its
/// [`excitation_condition`] over `samples` instants is lower; the step grows by `STEP_UP`
/// after a success and shrinks by `STEP_DOWN` after a failure. Returns
/// the best trajectory and its condition number. Deterministic for a given `seed`.
pub fn optimise_excitation<R, const N: usize, const B: usize>(
    model: &R,
    start: FourierTrajectory<N>,
    limits: &ExcitationLimits<N>,
    samples: usize,
    iterations: usize,
    seed: u64,
) -> (FourierTrajectory<N>, f64)
where
    R: BaseRegressorModel<N, B>,
{
    let mut rng = SplitMix(seed);
    let mut best = start;
    best.fit_to_limits(limits);
    let mut best_cond = excitation_condition::<R, N, B>(model, &best, samples);
    let mut step = FIRST_STEP;
    for _ in 0..iterations {
        let mut cand = best.clone();
        let scale = |c: &[Vec<f64>]| {
            let n = c.iter().map(Vec::len).sum::<usize>().max(1) as f64;
            libm::sqrt(c.iter().flatten().map(|x| x * x).sum::<f64>() / n)
        };
        let s = step * scale(&best.a).max(scale(&best.b)).max(f64::MIN_POSITIVE);
        for x in cand.a.iter_mut().chain(cand.b.iter_mut()).flatten() {
            *x += s * normal(&mut rng);
        }
        cand.fit_to_limits(limits);
        let c = excitation_condition::<R, N, B>(model, &cand, samples);
        if c < best_cond {
            (best, best_cond, step) = (cand, c, step * STEP_UP);
        } else {
            step *= STEP_DOWN;
        }
    }
    (best, best_cond)
}

/// A standard normal draw from `rng` (Box–Muller).
fn normal(rng: &mut SplitMix) -> f64 {
    let u = 1.0 - rng.unit(); // (0, 1]
    let v = rng.unit();
    libm::sqrt(-2.0 * libm::log(u)) * libm::cos(core::f64::consts::TAU * v)
}
