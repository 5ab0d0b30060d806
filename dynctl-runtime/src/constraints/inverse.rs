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
/// Solved on the stack: `G = Jc_a Jc_aᵀ + ε I`, and for a floating base the Lagrange
/// multiplier `ν` of the base rows `Jc_uᵀ λ = (M q̈ + n)_u` from the 6×6
/// `Jc_uᵀ G⁻¹ Jc_u ν = Jc_uᵀ G⁻¹ Jc_a h_a − h_u`, then `λ = G⁻¹ (Jc_a h_a − Jc_u ν)`.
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
    let gram = jc_a * jc_a.transpose();
    let eps = <T as Real>::from_f64(FORCE_REGULARISATION) * gram.trace()
        / <T as Real>::from_f64(K as f64);
    let g = (gram + SMatrix::<T, K, K>::identity() * eps).cholesky();
    let Some(g) = g.filter(|_| eps > <T as Real>::zero()) else {
        return fail(
            "no constraint row moves an actuated joint (or the state is not finite)".into(),
        );
    };
    let rhs = jc_a * h_a;
    let lambda = if unactuated == 0 {
        g.solve(&rhs)
    } else {
        let jc_u = SMatrix::<T, K, BASE>::from_fn(|i, k| kin.jacobian[(i, k)]);
        let h_u = Vector6::from_fn(|k, _| h[k]);
        let ginv_ju = g.solve(&jc_u);
        let ginv_rhs = g.solve(&rhs);
        let s: Matrix6<T> = jc_u.transpose() * ginv_ju;
        let delta = <T as Real>::from_f64(FORCE_REGULARISATION) * s.trace()
            / <T as Real>::from_f64(BASE as f64);
        let s = (s + Matrix6::identity() * delta).cholesky();
        let Some(s) = s else {
            return fail(
                "the constraints take no part of the base wrench (or the state is not finite)"
                    .into(),
            );
        };
        let nu = s.solve(&(jc_u.transpose() * ginv_rhs - h_u));
        ginv_rhs - ginv_ju * nu
    };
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
