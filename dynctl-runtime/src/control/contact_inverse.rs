//! [`ContactInverseDynamicsControl`]: the cheap whole-body law, the tasks' least squares under
//! the stance constraints, then [`contact_inverse_dynamics`] for `τ` and `λ` (no friction
//! cones, no torque limits: for those, the `wbc` feature's `WholeBodyQp`).

use super::whole_body::{check_floating, control_error, task_least_squares};
use super::whole_body::{TaskWeights, WholeBodyCommand, WholeBodyController, WholeBodyGains};
use super::whole_body::{WholeBodyReference, WholeBodyState};
use crate::constraints::{contact_inverse_dynamics, Actuation, Anchor, ConstraintSet};
use crate::constraints::{ContactType, ReferenceFrame};
use crate::nalgebra::{SMatrix, Vector3};
use crate::Error;
use alloc::format;

/// `δ` added to the diagonal of `Jc H⁻¹ Jcᵀ`, relative to its mean diagonal entry: a stance
/// whose rows are redundant still gives the minimum-norm multiplier, and `δ` is far below the
/// accelerations' resolution elsewhere.
const SCHUR_REGULARISATION: f64 = 1e-12;

/// The unconstrained contact-consistent inverse dynamics as a whole-body law: `q̈` minimises
/// the tasks' `Σ wᵢ ‖Aᵢ q̈ − bᵢ‖² + ε ‖q̈‖²` subject to the stance `Jc q̈ = −γ + (Baumgarte
/// target)` (the [`ConstraintSet`]'s rows: an equality-constrained least squares, solved
/// through `H = Σ wᵢ AᵢᵀAᵢ + ε I` and the Schur complement `Jc H⁻¹ Jcᵀ`), then `τ` and `λ`
/// from [`contact_inverse_dynamics`] (least joint effort, the base unactuated). The contact
/// forces are whatever the base's balance needs: no friction cone, no unilaterality, no
/// torque limit (the whole-body QP adds them). Allocation-free, on the stack.
///
/// The stance is the constraint set, fixed at construction (one law per stance: a robot that
/// lifts a foot switches to the law built for the feet that stay); the reference's
/// [`FootTask::Swing`](super::FootTask::Swing) entries are the swing feet's tasks and a [`FootTask::Stance`](super::FootTask::Stance) entry
/// adds no task.
#[derive(Clone, Debug)]
pub struct ContactInverseDynamicsControl<const F: usize, const K: usize> {
    stance: ConstraintSet<F, K>,
    gains: WholeBodyGains,
    weights: TaskWeights,
    /// The frame each 3-row block of `λ` belongs to.
    frames: [usize; K],
}

impl<const F: usize, const K: usize> ContactInverseDynamicsControl<F, K> {
    /// The law holding the feet of `stance` (each a [`ContactType::Contact3D`] to the world in
    /// [`ReferenceFrame::LocalWorldAligned`], so `λ` is the feet's forces in world axes), with
    /// `gains` and `weights`. Fails, naming the value, on a gain or weight
    /// [`WholeBodyGains::validated`] or [`TaskWeights::validated`] refuses, or on a constraint
    /// of another kind.
    pub fn new(
        stance: ConstraintSet<F, K>,
        gains: WholeBodyGains,
        weights: TaskWeights,
    ) -> Result<Self, Error> {
        let gains = gains.validated()?;
        let weights = weights.validated()?;
        let mut frames = [0; K];
        for (i, c) in stance.constraints().iter().enumerate() {
            let point = c.kind() == ContactType::Contact3D
                && c.reference() == ReferenceFrame::LocalWorldAligned
                && matches!(c.anchor(), Anchor::World(_));
            if !point {
                return Err(control_error(format!(
                    "contact inverse dynamics: stance constraint {i} must be a 3D contact to \
                     the world in LocalWorldAligned axes, got {:?} in {:?}",
                    c.kind(),
                    c.reference()
                )));
            }
            frames[3 * i..3 * i + 3].fill(c.frame().0.index());
        }
        Ok(ContactInverseDynamicsControl {
            stance,
            gains,
            weights,
            frames,
        })
    }

    /// The stance this law holds.
    pub fn stance(&self) -> &ConstraintSet<F, K> {
        &self.stance
    }
}

impl<const NQ: usize, const NV: usize, const F: usize, const K: usize>
    WholeBodyController<NQ, NV, F> for ContactInverseDynamicsControl<F, K>
{
    /// Fails if the model is not a floating base, if the tasks' `H` or the stance's Schur
    /// complement is not positive definite (a non-finite state), or where
    /// [`contact_inverse_dynamics`] does (a stance that cannot balance the base).
    fn control(
        &mut self,
        state: &WholeBodyState<NQ, NV, F>,
        reference: &WholeBodyReference<NQ, F>,
    ) -> Result<WholeBodyCommand<NV, F>, Error> {
        check_floating::<NQ, NV>("contact inverse dynamics")?;
        let ls = task_least_squares(state, reference, &self.gains, &self.weights, false);
        let kin = self.stance.kinematics(&state.terms, &state.v);
        let not_definite = || {
            control_error(format!(
                "contact inverse dynamics: the tasks' least squares is not positive definite \
                 (a non-finite state or reference; ‖H‖∞ = {:?})",
                ls.hessian.amax()
            ))
        };
        let h = ls.hessian.cholesky().ok_or_else(not_definite)?;
        // min q̈ᵀHq̈ − 2gᵀq̈ s.t. Jc q̈ = r: q̈ = H⁻¹(g − Jcᵀν), (Jc H⁻¹ Jcᵀ) ν = Jc H⁻¹ g − r.
        let r = kin.correction - kin.drift;
        let hinv_jt = h.solve(&kin.jacobian.transpose());
        let free = h.solve(&ls.gradient);
        let schur = kin.jacobian * hinv_jt;
        let delta = SCHUR_REGULARISATION * schur.trace() / K.max(1) as f64;
        let schur = (schur + SMatrix::<f64, K, K>::identity() * delta)
            .cholesky()
            .ok_or_else(not_definite)?;
        let nu = schur.solve(&(kin.jacobian * free - r));
        let qdd = free - hinv_jt * nu;
        let id = contact_inverse_dynamics(
            &state.terms,
            &state.v,
            &qdd,
            &self.stance,
            Actuation::UnactuatedBase,
        )?;
        let mut forces = [Vector3::zeros(); F];
        for (i, &k) in self.frames.iter().enumerate() {
            forces[k][i % 3] = id.lambda[i];
        }
        Ok(WholeBodyCommand {
            tau: id.tau,
            qdd,
            forces,
        })
    }
}
