//! The registry's schema: what a function's row says (its [`Spec`]: argument kinds, result
//! shape, [`Group`] and [`Method`]s) and the sizes those depend on ([`Dims`]).

use crate::algorithms;
use crate::model::Model;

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

/// A function's argument vectors, each under its [`InputKind`] (`inputs[InputKind::Qdd]`):
/// what [`Function::evaluate`](super::Function::evaluate) reads. A kind not given is empty.
#[derive(Clone, Copy, Debug)]
pub struct Inputs<'a, T> {
    vectors: [&'a [T]; InputKind::ALL.len()],
}

impl<'a, T> Inputs<'a, T> {
    /// `vectors[k]` under `kinds[k]` (a function's [`Spec::inputs`] and its arguments in
    /// signature order); the other kinds empty.
    ///
    /// ```
    /// use dynctl_runtime::registry::{Inputs, InputKind::{Q, Qd, Tau}};
    /// let x = Inputs::new(&[Q, Tau], &[&[1.0, 2.0], &[3.0, 4.0]]);
    /// assert_eq!((&x[Q], &x[Tau]), (&[1.0, 2.0][..], &[3.0, 4.0][..]));
    /// assert!(x[Qd].is_empty());
    /// ```
    pub fn new(kinds: &[InputKind], vectors: &[&'a [T]]) -> Self {
        debug_assert_eq!(kinds.len(), vectors.len(), "one vector per kind");
        Self::from_fn(|kind| {
            kinds
                .iter()
                .position(|&k| k == kind)
                .map_or(&[], |i| vectors[i])
        })
    }

    /// The vector of each kind from `vector(kind)`.
    pub fn from_fn(mut vector: impl FnMut(InputKind) -> &'a [T]) -> Self {
        Inputs {
            vectors: InputKind::ALL.map(&mut vector),
        }
    }
}

impl<'a, T> core::ops::Index<InputKind> for Inputs<'a, T> {
    type Output = [T];
    fn index(&self, kind: InputKind) -> &[T] {
        self.vectors[kind as usize]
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
    /// Inertial parameters P = 10 N, or 10 (N + 1) with a free-flying base's own ten
    /// ([`parameter_count`](algorithms::parameter_count)).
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
            params: algorithms::parameter_count(model),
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

/// A dimension of a result or a trait's generic argument: a constant or a size of the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dim {
    /// A fixed size (the 6 rows of a Jacobian).
    Fixed(usize),
    /// The degrees of freedom N.
    Dof,
    /// The velocity entries NV (N for a fixed base): the size of `M`, `C`, `τ` and the
    /// Jacobians' columns.
    Nv,
    /// The inertial parameters P (10 N, or 10 (N + 1) on a free-flying base).
    Params,
    /// The base parameters B.
    Base,
    /// The configuration entries NQ (N + 7 on a free-flying base).
    Nq,
    /// The frames F of [`Group::Frames`].
    Frames,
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
            Dim::Nq => dims.nq,
            Dim::Frames => dims.frames,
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

/// A block of a function's output: one slice of [`Function::evaluate`](super::Function::evaluate)'s `out`.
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
    /// The [`RobotModel`](crate::RobotModel) trait: always generated.
    Robot,
    /// The [`RegressorModel`](crate::RegressorModel) trait (opt-in: `regressor`).
    Regressor,
    /// The [`BaseRegressorModel`](crate::BaseRegressorModel) trait, generated with
    /// [`Group::Regressor`].
    BaseRegressor,
    /// The [`ParameterModel`](crate::ParameterModel) trait: dynamics with the inertial
    /// parameters as an input (opt-in: `parameters`).
    Parameters,
    /// The [`DerivativeModel`](crate::DerivativeModel) trait: ∂τ, ∂q̈, Ṁ and ∂g/∂q (opt-in:
    /// `derivatives`).
    Derivatives,
    /// The [`FramesModel`](crate::FramesModel) trait: pose, Jacobian and `J̇q̇` of each of F
    /// frames, and the fused terms over all of them with `M` and `n`
    /// ([`Function::FramesDynamicsTerms`](super::Function::FramesDynamicsTerms)) (opt-in by listing the frames: `frames = [...]`,
    /// `--frame NAME`).
    Frames,
    /// The [`CentroidalModel`](crate::CentroidalModel) trait: centre of mass, its Jacobian,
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
    /// [`Context::tip`](super::Context::tip) being that frame), each generated as its own function.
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

    /// The trait the group's functions form for a model of `dims`: its name and which sizes
    /// are its const generic arguments (the emitter prints the path). The root chooses the
    /// trait: on a free-flying base ([`Dims::is_floating`]) the [`Group::Robot`] functions form
    /// [`FloatingModel`](crate::FloatingModel) (NQ, NV), the frames
    /// [`FloatingFramesModel`](crate::FloatingFramesModel) (NQ, NV, F) and the centroidal ones
    /// [`FloatingCentroidalModel`](crate::FloatingCentroidalModel) (NQ, NV), the regressors
    /// [`FloatingRegressorModel`](crate::FloatingRegressorModel) (NQ, NV, P) and
    /// [`FloatingBaseRegressorModel`](crate::FloatingBaseRegressorModel) (NQ, NV, B), the
    /// parameter functions [`FloatingParameterModel`](crate::FloatingParameterModel) (NQ, NV,
    /// P) and the derivatives [`FloatingDerivativeModel`](crate::FloatingDerivativeModel) (NQ,
    /// NV), never `RobotModel`.
    ///
    /// ```
    /// use dynctl_runtime::registry::{Dim, Dims, Group};
    /// let dims = Dims::of(&dynctl_runtime::model::examples::planar_2r());
    /// let robot = Group::Robot.trait_id(&dims);
    /// assert_eq!((robot.name, robot.generics), ("RobotModel", &[Dim::Dof][..]));
    /// ```
    pub fn trait_id(self, dims: &Dims) -> TraitId {
        use Dim::{Base, Dof, Frames, Nq, Nv, Params};
        let (name, generics): (&'static str, &'static [Dim]) = match self {
            Group::Robot if dims.is_floating() => ("FloatingModel", &[Nq, Nv]),
            Group::Frames if dims.is_floating() => ("FloatingFramesModel", &[Nq, Nv, Frames]),
            Group::Centroidal if dims.is_floating() => ("FloatingCentroidalModel", &[Nq, Nv]),
            Group::Regressor if dims.is_floating() => ("FloatingRegressorModel", &[Nq, Nv, Params]),
            Group::BaseRegressor if dims.is_floating() => {
                ("FloatingBaseRegressorModel", &[Nq, Nv, Base])
            }
            Group::Parameters if dims.is_floating() => {
                ("FloatingParameterModel", &[Nq, Nv, Params])
            }
            Group::Derivatives if dims.is_floating() => ("FloatingDerivativeModel", &[Nq, Nv]),
            Group::Robot => ("RobotModel", &[Dof]),
            Group::Regressor => ("RegressorModel", &[Dof, Params]),
            Group::BaseRegressor => ("BaseRegressorModel", &[Dof, Base]),
            Group::Parameters => ("ParameterModel", &[Dof, Params]),
            Group::Derivatives => ("DerivativeModel", &[Dof]),
            Group::Frames => ("FramesModel", &[Dof, Frames]),
            Group::Centroidal => ("CentroidalModel", &[Dof]),
        };
        TraitId { name, generics }
    }
}

/// A trait of the runtime crate that generated code implements ([`Group::trait_id`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TraitId {
    /// Its name at the runtime crate's root (`RobotModel`).
    pub name: &'static str,
    /// The sizes that are its const generic arguments, in order (`[Dim::Dof]`: `RobotModel<N>`).
    pub generics: &'static [Dim],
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

/// The description of a [`Function`](super::Function).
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
