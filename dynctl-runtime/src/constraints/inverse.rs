//! [`contact_inverse_dynamics`]: the efforts and constraint forces that produce a desired
//! `q̈` with the constraints active, the floating base unactuated.

use super::dynamics::finite;
use super::model::ConstraintSet;
use crate::nalgebra::{Matrix6, SMatrix, SVector, Vector6};
use crate::Real;
use crate::{Error, ErrorKind, Float, FramesDynamicsTerms};
use alloc::format;

/// The weight `ε` of `‖λ‖²` next to `‖τ‖²`, relative to the mean diagonal of `Jc_a Jc_aᵀ`:
/// it picks the minimum-norm `λ` where the efforts leave `λ` undetermined (redundant
/// constraints) and is far below the efforts' resolution elsewhere.
const FORCE_REGULARISATION: f64 = 1e-12;

/// The base wrench left unbalanced, relative to `max(‖M q̈ + n‖∞, 1 N)`, above which the
/// constraints cannot produce the desired `q̈` of a floating base.
const BASE_RESIDUAL: f64 = 1e-9;

/// `ε` = [`FORCE_REGULARISATION`] times the mean diagonal entry, of a Gram matrix of trace
/// `trace` and size `n`.
fn regularisation<T: Float>(trace: T, n: usize) -> T {
    <T as Real>::from_f64(FORCE_REGULARISATION) * trace / <T as Real>::from_f64(n as f64)
}

/// Number of unactuated entries of a floating base's `v` (the free flyer's twist).
const BASE: usize = 6;

/// Which entries of `τ` are actuated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Actuation {
    /// Every entry (a fixed base).
    Full,
    /// All but the first six, the free flyer's wrench (a floating base), which stays zero.
    UnactuatedBase,
}

/// The result of [`contact_inverse_dynamics`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactInverseDynamics<T: Float, const NV: usize, const K: usize> {
    /// `τ` (`τ[0..6] = 0` for [`Actuation::UnactuatedBase`]).
    pub tau: SVector<T, NV>,
    /// `λ`, laid out and signed as [`ConstraintDynamics::lambda`](super::ConstraintDynamics):
    /// `M q̈ + n = τ + Jcᵀ λ`.
    pub lambda: SVector<T, K>,
    /// `Jc q̈ + γ − (Baumgarte target)`: how far the desired `q̈` is from one the constraints
    /// allow (zero for the `q̈` of [`constraint_dynamics`](super::constraint_dynamics));
    /// forces cannot change it.
    pub constraint_error: SVector<T, K>,
}

