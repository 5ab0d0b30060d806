//! The dynamics linear in the inertial parameters, for identification and adaptive control:
//! [`RegressorModel`], [`BaseRegressorModel`] and [`ParameterModel`], and their floating forms
//! [`FloatingRegressorModel`], [`FloatingBaseRegressorModel`] and [`FloatingParameterModel`].
//! Each pair comes from one declaration of its rows (`parameter_groups!`), so that the two
//! bases keep the same functions.

use super::batched::batched;
use crate::model::friction::{self, Coulomb, FRICTION_PARAMETERS};
use crate::model::Actuator;
use crate::nalgebra::{SMatrix, SVector};
use crate::{Float, FloatingModel, RobotModel};

/// Declares the three parameter traits of one base over the model trait `$base`: their rows
/// over the configuration's size `$nq` and the velocity's `$nv` (both `N` on a fixed base,
/// `$rows` their name in the docs), the velocity and acceleration arguments `$v`, `$a` and the
/// Slotine–Li references `$vr`, `$ar` (`$vs`, `$as`, `$vrs`, `$ars` in the docs). `$p` says
/// what `P` is, `$example` is an example base parameter, `$wrench` ends the doc of
/// `inverse_dynamics_with`, `$pinocchio` the regressor's; each trait gets its own doc, and the
/// regressor trait's items that differ between the bases (`actuators`, friction) follow
/// `regressor_tail`.
macro_rules! parameter_groups {
    (
        $base:ident<$($bg:ident),+>; sizes: $nq:ident, $nv:ident, $rows:literal;
        velocity: $v:ident $vs:literal, $a:ident $as:literal;
        reference: $vr:ident $vrs:literal, $ar:ident $ars:literal;
        p: $p:literal; example: $example:literal; wrench: $wrench:literal;
        pinocchio: $pinocchio:literal;
        $(#[$rdoc:meta])* regressor $rname:ident<$(const $rg:ident: usize),+>;
        regressor_tail { $($rtail:tt)* }
        $(#[$bdoc:meta])* base $bname:ident<$(const $bgen:ident: usize),+>;
        $(#[$pdoc:meta])* parameters $pname:ident<$(const $pg:ident: usize),+>;
    ) => {
        $(#[$rdoc])*
        pub trait $rname<$(const $rg: usize),+>: $base<$($bg),+> {
            /// The nominal π of the description (the physical parameters; see the trait docs).
            fn parameters(&self) -> SVector<f64, P>;

            batched! {
                #[doc = concat!(
                    "The joint-torque regressor `Y(q, ", $vs, ", ", $as, ")`, ", $rows,
                    " × P, with `Y π = τ`", $pinocchio, " (without the armature term)."
                )]
                fn regressor, regressor_batch, regressor_batch_par(
                    &self,
                    q: SVector<T, $nq>,
                    $v: SVector<T, $nv>,
                    $a: SVector<T, $nv>,
                ) -> SMatrix<T, $nv, P>;

                #[doc = concat!(
                    "The Slotine–Li regressor `Y_r(q, ", $vs, ", ", $vrs, ", ", $ars, ")`, ",
                    $rows, " × P, with `Y_r π = M(q) ", $ars, " + C(q, ", $vs, ") ", $vrs,
                    " + g(q)`, `C` the Christoffel matrix of [`coriolis_matrix`](",
                    stringify!($base), "::coriolis_matrix) (so `Ṁ − 2C` skew, as the ",
                    "adaptive law's proof needs)."
                )]
                fn regressor_reference, regressor_reference_batch, regressor_reference_batch_par(
                    &self,
                    q: SVector<T, $nq>,
                    $v: SVector<T, $nv>,
                    $vr: SVector<T, $nv>,
                    $ar: SVector<T, $nv>,
                ) -> SMatrix<T, $nv, P>;
            }

            $($rtail)*
        }

        $(#[$bdoc])*
        pub trait $bname<$(const $bgen: usize),+>: $base<$($bg),+> {
            /// The nominal `π_b = K π` of the description.
            fn base_parameters(&self) -> SVector<f64, B>;

            batched! {
                #[doc = concat!(
                    "The base regressor `Y_b(q, ", $vs, ", ", $as, ")`, ", $rows,
                    " × B, with `Y_b π_b = τ` (the regressor's independent columns)."
                )]
                fn base_regressor, base_regressor_batch, base_regressor_batch_par(
                    &self,
                    q: SVector<T, $nq>,
                    $v: SVector<T, $nv>,
                    $a: SVector<T, $nv>,
                ) -> SMatrix<T, $nv, B>;

                #[doc = concat!(
                    "The Slotine–Li base regressor, ", $rows, " × B, with `Y_rb π_b = M ",
                    $ars, " + C(q, ", $vs, ") ", $vrs, " + g`."
                )]
                fn base_regressor_reference,
                    base_regressor_reference_batch,
                    base_regressor_reference_batch_par(
                    &self,
                    q: SVector<T, $nq>,
                    $v: SVector<T, $nv>,
                    $vr: SVector<T, $nv>,
                    $ar: SVector<T, $nv>,
                ) -> SMatrix<T, $nv, B>;
            }

            #[doc = concat!(
                "Each base parameter as its combination of standard ones, e.g. `", $example,
                "` (names as in [`", stringify!($rname), "`])."
            )]
            fn base_parameter_names(&self) -> [&str; B];

            /// The standard parameter (index into π) each base parameter starts from.
            fn base_parameter_indices(&self) -> [usize; B];

            #[doc = concat!(
                "The map `K` (B × P, ", $p, "; other `P` is a compile error): `π_b = K π`."
            )]
            fn base_parameter_map<const P: usize>(&self) -> SMatrix<f64, B, P>;

            #[doc = concat!("`π_b = K π` for any parameter vector π (", $p, ").")]
            fn to_base_parameters<const P: usize>(&self, pi: &SVector<f64, P>) -> SVector<f64, B> {
                self.base_parameter_map::<P>() * pi
            }
        }

        $(#[$pdoc])*
        pub trait $pname<$(const $pg: usize),+>: $base<$($bg),+> {
            batched! {
                #[doc = concat!("`M(q)` with parameters π, ", $rows, " × ", $rows, ".")]
                fn mass_matrix_with, mass_matrix_with_batch, mass_matrix_with_batch_par(
                    &self,
                    q: SVector<T, $nq>,
                    pi: SVector<T, P>,
                ) -> SMatrix<T, $nv, $nv>;

                #[doc = concat!(
                    "`n(q, ", $vs, ") = C(q, ", $vs, ") ", $vs, " + g(q)` with parameters π."
                )]
                fn nonlinear_effects_with,
                    nonlinear_effects_with_batch,
                    nonlinear_effects_with_batch_par(
                    &self,
                    q: SVector<T, $nq>,
                    $v: SVector<T, $nv>,
                    pi: SVector<T, P>,
                ) -> SVector<T, $nv>;

                #[doc = concat!(
                    "`τ = M(q) ", $as, " + n(q, ", $vs, ")` with parameters π", $wrench, "."
                )]
                fn inverse_dynamics_with,
                    inverse_dynamics_with_batch,
                    inverse_dynamics_with_batch_par(
                    &self,
                    q: SVector<T, $nq>,
                    $v: SVector<T, $nv>,
                    $a: SVector<T, $nv>,
                    pi: SVector<T, P>,
                ) -> SVector<T, $nv>;
            }
        }
    };
}

