//! Finite-horizon and time-varying discrete LQR: the backward Riccati recursion over a horizon,
//! for one linearisation ([`finite_horizon_lqr`]) or one per knot of a trajectory
//! ([`time_varying_lqr`], from [`linearize_along`]), and the law that applies a gain per knot
//! ([`TimeVaryingLqr`]).

use super::lqr::{check_input_cost, check_state_cost, check_system, gain};
use super::{Controller, JointReference};
use crate::control::linearization::{linearize_along, state, Discrete};
use crate::nalgebra::allocator::Allocator;
use crate::nalgebra::{Const, DefaultAllocator, DimDiff, DimSub, SMatrix, SVector, U1};
use crate::{DerivativeModel, Error, ErrorKind};
use alloc::format;
use alloc::vec::Vec;

/// [`TimeVaryingLqr`] picks knot `⌊t / h + KNOT_SLACK⌋`: a call at a knot's time computed as
/// `k · h` (or by summing steps) may land a rounding error below it and must still get knot
/// `k`, not `k − 1`.
const KNOT_SLACK: f64 = 1e-6;

fn fail(message: alloc::string::String) -> Error {
    Error::new(ErrorKind::Control, message)
}

/// The backward recursion over `len` steps, step `k`'s linearisation from `system(k)`:
/// from `P_len = terminal`,
///
/// `K_k = (R + B_kᵀ P_{k+1} B_k)⁻¹ B_kᵀ P_{k+1} A_k`,
/// `P_k = Q + K_kᵀ R K_k + (A_k − B_k K_k)ᵀ P_{k+1} (A_k − B_k K_k)` (Joseph form: symmetric
/// and positive semi-definite in rounding too), writing `K_k` to `gains[k]`; returns `P_0`.
fn backward<'s, const N: usize, const X: usize>(
    system: impl Fn(usize) -> &'s Discrete<f64, N, X>,
    q: &SMatrix<f64, X, X>,
    r: &SMatrix<f64, N, N>,
    terminal: &SMatrix<f64, X, X>,
    gains: &mut [SMatrix<f64, N, X>],
) -> Result<SMatrix<f64, X, X>, Error> {
    let mut p = *terminal;
    for k in (0..gains.len()).rev() {
        let sys = system(k);
        check_system(sys).map_err(|e| fail(format!("step {k}: {e}")))?;
        let kk = gain(&sys.a, &sys.b, &p, r).map_err(|e| fail(format!("step {k}: {e}")))?;
        let closed = sys.a - sys.b * kk;
        let next = q + kk.transpose() * r * kk + closed.transpose() * p * closed;
        p = (next + next.transpose()) * 0.5;
        if !p.iter().all(|x| x.is_finite()) {
            return Err(fail(format!(
                "LQR: the backward Riccati recursion overflowed at step {k}"
            )));
        }
        gains[k] = kk;
    }
    Ok(p)
}

/// Checks the costs of a finite horizon: `Q` and the terminal cost positive semi-definite,
/// `R` positive definite, all symmetric and finite.
fn check_costs<const N: usize, const X: usize>(
    q: &SMatrix<f64, X, X>,
    r: &SMatrix<f64, N, N>,
    terminal: &SMatrix<f64, X, X>,
) -> Result<(), Error>
where
    Const<X>: DimSub<U1>,
    DefaultAllocator: Allocator<Const<X>, DimDiff<Const<X>, U1>> + Allocator<DimDiff<Const<X>, U1>>,
{
    check_state_cost(q, "Q")?;
    check_state_cost(terminal, "the terminal cost")?;
    check_input_cost(r)
}

