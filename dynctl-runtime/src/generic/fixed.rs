//! [`GenericModel`]: the run-time algorithms behind the [`RobotModel`] trait.

use crate::algorithms::base_parameters::BaseParameters;
use crate::algorithms::{self, BODY_PARAMETERS};
use crate::model::{Actuator, Model};
use crate::nalgebra::{
    IsometryMatrix3, Matrix3, Rotation3, SMatrix, SVector, Translation3, Vector3,
};
use crate::registry::{Context, Function, Inputs, Method};
use crate::traits::{BaseRegressorModel, ParameterModel, RegressorModel};
use crate::traits::{DynamicsTerms, RobotModel};
use crate::{CentroidalModel, FrameId, FramesDynamicsTerms, FramesModel};
use crate::{Error, ErrorKind};
use crate::{Fixed, Real, Storage};
use alloc::format;

/// A model evaluated by the generic algorithms at run time (the baseline generated code is
/// measured against): `N` joints, one tip frame, gravity from the model.
///
/// Per-call temporaries live on the stack ([`Fixed<N>`]), so no call allocates.
#[derive(Clone, Debug, PartialEq)]
pub struct GenericModel<const N: usize> {
    model: Model,
    tip: usize,
}

impl<const N: usize> GenericModel<N> {
    /// Wraps `model` with tip frame `tip` (a frame name; `None` for the model's default tip).
    /// A model on a free-flying base is refused (its `q` and `v` differ in length: see
    /// [`GenericFloatingModel`](crate::GenericFloatingModel)).
    pub fn new(model: Model, tip: Option<&str>) -> Result<Self, Error> {
        model.validate()?;
        if model.is_floating() {
            return Err(Error::new(
                ErrorKind::Model,
                format!(
                    "model `{}` has a free-flying base: use GenericFloatingModel (q has nq = {},                      v has nv = {} entries)",
                    model.name,
                    model.nq(),
                    model.nv()
                ),
            ));
        }
        if model.dof() != N {
            return Err(Error::new(
                ErrorKind::Model,
                format!(
                    "model `{}` has {} joints, GenericModel was instantiated with N = {N}",
                    model.name,
                    model.dof()
                ),
            ));
        }
        let tip = match tip {
            Some(name) => model.frame_index(name).ok_or_else(|| {
                Error::new(
                    ErrorKind::Model,
                    format!("model `{}` has no frame `{name}` to use as tip", model.name),
                )
            })?,
            None => model.default_tip(),
        };
        Ok(GenericModel { model, tip })
    }

    /// The underlying model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The tip frame's name.
    pub fn tip_name(&self) -> &str {
        &self.model.frames[self.tip].name
    }

    /// The tip frame's index in `model().frames`.
    pub fn tip_index(&self) -> usize {
        self.tip
    }

    /// Evaluates `f` by its first method (the registry's composition, on the stack).
    #[inline(always)]
    pub(super) fn eval<T: Real>(&self, f: Function, inputs: &[&[T]], out: &mut [&mut [T]]) {
        let cx = Context::new(&self.model, self.tip);
        f.evaluate::<T, Fixed<N>>(
            f.spec().methods[0],
            &cx,
            &Inputs::new(f.spec().inputs, inputs),
            out,
        );
    }

    /// `f`'s one N×N (or 6×N, N-vector, 6-vector) result.
    #[inline(always)]
    fn matrix<T: Real, const R: usize, const C: usize>(
        &self,
        f: Function,
        inputs: &[&[T]],
    ) -> SMatrix<T, R, C> {
        let mut m = SMatrix::<T, R, C>::from_element(T::zero());
        self.eval(f, inputs, &mut [m.as_mut_slice()]);
        m
    }
}

/// The isometry of the two blocks of a pose: translation and row-major rotation.
pub(crate) fn isometry<T: Real>(t: [T; 3], r: &[T]) -> IsometryMatrix3<T> {
    // The fields, not `from_parts`: that wants a `RealField`, which lane scalars are not.
    IsometryMatrix3 {
        rotation: Rotation3::from_matrix_unchecked(Matrix3::from_row_slice(r)),
        translation: Translation3::from(Vector3::from(t)),
    }
}

