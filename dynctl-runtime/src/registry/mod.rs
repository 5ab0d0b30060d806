//! The registry of dynamics functions: one description of every function dynctl generates.
//!
//! Each [`Function`] has a [`Spec`] (its name, argument vectors, return value, doc line and
//! the trait it belongs to) and a run-time composition, [`Function::evaluate`], written once
//! over the scalar and the storage policy. The same composition is what
//! [`GenericModel`](crate::GenericModel) evaluates on `f64` and what `dynctl-codegen` traces on
//! its symbolic scalar to generate code, so generated and generic agree by construction. The
//! tracer, the emitter, `stats`, the tests and the benchmarks iterate [`Function::ALL`].
//!
//! Adding a function: write its algorithm once in [`algorithms`], add a
//! variant here with its [`Spec`] and its arm of [`Function::evaluate`], and the trait method
//! (plus its arm of [`Function::invoke`] for the tests and benchmarks).

use crate::algorithms::{self, Parameters};
use crate::model::Model;
use crate::nalgebra::{IsometryMatrix3, SMatrix, SVector};
use crate::spatial::Pose;
use crate::traits::CentroidalModel;
use crate::traits::DerivativeModel;
use crate::traits::{BaseRegressorModel, RegressorModel};
use crate::traits::{DynamicsTerms, RobotModel};
use crate::traits::{FrameId, FramesDynamicsTerms, FramesModel};
use crate::{Float, Real, Storage};

/// An argument vector of a dynamics function.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum InputKind {
    /// Joint positions `q`.
    Q,
    /// Joint velocities `q̇`.
    Qd,
    /// Joint accelerations `q̈`.
    Qdd,
    /// Joint efforts `τ`.
    Tau,
    /// Reference velocities `q̇_r` (Slotine–Li).
    QdR,
    /// Reference accelerations `q̈_r` (Slotine–Li).
    QddR,
    /// Inertial parameters π (10 per body, Pinocchio's layout), for the run-time-parameter
    /// functions.
    Params,
}

impl InputKind {
    /// All kinds, in argument order.
    pub const ALL: [InputKind; 7] = [
        InputKind::Q,
        InputKind::Qd,
        InputKind::Qdd,
        InputKind::Tau,
        InputKind::QdR,
        InputKind::QddR,
        InputKind::Params,
    ];

    /// The argument's name in the generated signatures (`q`, `qd`, `qdd`, `tau`).
    pub fn name(self) -> &'static str {
        match self {
            InputKind::Q => "q",
            InputKind::Qd => "qd",
            InputKind::Qdd => "qdd",
            InputKind::Tau => "tau",
            InputKind::QdR => "qd_r",
            InputKind::QddR => "qdd_r",
            InputKind::Params => "pi",
        }
    }

    /// The vector's length for a model of `dims`: `q` has nq entries, the velocity-like
    /// vectors nv (both N for a fixed base; N + 7 and N + 6 on a free-flying base).
    pub fn len(self, dims: &Dims) -> usize {
        match self {
            InputKind::Q => dims.nq,
            InputKind::Qd | InputKind::Qdd | InputKind::Tau | InputKind::QdR | InputKind::QddR => {
                dims.nv
            }
            InputKind::Params => dims.params,
        }
    }
}

/// The sizes a function's arguments and results depend on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Dims {
    /// Degrees of freedom N (the joints, not counting a free-flying base).
    pub dof: usize,
    /// Configuration entries NQ: N, or N + 7 on a free-flying base ([`Model::nq`]).
    pub nq: usize,
    /// Velocity entries NV: N, or N + 6 on a free-flying base ([`Model::nv`]).
    pub nv: usize,
    /// Inertial parameters P = 10 N.
    pub params: usize,
    /// Base parameters B (0 until they are computed: [`Dims::with_base`]).
    pub base: usize,
    /// Frames F of the [`Group::Frames`] functions (0 unless [`Dims::with_frames`]).
    pub frames: usize,
}

impl Dims {
    /// The sizes of `model` (no base parameters counted).
    ///
    /// ```
    /// use dynctl_runtime::registry::{Dims, InputKind};
    /// use dynctl_runtime::spatial::Inertia;
    /// use dynctl_runtime::Root;
    /// let mut model = dynctl_runtime::model::examples::planar_2r();
    /// let fixed = Dims::of(&model);
    /// assert_eq!((fixed.dof, fixed.nq, fixed.nv), (2, 2, 2));
    /// model.root = Root::FreeFlyer { inertia: Inertia::zero() };
    /// let floating = Dims::of(&model);
    /// assert_eq!((floating.dof, floating.nq, floating.nv), (2, 9, 8));
    /// assert_eq!(InputKind::Q.len(&floating), 9);
    /// assert_eq!(InputKind::Tau.len(&floating), 8);
    /// ```
    pub fn of(model: &Model) -> Self {
        Dims {
            dof: model.dof(),
            nq: model.nq(),
            nv: model.nv(),
            params: algorithms::BODY_PARAMETERS * model.dof(),
            base: 0,
            frames: 0,
        }
    }

    /// Whether these are the sizes of a model on a free-flying base (`q` then has one entry
    /// more than `v`: the quaternion's fourth).
    pub fn is_floating(&self) -> bool {
        self.nq != self.nv
    }

    /// These sizes with `base` base parameters.
    pub fn with_base(self, base: usize) -> Self {
        Dims { base, ..self }
    }

    /// These sizes with `frames` frames.
    pub fn with_frames(self, frames: usize) -> Self {
        Dims { frames, ..self }
    }
}

/// A dimension of a result: a constant or a size of the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dim {
    /// A fixed size (the 6 rows of a Jacobian).
    Fixed(usize),
    /// The degrees of freedom N.
    Dof,
    /// The velocity entries NV (N for a fixed base): the size of `M`, `C`, `τ` and the
    /// Jacobians' columns.
    Nv,
    /// The inertial parameters P = 10 N.
    Params,
    /// The base parameters B.
    Base,
}

impl Dim {
    /// Its value for a model of `dims`.
    pub fn eval(self, dims: &Dims) -> usize {
        match self {
            Dim::Fixed(k) => k,
            Dim::Dof => dims.dof,
            Dim::Nv => dims.nv,
            Dim::Params => dims.params,
            Dim::Base => dims.base,
        }
    }
}

/// A value a function returns, as the Rust type the trait method has.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Value {
    /// A rigid pose, `nalgebra::IsometryMatrix3`: two blocks, the translation (3) and the
    /// rotation matrix (3×3, row-major).
    Pose,
    /// An `nalgebra::SMatrix` (an `SVector` when it has one column): one column-major block.
    Matrix(Dim, Dim),
    /// One value per frame of [`Dims::frames`], an array `[V; F]` (`V` not itself per frame):
    /// `V`'s blocks, each holding the F values one after another in frame order
    /// ([`Block::count`]).
    PerFrame(&'static Value),
}

/// How a function's values form its result.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Returns {
    /// One value.
    One(Value),
    /// A struct of the runtime crate (its path below the crate root) with these fields.
    Struct(&'static str, &'static [(&'static str, Value)]),
    /// A tuple of these values (named for the blocks).
    Tuple(&'static [(&'static str, Value)]),
}