/// `τ` and `λ` with `M q̈ + n = τ + Jcᵀ λ` for the desired `qdd` at the state `(q, v)` of
/// `terms`, `τ`'s unactuated entries zero (`actuation`): of all such pairs, the one that
/// minimises `‖τ‖² + ε ‖λ‖²` (`ε` = 1e-12 of the mean diagonal of `Jc_a Jc_aᵀ`, `Jc_a` the
/// actuated columns), so the least joint effort, and among the efforts that are equally
/// least the minimum-norm constraint forces (the null-space / projected inverse dynamics).
/// With `λ` of the layout of [`constraint_dynamics`](super::constraint_dynamics) this is its
/// inverse: at the `q̈` it returns for some `τ`, this `τ` gives back the same `q̈` and `λ`.
///
/// Solved on the stack by the null-space method: with `h = M q̈ + n`, `λ = λ_p + P y`, where
/// `λ_p` solves the base rows `Jc_uᵀ λ = h_u` in the least-squares sense (the 6×6 normal
/// equations, `Jc_u` the base columns), `P` projects on the null space of `Jc_uᵀ` (for a
/// fixed base `λ_p = 0`, `P = I`), and `(P Jc_a Jc_aᵀ P + ε I) y = P Jc_a (h_a − Jc_aᵀ λ_p)`.
///
/// Fails if no constraint row moves an actuated joint, if the base rows cannot be balanced
/// (the constraints cannot support the desired base acceleration: a base wrench above 1e-9 of
/// `M q̈ + n` is left; e.g. a single point foot asked to hold the body's rotation), for
/// `UnactuatedBase` with `NV < 6`, or on a non-finite result.
pub fn contact_inverse_dynamics<T: Float, const NV: usize, const F: usize, const K: usize>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    v: &SVector<T, NV>,
    qdd: &SVector<T, NV>,
    constraints: &ConstraintSet<F, K>,
    actuation: Actuation,
) -> Result<ContactInverseDynamics<T, NV, K>, Error> {
    let fail = |what: String| {
        Err(Error::new(
            ErrorKind::Constraint,
            format!("contact_inverse_dynamics: {what}"),
        ))
    };
    let unactuated = match actuation {
        Actuation::Full => 0,
        Actuation::UnactuatedBase if NV < BASE => {
            return fail(format!("an unactuated base needs NV ≥ 6, got NV = {NV}"))
        }
        Actuation::UnactuatedBase => BASE,
    };
    let kin = constraints.kinematics(terms, v);
    let h = terms.mass_matrix * qdd + terms.nonlinear_effects;
    // The actuated columns of Jc and entries of h (the others zero).
    let jc_a = SMatrix::<T, K, NV>::from_fn(|i, k| {
        if k < unactuated {
            <T as Real>::zero()
        } else {
            kin.jacobian[(i, k)]
        }
    });
    let h_a = SVector::<T, NV>::from_fn(|k, _| {
        if k < unactuated {
            <T as Real>::zero()
        } else {
            h[k]
        }
    });
    // λ = λ_p + P y: λ_p the least-squares (minimum-norm) solution of the base rows
    // Jc_uᵀ λ = h_u, P the projector on the null space of Jc_uᵀ (for a fixed base λ_p = 0,
    // P = I), y minimising ‖h_a − Jc_aᵀ λ‖² + ε ‖λ‖².
    let (lambda_p, projector) = if unactuated == 0 {
        (SVector::<T, K>::zeros(), SMatrix::<T, K, K>::identity())
    } else {
        let jc_u = SMatrix::<T, K, BASE>::from_fn(|i, k| kin.jacobian[(i, k)]);
        let h_u = Vector6::from_fn(|k, _| h[k]);
        let normal: Matrix6<T> = jc_u.transpose() * jc_u;
        let delta = regularisation(normal.trace(), BASE);
        let Some(normal) = (normal + Matrix6::identity() * delta).cholesky() else {
            return fail(
                "the constraints take no part of the base wrench (or the state is not finite)"
                    .into(),
            );
        };
        let lambda_p = jc_u * normal.solve(&h_u);
        let projector = SMatrix::<T, K, K>::identity() - jc_u * normal.solve(&jc_u.transpose());
        (lambda_p, projector)
    };
    let gram = projector * jc_a * jc_a.transpose() * projector;
    let eps = regularisation((jc_a * jc_a.transpose()).trace(), K);
    let g = (gram + SMatrix::<T, K, K>::identity() * eps).cholesky();
    let Some(g) = g.filter(|_| eps > <T as Real>::zero()) else {
        return fail(
            "no constraint row moves an actuated joint (or the state is not finite)".into(),
        );
    };
    let y = g.solve(&(projector * jc_a * (h_a - jc_a.transpose() * lambda_p)));
    let lambda = lambda_p + projector * y;
    let mut tau = h - kin.jacobian.transpose() * lambda;
    let residual = (0..unactuated).fold(<T as Real>::zero(), |m, k| m.max(tau[k].abs()));
    let scale = h.amax().max(<T as Real>::one());
    if residual > <T as Real>::from_f64(BASE_RESIDUAL) * scale {
        return fail(format!(
            "the constraints cannot produce the desired q̈: a base wrench of {residual:?} \
             (entry of τ[0..6]) is left unbalanced, with ‖M q̈ + n‖∞ = {:?}",
            h.amax()
        ));
    }
    for k in 0..unactuated {
        tau[k] = <T as Real>::zero();
    }
    let constraint_error = kin.jacobian * qdd + kin.drift - kin.correction;
    finite(tau.iter().chain(lambda.iter()), "contact_inverse_dynamics")?;
    Ok(ContactInverseDynamics {
        tau,
        lambda,
        constraint_error,
    })
}

use alloc::string::String;