/// [`Function::FramesDynamicsTerms`] by the registry's composition on the stack (storage `S`)
/// in `cx`, whose [`frames`](Context::frames) are the `F` frames: the generic models'
/// `frames_dynamics_terms`, `C` the velocity entries (N, or NV on a free-flying base). `x` is
/// `[q, q̇]`.
pub(crate) fn frames_dynamics_terms<T: Real, S: Storage, const C: usize, const F: usize>(
    cx: &Context<'_>,
    x: &[&[T]],
) -> FramesDynamicsTerms<T, C, F> {
    let zero = <T as crate::Real>::zero();
    // The per-frame blocks as arrays of the values' column-major entries (`[[T; 6]; C]` is a
    // 6×C matrix's storage), flattened into one slice each.
    let (mut t, mut r) = ([[zero; 3]; F], [[zero; 9]; F]);
    let mut j = [[[zero; 6]; C]; F];
    let mut jdq = [[zero; 6]; F];
    let mut mass_matrix = SMatrix::<T, C, C>::from_element(T::zero());
    let mut nonlinear_effects = SVector::<T, C>::from_element(T::zero());
    let mut out: [&mut [T]; 6] = [
        t.as_flattened_mut(),
        r.as_flattened_mut(),
        j.as_flattened_mut().as_flattened_mut(),
        jdq.as_flattened_mut(),
        mass_matrix.as_mut_slice(),
        nonlinear_effects.as_mut_slice(),
    ];
    let f = Function::FramesDynamicsTerms;
    f.evaluate::<T, S>(
        f.spec().methods[0],
        cx,
        &Inputs::new(f.spec().inputs, x),
        &mut out,
    );
    FramesDynamicsTerms {
        poses: core::array::from_fn(|k| isometry(t[k], &r[k])),
        jacobians: j.map(SMatrix::from),
        jacobian_dot_qdots: jdq.map(SVector::from),
        mass_matrix,
        nonlinear_effects,
    }
}

impl<const N: usize> RobotModel<N> for GenericModel<N> {
    fn joint_names(&self) -> [&str; N] {
        core::array::from_fn(|i| self.model.joints[i].name.as_str())
    }

    fn forward_kinematics<T: Real>(&self, q: &SVector<T, N>) -> IsometryMatrix3<T> {
        let zero = <T as crate::Real>::zero();
        let (mut t, mut r) = ([zero; 3], [zero; 9]);
        self.eval(
            Function::ForwardKinematics,
            &[q.as_slice()],
            &mut [&mut t, &mut r],
        );
        isometry(t, &r)
    }

    fn jacobian<T: Real>(&self, q: &SVector<T, N>) -> SMatrix<T, 6, N> {
        self.matrix(Function::Jacobian, &[q.as_slice()])
    }