/// The finite-horizon LQR of the time-invariant `sys` over `gains.len()` steps: the gains
/// `K_k` (written to `gains`) minimising
/// `Σ_{k < len} (δxₖᵀ Q δxₖ + δuₖᵀ R δuₖ) + δx_lenᵀ Q_f δx_len` under `δuₖ = −K_k δxₖ`, by
/// the backward Riccati recursion from `P_len = Q_f` (`terminal`); returns `P_0`, the
/// cost-to-go of the whole horizon. As the horizon grows, `K_0` and `P_0` converge to the
/// infinite-horizon [`lqr`](super::lqr()) solution (when it exists).
///
/// `Q`, `Q_f` symmetric positive semi-definite, `R` symmetric positive definite (errors
/// otherwise, as for [`lqr`](super::lqr())); no stabilisability is needed over a finite
/// horizon. Allocation-free: the caller owns `gains`.
///
/// ```
/// use dynctl_runtime::control::{finite_horizon_lqr, lqr};
/// use dynctl_runtime::linearization::Discrete;
/// use dynctl_runtime::nalgebra::{Matrix1, Matrix1x2, Matrix2, Vector2};
///
/// let h = 0.01;
/// let sys = Discrete::<f64, 1, 2> { a: Matrix2::new(1.0, h, 0.0, 1.0), b: Vector2::new(h * h / 2.0, h) };
/// let (q, r) = (Matrix2::identity(), Matrix1::new(1.0));
/// let mut gains = [Matrix1x2::zeros(); 3000];
/// let p0 = finite_horizon_lqr(&sys, &q, &r, &Matrix2::zeros(), &mut gains).unwrap();
/// let steady = lqr(&sys, &q, &r).unwrap();
/// assert!((p0 - steady.p).amax() < 1e-9 * steady.p.amax());
/// assert!((gains[0] - steady.k).amax() < 1e-9 * steady.k.amax());
/// ```
pub fn finite_horizon_lqr<const N: usize, const X: usize>(
    sys: &Discrete<f64, N, X>,
    q: &SMatrix<f64, X, X>,
    r: &SMatrix<f64, N, N>,
    terminal: &SMatrix<f64, X, X>,
    gains: &mut [SMatrix<f64, N, X>],
) -> Result<SMatrix<f64, X, X>, Error>
where
    Const<X>: DimSub<U1>,
    DefaultAllocator: Allocator<Const<X>, DimDiff<Const<X>, U1>> + Allocator<DimDiff<Const<X>, U1>>,
{
    check_costs(q, r, terminal)?;
    backward(|_| sys, q, r, terminal, gains)
}

/// The time-varying LQR along a trajectory: step `k` follows `systems[k]`
/// (`δx_{k+1} = A_k δxₖ + B_k δuₖ`, e.g. [`linearize_along`] discretised at the step), the
/// gains `K_k` (written to `gains`, one per system) minimise the cost of
/// [`finite_horizon_lqr`] by the same backward recursion; returns `P_0`.
///
/// Fails when `gains` and `systems` differ in length, for costs as in
/// [`finite_horizon_lqr`], and for a non-finite linearisation (naming its step).
/// Allocation-free: the caller owns `gains`.
pub fn time_varying_lqr<const N: usize, const X: usize>(
    systems: &[Discrete<f64, N, X>],
    q: &SMatrix<f64, X, X>,
    r: &SMatrix<f64, N, N>,
    terminal: &SMatrix<f64, X, X>,
    gains: &mut [SMatrix<f64, N, X>],
) -> Result<SMatrix<f64, X, X>, Error>
where
    Const<X>: DimSub<U1>,
    DefaultAllocator: Allocator<Const<X>, DimDiff<Const<X>, U1>> + Allocator<DimDiff<Const<X>, U1>>,
{
    if systems.len() != gains.len() {
        return Err(fail(format!(
            "LQR: {} linearisations but {} gains",
            systems.len(),
            gains.len()
        )));
    }
    check_costs(q, r, terminal)?;
    backward(|k| &systems[k], q, r, terminal, gains)
}

/// The time-varying LQR law along a nominal trajectory with knots every `step` seconds from
/// `t = 0`: at knot `k = ⌊t / step⌋`, `τ = τ_k − K_k (x − x_d)`, `x = (q, q̇)`, `x_d` from
/// the reference's position and velocity (the nominal trajectory), `τ_k` the nominal effort
/// of the knot. After the last knot its gain and effort stay.
///
/// Holds its gains and efforts in vectors, allocated once by [`new`](Self::new) or
/// [`along`](Self::along); [`torque`](Controller::torque) does not allocate.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeVaryingLqr<const N: usize, const X: usize> {
    gains: Vec<SMatrix<f64, N, X>>,
    efforts: Vec<SVector<f64, N>>,
    step: f64,
}

