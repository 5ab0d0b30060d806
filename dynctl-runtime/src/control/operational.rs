//! Operational-space dynamics (Khatib): the task-space inertia `Λ = M_μ`, the dynamically
//! consistent inverse `J̄`, the task-space bias `n_μ`, and the law built on them.

use super::linalg::{head, rows};
use super::task::{task_state, NullSpacePosture, TaskDim};
use super::{Controller, DampedPseudoInverse, PdGains, TaskReference};
use crate::nalgebra::{SMatrix, SVector};
use crate::{DynamicsTerms, RobotModel};

/// The operational-space quantities of a `D`-dimensional task at one configuration.
///
/// With `M = M(q)` and the task Jacobian `J` (`D×N`, full row rank):
/// - `Λ = M_μ = (J M⁻¹ Jᵀ)⁻¹`, the inertia the task "feels" (for a square invertible `J`,
///   `Λ = J⁻ᵀ M J⁻¹`);
/// - `J̄ = M⁻¹ Jᵀ Λ`, the dynamically consistent (inertia-weighted) right inverse of `J`:
///   `J J̄ = I`, and a joint torque `Nᵀ τ₀ = (I − Jᵀ J̄ᵀ) τ₀` produces no task acceleration,
///   `J M⁻¹ Nᵀ τ₀ = 0` (Khatib 1987);
/// - [`bias`](Self::bias): `n_μ = J̄ᵀ n − Λ J̇q̇` (for a square `J`, `J⁻ᵀ n − M_μ J̇q̇`),
///   so that the task dynamics read `Λ ẍ + n_μ = F` under `τ = Jᵀ F`.
///
/// Near a singularity of the task `Λ⁻¹ = J M⁻¹ Jᵀ` loses rank; `Λ` is then computed as
/// `(J M⁻¹ Jᵀ + λ² μ I)⁻¹`: the damping `λ²` of [`DampedPseudoInverse`] is decided by the
/// Jacobian's smallest singular value (`σ_min(J) < ε`, a kinematic property: the switch does
/// not depend on the mass unit) and carried into the unit of `J M⁻¹ Jᵀ` (1/kg) by
/// `μ = tr(J M⁻¹ Jᵀ) / tr(J Jᵀ)`. Zero away from singularities, so the identities above hold
/// exactly there for any mass (grams or tonnes), and `Λ` scales with the mass everywhere
/// (`M → kM` gives `Λ → kΛ`). Allocation-free.
///
/// ```
/// use dynctl_runtime::control::{DampedPseudoInverse, OperationalSpace};
/// use dynctl_runtime::nalgebra::{Matrix2, Matrix2x3, Matrix3, Vector3};
/// let m = Matrix3::new(2.0, 0.3, 0.1, 0.3, 1.0, 0.2, 0.1, 0.2, 0.5);
/// let j = Matrix2x3::new(1.0, 0.5, 0.2, 0.0, 1.0, 0.7);
/// let os = OperationalSpace::new(&m, &j, &DampedPseudoInverse::default()).unwrap();
/// let lambda_inv = j * m.try_inverse().unwrap() * j.transpose();
/// assert!((os.inertia * lambda_inv - Matrix2::identity()).norm() < 1e-12);
/// assert!((j * os.inverse - Matrix2::identity()).norm() < 1e-12); // J J̄ = I
/// // A null-space torque accelerates no task coordinate: J M⁻¹ Nᵀ τ₀ = 0.
/// let tau0 = Vector3::new(1.0, -2.0, 0.5);
/// let a = j * m.try_inverse().unwrap() * os.null_space_torque(&tau0);
/// assert!(a.norm() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OperationalSpace<const D: usize, const N: usize> {
    /// The task Jacobian `J` (`D×N`).
    pub jacobian: SMatrix<f64, D, N>,
    /// `Λ = M_μ = (J M⁻¹ Jᵀ)⁻¹` (`D×D`, symmetric positive definite).
    pub inertia: SMatrix<f64, D, D>,
    /// `J̄ = M⁻¹ Jᵀ Λ` (`N×D`).
    pub inverse: SMatrix<f64, N, D>,
}

impl<const D: usize, const N: usize> OperationalSpace<D, N> {
    /// The quantities for the mass matrix `m` (`N×N`, symmetric positive definite) and the
    /// task Jacobian `j` (`D×N`), damped near singularities by `damping`. `None` when `m` is
    /// not positive definite or the input is not finite.
    pub fn new(
        m: &SMatrix<f64, N, N>,
        j: &SMatrix<f64, D, N>,
        damping: &DampedPseudoInverse,
    ) -> Option<Self> {
        let m_inv_jt = m.cholesky()?.solve(&j.transpose()); // M⁻¹ Jᵀ
                                                            // (J M⁻¹ Jᵀ + λ²μ I)⁻¹, the damping decided by σ_min(J)
        let lambda = damping.damped_weighted_gram_inverse(j, &(j * m_inv_jt))?;
        Some(OperationalSpace {
            jacobian: *j,
            inertia: lambda,
            inverse: m_inv_jt * lambda,
        })
    }

    /// The quantities of the first `D` rows of the tip Jacobian in `terms` (`D = 3`: the tip
    /// position, `D = 6`: the full pose).
    pub fn from_terms(
        terms: &DynamicsTerms<f64, N>,
        damping: &DampedPseudoInverse,
    ) -> Option<Self> {
        Self::new(&terms.mass_matrix, &rows::<D, N>(&terms.jacobian), damping)
    }