    fn jacobian_dot_qdot<T: Real>(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, 6> {
        self.matrix(Function::JacobianDotQdot, &[q.as_slice(), qd.as_slice()])
    }

    fn mass_matrix<T: Real>(&self, q: &SVector<T, N>) -> SMatrix<T, N, N> {
        self.matrix(Function::MassMatrix, &[q.as_slice()])
    }

    fn mass_matrix_inverse<T: Real>(&self, q: &SVector<T, N>) -> SMatrix<T, N, N> {
        self.matrix(Function::MassMatrixInverse, &[q.as_slice()])
    }

    fn coriolis_matrix<T: Real>(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SMatrix<T, N, N> {
        self.matrix(Function::CoriolisMatrix, &[q.as_slice(), qd.as_slice()])
    }

    fn coriolis<T: Real>(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, N> {
        self.matrix(Function::Coriolis, &[q.as_slice(), qd.as_slice()])
    }

    fn gravity<T: Real>(&self, q: &SVector<T, N>) -> SVector<T, N> {
        self.matrix(Function::Gravity, &[q.as_slice()])
    }

    fn nonlinear_effects<T: Real>(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, N> {
        self.matrix(Function::NonlinearEffects, &[q.as_slice(), qd.as_slice()])
    }

    fn inverse_dynamics<T: Real>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        qdd: &SVector<T, N>,
    ) -> SVector<T, N> {
        let x = [q.as_slice(), qd.as_slice(), qdd.as_slice()];
        self.matrix(Function::InverseDynamics, &x)
    }

    fn forward_dynamics<T: Real>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        tau: &SVector<T, N>,
    ) -> SVector<T, N> {
        let x = [q.as_slice(), qd.as_slice(), tau.as_slice()];
        self.matrix(Function::ForwardDynamics, &x)
    }

    fn dynamics_terms<T: Real>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
    ) -> DynamicsTerms<T, N> {
        let zero = <T as crate::Real>::zero();
        let (mut t, mut r) = ([zero; 3], [zero; 9]);
        let mut jacobian = SMatrix::<T, 6, N>::from_element(T::zero());
        let mut jacobian_dot_qdot = SVector::<T, 6>::from_element(T::zero());
        let mut mass_matrix = SMatrix::<T, N, N>::from_element(T::zero());
        let mut nonlinear_effects = SVector::<T, N>::from_element(T::zero());
        let mut out: [&mut [T]; 6] = [
            &mut t,
            &mut r,
            jacobian.as_mut_slice(),
            jacobian_dot_qdot.as_mut_slice(),
            mass_matrix.as_mut_slice(),
            nonlinear_effects.as_mut_slice(),
        ];
        self.eval(
            Function::DynamicsTerms,
            &[q.as_slice(), qd.as_slice()],
            &mut out,
        );
        DynamicsTerms {
            tip_pose: isometry(t, &r),
            jacobian,
            jacobian_dot_qdot,
            mass_matrix,
            nonlinear_effects,
        }
    }
}

impl<const N: usize, const P: usize> RegressorModel<N, P> for GenericModel<N> {
    fn parameters(&self) -> SVector<f64, P> {
        const { assert!(P == BODY_PARAMETERS * N, "P must be 10 N") };
        let mut pi = SVector::<f64, P>::zeros();
        algorithms::model_parameters(&self.model, pi.as_mut_slice());
        pi
    }

    fn regressor<T: Real>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        qdd: &SVector<T, N>,
    ) -> SMatrix<T, N, P> {
        const { assert!(P == BODY_PARAMETERS * N, "P must be 10 N") };
        let x = [q.as_slice(), qd.as_slice(), qdd.as_slice()];
        self.matrix(Function::Regressor, &x)
    }

    fn regressor_reference<T: Real>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        qd_r: &SVector<T, N>,
        qdd_r: &SVector<T, N>,
    ) -> SMatrix<T, N, P> {
        const { assert!(P == BODY_PARAMETERS * N, "P must be 10 N") };
        let x = [
            q.as_slice(),
            qd.as_slice(),
            qd_r.as_slice(),
            qdd_r.as_slice(),
        ];
        self.matrix(Function::RegressorReference, &x)
    }

    fn actuators(&self) -> [Actuator; N] {
        core::array::from_fn(|i| self.model.joints[i].actuator)
    }
}

/// A [`GenericModel`] with its [`BaseParameters`]: the run-time [`BaseRegressorModel`] with
/// `B` base parameters (checked against the model's when it is made:
/// [`GenericModel::with_base_parameters`]).
#[derive(Clone, Debug, PartialEq)]
pub struct GenericBaseModel<const N: usize, const B: usize> {
    generic: GenericModel<N>,
    base: BaseParameters,
    nominal: SVector<f64, B>,
}

