//! [`FloatingRegressorModel`], [`FloatingBaseRegressorModel`] and [`FloatingParameterModel`]:
//! the regressor and run-time-parameter groups on a free-flying base (the floating forms of
//! [`RegressorModel`](crate::RegressorModel), [`BaseRegressorModel`](crate::BaseRegressorModel)
//! and [`ParameterModel`](crate::ParameterModel)).

use super::batched::batched;
use crate::model::Actuator;
use crate::nalgebra::{SMatrix, SVector};
use crate::FloatingModel;

/// The dynamics of a [`FloatingModel`] written linearly in the inertial parameters:
/// `τ = Y(q, v, a) π`, NV × P with `P = 10 (n + 1)`: the free-flying base body's ten parameters
/// first, then ten per joint's body in joint order (Pinocchio's `computeJointTorqueRegressor`
/// on a `JointModelFreeFlyer` model, whose `model.inertias[1]` is the base). The layout per body
/// and the standard names are [`RegressorModel`](crate::RegressorModel)'s, the base being body
/// 0 (`m0 MX0 … ZZ0`, [`standard_names`](crate::algorithms::base_parameters::standard_names)).
/// The rows are `τ`'s: the base wrench `[f; n]` in the base frame, then the joints.
///
/// The armature is not an inertial parameter: with one, `inverse_dynamics = Y π + I_a a`.
pub trait FloatingRegressorModel<const NQ: usize, const NV: usize, const P: usize>:
    FloatingModel<NQ, NV>
{
    /// The nominal π of the description (the base body's ten first).
    fn parameters(&self) -> SVector<f64, P>;

    batched! {
        /// The joint-torque regressor `Y(q, v, a)`, NV × P, with `Y π = τ` (without the
        /// armature term).
        fn regressor, regressor_batch, regressor_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
            a: SVector<T, NV>,
        ) -> SMatrix<T, NV, P>;

        /// The Slotine–Li regressor `Y_r(q, v, v_r, a_r)`, NV × P, with
        /// `Y_r π = M(q) a_r + C(q, v) v_r + g(q)`, `C` the Christoffel matrix of
        /// [`FloatingModel::coriolis_matrix`].
        fn regressor_reference, regressor_reference_batch, regressor_reference_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
            v_r: SVector<T, NV>,
            a_r: SVector<T, NV>,
        ) -> SMatrix<T, NV, P>;
    }

    /// Each joint's armature and friction coefficients, as described (`NV − 6` of them, in
    /// joint order; the base has none).
    fn actuators(&self) -> impl ExactSizeIterator<Item = Actuator>;
}

/// The dynamics of a [`FloatingModel`] in its base (identifiable) parameters `π_b = K π`, B of
/// them: `τ = Y_b(q, v, a) π_b` (see [`BaseRegressorModel`](crate::BaseRegressorModel); the
/// standard parameters are [`FloatingRegressorModel`]'s, the base body's included).
pub trait FloatingBaseRegressorModel<const NQ: usize, const NV: usize, const B: usize>:
    FloatingModel<NQ, NV>
{
    /// The nominal `π_b = K π` of the description.
    fn base_parameters(&self) -> SVector<f64, B>;

    batched! {
        /// The base regressor `Y_b(q, v, a)`, NV × B, with `Y_b π_b = τ` (the regressor's
        /// independent columns).
        fn base_regressor, base_regressor_batch, base_regressor_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
            a: SVector<T, NV>,
        ) -> SMatrix<T, NV, B>;

        /// The Slotine–Li base regressor, NV × B, with `Y_rb π_b = M a_r + C(q, v) v_r + g`.
        fn base_regressor_reference,
            base_regressor_reference_batch,
            base_regressor_reference_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
            v_r: SVector<T, NV>,
            a_r: SVector<T, NV>,
        ) -> SMatrix<T, NV, B>;
    }

    /// Each base parameter as its combination of standard ones, e.g. `m0 + m1 + m2`.
    fn base_parameter_names(&self) -> [&str; B];

    /// The standard parameter (index into π) each base parameter starts from.
    fn base_parameter_indices(&self) -> [usize; B];

    /// The map `K` (B × P, `P = 10 (NV − 5)`; other `P` is a compile error): `π_b = K π`.
    fn base_parameter_map<const P: usize>(&self) -> SMatrix<f64, B, P>;

    /// `π_b = K π` for any parameter vector π (`P = 10 (NV − 5)`).
    fn to_base_parameters<const P: usize>(&self, pi: &SVector<f64, P>) -> SVector<f64, B> {
        self.base_parameter_map::<P>() * pi
    }
}

/// The dynamics of a [`FloatingModel`] with the inertial parameters π as an input
/// (`P = 10 (n + 1)`, layout as in [`FloatingRegressorModel`]: the base body's ten first). The
/// kinematics and the armature stay the description's; with π = the nominal parameters they
/// equal the [`FloatingModel`] functions.
pub trait FloatingParameterModel<const NQ: usize, const NV: usize, const P: usize>:
    FloatingModel<NQ, NV>
{
    batched! {
        /// `M(q)` with parameters π, NV × NV.
        fn mass_matrix_with, mass_matrix_with_batch, mass_matrix_with_batch_par(
            &self,
            q: SVector<T, NQ>,
            pi: SVector<T, P>,
        ) -> SMatrix<T, NV, NV>;

        /// `n(q, v) = C(q, v) v + g(q)` with parameters π.
        fn nonlinear_effects_with, nonlinear_effects_with_batch, nonlinear_effects_with_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
            pi: SVector<T, P>,
        ) -> SVector<T, NV>;

        /// `τ = M(q) a + n(q, v)` with parameters π, `τ[0..6]` the base wrench.
        fn inverse_dynamics_with, inverse_dynamics_with_batch, inverse_dynamics_with_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
            a: SVector<T, NV>,
            pi: SVector<T, P>,
        ) -> SVector<T, NV>;
    }
}
