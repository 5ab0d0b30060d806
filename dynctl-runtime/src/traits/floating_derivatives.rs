//! [`FloatingDerivativeModel`]: the derivatives of the dynamics on a free-flying base, the
//! floating form of [`DerivativeModel`](crate::DerivativeModel).

use super::batched::batched;
use crate::nalgebra::{SMatrix, SVector};
use crate::FloatingModel;

/// The partial derivatives of inverse and forward dynamics, `Ṁ` and `∂g/∂q` of a
/// [`FloatingModel`], all NV×NV (entry (i, j) the derivative of output i by input j).
///
/// `∂/∂q` is in the free flyer's tangent space, as Pinocchio's `computeRNEADerivatives`,
/// `computeABADerivatives` and `computeGeneralizedGravityDerivatives` on a `JointModelFreeFlyer`
/// model: column k is `d/dε f(q ⊕ ε e_k)` at ε = 0 ([`FloatingModel::integrate`]; for the base,
/// a translation and a rotation increment in the base frame), so NV columns, not NQ.
///
/// Implemented by [`GenericFloatingModel`](crate::GenericFloatingModel) and by generated code
/// for a floating description with `derivatives = true`.
pub trait FloatingDerivativeModel<const NQ: usize, const NV: usize>: FloatingModel<NQ, NV> {
    batched! {
        /// `(∂τ/∂q, ∂τ/∂v)` of [`inverse_dynamics`](FloatingModel::inverse_dynamics) at
        /// `(q, v, a)`; `∂τ/∂a` is [`mass_matrix`](FloatingModel::mass_matrix).
        #[allow(clippy::type_complexity)]
        fn inverse_dynamics_derivatives,
            inverse_dynamics_derivatives_batch,
            inverse_dynamics_derivatives_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
            a: SVector<T, NV>,
        ) -> (SMatrix<T, NV, NV>, SMatrix<T, NV, NV>);

        /// `(∂a/∂q, ∂a/∂v, ∂a/∂τ = M⁻¹)` of
        /// [`forward_dynamics`](FloatingModel::forward_dynamics) at `(q, v, τ)`.
        #[allow(clippy::type_complexity)]
        fn forward_dynamics_derivatives,
            forward_dynamics_derivatives_batch,
            forward_dynamics_derivatives_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
            tau: SVector<T, NV>,
        ) -> (SMatrix<T, NV, NV>, SMatrix<T, NV, NV>, SMatrix<T, NV, NV>);

        /// `Ṁ(q, v) = d/dt M(q ⊕ v t)` at t = 0 (equal to `C + Cᵀ` with the Christoffel
        /// [`coriolis_matrix`](FloatingModel::coriolis_matrix)).
        fn mass_matrix_dot, mass_matrix_dot_batch, mass_matrix_dot_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
        ) -> SMatrix<T, NV, NV>;

        /// `∂g/∂q` of the gravity effort [`gravity`](FloatingModel::gravity), in the tangent
        /// space.
        fn gravity_derivative, gravity_derivative_batch, gravity_derivative_batch_par(
            &self,
            q: SVector<T, NQ>,
        ) -> SMatrix<T, NV, NV>;
    }
}