impl<const N: usize> GenericModel<N> {
    /// This model with its base parameters computed ([`BaseParameters::of`]); fails when the
    /// model has not exactly `B` (say which B it has: [`BaseParameters::count`]).
    pub fn with_base_parameters<const B: usize>(self) -> Result<GenericBaseModel<N, B>, Error> {
        let base = BaseParameters::of(&self.model);
        if base.count() != B {
            return Err(Error::new(
                ErrorKind::Model,
                format!(
                    "model `{}` has {} base parameters, GenericBaseModel was instantiated with \
                     B = {B}",
                    self.model.name,
                    base.count()
                ),
            ));
        }
        let mut pi = alloc::vec![0.0; BODY_PARAMETERS * N];
        algorithms::model_parameters(&self.model, &mut pi);
        let nominal = SVector::from_column_slice(&base.apply(&pi));
        Ok(GenericBaseModel {
            generic: self,
            base,
            nominal,
        })
    }
}

impl<const N: usize, const B: usize> GenericBaseModel<N, B> {
    /// The generic model.
    pub fn generic(&self) -> &GenericModel<N> {
        &self.generic
    }

    /// The base parameters.
    pub fn base(&self) -> &BaseParameters {
        &self.base
    }

    /// `f`'s N × B result.
    fn base_matrix<T: Real>(&self, f: Function, inputs: &[&[T]]) -> SMatrix<T, N, B> {
        let g = &self.generic;
        let cx = Context {
            base: self.base.independent(),
            ..Context::new(&g.model, g.tip)
        };
        let mut m = SMatrix::<T, N, B>::from_element(T::zero());
        f.evaluate::<T, Fixed<N>>(
            Method::Direct,
            &cx,
            &Inputs::new(f.spec().inputs, inputs),
            &mut [m.as_mut_slice()],
        );
        m
    }
}

impl<const N: usize, const B: usize> core::ops::Deref for GenericBaseModel<N, B> {
    type Target = GenericModel<N>;
    fn deref(&self) -> &GenericModel<N> {
        &self.generic
    }
}

impl<const N: usize, const B: usize> BaseRegressorModel<N, B> for GenericBaseModel<N, B> {
    fn base_parameters(&self) -> SVector<f64, B> {
        self.nominal
    }

    fn base_regressor<T: Real>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        qdd: &SVector<T, N>,
    ) -> SMatrix<T, N, B> {
        let x = [q.as_slice(), qd.as_slice(), qdd.as_slice()];
        self.base_matrix(Function::BaseRegressor, &x)
    }

    fn base_regressor_reference<T: Real>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        qd_r: &SVector<T, N>,
        qdd_r: &SVector<T, N>,
    ) -> SMatrix<T, N, B> {
        let x = [
            q.as_slice(),
            qd.as_slice(),
            qd_r.as_slice(),
            qdd_r.as_slice(),
        ];
        self.base_matrix(Function::BaseRegressorReference, &x)
    }

    fn base_parameter_names(&self) -> [&str; B] {
        core::array::from_fn(|b| self.base.names()[b].as_str())
    }

    fn base_parameter_indices(&self) -> [usize; B] {
        core::array::from_fn(|b| self.base.independent()[b])
    }

    fn base_parameter_map<const P: usize>(&self) -> SMatrix<f64, B, P> {
        const { assert!(P == BODY_PARAMETERS * N, "P must be 10 N") };
        SMatrix::from_fn(|b, k| self.base.coefficient(b, k))
    }
}

/// Delegates the [`RobotModel`] and [`RegressorModel`] methods to the generic model.
macro_rules! delegate {
    ($($name:ident($($arg:ident),*) -> $ret:ty;)*) => {
        $(
            fn $name<T: Real>(&self, $($arg: &SVector<T, N>),*) -> $ret {
                self.generic.$name($($arg),*)
            }
        )*
    };
}

