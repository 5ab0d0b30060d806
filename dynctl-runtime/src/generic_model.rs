//! [`GenericModel`]: the run-time algorithms behind the [`RobotModel`] trait.

use crate::model::Model;
use crate::nalgebra::{
    IsometryMatrix3, Matrix3, Rotation3, SMatrix, SVector, Translation3, Vector3,
};
use crate::registry::{Context, Function};
use crate::robot_model::{DynamicsTerms, RobotModel};
use crate::{Error, ErrorKind};
use crate::{Fixed, Float};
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
    pub fn new(model: Model, tip: Option<&str>) -> Result<Self, Error> {
        model.validate()?;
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
    fn eval<T: Float>(&self, f: Function, inputs: &[&[T]], out: &mut [&mut [T]]) {
        let cx = Context {
            model: &self.model,
            tip: self.tip,
        };
        f.evaluate::<T, Fixed<N>>(f.spec().methods[0], &cx, inputs, out);
    }

    /// `f`'s one N×N (or 6×N, N-vector, 6-vector) result.
    #[inline(always)]
    fn matrix<T: Float, const R: usize, const C: usize>(
        &self,
        f: Function,
        inputs: &[&[T]],
    ) -> SMatrix<T, R, C> {
        let mut m = SMatrix::<T, R, C>::zeros();
        self.eval(f, inputs, &mut [m.as_mut_slice()]);
        m
    }
}

/// The isometry of the two blocks of a pose: translation and row-major rotation.
fn isometry<T: Float>(t: [T; 3], r: &[T]) -> IsometryMatrix3<T> {
    let m = Matrix3::from_row_slice(r);
    IsometryMatrix3::from_parts(
        Translation3::from(Vector3::from(t)),
        Rotation3::from_matrix_unchecked(m),
    )
}

impl<const N: usize> RobotModel<N> for GenericModel<N> {
    fn joint_names(&self) -> [&str; N] {
        core::array::from_fn(|i| self.model.joints[i].name.as_str())
    }

    fn forward_kinematics<T: Float>(&self, q: &SVector<T, N>) -> IsometryMatrix3<T> {
        let zero = <T as crate::Real>::zero();
        let (mut t, mut r) = ([zero; 3], [zero; 9]);
        self.eval(
            Function::ForwardKinematics,
            &[q.as_slice()],
            &mut [&mut t, &mut r],
        );
        isometry(t, &r)
    }

    fn jacobian<T: Float>(&self, q: &SVector<T, N>) -> SMatrix<T, 6, N> {
        self.matrix(Function::Jacobian, &[q.as_slice()])
    }

    fn jacobian_dot_qdot<T: Float>(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, 6> {
        self.matrix(Function::JacobianDotQdot, &[q.as_slice(), qd.as_slice()])
    }

    fn mass_matrix<T: Float>(&self, q: &SVector<T, N>) -> SMatrix<T, N, N> {
        self.matrix(Function::MassMatrix, &[q.as_slice()])
    }

    fn mass_matrix_inverse<T: Float>(&self, q: &SVector<T, N>) -> SMatrix<T, N, N> {
        self.matrix(Function::MassMatrixInverse, &[q.as_slice()])
    }

    fn coriolis_matrix<T: Float>(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SMatrix<T, N, N> {
        self.matrix(Function::CoriolisMatrix, &[q.as_slice(), qd.as_slice()])
    }

    fn coriolis<T: Float>(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, N> {
        self.matrix(Function::Coriolis, &[q.as_slice(), qd.as_slice()])
    }

    fn gravity<T: Float>(&self, q: &SVector<T, N>) -> SVector<T, N> {
        self.matrix(Function::Gravity, &[q.as_slice()])
    }

    fn nonlinear_effects<T: Float>(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, N> {
        self.matrix(Function::NonlinearEffects, &[q.as_slice(), qd.as_slice()])
    }

    fn inverse_dynamics<T: Float>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        qdd: &SVector<T, N>,
    ) -> SVector<T, N> {
        let x = [q.as_slice(), qd.as_slice(), qdd.as_slice()];
        self.matrix(Function::InverseDynamics, &x)
    }

    fn forward_dynamics<T: Float>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        tau: &SVector<T, N>,
    ) -> SVector<T, N> {
        let x = [q.as_slice(), qd.as_slice(), tau.as_slice()];
        self.matrix(Function::ForwardDynamics, &x)
    }

    fn dynamics_terms<T: Float>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
    ) -> DynamicsTerms<T, N> {
        let zero = <T as crate::Real>::zero();
        let (mut t, mut r) = ([zero; 3], [zero; 9]);
        let mut jacobian = SMatrix::<T, 6, N>::zeros();
        let mut jacobian_dot_qdot = SVector::<T, 6>::zeros();
        let mut mass_matrix = SMatrix::<T, N, N>::zeros();
        let mut nonlinear_effects = SVector::<T, N>::zeros();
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
