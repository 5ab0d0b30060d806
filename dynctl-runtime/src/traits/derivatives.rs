//! [`DerivativeModel`]: the derivatives of the dynamics, for MPC, DDP/iLQR, LQR and
//! estimation.

use super::batched::batched;
use crate::nalgebra::{SMatrix, SVector};
use crate::RobotModel;

/// The partial derivatives of inverse and forward dynamics, `Ṁ` and `∂g/∂q`.
///
/// Derivatives are with respect to this crate's joint coordinates (a revolute or continuous
/// joint's angle, a prismatic joint's displacement): Pinocchio's `computeRNEADerivatives` and
/// `computeABADerivatives` in the tangent space. All matrices are N×N, entry (i, j) the
/// derivative of output i by input j.
///
/// Implemented by [`GenericModel`](crate::GenericModel) (dual numbers through the generic
/// algorithms) and by generated code (`derivatives = true`).
pub trait DerivativeModel<const N: usize>: RobotModel<N> {
    batched! {
        /// `(∂τ/∂q, ∂τ/∂q̇)` of [`inverse_dynamics`](RobotModel::inverse_dynamics) at
        /// `(q, q̇, q̈)`; `∂τ/∂q̈` is [`mass_matrix`](RobotModel::mass_matrix).
        #[allow(clippy::type_complexity)]
        fn inverse_dynamics_derivatives,
            inverse_dynamics_derivatives_batch,
            inverse_dynamics_derivatives_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
            qdd: SVector<T, N>,
        ) -> (SMatrix<T, N, N>, SMatrix<T, N, N>);

        /// `(∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ = M⁻¹)` of
        /// [`forward_dynamics`](RobotModel::forward_dynamics) at `(q, q̇, τ)`.
        #[allow(clippy::type_complexity)]
        fn forward_dynamics_derivatives,
            forward_dynamics_derivatives_batch,
            forward_dynamics_derivatives_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
            tau: SVector<T, N>,
        ) -> (SMatrix<T, N, N>, SMatrix<T, N, N>, SMatrix<T, N, N>);

        /// `Ṁ(q, q̇) = Σⱼ ∂M/∂qⱼ q̇ⱼ` (equal to `C + Cᵀ` with the Christoffel
        /// [`coriolis_matrix`](RobotModel::coriolis_matrix)).
        fn mass_matrix_dot, mass_matrix_dot_batch, mass_matrix_dot_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
        ) -> SMatrix<T, N, N>;

        /// `∂g/∂q` of the gravity effort [`gravity`](RobotModel::gravity).
        fn gravity_derivative, gravity_derivative_batch, gravity_derivative_batch_par(
            &self,
            q: SVector<T, N>,
        ) -> SMatrix<T, N, N>;
    }
}