impl<const N: usize, const X: usize> TimeVaryingLqr<N, X> {
    /// The law with `gains[k]` and nominal effort `efforts[k]` at knot `k` (time `k · step`).
    /// Fails unless the two have the same, non-zero length, their entries are finite and the
    /// step is finite and positive.
    pub fn new(
        gains: Vec<SMatrix<f64, N, X>>,
        efforts: Vec<SVector<f64, N>>,
        step: f64,
    ) -> Result<Self, Error> {
        if gains.is_empty() || gains.len() != efforts.len() {
            return Err(fail(format!(
                "time-varying LQR: {} gains and {} efforts (equal and at least one)",
                gains.len(),
                efforts.len()
            )));
        }
        if !(step.is_finite() && step > 0.0) {
            return Err(fail(format!(
                "time-varying LQR: the knot step must be positive, got {step}"
            )));
        }
        let finite = |m: &[f64]| m.iter().all(|x| x.is_finite());
        if let Some(k) = (0..gains.len())
            .find(|&k| !finite(gains[k].as_slice()) || !finite(efforts[k].as_slice()))
        {
            return Err(fail(format!(
                "time-varying LQR: knot {k}'s gain or effort is not finite"
            )));
        }
        Ok(TimeVaryingLqr {
            gains,
            efforts,
            step,
        })
    }

    /// The law along the nominal trajectory `points` (`(q, q̇, τ)` at knots `step` apart):
    /// [`linearize_along`], zero-order hold at `step`, [`time_varying_lqr`] with the costs
    /// `q`, `r` and `terminal` (after the last knot; e.g. the infinite-horizon
    /// [`lqr`](super::lqr())'s `P` at the final state, so the last gains approach its `K`).
    /// Allocates the linearisations and the gains (once, at design time).
    pub fn along<R: DerivativeModel<N>>(
        model: &R,
        points: &[(SVector<f64, N>, SVector<f64, N>, SVector<f64, N>)],
        step: f64,
        q: &SMatrix<f64, X, X>,
        r: &SMatrix<f64, N, N>,
        terminal: &SMatrix<f64, X, X>,
    ) -> Result<Self, Error>
    where
        Const<X>: DimSub<U1>,
        DefaultAllocator:
            Allocator<Const<X>, DimDiff<Const<X>, U1>> + Allocator<DimDiff<Const<X>, U1>>,
    {
        let systems: Vec<Discrete<f64, N, X>> = linearize_along::<f64, N, X, R>(model, points)
            .iter()
            .map(|c| c.zoh(step))
            .collect();
        let mut gains = alloc::vec![SMatrix::<f64, N, X>::zeros(); systems.len()];
        time_varying_lqr(&systems, q, r, terminal, &mut gains)?;
        TimeVaryingLqr::new(gains, points.iter().map(|p| p.2).collect(), step)
    }

    /// The gains, one per knot.
    pub fn gains(&self) -> &[SMatrix<f64, N, X>] {
        &self.gains
    }

    /// The knot in force at time `t` (s): `⌊t / step⌋`, clamped to the knots.
    pub fn knot(&self, t: f64) -> usize {
        let k = libm::floor(t / self.step + KNOT_SLACK).max(0.0);
        (k as usize).min(self.gains.len() - 1)
    }
}

impl<const N: usize, const X: usize> Controller<N> for TimeVaryingLqr<N, X> {
    type Reference = JointReference<N>;

    fn torque(
        &mut self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        reference: &JointReference<N>,
    ) -> SVector<f64, N> {
        let k = self.knot(t);
        let dx = state::<f64, N, X>(q, qd) - state::<f64, N, X>(&reference.pos, &reference.vel);
        self.efforts[k] - self.gains[k] * dx
    }
}
