//! [`RegressorModel`] and [`BaseRegressorModel`]: the dynamics linear in the inertial
//! parameters, for identification and adaptive control.

use super::batched::batched;
use crate::model::friction::{self, Coulomb, FRICTION_PARAMETERS};
use crate::model::Actuator;
use crate::nalgebra::{SMatrix, SVector};
use crate::{Float, RobotModel};

/// The rigid-body dynamics written linearly in the inertial parameters:
/// `τ = Y(q, q̇, q̈) π`, `P = 10 N` (one body per joint after fixed-joint merging).
///
/// π holds, per body in joint order, Pinocchio's dynamic parameters
/// `[m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]`: mass, first moment and the
/// rotational inertia about the body (joint) frame origin in body axes. The standard names of
/// body `j` (1-based) are `m{j} MX{j} MY{j} MZ{j} XX{j} XY{j} YY{j} XZ{j} YZ{j} ZZ{j}`
/// ([`crate::algorithms::base_parameters::standard_names`]).
///
/// The armature is not an inertial parameter: with one, `inverse_dynamics = Y π + I_a q̈`.
/// Friction has its own columns ([`friction_regressor`](Self::friction_regressor)).
pub trait RegressorModel<const N: usize, const P: usize>: RobotModel<N> {
    /// The nominal π of the description (the physical parameters; see the trait docs).
    fn parameters(&self) -> SVector<f64, P>;

    batched! {
        /// The joint-torque regressor `Y(q, q̇, q̈)`, N × P, with `Y π = τ` (Pinocchio's
        /// `computeJointTorqueRegressor`; without the armature term).
        fn regressor, regressor_batch, regressor_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
            qdd: SVector<T, N>,
        ) -> SMatrix<T, N, P>;

        /// The Slotine–Li regressor `Y_r(q, q̇, q̇_r, q̈_r)`, N × P, with
        /// `Y_r π = M(q) q̈_r + C(q, q̇) q̇_r + g(q)`, `C` the Christoffel matrix of
        /// [`RobotModel::coriolis_matrix`] (so `Ṁ − 2C` skew, as the adaptive law's proof needs).
        fn regressor_reference, regressor_reference_batch, regressor_reference_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
            qd_r: SVector<T, N>,
            qdd_r: SVector<T, N>,
        ) -> SMatrix<T, N, P>;
    }

    /// Each joint's armature and friction coefficients, as described.
    fn actuators(&self) -> [Actuator; N];

    /// The friction effort `τ_f = F_v q̇ + F_c sign(q̇) + τ_o` of the description (sign(0) = 0;
    /// see [`friction`] for the smooth option and the sign convention).
    fn friction<T: Float>(&self, qd: &SVector<T, N>) -> SVector<T, N> {
        friction::effort(&self.actuators(), qd, Coulomb::Sign)
    }

    /// The friction regressor, N × F with `F = 3 N`: row `i` has `[q̇ᵢ, sign(q̇ᵢ), 1]` in the
    /// columns `3 i .. 3 i + 3`, so `friction_regressor(q̇) · friction_parameters() = friction(q̇)`.
    /// `F` other than `3 N` is a compile error.
    fn friction_regressor<T: Float, const F: usize>(&self, qd: &SVector<T, N>) -> SMatrix<T, N, F> {
        friction::regressor(qd, Coulomb::Sign)
    }

    /// The friction parameters `[F_v, F_c, τ_o]` per joint (`F = 3 N`; other `F` is a compile
    /// error).
    fn friction_parameters<const F: usize>(&self) -> SVector<f64, F> {
        const { assert!(F == FRICTION_PARAMETERS * N, "F must be 3 N") };
        let a = self.actuators();
        SVector::from_fn(|k, _| {
            let j = &a[k / FRICTION_PARAMETERS];
            [j.viscous, j.coulomb, j.offset][k % FRICTION_PARAMETERS]
        })
    }
}

/// The dynamics in the base (identifiable) parameters `π_b = K π`, B of them:
/// `τ = Y_b(q, q̇, q̈) π_b`. B is the rank of the regressor stacked over generic states; each
/// base parameter is a standard parameter plus a combination of the ones that have no effect
/// of their own (see [`base_parameter_names`](Self::base_parameter_names)).
pub trait BaseRegressorModel<const N: usize, const B: usize>: RobotModel<N> {
    /// The nominal `π_b = K π` of the description.
    fn base_parameters(&self) -> SVector<f64, B>;

    batched! {
        /// The base regressor `Y_b(q, q̇, q̈)`, N × B, with `Y_b π_b = τ` (the regressor's
        /// independent columns).
        fn base_regressor, base_regressor_batch, base_regressor_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
            qdd: SVector<T, N>,
        ) -> SMatrix<T, N, B>;

        /// The Slotine–Li base regressor, N × B, with `Y_rb π_b = M q̈_r + C(q, q̇) q̇_r + g`.
        fn base_regressor_reference,
            base_regressor_reference_batch,
            base_regressor_reference_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
            qd_r: SVector<T, N>,
            qdd_r: SVector<T, N>,
        ) -> SMatrix<T, N, B>;
    }

    /// Each base parameter as its combination of standard ones, e.g. `ZZ2 + 0.180625·m3`
    /// (names as in [`RegressorModel`]).
    fn base_parameter_names(&self) -> [&str; B];

    /// The standard parameter (index into π) each base parameter starts from.
    fn base_parameter_indices(&self) -> [usize; B];

    /// The map `K` (B × P, `P = 10 N`; other `P` is a compile error): `π_b = K π`.
    fn base_parameter_map<const P: usize>(&self) -> SMatrix<f64, B, P>;

    /// `π_b = K π` for any parameter vector π (`P = 10 N`).
    fn to_base_parameters<const P: usize>(&self, pi: &SVector<f64, P>) -> SVector<f64, B> {
        self.base_parameter_map::<P>() * pi
    }
}

/// Dynamics with the inertial parameters π as an input (`P = 10 N`, layout as in
/// [`RegressorModel`]): for adaptive control, payload changes and identification without
/// regenerating code. The kinematics and the armature stay the description's. With
/// π = the nominal parameters they equal the [`RobotModel`] functions.
pub trait ParameterModel<const N: usize, const P: usize>: RobotModel<N> {
    batched! {
        /// `M(q)` with parameters π.
        fn mass_matrix_with, mass_matrix_with_batch, mass_matrix_with_batch_par(
            &self,
            q: SVector<T, N>,
            pi: SVector<T, P>,
        ) -> SMatrix<T, N, N>;

        /// `n(q, q̇) = C(q, q̇) q̇ + g(q)` with parameters π.
        fn nonlinear_effects_with, nonlinear_effects_with_batch, nonlinear_effects_with_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
            pi: SVector<T, P>,
        ) -> SVector<T, N>;

        /// `τ = M(q) q̈ + n(q, q̇)` with parameters π.
        fn inverse_dynamics_with, inverse_dynamics_with_batch, inverse_dynamics_with_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
            qdd: SVector<T, N>,
            pi: SVector<T, P>,
        ) -> SVector<T, N>;
    }
}