/// Implements [`RobotModel`] for a wrapper (`$ty<N, $k>`) of the `GenericModel` in its
/// `generic` field, every method delegated.
macro_rules! delegate_robot_model {
    ($ty:ident<N, $k:ident>) => {
        impl<const N: usize, const $k: usize> RobotModel<N> for $ty<N, $k> {
            fn joint_names(&self) -> [&str; N] {
                self.generic.joint_names()
            }
            delegate! {
                forward_kinematics(q) -> IsometryMatrix3<T>;
                jacobian(q) -> SMatrix<T, 6, N>;
                jacobian_dot_qdot(q, qd) -> SVector<T, 6>;
                mass_matrix(q) -> SMatrix<T, N, N>;
                mass_matrix_inverse(q) -> SMatrix<T, N, N>;
                coriolis_matrix(q, qd) -> SMatrix<T, N, N>;
                coriolis(q, qd) -> SVector<T, N>;
                gravity(q) -> SVector<T, N>;
                nonlinear_effects(q, qd) -> SVector<T, N>;
                inverse_dynamics(q, qd, qdd) -> SVector<T, N>;
                forward_dynamics(q, qd, tau) -> SVector<T, N>;
                dynamics_terms(q, qd) -> DynamicsTerms<T, N>;
            }
        }
    };
}

delegate_robot_model!(GenericBaseModel<N, B>);

impl<const N: usize, const B: usize, const P: usize> RegressorModel<N, P>
    for GenericBaseModel<N, B>
{
    fn parameters(&self) -> SVector<f64, P> {
        RegressorModel::<N, P>::parameters(&self.generic)
    }
    delegate! {
        regressor(q, qd, qdd) -> SMatrix<T, N, P>;
        regressor_reference(q, qd, qd_r, qdd_r) -> SMatrix<T, N, P>;
    }
    fn actuators(&self) -> [Actuator; N] {
        RegressorModel::<N, P>::actuators(&self.generic)
    }
}

impl<const N: usize, const P: usize> ParameterModel<N, P> for GenericModel<N> {
    fn mass_matrix_with<T: Real>(&self, q: &SVector<T, N>, pi: &SVector<T, P>) -> SMatrix<T, N, N> {
        const { assert!(P == BODY_PARAMETERS * N, "P must be 10 N") };
        self.matrix(Function::MassMatrixWith, &[q.as_slice(), pi.as_slice()])
    }

    fn nonlinear_effects_with<T: Real>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        pi: &SVector<T, P>,
    ) -> SVector<T, N> {
        const { assert!(P == BODY_PARAMETERS * N, "P must be 10 N") };
        let x = [q.as_slice(), qd.as_slice(), pi.as_slice()];
        self.matrix(Function::NonlinearEffectsWith, &x)
    }

    fn inverse_dynamics_with<T: Real>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        qdd: &SVector<T, N>,
        pi: &SVector<T, P>,
    ) -> SVector<T, N> {
        const { assert!(P == BODY_PARAMETERS * N, "P must be 10 N") };
        let x = [q.as_slice(), qd.as_slice(), qdd.as_slice(), pi.as_slice()];
        self.matrix(Function::InverseDynamicsWith, &x)
    }
}

impl<const N: usize> CentroidalModel<N> for GenericModel<N> {
    fn total_mass(&self) -> f64 {
        algorithms::total_mass(&self.model)
    }

    fn centre_of_mass<T: Real>(&self, q: &SVector<T, N>) -> SVector<T, 3> {
        self.matrix(Function::CentreOfMass, &[q.as_slice()])
    }

    fn centre_of_mass_jacobian<T: Real>(&self, q: &SVector<T, N>) -> SMatrix<T, 3, N> {
        self.matrix(Function::CentreOfMassJacobian, &[q.as_slice()])
    }

    fn centroidal_momentum_matrix<T: Real>(&self, q: &SVector<T, N>) -> SMatrix<T, 6, N> {
        self.matrix(Function::CentroidalMomentumMatrix, &[q.as_slice()])
    }

    fn centroidal_momentum_bias<T: Real>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
    ) -> SVector<T, 6> {
        let x = [q.as_slice(), qd.as_slice()];
        self.matrix(Function::CentroidalMomentumBias, &x)
    }
}

/// A [`GenericModel`] with `F` frames: the run-time [`FramesModel`] (made by
/// [`GenericModel::with_frames`]).
#[derive(Clone, Debug, PartialEq)]
pub struct GenericFramesModel<const N: usize, const F: usize> {
    generic: GenericModel<N>,
    /// Each frame's index in `model.frames`.
    frames: [usize; F],
}

