//! [`impulse_dynamics`]: the velocity jump at a touchdown, Pinocchio's `impulseDynamics`.

use super::dynamics::finite;
use super::model::ConstraintSet;
use super::solve::{Convergence, ProximalSettings, Schur};
use crate::nalgebra::SVector;
use crate::Real;
use crate::{Error, ErrorKind, Float, FramesDynamicsTerms};
use alloc::format;

/// The result of [`impulse_dynamics`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpulseDynamics<T: Float, const NV: usize, const K: usize> {
    /// `v⁺`, the velocity just after the impact.
    pub v_after: SVector<T, NV>,
    /// The impulses on the robot (N·s; the layout and frames of
    /// [`ConstraintDynamics::lambda`](super::ConstraintDynamics::lambda)):
    /// `M (v⁺ − v) = Jcᵀ Λ`. Pinocchio's `data.impulse_c`.
    pub impulse: SVector<T, K>,
    /// How the solve for `Λ` ended.
    pub convergence: Convergence<T>,
}

/// The velocity `v⁺` after an impact at which the `constraints` become active, and the
/// impulse `Λ`, from the velocity `v_before` at the configuration of `terms` (only its poses,
/// Jacobians and `M` are used), with the restitution coefficient `restitution` `e ∈ [0, 1]`:
///
/// ```text
/// M (v⁺ − v) = Jcᵀ Λ,   Jc v⁺ = −e Jc v
/// ```
///
/// (`e = 0`: a plastic impact, the constraint velocity vanishes; `e = 1`: an elastic one, it
/// reverses), solved as [`constraint_dynamics`](super::constraint_dynamics) solves for `λ`:
/// `D Λ = −(1 + e) Jc v`. Pinocchio's `impulseDynamics`, whose constraint velocity is frame 1's
/// alone; here it is `Jc v`, the same for a contact with the world and the relative velocity
/// for a loop closure. Fails as `constraint_dynamics` does, or if `e` is outside `[0, 1]`.
pub fn impulse_dynamics<T: Float, const NV: usize, const F: usize, const K: usize>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    v_before: &SVector<T, NV>,
    constraints: &ConstraintSet<F, K>,
    restitution: f64,
    settings: &ProximalSettings,
) -> Result<ImpulseDynamics<T, NV, K>, Error> {
    if !(0.0..=1.0).contains(&restitution) {
        return Err(Error::new(
            ErrorKind::Constraint,
            format!("impulse_dynamics: the restitution coefficient must be in [0, 1], got {restitution}"),
        ));
    }
    let kin = constraints.kinematics(terms, v_before);
    let mut schur = Schur::unformed(&terms.mass_matrix, &kin.jacobian);
    schur.form()?;
    let b = kin.velocity * -<T as Real>::from_f64(1.0 + restitution);
    let (impulse, convergence) = schur.solve_lambda(&b, settings)?;
    let mut v_after = SVector::zeros();
    schur.lift(&mut v_after, &impulse);
    v_after += v_before;
    finite(v_after.iter().chain(impulse.iter()), "impulse_dynamics")?;
    Ok(ImpulseDynamics {
        v_after,
        impulse,
        convergence,
    })
}
