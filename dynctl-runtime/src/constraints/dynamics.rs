//! [`constraint_dynamics`]: the forward dynamics of a robot held by constraints, Pinocchio's
//! `constraintDynamics`.

use super::kinematics::ConstraintKinematics;
use super::model::ConstraintSet;
use super::solve::{Convergence, Delassus, ProximalSettings, Schur};
use crate::nalgebra::SVector;
use crate::{Error, ErrorKind, Float, FramesDynamicsTerms};

/// The result of [`constraint_dynamics`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstraintDynamics<T: Float, const NV: usize, const K: usize> {
    /// `q̈` (`v̇`, NV entries).
    pub qdd: SVector<T, NV>,
    /// `λ`, the constraint forces on the robot (the rows of the [`ConstraintSet`], each in its
    /// reference frame: a force `[f]` for 3D, a wrench `[f; n]` at frame 1's origin for 6D,
    /// exerted on frame 1 by the world or by frame 2): `M q̈ + n = τ + Jcᵀ λ`. Pinocchio's
    /// `data.lambda_c`.
    pub lambda: SVector<T, K>,
    /// How the solve for `λ` ended.
    pub convergence: Convergence<T>,
}

/// `q̈` and `λ` of a robot at the state `(q, v)` of `terms` (its `frames_dynamics_terms(q, v)`:
/// a fixed-base [`FramesModel`](crate::FramesModel) or a
/// [`FloatingFramesModel`](crate::FloatingFramesModel)) under the efforts `tau` and the
/// `constraints`: the solution of
///
/// ```text
/// [ M   Jcᵀ ] [  q̈ ]   [ τ − n              ]
/// [ Jc  0   ] [ −λ ] = [ −γ − Kp e − Kd Jc v ]
/// ```
///
/// with `Jc`, `γ` and the Baumgarte terms of [`ConstraintSet::kinematics`]: with `M`'s
/// tree-sparse factor `M = Lᵀ D_M L` (Featherstone's LTDL, found from `M`'s zeros: a joint
/// couples only to its ancestors), `q̈_free = M⁻¹ (τ − n)`, the Delassus matrix
/// `D = Jc M⁻¹ Jcᵀ = (Jc L⁻¹) D_M⁻¹ (Jc L⁻¹)ᵀ` and
/// `D λ = −γ − Kp e − Kd Jc v − Jc q̈_free` solved by `settings` (exactly for `mu = 0`, by
/// proximal iterations otherwise), then `q̈ = q̈_free + M⁻¹ Jcᵀ λ`. Allocation-free.
///
/// Fails (never a NaN) if `M` is not positive definite, if `D` is singular with `mu = 0`
/// (redundant constraints: a closed planar loop, a foot held twice), if the proximal
/// iterations do not reach the accuracy (constraints that cannot be satisfied), or if the
/// result is not finite.
///
/// ```
/// use dynctl_runtime::constraints::{constraint_dynamics, ConstraintSet, ContactType};
/// use dynctl_runtime::constraints::{ProximalSettings, ReferenceFrame, RigidConstraintModel};
/// use dynctl_runtime::nalgebra::SVector;
/// use dynctl_runtime::{FramesModel, GenericModel};
///
/// // The planar arm's tip pinned to the world: it cannot fall.
/// let model = dynctl_runtime::model::examples::planar_2r();
/// let arm = GenericModel::<2>::new(model, None)?.with_frames(["tip"])?;
/// let tip = arm.frame_id("tip").expect("a frame");
/// let pin = RigidConstraintModel::to_world(ContactType::Contact3D, tip, ReferenceFrame::Local);
/// let set = ConstraintSet::<1, 3>::new([pin])?;
/// let (q, v) = (SVector::from([0.3, 0.4]), SVector::zeros());
/// let terms = arm.frames_dynamics_terms(&q, &v);
/// # let settings = ProximalSettings::new(1e-9, 50, 1e-12)?;
/// // The pinned planar arm's out-of-plane row is redundant: damp it.
/// let out = constraint_dynamics(&terms, &v, &SVector::zeros(), &set, &settings)?;
/// assert!(out.qdd.norm() < 1e-6);
/// # Ok::<(), dynctl_runtime::Error>(())
/// ```
pub fn constraint_dynamics<T: Float, const NV: usize, const F: usize, const K: usize>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    v: &SVector<T, NV>,
    tau: &SVector<T, NV>,
    constraints: &ConstraintSet<F, K>,
    settings: &ProximalSettings,
) -> Result<ConstraintDynamics<T, NV, K>, Error> {
    forward(terms, (v, tau), constraints, settings, |_| ()).map(|(out, ())| out)
}

/// [`constraint_dynamics`] with the factors it used (`M`'s, `M⁻¹ Jcᵀ`, `D` and the factor of
/// `D + μ I`), which its derivatives reuse.
pub(crate) fn solve<T: Float, const NV: usize, const F: usize, const K: usize>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    v: &SVector<T, NV>,
    tau: &SVector<T, NV>,
    constraints: &ConstraintSet<F, K>,
    settings: &ProximalSettings,
) -> Result<(ConstraintDynamics<T, NV, K>, Delassus<T, NV, K>), Error> {
    forward(terms, (v, tau), constraints, settings, |schur| {
        schur.to_delassus(settings.mu())
    })
}

/// [`constraint_dynamics`], and what `keep` makes of its [`Schur`] factors (formed in place,
/// nothing of them moved): with
/// `u = D_M⁻¹ L⁻ᵀ (τ − n)`, `Jc q̈_free = Y u` and `q̈ = L⁻¹ (u + D_M⁻¹ Yᵀ λ)` (`Y = Jc L⁻¹`):
/// two sparse triangular solves, no `M⁻¹ Jcᵀ`.
#[inline]
fn forward<T: Float, const NV: usize, const F: usize, const K: usize, R>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    (v, tau): (&SVector<T, NV>, &SVector<T, NV>),
    constraints: &ConstraintSet<F, K>,
    settings: &ProximalSettings,
    keep: impl FnOnce(&Schur<T, NV, K>) -> R,
) -> Result<(ConstraintDynamics<T, NV, K>, R), Error> {
    let mut kin = ConstraintKinematics::zeros();
    constraints.kinematics_into(terms, v, &mut kin);
    let mut schur = Schur::unformed(&terms.mass_matrix, &kin.jacobian);
    schur.form()?;
    let mut qdd = tau - terms.nonlinear_effects;
    let b = kin.correction - kin.drift - schur.project(&mut qdd);
    let (lambda, convergence) = schur.solve_lambda(&b, settings)?;
    schur.lift(&mut qdd, &lambda);
    finite(qdd.iter().chain(lambda.iter()), "constraint_dynamics")?;
    let out = ConstraintDynamics {
        qdd,
        lambda,
        convergence,
    };
    Ok((out, keep(&schur)))
}

/// Fails unless every value is finite (a non-finite state or effort).
pub(crate) fn finite<'a, T: Float>(
    values: impl IntoIterator<Item = &'a T>,
    what: &str,
) -> Result<(), Error> {
    if values.into_iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Error::new(
            ErrorKind::Constraint,
            alloc::format!(
                "{what}: the result is not finite (a non-finite state, effort or model)"
            ),
        ))
    }
}