impl Returns {
    /// Whether the result holds a value for every frame ([`Value::PerFrame`]): such a function
    /// covers all frames itself, so it is evaluated once, not per frame, and a struct of it
    /// takes F as its last generic argument (`FramesDynamicsTerms<T, N, F>`).
    pub fn covers_frames(&self) -> bool {
        let fields = match self {
            Returns::One(v) => return matches!(v, Value::PerFrame(_)),
            Returns::Struct(_, fields) | Returns::Tuple(fields) => fields,
        };
        fields.iter().any(|(_, v)| matches!(v, Value::PerFrame(_)))
    }
}

/// How the output of a function is laid out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// Column-major (nalgebra's layout; vectors are `rows × 1`).
    ColMajor,
    /// Row-major (only the rotation matrix of a pose).
    RowMajor,
}

/// A block of a function's output: one slice of [`Function::evaluate`]'s `out`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Block {
    /// What the block is: the function's or the field's name, or `translation` / `rotation`
    /// for the halves of a pose.
    pub name: &'static str,
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Element order (of each value).
    pub layout: Layout,
    /// How many `rows × cols` values the block holds one after another: F for the blocks of a
    /// [`Value::PerFrame`], 1 otherwise.
    pub count: usize,
}

impl Block {
    /// Number of elements.
    pub fn len(&self) -> usize {
        self.rows * self.cols * self.count
    }

    /// Whether the block has no elements (a 0-DoF model's matrices).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The group of functions a trait (and an opt-in generation flag) covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Group {
    /// The [`RobotModel`] trait: always generated.
    Robot,
    /// The [`RegressorModel`] trait (opt-in: `regressor`).
    Regressor,
    /// The [`BaseRegressorModel`] trait, generated with
    /// [`Group::Regressor`].
    BaseRegressor,
    /// The [`ParameterModel`](crate::ParameterModel) trait: dynamics with the inertial
    /// parameters as an input (opt-in: `parameters`).
    Parameters,
    /// The [`DerivativeModel`] trait: ∂τ, ∂q̈, Ṁ and ∂g/∂q (opt-in:
    /// `derivatives`).
    Derivatives,
    /// The [`FramesModel`] trait: pose, Jacobian and `J̇q̇` of each of F
    /// frames, and the fused terms over all of them with `M` and `n`
    /// ([`Function::FramesDynamicsTerms`]) (opt-in by listing the frames: `frames = [...]`,
    /// `--frame NAME`).
    Frames,
    /// The [`CentroidalModel`] trait: centre of mass, its Jacobian,
    /// the centroidal momentum matrix and its bias (opt-in: `centroidal`).
    Centroidal,
}

impl Group {
    /// Every group.
    pub const ALL: [Group; 7] = [
        Group::Robot,
        Group::Regressor,
        Group::BaseRegressor,
        Group::Parameters,
        Group::Derivatives,
        Group::Frames,
        Group::Centroidal,
    ];

    /// The name of the opt-in flag that generates the group (`dynctl-codegen generate
    /// --NAME`, `robot_model!(…, NAME = true)`, `Builder::NAME(true)`); `None` for the
    /// always-generated [`Group::Robot`], for groups that come with another
    /// ([`companions`](Self::companions)) and for [`Group::Frames`], which a list of frames
    /// turns on.
    pub fn option(self) -> Option<&'static str> {
        match self {
            Group::Robot | Group::BaseRegressor | Group::Frames => None,
            Group::Regressor => Some("regressor"),
            Group::Parameters => Some("parameters"),
            Group::Derivatives => Some("derivatives"),
            Group::Centroidal => Some("centroidal"),
        }
    }

    /// Whether the group's functions are evaluated once per frame of [`Dims::frames`] (the
    /// [`Context::tip`] being that frame), each generated as its own function.
    pub fn per_frame(self) -> bool {
        self == Group::Frames
    }

    /// Whether the group's functions depend on the inertias only through `M`, `C`, `g` (so
    /// the generator may trace them on a dynamically equivalent model with regrouped
    /// inertias): not the centre of mass and the momentum, which see every body's mass.
    pub fn joint_space_dynamics_only(self) -> bool {
        self != Group::Centroidal
    }

    /// The groups generated together with this one (its flag turns them on too).
    pub fn companions(self) -> &'static [Group] {
        match self {
            Group::Regressor => &[Group::BaseRegressor],
            Group::Robot
            | Group::BaseRegressor
            | Group::Parameters
            | Group::Derivatives
            | Group::Frames
            | Group::Centroidal => &[],
        }
    }

    /// The group whose opt-in flag is `name`.
    pub fn from_option(name: &str) -> Option<Group> {
        Self::ALL.into_iter().find(|g| g.option() == Some(name))
    }

    /// Whether the group can be generated for a model on a free-flying base: the
    /// [`Group::Robot`] functions (as [`FloatingModel`](Self::trait_path)), the frames and the
    /// centroidal functions.
    pub fn supports_floating_base(self) -> bool {
        matches!(self, Group::Robot | Group::Frames | Group::Centroidal)
    }

    /// The trait's name in the runtime crate and its generic arguments for a model of `dims`.
    /// The root chooses the trait: on a free-flying base ([`Dims::is_floating`]) the
    /// [`Group::Robot`] functions form `FloatingModel<NQ, NV>`, the frames
    /// `FloatingFramesModel<NQ, NV, F>` and the centroidal ones `FloatingCentroidalModel<NQ, NV>`,
    /// never `RobotModel`.
    pub fn trait_path(self, dims: &Dims) -> alloc::string::String {
        match self {
            Group::Robot if dims.is_floating() => {
                alloc::format!("FloatingModel<{}, {}>", dims.nq, dims.nv)
            }
            Group::Frames if dims.is_floating() => alloc::format!(
                "FloatingFramesModel<{}, {}, {}>",
                dims.nq,
                dims.nv,
                dims.frames
            ),
            Group::Centroidal if dims.is_floating() => {
                alloc::format!("FloatingCentroidalModel<{}, {}>", dims.nq, dims.nv)
            }
            Group::Robot => alloc::format!("RobotModel<{}>", dims.dof),
            Group::Regressor => alloc::format!("RegressorModel<{}, {}>", dims.dof, dims.params),
            Group::BaseRegressor => {
                alloc::format!("BaseRegressorModel<{}, {}>", dims.dof, dims.base)
            }
            Group::Parameters => alloc::format!("ParameterModel<{}, {}>", dims.dof, dims.params),
            Group::Derivatives => alloc::format!("DerivativeModel<{}>", dims.dof),
            Group::Frames => alloc::format!("FramesModel<{}, {}>", dims.dof, dims.frames),
            Group::Centroidal => alloc::format!("CentroidalModel<{}>", dims.dof),
        }
    }
}