parameter_groups! {
    RobotModel<N>; sizes: N, N, "N";
    velocity: qd "q̇", qdd "q̈";
    reference: qd_r "q̇_r", qdd_r "q̈_r";
    p: "`P = 10 N`"; example: "ZZ2 + 0.180625·m3"; wrench: "";
    pinocchio: " (Pinocchio's `computeJointTorqueRegressor`)";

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
    regressor RegressorModel<const N: usize, const P: usize>;
    regressor_tail {
        /// Each joint's armature and friction coefficients, as described.
        fn actuators(&self) -> [Actuator; N];

        /// The friction effort `τ_f = F_v q̇ + F_c sign(q̇) + τ_o` of the description (sign(0) = 0;
        /// see [`friction`] for the smooth option and the sign convention).
        fn friction<T: Float>(&self, qd: &SVector<T, N>) -> SVector<T, N> {
            friction::effort(&self.actuators(), qd, Coulomb::Sign)
        }

        /// The friction regressor, N × F with `F = 3 N`: row `i` has `[q̇ᵢ, sign(q̇ᵢ), 1]` in the
        /// columns `3 i .. 3 i + 3`, so `friction_regressor(q̇) · friction_parameters() =
        /// friction(q̇)`. `F` other than `3 N` is a compile error.
        fn friction_regressor<T: Float, const F: usize>(
            &self,
            qd: &SVector<T, N>,
        ) -> SMatrix<T, N, F> {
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
    base BaseRegressorModel<const N: usize, const B: usize>;

    /// Dynamics with the inertial parameters π as an input (`P = 10 N`, layout as in
    /// [`RegressorModel`]): for adaptive control, payload changes and identification without
    /// regenerating code. The kinematics and the armature stay the description's. With
    /// π = the nominal parameters they equal the [`RobotModel`] functions.
    parameters ParameterModel<const N: usize, const P: usize>;
}

parameter_groups! {
    FloatingModel<NQ, NV>; sizes: NQ, NV, "NV";
    velocity: v "v", a "a";
    reference: v_r "v_r", a_r "a_r";
    p: "`P = 10 (NV − 5)`"; example: "m0 + m1 + m2"; wrench: ", `τ[0..6]` the base wrench";
    pinocchio: "";

    /// The dynamics of a [`FloatingModel`] written linearly in the inertial parameters:
    /// `τ = Y(q, v, a) π`, NV × P with `P = 10 (n + 1)`: the free-flying base body's ten
    /// parameters first, then ten per joint's body in joint order (Pinocchio's
    /// `computeJointTorqueRegressor` on a `JointModelFreeFlyer` model, whose `model.inertias[1]`
    /// is the base). The layout per body and the standard names are [`RegressorModel`]'s, the
    /// base being body 0 (`m0 MX0 … ZZ0`,
    /// [`standard_names`](crate::algorithms::base_parameters::standard_names)). The rows are
    /// `τ`'s: the base wrench `[f; n]` in the base frame, then the joints.
    ///
    /// The armature is not an inertial parameter: with one, `inverse_dynamics = Y π + I_a a`.
    regressor FloatingRegressorModel<const NQ: usize, const NV: usize, const P: usize>;
    regressor_tail {
        /// Each joint's armature and friction coefficients, as described (`NV − 6` of them, in
        /// joint order; the base has none).
        fn actuators(&self) -> impl ExactSizeIterator<Item = Actuator>;
    }

    /// The dynamics of a [`FloatingModel`] in its base (identifiable) parameters `π_b = K π`, B
    /// of them: `τ = Y_b(q, v, a) π_b` (see [`BaseRegressorModel`]; the standard parameters are
    /// [`FloatingRegressorModel`]'s, the base body's included).
    base FloatingBaseRegressorModel<const NQ: usize, const NV: usize, const B: usize>;

    /// The dynamics of a [`FloatingModel`] with the inertial parameters π as an input
    /// (`P = 10 (n + 1)`, layout as in [`FloatingRegressorModel`]: the base body's ten first).
    /// The kinematics and the armature stay the description's; with π = the nominal parameters
    /// they equal the [`FloatingModel`] functions.
    parameters FloatingParameterModel<const NQ: usize, const NV: usize, const P: usize>;
}
