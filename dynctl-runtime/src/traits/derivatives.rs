//! [`DerivativeModel`] and its floating form [`FloatingDerivativeModel`]: the derivatives of
//! the dynamics, for MPC, DDP/iLQR, LQR and estimation. Both traits come from one declaration
//! of their rows (`derivative_model!`), so that the two bases keep the same functions.

use super::batched::batched;
use crate::nalgebra::{SMatrix, SVector};
use crate::{FloatingModel, RobotModel};

/// Declares a derivative trait `$name` over the model trait `$base`: its rows over the
/// configuration's size `$nq` and the velocity's `$nv` (both `N` on a fixed base), the
/// velocity and acceleration arguments named `$v`, `$a` (`$vs`, `$as` in the docs); `$mdot`
/// defines `Ṁ` and `$tangent` ends the doc of `∂g/∂q`.
macro_rules! derivative_model {
    ($(#[$doc:meta])* $name:ident<$(const $g:ident: usize),+>: $base:ident<$($bg:ident),+>;
        sizes: $nq:ident, $nv:ident; velocity: $v:ident $vs:literal, $a:ident $as:literal;
        mdot: $mdot:literal; tangent: $tangent:literal;) => {
        $(#[$doc])*
        pub trait $name<$(const $g: usize),+>: $base<$($bg),+> {
            batched! {
                #[doc = concat!(
                    "`(∂τ/∂q, ∂τ/∂", $vs, ")` of [`inverse_dynamics`](", stringify!($base),
                    "::inverse_dynamics) at `(q, ", $vs, ", ", $as, ")`; `∂τ/∂", $as,
                    "` is [`mass_matrix`](", stringify!($base), "::mass_matrix)."
                )]
                #[allow(clippy::type_complexity)]
                fn inverse_dynamics_derivatives,
                    inverse_dynamics_derivatives_batch,
                    inverse_dynamics_derivatives_batch_par(
                    &self,
                    q: SVector<T, $nq>,
                    $v: SVector<T, $nv>,
                    $a: SVector<T, $nv>,
                ) -> (SMatrix<T, $nv, $nv>, SMatrix<T, $nv, $nv>);

                #[doc = concat!(
                    "`(∂", $as, "/∂q, ∂", $as, "/∂", $vs, ", ∂", $as, "/∂τ = M⁻¹)` of ",
                    "[`forward_dynamics`](", stringify!($base), "::forward_dynamics) at `(q, ",
                    $vs, ", τ)`."
                )]
                #[allow(clippy::type_complexity)]
                fn forward_dynamics_derivatives,
                    forward_dynamics_derivatives_batch,
                    forward_dynamics_derivatives_batch_par(
                    &self,
                    q: SVector<T, $nq>,
                    $v: SVector<T, $nv>,
                    tau: SVector<T, $nv>,
                ) -> (SMatrix<T, $nv, $nv>, SMatrix<T, $nv, $nv>, SMatrix<T, $nv, $nv>);

                #[doc = concat!(
                    $mdot, " (equal to `C + Cᵀ` with the Christoffel [`coriolis_matrix`](",
                    stringify!($base), "::coriolis_matrix))."
                )]
                fn mass_matrix_dot, mass_matrix_dot_batch, mass_matrix_dot_batch_par(
                    &self,
                    q: SVector<T, $nq>,
                    $v: SVector<T, $nv>,
                ) -> SMatrix<T, $nv, $nv>;

                #[doc = concat!(
                    "`∂g/∂q` of the gravity effort [`gravity`](", stringify!($base), "::gravity)",
                    $tangent, "."
                )]
                fn gravity_derivative, gravity_derivative_batch, gravity_derivative_batch_par(
                    &self,
                    q: SVector<T, $nq>,
                ) -> SMatrix<T, $nv, $nv>;
            }
        }
    };
}

derivative_model! {
    /// The partial derivatives of inverse and forward dynamics, `Ṁ` and `∂g/∂q`.
    ///
    /// Derivatives are with respect to this crate's joint coordinates (a revolute or
    /// continuous joint's angle, a prismatic joint's displacement): Pinocchio's
    /// `computeRNEADerivatives` and `computeABADerivatives` in the tangent space. All matrices
    /// are N×N, entry (i, j) the derivative of output i by input j.
    ///
    /// Implemented by [`GenericModel`](crate::GenericModel) (dual numbers through the generic
    /// algorithms) and by generated code (`derivatives = true`).
    DerivativeModel<const N: usize>: RobotModel<N>;
    sizes: N, N;
    velocity: qd "q̇", qdd "q̈";
    mdot: "`Ṁ(q, q̇) = Σⱼ ∂M/∂qⱼ q̇ⱼ`";
    tangent: "";
}

derivative_model! {
    /// The partial derivatives of inverse and forward dynamics, `Ṁ` and `∂g/∂q` of a
    /// [`FloatingModel`], all NV×NV (entry (i, j) the derivative of output i by input j): the
    /// floating form of [`DerivativeModel`].
    ///
    /// `∂/∂q` is in the free flyer's tangent space, as Pinocchio's `computeRNEADerivatives`,
    /// `computeABADerivatives` and `computeGeneralizedGravityDerivatives` on a
    /// `JointModelFreeFlyer` model: column k is `d/dε f(q ⊕ ε e_k)` at ε = 0
    /// ([`FloatingModel::integrate`]; for the base, a translation and a rotation increment in
    /// the base frame), so NV columns, not NQ.
    ///
    /// Implemented by [`GenericFloatingModel`](crate::GenericFloatingModel) and by generated
    /// code for a floating description with `derivatives = true`.
    FloatingDerivativeModel<const NQ: usize, const NV: usize>: FloatingModel<NQ, NV>;
    sizes: NQ, NV;
    velocity: v "v", a "a";
    mdot: "`Ṁ(q, v) = d/dt M(q ⊕ v t)` at t = 0";
    tangent: ", in the tangent space";
}