/// An algorithm that computes a function; most functions have one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// The function's one composition.
    Direct,
    /// The articulated-body algorithm.
    Aba,
    /// The composite-rigid-body algorithm and the tree-sparse `LᵀDL` of `M`.
    CrbaLtdl,
    /// Dual numbers through the primal algorithm (a derivative by forward-mode
    /// differentiation).
    Dual,
    /// The analytical derivatives of inverse dynamics (Carpentier & Mansard's base-frame
    /// recursion, [`rnea_derivatives_analytical`](algorithms::rnea_derivatives_analytical));
    /// for `∂q̈`, `−M⁻¹ ∂τ` with them (where [`Method::CrbaLtdl`] takes the dual `∂τ`), by
    /// tree-sparse solves ([`Elimination::Solves`](algorithms::Elimination::Solves)).
    Analytical,
    /// [`Method::Analytical`] for `∂q̈` with `−M⁻¹ ∂τ` by dense products with `M⁻¹`
    /// ([`Elimination::Product`](algorithms::Elimination::Product)).
    AnalyticalProduct,
    /// [`Method::CrbaLtdl`] for `∂q̈` (the dual `∂τ`) with `−M⁻¹ ∂τ` by dense products with
    /// `M⁻¹`.
    CrbaLtdlProduct,
}

impl Method {
    /// Its name in `stats` and the generated code's notes.
    pub fn name(self) -> &'static str {
        match self {
            Method::Direct => "direct",
            Method::Aba => "aba",
            Method::CrbaLtdl => "crba+ltdl",
            Method::Dual => "dual",
            Method::Analytical => "analytical",
            Method::AnalyticalProduct => "analytical+product",
            Method::CrbaLtdlProduct => "crba+ltdl+product",
        }
    }
}

/// The description of a [`Function`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spec {
    /// The trait method's name.
    pub name: &'static str,
    /// Its one-line doc.
    pub doc: &'static str,
    /// Its argument vectors, in signature order.
    pub inputs: &'static [InputKind],
    /// Its result.
    pub returns: Returns,
    /// The algorithms that compute it: the first is what [`GenericModel`](crate::GenericModel)
    /// runs; the generator traces all and keeps the cheapest.
    pub methods: &'static [Method],
    /// The trait it belongs to.
    pub group: Group,
}

/// Every generated dynamics function.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Function {
    /// [`RobotModel::forward_kinematics`].
    ForwardKinematics,
    /// [`RobotModel::jacobian`].
    Jacobian,
    /// [`RobotModel::jacobian_dot_qdot`].
    JacobianDotQdot,
    /// [`RobotModel::mass_matrix`].
    MassMatrix,
    /// [`RobotModel::mass_matrix_inverse`].
    MassMatrixInverse,
    /// [`RobotModel::coriolis_matrix`].
    CoriolisMatrix,
    /// [`RobotModel::coriolis`].
    Coriolis,
    /// [`RobotModel::gravity`].
    Gravity,
    /// [`RobotModel::nonlinear_effects`].
    NonlinearEffects,
    /// [`RobotModel::inverse_dynamics`].
    InverseDynamics,
    /// [`RobotModel::forward_dynamics`].
    ForwardDynamics,
    /// [`RobotModel::dynamics_terms`].
    DynamicsTerms,
    /// [`RegressorModel::regressor`].
    Regressor,
    /// [`RegressorModel::regressor_reference`].
    RegressorReference,
    /// [`BaseRegressorModel::base_regressor`].
    BaseRegressor,
    /// [`BaseRegressorModel::base_regressor_reference`].
    BaseRegressorReference,
    /// [`ParameterModel::mass_matrix_with`](crate::ParameterModel::mass_matrix_with).
    MassMatrixWith,
    /// [`ParameterModel::nonlinear_effects_with`](crate::ParameterModel::nonlinear_effects_with).
    NonlinearEffectsWith,
    /// [`ParameterModel::inverse_dynamics_with`](crate::ParameterModel::inverse_dynamics_with).
    InverseDynamicsWith,
    /// [`DerivativeModel::inverse_dynamics_derivatives`].
    InverseDynamicsDerivatives,
    /// [`DerivativeModel::forward_dynamics_derivatives`].
    ForwardDynamicsDerivatives,
    /// [`DerivativeModel::mass_matrix_dot`].
    MassMatrixDot,
    /// [`DerivativeModel::gravity_derivative`].
    GravityDerivative,
    /// [`FramesModel::frame_pose`].
    FramePose,
    /// [`FramesModel::frame_jacobian`].
    FrameJacobian,
    /// [`FramesModel::frame_jacobian_dot_qdot`].
    FrameJacobianDotQdot,
    /// [`FramesModel::frames_dynamics_terms`].
    FramesDynamicsTerms,
    /// [`CentroidalModel::centre_of_mass`].
    CentreOfMass,
    /// [`CentroidalModel::centre_of_mass_jacobian`].
    CentreOfMassJacobian,
    /// [`CentroidalModel::centroidal_momentum_matrix`].
    CentroidalMomentumMatrix,
    /// [`CentroidalModel::centroidal_momentum_bias`].
    CentroidalMomentumBias,
}

use InputKind::{Params, Qd, QdR, Qdd, QddR, Tau, Q};

const N_BY_N: Value = Value::Matrix(Dim::Nv, Dim::Nv);
const N_VEC: Value = Value::Matrix(Dim::Nv, Dim::Fixed(1));
const JACOBIAN: Value = Value::Matrix(Dim::Fixed(6), Dim::Nv);
const SIX_VEC: Value = Value::Matrix(Dim::Fixed(6), Dim::Fixed(1));

/// One [`Spec`] of the [`RobotModel`] group with the direct method.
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

const REGRESSOR: Value = Value::Matrix(Dim::Dof, Dim::Params);
const BASE_REGRESSOR: Value = Value::Matrix(Dim::Dof, Dim::Base);