    /// The task-space bias `n_μ = J̄ᵀ n − Λ J̇q̇` for the joint-space nonlinear effects `n`
    /// (`N`) and the task's `J̇q̇` (`D`).
    pub fn bias(&self, n: &SVector<f64, N>, jdot_qdot: &SVector<f64, D>) -> SVector<f64, D> {
        self.inverse.transpose() * n - self.inertia * jdot_qdot
    }

    /// The null-space torque `Nᵀ τ₀ = (I − Jᵀ J̄ᵀ) τ₀`: the part of `τ₀` that accelerates no
    /// task coordinate.
    pub fn null_space_torque(&self, tau0: &SVector<f64, N>) -> SVector<f64, N> {
        tau0 - self.jacobian.transpose() * (self.inverse.transpose() * tau0)
    }

    /// The null-space acceleration `N̄ u = (I − J̄ J) u`: the part of `u` the task does not
    /// see (`J N̄ u = 0`), orthogonal to the task's directions in the metric of `M`.
    pub fn null_space_acceleration(&self, u: &SVector<f64, N>) -> SVector<f64, N> {
        u - self.inverse * (self.jacobian * u)
    }
}

/// The operational-space formulation of task-space computed torque, as the lecture writes it:
///
/// `F = M_μ (μ̈_d + Γ₁ ė + Γ₂ e) + n_μ`, `τ = Jᵀ F + Nᵀ τ₀`,
///
/// with `M_μ = Λ` and `n_μ` from [`OperationalSpace`] (`M_μ = J⁻ᵀ M J⁻¹` and
/// `n_μ = J⁻ᵀ n − M_μ J̇q̇` for a square `J`), the task error `e = ẽ` of
/// [`task_error`](super::task_error), `ė = ẋ_d − J q̇`, `Γ₁ = K_d`, `Γ₂ = K_p`, and the
/// optional posture of a redundant arm through the dynamically consistent projector
/// `Nᵀ = I − Jᵀ J̄ᵀ`: `τ₀ = K_p (q_rest − q) − K_d q̇ + n` with the posture stiffness and
/// damping of [`NullSpacePosture`] (N·m/rad: scale them by the inertia, [`PdGains::scaled`])
/// and the nonlinear effects compensated in the null space too.
///
/// Stability: on a perfect model `M q̈ + n = τ` gives `J q̈ = J M⁻¹ Jᵀ F − J M⁻¹ n` (the
/// posture term drops out, `J M⁻¹ Nᵀ = 0`), so `ẍ = J q̈ + J̇q̇ = μ̈_d + Γ₁ ė + Γ₂ e`: the task
/// error obeys `ë + Γ₁ ė + Γ₂ e = 0` (exactly for the position, to first order in the
/// orientation error as in [`TaskComputedTorque`](super::TaskComputedTorque)) whatever the
/// posture does. The joint acceleration is `q̈ = J̄(ẍ − J̇q̇) + M⁻¹ Nᵀ (K_p (q_rest − q) − K_d q̇)`:
/// in the directions the task leaves free the posture is a spring–damper, at rest where
/// `Nᵀ K_p (q_rest − q) = 0`, i.e. where `K_p (q_rest − q)` lies in the range of `Jᵀ` — the
/// configuration closest to `q_rest` (in the metric `K_p`) that the task allows. Without a
/// posture nothing damps the self-motion of a redundant arm: give one (`K_p = 0` damps
/// only). For a square `J` the law collapses to `τ = M J⁻¹ (μ̈_d + Γ₁ ė + Γ₂ e − J̇q̇) + n`.
///
/// Non-finite states (a NaN joint position makes `M` unfactorable) give NaN efforts, never a
/// panic.
#[derive(Clone, Debug, PartialEq)]
pub struct OperationalSpaceControl<R, const N: usize, const D: usize> {
    /// The controller's model of the robot.
    pub model: R,
    /// `Γ₂ = K_p`, `Γ₁ = K_d` per task axis (per unit task inertia).
    pub gains: PdGains<D>,
    /// The posture for the redundant directions, if any.
    pub posture: Option<NullSpacePosture<N>>,
    /// The damping of `Λ` near singularities.
    pub damping: DampedPseudoInverse,
}

impl<R, const N: usize, const D: usize> OperationalSpaceControl<R, N, D> {
    /// The law on `model` with `gains`, no posture.
    pub fn new(model: R, gains: PdGains<D>) -> Self {
        let () = TaskDim::<D>::VALID;
        OperationalSpaceControl {
            model,
            gains,
            posture: None,
            damping: Default::default(),
        }
    }

    /// The same law with a null-space posture.
    pub fn with_posture(mut self, posture: NullSpacePosture<N>) -> Self {
        self.posture = Some(posture);
        self
    }
}

impl<R: RobotModel<N>, const N: usize, const D: usize> Controller<N>
    for OperationalSpaceControl<R, N, D>
{
    type Reference = TaskReference;

    fn torque(
        &mut self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        r: &TaskReference,
    ) -> SVector<f64, N> {
        let terms = self.model.dynamics_terms(q, qd);
        let Some(os) = OperationalSpace::<D, N>::from_terms(&terms, &self.damping) else {
            return SVector::repeat(f64::NAN); // a model whose M is not positive definite
        };
        let s = task_state::<D, N>(r, &terms.tip_pose, &terms.jacobian, qd);
        let a = s.acc_d + self.gains.kd.component_mul(&s.ed) + self.gains.kp.component_mul(&s.e);
        let mu = os.bias(
            &terms.nonlinear_effects,
            &head::<D>(&terms.jacobian_dot_qdot),
        );
        let f = os.inertia * a + mu;
        let mut tau = os.jacobian.transpose() * f;
        if let Some(p) = &self.posture {
            let tau0 = p.command(q, qd) + terms.nonlinear_effects;
            tau += os.null_space_torque(&tau0);
        }
        tau
    }
}
