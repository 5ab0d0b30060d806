//! The table of functions: one entry per function, from which [`Function`], its [`Spec`]s
//! and [`Function::ALL`] follow (so they cannot disagree: [`Function::spec`] indexes the specs
//! by the variant's discriminant, which is its row).

use super::{Dim, Group, InputKind, Method, Returns, Spec, Value};

/// Declares [`Function`] (one variant per row, documented by the row's doc comment), the
/// [`Spec`] of each (`SPECS`, in row order) and [`Function::ALL`] (the variants in row order).
macro_rules! functions {
    ($($(#[$doc:meta])* $variant:ident = $spec:expr,)*) => {
        /// Every generated dynamics function: one row of the registry's table.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Function {
            $($(#[$doc])* $variant,)*
        }

        /// The number of functions.
        const COUNT: usize = [$(Function::$variant),*].len();

        /// Each function's description, in row order (indexed by the discriminant).
        pub(super) const SPECS: [Spec; COUNT] = [$($spec),*];

        impl Function {
            /// Every function, in the order the generated code lists them (the table's).
            pub const ALL: [Function; COUNT] = [$(Function::$variant),*];
        }
    };
}

use InputKind::{Params, Qd, QdR, Qdd, QddR, Tau, Q};

const N_BY_N: Value = Value::Matrix(Dim::Nv, Dim::Nv);
const N_VEC: Value = Value::Matrix(Dim::Nv, Dim::Fixed(1));
const JACOBIAN: Value = Value::Matrix(Dim::Fixed(6), Dim::Nv);
const SIX_VEC: Value = Value::Matrix(Dim::Fixed(6), Dim::Fixed(1));

/// One [`Spec`] of the [`Group::Robot`] functions with the direct method.
const fn robot(
    name: &'static str,
    doc: &'static str,
    inputs: &'static [InputKind],
    value: Value,
) -> Spec {
    Spec {
        name,
        doc,
        inputs,
        returns: Returns::One(value),
        methods: &[Method::Direct],
        group: Group::Robot,
    }
}

/// One [`Spec`] of group `group` with the direct method.
const fn in_group(
    group: Group,
    name: &'static str,
    doc: &'static str,
    inputs: &'static [InputKind],
    value: Value,
) -> Spec {
    Spec {
        group,
        ..robot(name, doc, inputs, value)
    }
}

const REGRESSOR: Value = Value::Matrix(Dim::Nv, Dim::Params);
const BASE_REGRESSOR: Value = Value::Matrix(Dim::Nv, Dim::Base);

functions! {
    /// [`RobotModel::forward_kinematics`](crate::RobotModel::forward_kinematics).
    ForwardKinematics = robot(
        "forward_kinematics",
        "Pose of the tip frame in the base frame.",
        &[Q],
        Value::Pose,
    ),
    /// [`RobotModel::jacobian`](crate::RobotModel::jacobian).
    Jacobian = robot(
        "jacobian",
        "Geometric Jacobian of the tip, rows `[v; ω]` in the base frame.",
        &[Q],
        JACOBIAN,
    ),
    /// [`RobotModel::jacobian_dot_qdot`](crate::RobotModel::jacobian_dot_qdot).
    JacobianDotQdot = robot(
        "jacobian_dot_qdot",
        "`J̇ q̇` of the tip, classical linear acceleration.",
        &[Q, Qd],
        SIX_VEC,
    ),
    /// [`RobotModel::mass_matrix`](crate::RobotModel::mass_matrix).
    MassMatrix = robot(
        "mass_matrix",
        "Joint-space mass matrix `M(q)`.",
        &[Q],
        N_BY_N,
    ),
    /// [`RobotModel::mass_matrix_inverse`](crate::RobotModel::mass_matrix_inverse).
    MassMatrixInverse = Spec {
        methods: &[Method::CrbaLtdl, Method::Aba],
        ..robot("mass_matrix_inverse", "`M(q)⁻¹`.", &[Q], N_BY_N)
    },
    /// [`RobotModel::coriolis_matrix`](crate::RobotModel::coriolis_matrix).
    CoriolisMatrix = robot(
        "coriolis_matrix",
        "Christoffel-consistent Coriolis matrix `C(q, q̇)`.",
        &[Q, Qd],
        N_BY_N,
    ),
    /// [`RobotModel::coriolis`](crate::RobotModel::coriolis).
    Coriolis = robot(
        "coriolis",
        "Coriolis and centrifugal effort `C(q, q̇) q̇`.",
        &[Q, Qd],
        N_VEC,
    ),
    /// [`RobotModel::gravity`](crate::RobotModel::gravity).
    Gravity = robot("gravity", "Gravity effort `g(q)`.", &[Q], N_VEC),
    /// [`RobotModel::nonlinear_effects`](crate::RobotModel::nonlinear_effects).
    NonlinearEffects = robot(
        "nonlinear_effects",
        "Nonlinear effects `n = C(q, q̇) q̇ + g(q)`.",
        &[Q, Qd],
        N_VEC,
    ),
    /// [`RobotModel::inverse_dynamics`](crate::RobotModel::inverse_dynamics).
    InverseDynamics = robot(
        "inverse_dynamics",
        "Inverse dynamics `τ = M(q) q̈ + n(q, q̇)`.",
        &[Q, Qd, Qdd],
        N_VEC,
    ),
    /// [`RobotModel::forward_dynamics`](crate::RobotModel::forward_dynamics).
    ForwardDynamics = Spec {
        methods: &[Method::Aba, Method::CrbaLtdl],
        ..robot(
            "forward_dynamics",
            "Forward dynamics `q̈ = M(q)⁻¹ (τ − n(q, q̇))`.",
            &[Q, Qd, Tau],
            N_VEC,
        )
    },
    /// [`RobotModel::dynamics_terms`](crate::RobotModel::dynamics_terms).
    DynamicsTerms = Spec {
        returns: Returns::Struct(
            "DynamicsTerms",
            &[
                ("tip_pose", Value::Pose),
                ("jacobian", JACOBIAN),
                ("jacobian_dot_qdot", SIX_VEC),
                ("mass_matrix", N_BY_N),
                ("nonlinear_effects", N_VEC),
            ],
        ),
        ..robot(
            "dynamics_terms",
            "Pose, J, J̇q̇, M and n at one `(q, q̇)`, fused.",
            &[Q, Qd],
            Value::Pose,
        )
    },
    /// [`RegressorModel::regressor`](crate::RegressorModel::regressor).
    Regressor = in_group(
        Group::Regressor,
        "regressor",
        "Joint-torque regressor `Y(q, q̇, q̈)`, `Y π = τ` (rigid body, no armature).",
        &[Q, Qd, Qdd],
        REGRESSOR,
    ),
    /// [`RegressorModel::regressor_reference`](crate::RegressorModel::regressor_reference).
    RegressorReference = in_group(
        Group::Regressor,
        "regressor_reference",
        "Slotine–Li regressor `Y_r`, `Y_r π = M q̈_r + C(q, q̇) q̇_r + g`.",
        &[Q, Qd, QdR, QddR],
        REGRESSOR,
    ),
    /// [`BaseRegressorModel::base_regressor`](crate::BaseRegressorModel::base_regressor).
    BaseRegressor = in_group(
        Group::BaseRegressor,
        "base_regressor",
        "Base-parameter regressor `Y_b(q, q̇, q̈)`, `Y_b π_b = τ`.",
        &[Q, Qd, Qdd],
        BASE_REGRESSOR,
    ),
    /// [`BaseRegressorModel::base_regressor_reference`](crate::BaseRegressorModel::base_regressor_reference).
    BaseRegressorReference = in_group(
        Group::BaseRegressor,
        "base_regressor_reference",
        "Slotine–Li base regressor, `Y_rb π_b = M q̈_r + C(q, q̇) q̇_r + g`.",
        &[Q, Qd, QdR, QddR],
        BASE_REGRESSOR,
    ),
    /// [`ParameterModel::mass_matrix_with`](crate::ParameterModel::mass_matrix_with).
    MassMatrixWith = in_group(
        Group::Parameters,
        "mass_matrix_with",
        "`M(q)` with the inertial parameters π.",
        &[Q, Params],
        N_BY_N,
    ),
    /// [`ParameterModel::nonlinear_effects_with`](crate::ParameterModel::nonlinear_effects_with).
    NonlinearEffectsWith = in_group(
        Group::Parameters,
        "nonlinear_effects_with",
        "`n(q, q̇) = C q̇ + g` with the inertial parameters π.",
        &[Q, Qd, Params],
        N_VEC,
    ),
    /// [`ParameterModel::inverse_dynamics_with`](crate::ParameterModel::inverse_dynamics_with).
    InverseDynamicsWith = in_group(
        Group::Parameters,
        "inverse_dynamics_with",
        "`τ = M q̈ + n` with the inertial parameters π (`= Y π` plus the armature).",
        &[Q, Qd, Qdd, Params],
        N_VEC,
    ),
    /// [`DerivativeModel::inverse_dynamics_derivatives`](crate::DerivativeModel::inverse_dynamics_derivatives).
    InverseDynamicsDerivatives = Spec {
        returns: Returns::Tuple(&[("dtau_dq", N_BY_N), ("dtau_dqd", N_BY_N)]),
        methods: &[Method::Analytical, Method::Dual],
        ..in_group(
            Group::Derivatives,
            "inverse_dynamics_derivatives",
            "`(∂τ/∂q, ∂τ/∂q̇)` of inverse dynamics at `(q, q̇, q̈)`.",
            &[Q, Qd, Qdd],
            N_BY_N,
        )
    },
    /// [`DerivativeModel::forward_dynamics_derivatives`](crate::DerivativeModel::forward_dynamics_derivatives).
    ForwardDynamicsDerivatives = Spec {
        returns: Returns::Tuple(&[
            ("dqdd_dq", N_BY_N),
            ("dqdd_dqd", N_BY_N),
            ("dqdd_dtau", N_BY_N),
        ]),
        methods: &[
            Method::Analytical,
            Method::AnalyticalProduct,
            Method::CrbaLtdl,
            Method::CrbaLtdlProduct,
            Method::Aba,
        ],
        ..in_group(
            Group::Derivatives,
            "forward_dynamics_derivatives",
            "`(∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ = M⁻¹)` of forward dynamics at `(q, q̇, τ)`.",
            &[Q, Qd, Tau],
            N_BY_N,
        )
    },
    /// [`DerivativeModel::mass_matrix_dot`](crate::DerivativeModel::mass_matrix_dot).
    MassMatrixDot = Spec {
        methods: &[Method::Dual, Method::Direct],
        ..in_group(
            Group::Derivatives,
            "mass_matrix_dot",
            "`Ṁ(q, q̇)` (`= C + Cᵀ`).",
            &[Q, Qd],
            N_BY_N,
        )
    },
    /// [`DerivativeModel::gravity_derivative`](crate::DerivativeModel::gravity_derivative).
    GravityDerivative = Spec {
        methods: &[Method::Analytical, Method::Dual],
        ..in_group(
            Group::Derivatives,
            "gravity_derivative",
            "`∂g/∂q` of the gravity effort.",
            &[Q],
            N_BY_N,
        )
    },
    /// [`FramesModel::frame_pose`](crate::FramesModel::frame_pose).
    FramePose = in_group(
        Group::Frames,
        "frame_pose",
        "Pose of the frame in the base frame.",
        &[Q],
        Value::Pose,
    ),
    /// [`FramesModel::frame_jacobian`](crate::FramesModel::frame_jacobian).
    FrameJacobian = in_group(
        Group::Frames,
        "frame_jacobian",
        "Geometric Jacobian of the frame, rows `[v; ω]` in the base frame.",
        &[Q],
        JACOBIAN,
    ),
    /// [`FramesModel::frame_jacobian_dot_qdot`](crate::FramesModel::frame_jacobian_dot_qdot).
    FrameJacobianDotQdot = in_group(
        Group::Frames,
        "frame_jacobian_dot_qdot",
        "`J̇ q̇` of the frame, classical linear acceleration.",
        &[Q, Qd],
        SIX_VEC,
    ),
    /// [`FramesModel::frames_dynamics_terms`](crate::FramesModel::frames_dynamics_terms).
    FramesDynamicsTerms = Spec {
        returns: Returns::Struct(
            "FramesDynamicsTerms",
            &[
                ("poses", Value::PerFrame(&Value::Pose)),
                ("jacobians", Value::PerFrame(&JACOBIAN)),
                ("jacobian_dot_qdots", Value::PerFrame(&SIX_VEC)),
                ("mass_matrix", N_BY_N),
                ("nonlinear_effects", N_VEC),
            ],
        ),
        ..in_group(
            Group::Frames,
            "frames_dynamics_terms",
            "Every frame's pose, J and J̇q̇ with M and n at one `(q, q̇)`, fused.",
            &[Q, Qd],
            Value::Pose,
        )
    },
    /// [`CentroidalModel::centre_of_mass`](crate::CentroidalModel::centre_of_mass).
    CentreOfMass = in_group(
        Group::Centroidal,
        "centre_of_mass",
        "Centre of mass in the base frame.",
        &[Q],
        Value::Matrix(Dim::Fixed(3), Dim::Fixed(1)),
    ),
    /// [`CentroidalModel::centre_of_mass_jacobian`](crate::CentroidalModel::centre_of_mass_jacobian).
    CentreOfMassJacobian = in_group(
        Group::Centroidal,
        "centre_of_mass_jacobian",
        "Jacobian of the centre of mass (3×N, base frame).",
        &[Q],
        Value::Matrix(Dim::Fixed(3), Dim::Nv),
    ),
    /// [`CentroidalModel::centroidal_momentum_matrix`](crate::CentroidalModel::centroidal_momentum_matrix).
    CentroidalMomentumMatrix = in_group(
        Group::Centroidal,
        "centroidal_momentum_matrix",
        "Centroidal momentum matrix `A_G(q)`, rows `[p; L_G]`.",
        &[Q],
        JACOBIAN,
    ),
    /// [`CentroidalModel::centroidal_momentum_bias`](crate::CentroidalModel::centroidal_momentum_bias).
    CentroidalMomentumBias = in_group(
        Group::Centroidal,
        "centroidal_momentum_bias",
        "`Ȧ_G q̇`: the centroidal momentum's rate at `q̈ = 0`.",
        &[Q, Qd],
        SIX_VEC,
    ),
}