const SPECS: [Spec; 31] = [
    robot(
        "forward_kinematics",
        "Pose of the tip frame in the base frame.",
        &[Q],
        Value::Pose,
    ),
    robot(
        "jacobian",
        "Geometric Jacobian of the tip, rows `[v; ω]` in the base frame.",
        &[Q],
        JACOBIAN,
    ),
    robot(
        "jacobian_dot_qdot",
        "`J̇ q̇` of the tip, classical linear acceleration.",
        &[Q, Qd],
        SIX_VEC,
    ),
    robot(
        "mass_matrix",
        "Joint-space mass matrix `M(q)`.",
        &[Q],
        N_BY_N,
    ),
    Spec {
        methods: &[Method::CrbaLtdl, Method::Aba],
        ..robot("mass_matrix_inverse", "`M(q)⁻¹`.", &[Q], N_BY_N)
    },
    robot(
        "coriolis_matrix",
        "Christoffel-consistent Coriolis matrix `C(q, q̇)`.",
        &[Q, Qd],
        N_BY_N,
    ),
    robot(
        "coriolis",
        "Coriolis and centrifugal effort `C(q, q̇) q̇`.",
        &[Q, Qd],
        N_VEC,
    ),
    robot("gravity", "Gravity effort `g(q)`.", &[Q], N_VEC),
    robot(
        "nonlinear_effects",
        "Nonlinear effects `n = C(q, q̇) q̇ + g(q)`.",
        &[Q, Qd],
        N_VEC,
    ),
    robot(
        "inverse_dynamics",
        "Inverse dynamics `τ = M(q) q̈ + n(q, q̇)`.",
        &[Q, Qd, Qdd],
        N_VEC,
    ),
    Spec {
        methods: &[Method::Aba, Method::CrbaLtdl],
        ..robot(
            "forward_dynamics",
            "Forward dynamics `q̈ = M(q)⁻¹ (τ − n(q, q̇))`.",
            &[Q, Qd, Tau],
            N_VEC,
        )
    },
    Spec {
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
    in_group(
        Group::Regressor,
        "regressor",
        "Joint-torque regressor `Y(q, q̇, q̈)`, `Y π = τ` (rigid body, no armature).",
        &[Q, Qd, Qdd],
        REGRESSOR,
    ),
    in_group(
        Group::Regressor,
        "regressor_reference",
        "Slotine–Li regressor `Y_r`, `Y_r π = M q̈_r + C(q, q̇) q̇_r + g`.",
        &[Q, Qd, QdR, QddR],
        REGRESSOR,
    ),
    in_group(
        Group::BaseRegressor,
        "base_regressor",
        "Base-parameter regressor `Y_b(q, q̇, q̈)`, `Y_b π_b = τ`.",
        &[Q, Qd, Qdd],
        BASE_REGRESSOR,
    ),
    in_group(
        Group::BaseRegressor,
        "base_regressor_reference",
        "Slotine–Li base regressor, `Y_rb π_b = M q̈_r + C(q, q̇) q̇_r + g`.",
        &[Q, Qd, QdR, QddR],
        BASE_REGRESSOR,
    ),
    in_group(
        Group::Parameters,
        "mass_matrix_with",
        "`M(q)` with the inertial parameters π.",
        &[Q, Params],
        N_BY_N,
    ),
    in_group(
        Group::Parameters,
        "nonlinear_effects_with",
        "`n(q, q̇) = C q̇ + g` with the inertial parameters π.",
        &[Q, Qd, Params],
        N_VEC,
    ),
    in_group(
        Group::Parameters,
        "inverse_dynamics_with",
        "`τ = M q̈ + n` with the inertial parameters π (`= Y π` plus the armature).",
        &[Q, Qd, Qdd, Params],
        N_VEC,
    ),
    Spec {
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
    Spec {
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
    Spec {
        methods: &[Method::Dual, Method::Direct],
        ..in_group(
            Group::Derivatives,
            "mass_matrix_dot",
            "`Ṁ(q, q̇)` (`= C + Cᵀ`).",
            &[Q, Qd],
            N_BY_N,
        )
    },
    Spec {
        methods: &[Method::Analytical, Method::Dual],
        ..in_group(
            Group::Derivatives,
            "gravity_derivative",
            "`∂g/∂q` of the gravity effort.",
            &[Q],
            N_BY_N,
        )
    },
    in_group(
        Group::Frames,
        "frame_pose",
        "Pose of the frame in the base frame.",
        &[Q],
        Value::Pose,
    ),
    in_group(
        Group::Frames,
        "frame_jacobian",
        "Geometric Jacobian of the frame, rows `[v; ω]` in the base frame.",
        &[Q],
        JACOBIAN,
    ),
    in_group(
        Group::Frames,
        "frame_jacobian_dot_qdot",
        "`J̇ q̇` of the frame, classical linear acceleration.",
        &[Q, Qd],
        SIX_VEC,
    ),
    Spec {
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
    in_group(
        Group::Centroidal,
        "centre_of_mass",
        "Centre of mass in the base frame.",
        &[Q],
        Value::Matrix(Dim::Fixed(3), Dim::Fixed(1)),
    ),
    in_group(
        Group::Centroidal,
        "centre_of_mass_jacobian",
        "Jacobian of the centre of mass (3×N, base frame).",
        &[Q],
        Value::Matrix(Dim::Fixed(3), Dim::Nv),
    ),
    in_group(
        Group::Centroidal,
        "centroidal_momentum_matrix",
        "Centroidal momentum matrix `A_G(q)`, rows `[p; L_G]`.",
        &[Q],
        JACOBIAN,
    ),
    in_group(
        Group::Centroidal,
        "centroidal_momentum_bias",
        "`Ȧ_G q̇`: the centroidal momentum's rate at `q̈ = 0`.",
        &[Q, Qd],
        SIX_VEC,
    ),
];

/// Where a function is evaluated: the model and its tip frame.
#[derive(Clone, Copy, Debug)]
pub struct Context<'a> {
    /// The model.
    pub model: &'a Model,
    /// The frame the kinematic functions refer to (an index into `model.frames`): the tip for
    /// the [`RobotModel`] ones, the frame being evaluated for the per-frame
    /// ([`Group::per_frame`]) ones.
    pub tip: usize,
    /// The parameter indices of the base parameters, ascending (the independent columns of the
    /// regressor, [`BaseParameters::independent`](crate::BaseParameters::independent)); empty
    /// when the base functions are not evaluated.
    pub base: &'a [usize],
    /// The frames (indices into `model.frames`, [`FrameId`] order) of the functions over every
    /// frame ([`Returns::covers_frames`]: [`Function::FramesDynamicsTerms`]); as many as
    /// [`Dims::frames`]. Empty when those are not evaluated.
    pub frames: &'a [usize],
}

impl<'a> Context<'a> {
    /// A context without base parameters or frames.
    pub fn new(model: &'a Model, tip: usize) -> Self {
        Context {
            model,
            tip,
            base: &[],
            frames: &[],
        }
    }
}

impl Function {
    /// Every function, in the order the generated code lists them.
    pub const ALL: [Function; 31] = [
        Function::ForwardKinematics,
        Function::Jacobian,
        Function::JacobianDotQdot,
        Function::MassMatrix,
        Function::MassMatrixInverse,
        Function::CoriolisMatrix,
        Function::Coriolis,
        Function::Gravity,
        Function::NonlinearEffects,
        Function::InverseDynamics,
        Function::ForwardDynamics,
        Function::DynamicsTerms,
        Function::Regressor,
        Function::RegressorReference,
        Function::BaseRegressor,
        Function::BaseRegressorReference,
        Function::MassMatrixWith,
        Function::NonlinearEffectsWith,
        Function::InverseDynamicsWith,
        Function::InverseDynamicsDerivatives,
        Function::ForwardDynamicsDerivatives,
        Function::MassMatrixDot,
        Function::GravityDerivative,
        Function::FramePose,
        Function::FrameJacobian,
        Function::FrameJacobianDotQdot,
        Function::FramesDynamicsTerms,
        Function::CentreOfMass,
        Function::CentreOfMassJacobian,
        Function::CentroidalMomentumMatrix,
        Function::CentroidalMomentumBias,
    ];

    /// Its description.
    pub fn spec(self) -> &'static Spec {
        &SPECS[self as usize]
    }

    /// The trait method's name.
    pub fn name(self) -> &'static str {
        self.spec().name
    }

    /// The function called `name`.
    pub fn from_name(name: &str) -> Option<Function> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Whether the function is a method of the floating-base traits
    /// ([`FloatingModel`](crate::FloatingModel), [`FloatingFramesModel`](crate::FloatingFramesModel)),
    /// so generated for a model on a free-flying base: the dynamics and the frames, not the
    /// single-tip kinematics of [`RobotModel`] (a floating model's frames are the
    /// [`Group::Frames`] ones) nor the groups without a floating form
    /// ([`Group::supports_floating_base`]).
    pub fn on_floating_base(self) -> bool {
        let tip = [
            Function::ForwardKinematics,
            Function::Jacobian,
            Function::JacobianDotQdot,
            Function::DynamicsTerms,
        ];
        self.spec().group.supports_floating_base() && !tip.contains(&self)
    }

    /// Whether the function is evaluated once per frame of [`Dims::frames`], each frame
    /// generated as its own function: a function of a [`Group::per_frame`] group whose result
    /// does not already cover every frame ([`Returns::covers_frames`]).
    pub fn per_frame(self) -> bool {
        let spec = self.spec();
        spec.group.per_frame() && !spec.returns.covers_frames()
    }

    /// The output blocks, in the order of [`evaluate`](Self::evaluate)'s `out`, for a model of
    /// `dims`.
    pub fn blocks(self, dims: &Dims) -> alloc::vec::Vec<Block> {
        let spec = self.spec();
        let mut out = alloc::vec::Vec::new();
        match spec.returns {
            Returns::One(value) => push_blocks(&mut out, spec.name, value, 1, dims),
            Returns::Struct(_, fields) | Returns::Tuple(fields) => fields
                .iter()
                .for_each(|&(f, v)| push_blocks(&mut out, f, v, 1, dims)),
        }
        out
    }

    /// Evaluates the function by `method` (one of its [`Spec::methods`]): `inputs` are its
    /// argument vectors in [`Spec::inputs`] order, `out` its [`blocks`](Self::blocks), each
    /// slice of the block's length.
    ///
    /// This is the one composition of the runtime's algorithms behind the function:
    /// [`GenericModel`](crate::GenericModel) runs it on numbers and `dynctl-codegen` traces it.
    #[inline]
    pub fn evaluate<T: Real, S: Storage>(
        self,
        method: Method,
        cx: &Context<'_>,
        inputs: &[&[T]],
        out: &mut [&mut [T]],
    ) {
        let (model, tip) = (cx.model, cx.tip);
        let n = model.nv();
        let g = model.gravity.map(T::from_f64);
        let zero = S::filled(n, T::zero());
        let zero = zero.as_ref();
        let x = inputs;
        let rnea = |qd: &[T], qdd: &[T], g: [T; 3], tau: &mut [T]| {
            algorithms::rnea::<T, S>(model, x[0], qd, qdd, g, tau)
        };
        match self {
            Function::ForwardKinematics | Function::FramePose => {
                pose_out(&algorithms::frame_placement(model, tip, x[0]), out)
            }
            Function::Jacobian | Function::FrameJacobian => {
                algorithms::frame_jacobian::<T, S>(model, tip, x[0], out[0])
            }
            Function::JacobianDotQdot | Function::FrameJacobianDotQdot => out[0].copy_from_slice(
                &algorithms::frame_jacobian_dot_qdot::<T, S>(model, tip, x[0], x[1]),
            ),
            Function::MassMatrix => algorithms::crba::<T, S>(model, x[0], out[0]),
            Function::MassMatrixInverse => match method {
                Method::Aba => algorithms::mass_matrix_inverse_aba::<T, S>(model, x[0], out[0]),
                _ => algorithms::mass_matrix_inverse::<T, S>(model, x[0], out[0]),
            },
            Function::CoriolisMatrix => {
                algorithms::coriolis_matrix::<T, S>(model, x[0], x[1], out[0])
            }
            Function::Coriolis => rnea(x[1], zero, [T::zero(); 3], out[0]),
            Function::Gravity => rnea(zero, zero, g, out[0]),
            Function::NonlinearEffects => rnea(x[1], zero, g, out[0]),
            Function::InverseDynamics => rnea(x[1], x[2], g, out[0]),
            Function::ForwardDynamics => match method {
                Method::CrbaLtdl => {
                    algorithms::forward_dynamics_ltdl::<T, S>(model, x[0], x[1], x[2], g, out[0])
                }
                _ => algorithms::aba::<T, S>(model, x[0], x[1], x[2], g, out[0]),
            },
            Function::FramesDynamicsTerms => frames_dynamics_terms::<T, S>(cx, x, out),
            Function::DynamicsTerms => {
                let (pose, rest) = out.split_at_mut(2);
                Function::ForwardKinematics.evaluate::<T, S>(Method::Direct, cx, &x[..1], pose);
                Function::Jacobian.evaluate::<T, S>(Method::Direct, cx, &x[..1], &mut rest[..1]);
                Function::JacobianDotQdot.evaluate::<T, S>(Method::Direct, cx, x, &mut rest[1..2]);
                Function::MassMatrix.evaluate::<T, S>(Method::Direct, cx, &x[..1], &mut rest[2..3]);
                Function::NonlinearEffects.evaluate::<T, S>(Method::Direct, cx, x, &mut rest[3..]);
            }
            Function::Regressor
            | Function::BaseRegressor
            | Function::RegressorReference
            | Function::BaseRegressorReference
            | Function::MassMatrixWith
            | Function::NonlinearEffectsWith
            | Function::InverseDynamicsWith => self.evaluate_parameters::<T, S>(cx, x, out),
            Function::InverseDynamicsDerivatives
            | Function::ForwardDynamicsDerivatives
            | Function::MassMatrixDot
            | Function::GravityDerivative => self.evaluate_derivatives::<T, S>(method, cx, x, out),
            Function::CentreOfMass => {
                out[0].copy_from_slice(&algorithms::centre_of_mass::<T, S>(model, x[0]))
            }
            Function::CentreOfMassJacobian => {
                algorithms::centre_of_mass_jacobian::<T, S>(model, x[0], out[0])
            }
            Function::CentroidalMomentumMatrix => {
                algorithms::centroidal_momentum_matrix::<T, S>(model, x[0], out[0])
            }
            Function::CentroidalMomentumBias => out[0].copy_from_slice(
                &algorithms::centroidal_momentum_bias::<T, S>(model, x[0], x[1]),
            ),
        }
    }

    /// [`evaluate`](Self::evaluate)'s arms of the regressor and run-time-parameter groups
    /// (other functions write nothing: `evaluate` sends only these here).
    #[inline]
    fn evaluate_parameters<T: Real, S: Storage>(
        self,
        cx: &Context<'_>,
        x: &[&[T]],
        out: &mut [&mut [T]],
    ) {
        let model = cx.model;
        let g = model.gravity.map(T::from_f64);
        let zero = S::filled(model.nv(), T::zero());
        let zero = zero.as_ref();
        match self {
            Function::Regressor | Function::BaseRegressor => {
                let columns = self.columns(cx);
                algorithms::joint_torque_regressor::<T, S>(
                    model, x[0], x[1], x[2], g, columns, out[0],
                )
            }
            Function::MassMatrixWith => {
                algorithms::crba_with::<T, S>(model, &Parameters(x[1]), x[0], out[0])
            }
            Function::NonlinearEffectsWith => {
                let pi = Parameters(x[2]);
                algorithms::rnea_with::<T, S>(model, &pi, x[0], x[1], zero, g, out[0])
            }
            Function::InverseDynamicsWith => {
                let pi = Parameters(x[3]);
                algorithms::rnea_with::<T, S>(model, &pi, x[0], x[1], x[2], g, out[0])
            }
            Function::RegressorReference | Function::BaseRegressorReference => {
                let columns = self.columns(cx);
                let x = [x[0], x[1], x[2], x[3]];
                algorithms::reference_regressor::<T, S>(model, x, g, columns, out[0])
            }
            _ => {}
        }
    }

    /// [`evaluate`](Self::evaluate)'s arms of the derivative group, by `method` (other
    /// functions write nothing: `evaluate` sends only these here).
    #[inline]
    fn evaluate_derivatives<T: Real, S: Storage>(
        self,
        method: Method,
        cx: &Context<'_>,
        x: &[&[T]],
        out: &mut [&mut [T]],
    ) {
        let (model, n) = (cx.model, cx.model.nv());
        let g = model.gravity.map(T::from_f64);
        match self {
            Function::InverseDynamicsDerivatives => {
                let [dq, dqd] = out else { return };
                let dtau = inverse_dynamics_derivatives::<T, S>(method);
                dtau(model, [x[0], x[1], x[2]], g, dq, dqd)
            }
            Function::ForwardDynamicsDerivatives => {
                let [dq, dqd, minv] = out else { return };
                let (x, out) = ([x[0], x[1], x[2]], [&mut **dq, &mut **dqd, &mut **minv]);
                match method {
                    Method::Aba => {
                        algorithms::forward_dynamics_derivatives_aba::<T, S>(model, x, g, out)
                    }
                    _ => {
                        let how = forward_dynamics_route::<T, S>(method);
                        algorithms::forward_dynamics_derivatives::<T, S>(model, x, g, out, how)
                    }
                }
            }
            Function::MassMatrixDot => match method {
                Method::Dual => algorithms::mass_matrix_dot::<T, S>(model, x[0], x[1], out[0]),
                // Ṁ = C + Cᵀ
                _ => {
                    algorithms::coriolis_matrix::<T, S>(model, x[0], x[1], out[0]);
                    add_transpose(n, out[0]);
                }
            },
            Function::GravityDerivative => match method {
                Method::Analytical => {
                    algorithms::gravity_derivative_analytical::<T, S>(model, x[0], g, out[0])
                }
                _ => algorithms::gravity_derivative::<T, S>(model, x[0], g, out[0]),
            },
            _ => {}
        }
    }

    /// The regressor columns a function writes: all, or the base ones.
    fn columns<'a>(self, cx: &Context<'a>) -> algorithms::Columns<'a> {
        match self {
            Function::BaseRegressor | Function::BaseRegressorReference => {
                algorithms::Columns::Only(cx.base)
            }
            _ => algorithms::Columns::All,
        }
    }
}