impl<const N: usize> GenericModel<N> {
    /// This model with the frames `names` (frame names of the model, e.g. both grippers);
    /// fails naming the first that is not a frame of the model.
    pub fn with_frames<const F: usize>(
        self,
        names: [&str; F],
    ) -> Result<GenericFramesModel<N, F>, Error> {
        let frames = self.model.frame_indices(names)?;
        Ok(GenericFramesModel {
            generic: self,
            frames,
        })
    }
}

impl<const N: usize, const F: usize> GenericFramesModel<N, F> {
    /// The generic model.
    pub fn generic(&self) -> &GenericModel<N> {
        &self.generic
    }

    /// The model frame (index into `model().frames`) of `frame`.
    pub fn frame_index(&self, frame: FrameId<F>) -> usize {
        self.frames[frame.index()]
    }

    /// `f`'s result for `frame`.
    #[inline(always)]
    fn frame_matrix<T: Real, const R: usize, const C: usize>(
        &self,
        f: Function,
        frame: FrameId<F>,
        inputs: &[&[T]],
    ) -> SMatrix<T, R, C> {
        let cx = Context::new(&self.generic.model, self.frame_index(frame));
        let mut m = SMatrix::<T, R, C>::from_element(T::zero());
        f.evaluate::<T, Fixed<N>>(
            Method::Direct,
            &cx,
            &Inputs::new(f.spec().inputs, inputs),
            &mut [m.as_mut_slice()],
        );
        m
    }
}

impl<const N: usize, const F: usize> core::ops::Deref for GenericFramesModel<N, F> {
    type Target = GenericModel<N>;
    fn deref(&self) -> &GenericModel<N> {
        &self.generic
    }
}

impl<const N: usize, const F: usize> FramesModel<N, F> for GenericFramesModel<N, F> {
    fn frame_names(&self) -> [&str; F] {
        core::array::from_fn(|k| self.generic.model.frames[self.frames[k]].name.as_str())
    }

    fn frame_pose<T: Real>(&self, frame: FrameId<F>, q: &SVector<T, N>) -> IsometryMatrix3<T> {
        let zero = <T as crate::Real>::zero();
        let (mut t, mut r) = ([zero; 3], [zero; 9]);
        let cx = Context::new(&self.generic.model, self.frame_index(frame));
        let f = Function::FramePose;
        f.evaluate::<T, Fixed<N>>(
            Method::Direct,
            &cx,
            &Inputs::new(f.spec().inputs, &[q.as_slice()]),
            &mut [&mut t, &mut r],
        );
        isometry(t, &r)
    }

    fn frame_jacobian<T: Real>(&self, frame: FrameId<F>, q: &SVector<T, N>) -> SMatrix<T, 6, N> {
        self.frame_matrix(Function::FrameJacobian, frame, &[q.as_slice()])
    }

    fn frame_jacobian_dot_qdot<T: Real>(
        &self,
        frame: FrameId<F>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
    ) -> SVector<T, 6> {
        let x = [q.as_slice(), qd.as_slice()];
        self.frame_matrix(Function::FrameJacobianDotQdot, frame, &x)
    }

    fn frames_dynamics_terms<T: Real>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
    ) -> FramesDynamicsTerms<T, N, F> {
        let g = &self.generic;
        let cx = Context {
            frames: &self.frames,
            ..Context::new(&g.model, g.tip)
        };
        frames_dynamics_terms::<T, Fixed<N>, N, F>(&cx, &[q.as_slice(), qd.as_slice()])
    }
}

delegate_robot_model!(GenericFramesModel<N, F>);

impl<const N: usize, const F: usize> CentroidalModel<N> for GenericFramesModel<N, F> {
    fn total_mass(&self) -> f64 {
        self.generic.total_mass()
    }
    delegate! {
        centre_of_mass(q) -> SVector<T, 3>;
        centre_of_mass_jacobian(q) -> SMatrix<T, 3, N>;
        centroidal_momentum_matrix(q) -> SMatrix<T, 6, N>;
        centroidal_momentum_bias(q, qd) -> SVector<T, 6>;
    }
}