/// The `(∂τ/∂q, ∂τ/∂q̇)` algorithm of `method`: the analytical recursion for
/// [`Method::Analytical`], dual numbers through RNEA otherwise.
fn inverse_dynamics_derivatives<T: Real, S: Storage>(
    method: Method,
) -> algorithms::InverseDynamicsDerivatives<T> {
    match method {
        Method::Analytical | Method::AnalyticalProduct => {
            algorithms::rnea_derivatives_analytical::<T, S>
        }
        _ => algorithms::rnea_derivatives::<T, S>,
    }
}

/// Appends the blocks of `value` (named `name`), each holding `count` values, to `out`.
fn push_blocks(
    out: &mut alloc::vec::Vec<Block>,
    name: &'static str,
    value: Value,
    count: usize,
    dims: &Dims,
) {
    let block = |name, rows, cols, layout| Block {
        name,
        rows,
        cols,
        layout,
        count,
    };
    match value {
        Value::Pose => {
            out.push(block("translation", 3, 1, Layout::ColMajor));
            out.push(block("rotation", 3, 3, Layout::RowMajor));
        }
        Value::Matrix(r, c) => out.push(block(name, r.eval(dims), c.eval(dims), Layout::ColMajor)),
        Value::PerFrame(v) => push_blocks(out, name, *v, count * dims.frames, dims),
    }
}

/// [`Function::FramesDynamicsTerms`]: for the k-th frame of `cx.frames`, its pose, Jacobian and
/// `J̇ q̇` (the frame functions' compositions, with the frame as the tip) into the k-th value
/// of the per-frame blocks `[translations, rotations, jacobians, jacobian_dot_qdots]`; then `M`
/// and `n` into the last two blocks.
fn frames_dynamics_terms<T: Real, S: Storage>(cx: &Context<'_>, x: &[&[T]], out: &mut [&mut [T]]) {
    let [t, r, j, jdq, shared @ ..] = out else {
        return;
    };
    // Each block holds one value per frame, of the block's length over the frame count.
    let f = cx.frames.len().max(1);
    let (lt, lr, lj, ljdq) = (t.len() / f, r.len() / f, j.len() / f, jdq.len() / f);
    let at = |k: usize, len: usize| k * len..(k + 1) * len;
    let direct = Method::Direct;
    for (k, &frame) in cx.frames.iter().enumerate() {
        let cx = Context { tip: frame, ..*cx };
        let pose: &mut [&mut [T]] = &mut [&mut t[at(k, lt)], &mut r[at(k, lr)]];
        Function::FramePose.evaluate::<T, S>(direct, &cx, &x[..1], pose);
        let jacobian: &mut [&mut [T]] = &mut [&mut j[at(k, lj)]];
        Function::FrameJacobian.evaluate::<T, S>(direct, &cx, &x[..1], jacobian);
        let acceleration: &mut [&mut [T]] = &mut [&mut jdq[at(k, ljdq)]];
        Function::FrameJacobianDotQdot.evaluate::<T, S>(direct, &cx, x, acceleration);
    }
    Function::MassMatrix.evaluate::<T, S>(direct, cx, &x[..1], &mut shared[..1]);
    Function::NonlinearEffects.evaluate::<T, S>(direct, cx, x, &mut shared[1..]);
}

/// The `∂τ` algorithm and the elimination of `−M⁻¹ ∂τ` of a `∂q̈` `method` (other than
/// [`Method::Aba`]).
fn forward_dynamics_route<T: Real, S: Storage>(
    method: Method,
) -> (
    algorithms::InverseDynamicsDerivatives<T>,
    algorithms::Elimination,
) {
    let elimination = match method {
        Method::AnalyticalProduct | Method::CrbaLtdlProduct => algorithms::Elimination::Product,
        _ => algorithms::Elimination::Solves,
    };
    (inverse_dynamics_derivatives::<T, S>(method), elimination)
}

/// `m ← m + mᵀ` for the column-major n×n `m`.
fn add_transpose<T: Real>(n: usize, m: &mut [T]) {
    for j in 0..n {
        for i in 0..=j {
            let s = m[algorithms::at(n, i, j)] + m[algorithms::at(n, j, i)];
            m[algorithms::at(n, i, j)] = s;
            m[algorithms::at(n, j, i)] = s;
        }
    }
}

/// Writes a pose as the two blocks of [`Value::Pose`]: translation, rotation row-major.
fn pose_out<T: Real>(p: &Pose<T>, out: &mut [&mut [T]]) {
    out[0].copy_from_slice(&p.trans.0);
    out[1].copy_from_slice(p.rot.0.as_flattened());
}

/// The numeric arguments of [`Function::invoke`]: one vector per [`InputKind`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arguments<T: Float, const N: usize> {
    /// Joint positions.
    pub q: SVector<T, N>,
    /// Joint velocities.
    pub qd: SVector<T, N>,
    /// Joint accelerations.
    pub qdd: SVector<T, N>,
    /// Joint efforts.
    pub tau: SVector<T, N>,
}

/// What [`Function::invoke`] returns: the trait method's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Output<T: Float, const N: usize> {
    /// A pose.
    Pose(IsometryMatrix3<T>),
    /// A 6-vector.
    Six(SVector<T, 6>),
    /// An N-vector.
    Vector(SVector<T, N>),
    /// A 6×N matrix.
    Jacobian(SMatrix<T, 6, N>),
    /// A 3-vector (a point).
    Three(SVector<T, 3>),
    /// A 3×N matrix (a point's Jacobian).
    ThreeByN(SMatrix<T, 3, N>),
    /// An N×N matrix.
    Square(SMatrix<T, N, N>),
    /// The fused terms.
    Terms(DynamicsTerms<T, N>),
    /// Two N×N matrices (inverse dynamics derivatives).
    Pair(SMatrix<T, N, N>, SMatrix<T, N, N>),
    /// Three N×N matrices (forward dynamics derivatives).
    Triple(SMatrix<T, N, N>, SMatrix<T, N, N>, SMatrix<T, N, N>),
    /// The function is not a [`RobotModel`] method (see [`Function::invoke_regressor`]).
    Elsewhere,
}

/// A pose in the layout of [`Value::Pose`]: translation, rotation row-major.
fn pose_vec<T: Float>(p: &IsometryMatrix3<T>) -> alloc::vec::Vec<T> {
    let mut v = p.translation.vector.as_slice().to_vec();
    v.extend(p.rotation.matrix().transpose().as_slice());
    v
}

impl<T: Float, const N: usize> Output<T, N> {
    /// The values in the layout of [`Function::blocks`], concatenated.
    pub fn to_vec(&self) -> alloc::vec::Vec<T> {
        let pose = pose_vec;
        match self {
            Output::Pose(p) => pose(p),
            Output::Six(v) => v.as_slice().to_vec(),
            Output::Vector(v) => v.as_slice().to_vec(),
            Output::Jacobian(j) => j.as_slice().to_vec(),
            Output::Three(v) => v.as_slice().to_vec(),
            Output::ThreeByN(j) => j.as_slice().to_vec(),
            Output::Square(m) => m.as_slice().to_vec(),
            Output::Terms(t) => {
                let mut v = pose(&t.tip_pose);
                v.extend(t.jacobian.as_slice());
                v.extend(t.jacobian_dot_qdot.as_slice());
                v.extend(t.mass_matrix.as_slice());
                v.extend(t.nonlinear_effects.as_slice());
                v
            }
            Output::Pair(a, b) => [a, b].iter().flat_map(|m| m.iter().copied()).collect(),
            Output::Triple(a, b, c) => [a, b, c].iter().flat_map(|m| m.iter().copied()).collect(),
            Output::Elsewhere => alloc::vec::Vec::new(),
        }
    }
}

impl Function {
    /// Calls the trait method this function is on `model` (for tests, benchmarks and tools
    /// that iterate the registry; a caller that knows the function calls the method).
    #[inline(always)]
    pub fn invoke<T: Float, const N: usize, R: RobotModel<N>>(
        self,
        model: &R,
        x: &Arguments<T, N>,
    ) -> Output<T, N> {
        let (q, qd) = (&x.q, &x.qd);
        match self {
            Function::ForwardKinematics => Output::Pose(model.forward_kinematics(q)),
            Function::Jacobian => Output::Jacobian(model.jacobian(q)),
            Function::JacobianDotQdot => Output::Six(model.jacobian_dot_qdot(q, qd)),
            Function::MassMatrix => Output::Square(model.mass_matrix(q)),
            Function::MassMatrixInverse => Output::Square(model.mass_matrix_inverse(q)),
            Function::CoriolisMatrix => Output::Square(model.coriolis_matrix(q, qd)),
            Function::Coriolis => Output::Vector(model.coriolis(q, qd)),
            Function::Gravity => Output::Vector(model.gravity(q)),
            Function::NonlinearEffects => Output::Vector(model.nonlinear_effects(q, qd)),
            Function::InverseDynamics => Output::Vector(model.inverse_dynamics(q, qd, &x.qdd)),
            Function::ForwardDynamics => Output::Vector(model.forward_dynamics(q, qd, &x.tau)),
            Function::DynamicsTerms => Output::Terms(model.dynamics_terms(q, qd)),
            Function::Regressor
            | Function::RegressorReference
            | Function::BaseRegressor
            | Function::BaseRegressorReference
            | Function::MassMatrixWith
            | Function::NonlinearEffectsWith
            | Function::InverseDynamicsWith
            | Function::InverseDynamicsDerivatives
            | Function::ForwardDynamicsDerivatives
            | Function::MassMatrixDot
            | Function::GravityDerivative => Output::Elsewhere,
            Function::FramePose
            | Function::FrameJacobian
            | Function::FrameJacobianDotQdot
            | Function::FramesDynamicsTerms
            | Function::CentreOfMass
            | Function::CentreOfMassJacobian
            | Function::CentroidalMomentumMatrix
            | Function::CentroidalMomentumBias => Output::Elsewhere,
        }
    }

    /// Calls the [`DerivativeModel`] method this function is on `model` (`None` for the
    /// functions of other traits): the tests' and benchmarks' dispatcher for
    /// [`Group::Derivatives`].
    #[inline(always)]
    pub fn invoke_derivatives<T: Float, const N: usize, R: DerivativeModel<N>>(
        self,
        model: &R,
        x: &Arguments<T, N>,
    ) -> Option<Output<T, N>> {
        let (q, qd) = (&x.q, &x.qd);
        Some(match self {
            Function::InverseDynamicsDerivatives => {
                let (a, b) = model.inverse_dynamics_derivatives(q, qd, &x.qdd);
                Output::Pair(a, b)
            }
            Function::ForwardDynamicsDerivatives => {
                let (a, b, c) = model.forward_dynamics_derivatives(q, qd, &x.tau);
                Output::Triple(a, b, c)
            }
            Function::MassMatrixDot => Output::Square(model.mass_matrix_dot(q, qd)),
            Function::GravityDerivative => Output::Square(model.gravity_derivative(q)),
            _ => return None,
        })
    }

    /// Calls the [`RegressorModel`] or [`BaseRegressorModel`] method this function is on
    /// `model` (`None` for the [`RobotModel`] functions): the tests' and benchmarks'
    /// dispatcher for the regressor groups. `x` holds `[q, q̇, q̈, q̇_r, q̈_r]`.
    #[inline(always)]
    pub fn invoke_regressor<T, R, const N: usize, const P: usize, const B: usize>(
        self,
        model: &R,
        x: &[SVector<T, N>; 5],
    ) -> Option<RegressorOutput<T, N, P, B>>
    where
        T: Float,
        R: RegressorModel<N, P> + BaseRegressorModel<N, B>,
    {
        let [q, qd, qdd, qd_r, qdd_r] = x;
        Some(match self {
            Function::Regressor => RegressorOutput::Full(model.regressor(q, qd, qdd)),
            Function::RegressorReference => {
                RegressorOutput::Full(model.regressor_reference(q, qd, qd_r, qdd_r))
            }
            Function::BaseRegressor => RegressorOutput::Base(model.base_regressor(q, qd, qdd)),
            Function::BaseRegressorReference => {
                RegressorOutput::Base(model.base_regressor_reference(q, qd, qd_r, qdd_r))
            }
            _ => return None,
        })
    }
}

/// What [`Function::invoke_frames`] and [`Function::invoke_floating`] return: one value of
/// size N (one frame's, or the model's), or the terms over all F frames.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FramesOutput<T: Float, const N: usize, const F: usize> {
    /// A frame's (or a joint-space function's) result.
    One(Output<T, N>),
    /// [`Function::FramesDynamicsTerms`]'s result (the `frame` argument is not used).
    Terms(FramesDynamicsTerms<T, N, F>),
}

impl<T: Float, const N: usize, const F: usize> FramesOutput<T, N, F> {
    /// The values in the layout of [`Function::blocks`], concatenated (the per-frame fields
    /// frame by frame).
    pub fn to_vec(&self) -> alloc::vec::Vec<T> {
        let t = match self {
            FramesOutput::One(one) => return one.to_vec(),
            FramesOutput::Terms(t) => t,
        };
        let poses: alloc::vec::Vec<_> = t.poses.iter().map(pose_vec).collect();
        let mut v: alloc::vec::Vec<T> = poses.iter().flat_map(|p| p[..3].to_vec()).collect();
        v.extend(poses.iter().flat_map(|p| p[3..].to_vec()));
        v.extend(t.jacobians.iter().flat_map(|j| j.iter().copied()));
        v.extend(t.jacobian_dot_qdots.iter().flat_map(|a| a.iter().copied()));
        v.extend(t.mass_matrix.as_slice());
        v.extend(t.nonlinear_effects.as_slice());
        v
    }
}

impl Function {
    /// Calls the [`FramesModel`] method this function is on `model` for `frame` (`None` for
    /// the functions of other groups): the tests' and benchmarks' dispatcher.
    #[inline(always)]
    pub fn invoke_frames<T: Float, const N: usize, const F: usize, R: FramesModel<N, F>>(
        self,
        model: &R,
        frame: FrameId<F>,
        x: &Arguments<T, N>,
    ) -> Option<FramesOutput<T, N, F>> {
        let (q, qd) = (&x.q, &x.qd);
        Some(FramesOutput::One(match self {
            Function::FramePose => Output::Pose(model.frame_pose(frame, q)),
            Function::FrameJacobian => Output::Jacobian(model.frame_jacobian(frame, q)),
            Function::FrameJacobianDotQdot => {
                Output::Six(model.frame_jacobian_dot_qdot(frame, q, qd))
            }
            Function::FramesDynamicsTerms => {
                return Some(FramesOutput::Terms(model.frames_dynamics_terms(q, qd)))
            }
            _ => return None,
        }))
    }

    /// Calls the [`CentroidalModel`] method this function is on `model` (`None` for the
    /// functions of other groups).
    #[inline(always)]
    pub fn invoke_centroidal<T: Float, const N: usize, R: CentroidalModel<N>>(
        self,
        model: &R,
        x: &Arguments<T, N>,
    ) -> Option<Output<T, N>> {
        let (q, qd) = (&x.q, &x.qd);
        Some(match self {
            Function::CentreOfMass => Output::Three(model.centre_of_mass(q)),
            Function::CentreOfMassJacobian => Output::ThreeByN(model.centre_of_mass_jacobian(q)),
            Function::CentroidalMomentumMatrix => {
                Output::Jacobian(model.centroidal_momentum_matrix(q))
            }
            Function::CentroidalMomentumBias => Output::Six(model.centroidal_momentum_bias(q, qd)),
            _ => return None,
        })
    }
}

/// What [`Function::invoke_regressor`] returns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RegressorOutput<T: Float, const N: usize, const P: usize, const B: usize> {
    /// An N × P regressor.
    Full(SMatrix<T, N, P>),
    /// An N × B base regressor.
    Base(SMatrix<T, N, B>),
}

impl<T: Float, const N: usize, const P: usize, const B: usize> RegressorOutput<T, N, P, B> {
    /// The entries, column-major.
    pub fn to_vec(&self) -> alloc::vec::Vec<T> {
        match self {
            RegressorOutput::Full(m) => m.as_slice().to_vec(),
            RegressorOutput::Base(m) => m.as_slice().to_vec(),
        }
    }
}

/// The numeric arguments of [`Function::invoke_floating`]: the configuration (NQ) and the
/// velocity-like vectors (NV) of a free-flying-base model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloatingArguments<T: Float, const NQ: usize, const NV: usize> {
    /// Configuration: base position, quaternion `(x, y, z, w)`, joints.
    pub q: SVector<T, NQ>,
    /// Velocity: base twist in the base frame, joints.
    pub v: SVector<T, NV>,
    /// Acceleration.
    pub a: SVector<T, NV>,
    /// Effort (base wrench, joint efforts).
    pub tau: SVector<T, NV>,
}

impl Function {
    /// Calls the [`FloatingModel`](crate::FloatingModel),
    /// [`FloatingCentroidalModel`](crate::FloatingCentroidalModel) or (for `frame`)
    /// [`FloatingFramesModel`](crate::FloatingFramesModel) method this function is on `model`
    /// (`None` for the functions those traits do not have): the tests' and benchmarks'
    /// dispatcher for floating-base models. Results are [`Output`]s of size NV, or the terms
    /// over all frames.
    #[inline(always)]
    pub fn invoke_floating<T, R, const NQ: usize, const NV: usize, const F: usize>(
        self,
        model: &R,
        frame: FrameId<F>,
        x: &FloatingArguments<T, NQ, NV>,
    ) -> Option<FramesOutput<T, NV, F>>
    where
        T: Float,
        R: crate::FloatingFramesModel<NQ, NV, F> + crate::FloatingCentroidalModel<NQ, NV>,
    {
        let (q, v) = (&x.q, &x.v);
        Some(FramesOutput::One(match self {
            Function::MassMatrix => Output::Square(model.mass_matrix(q)),
            Function::MassMatrixInverse => Output::Square(model.mass_matrix_inverse(q)),
            Function::CoriolisMatrix => Output::Square(model.coriolis_matrix(q, v)),
            Function::Coriolis => Output::Vector(model.coriolis(q, v)),
            Function::Gravity => Output::Vector(model.gravity(q)),
            Function::NonlinearEffects => Output::Vector(model.nonlinear_effects(q, v)),
            Function::InverseDynamics => Output::Vector(model.inverse_dynamics(q, v, &x.a)),
            Function::ForwardDynamics => Output::Vector(model.forward_dynamics(q, v, &x.tau)),
            Function::FramePose => Output::Pose(model.frame_pose(frame, q)),
            Function::FrameJacobian => Output::Jacobian(model.frame_jacobian(frame, q)),
            Function::FrameJacobianDotQdot => {
                Output::Six(model.frame_jacobian_dot_qdot(frame, q, v))
            }
            Function::CentreOfMass => Output::Three(model.centre_of_mass(q)),
            Function::CentreOfMassJacobian => Output::ThreeByN(model.centre_of_mass_jacobian(q)),
            Function::CentroidalMomentumMatrix => {
                Output::Jacobian(model.centroidal_momentum_matrix(q))
            }
            Function::CentroidalMomentumBias => Output::Six(model.centroidal_momentum_bias(q, v)),
            Function::FramesDynamicsTerms => {
                return Some(FramesOutput::Terms(model.frames_dynamics_terms(q, v)))
            }
            _ => return None,
        }))
    }
}
