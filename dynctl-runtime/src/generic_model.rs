//! [`GenericModel`]: the run-time algorithms behind the [`RobotModel`] trait.

use crate::algorithms;
use crate::model::Model;
use crate::nalgebra::{
    IsometryMatrix3, Matrix3, Rotation3, SMatrix, SVector, Translation3, Vector3,
};
use crate::robot_model::RobotModel;
use crate::spatial::Pose;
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

    fn gravity_vec<T: Float>(&self) -> [T; 3] {
        self.model.gravity.map(<T as crate::Real>::from_f64)
    }
}

/// Converts a dynctl pose to an nalgebra isometry (rotation matrix and translation).
pub(crate) fn pose_to_isometry<T: Float>(p: &Pose<T>) -> IsometryMatrix3<T> {
    let r = p.rot.0;
    let m = Matrix3::new(
        r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
    );
    IsometryMatrix3::from_parts(
        Translation3::from(Vector3::from(p.trans.0)),
        Rotation3::from_matrix_unchecked(m),
    )
}

impl<const N: usize> RobotModel<N> for GenericModel<N> {
    fn joint_names(&self) -> [&str; N] {
        core::array::from_fn(|i| self.model.joints[i].name.as_str())
    }

    fn forward_kinematics<T: Float>(&self, q: &SVector<T, N>) -> IsometryMatrix3<T> {
        pose_to_isometry(&algorithms::frame_placement(
            &self.model,
            self.tip,
            q.as_slice(),
        ))
    }

    fn jacobian<T: Float>(&self, q: &SVector<T, N>) -> SMatrix<T, 6, N> {
        let mut j = SMatrix::<T, 6, N>::zeros();
        algorithms::frame_jacobian::<T, Fixed<N>>(
            &self.model,
            self.tip,
            q.as_slice(),
            j.as_mut_slice(),
        );
        j
    }

    fn jacobian_dot_qdot<T: Float>(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, 6> {
        SVector::from(algorithms::frame_jacobian_dot_qdot::<T, Fixed<N>>(
            &self.model,
            self.tip,
            q.as_slice(),
            qd.as_slice(),
        ))
    }

    fn mass_matrix<T: Float>(&self, q: &SVector<T, N>) -> SMatrix<T, N, N> {
        let mut m = SMatrix::<T, N, N>::zeros();
        algorithms::crba::<T, Fixed<N>>(&self.model, q.as_slice(), m.as_mut_slice());
        m
    }

    fn mass_matrix_inverse<T: Float>(&self, q: &SVector<T, N>) -> SMatrix<T, N, N> {
        let mut h = SMatrix::<T, N, N>::zeros();
        let mut out = SMatrix::<T, N, N>::zeros();
        algorithms::mass_matrix_inverse::<T, Fixed<N>>(
            &self.model,
            q.as_slice(),
            h.as_mut_slice(),
            out.as_mut_slice(),
        );
        out
    }

    fn coriolis_matrix<T: Float>(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SMatrix<T, N, N> {
        let mut c = SMatrix::<T, N, N>::zeros();
        algorithms::coriolis_matrix::<T, Fixed<N>>(
            &self.model,
            q.as_slice(),
            qd.as_slice(),
            c.as_mut_slice(),
        );
        c
    }

    fn coriolis<T: Float>(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, N> {
        let mut tau = SVector::<T, N>::zeros();
        let zero = SVector::<T, N>::zeros();
        algorithms::rnea::<T, Fixed<N>>(
            &self.model,
            q.as_slice(),
            qd.as_slice(),
            zero.as_slice(),
            [<T as crate::Real>::zero(); 3],
            tau.as_mut_slice(),
        );
        tau
    }

    fn gravity<T: Float>(&self, q: &SVector<T, N>) -> SVector<T, N> {
        let mut tau = SVector::<T, N>::zeros();
        let zero = SVector::<T, N>::zeros();
        algorithms::rnea::<T, Fixed<N>>(
            &self.model,
            q.as_slice(),
            zero.as_slice(),
            zero.as_slice(),
            self.gravity_vec(),
            tau.as_mut_slice(),
        );
        tau
    }

    fn nonlinear_effects<T: Float>(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, N> {
        let zero = SVector::<T, N>::zeros();
        self.inverse_dynamics(q, qd, &zero)
    }

    fn inverse_dynamics<T: Float>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        qdd: &SVector<T, N>,
    ) -> SVector<T, N> {
        let mut tau = SVector::<T, N>::zeros();
        algorithms::rnea::<T, Fixed<N>>(
            &self.model,
            q.as_slice(),
            qd.as_slice(),
            qdd.as_slice(),
            self.gravity_vec(),
            tau.as_mut_slice(),
        );
        tau
    }

    fn forward_dynamics<T: Float>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        tau: &SVector<T, N>,
    ) -> SVector<T, N> {
        let mut qdd = SVector::<T, N>::zeros();
        algorithms::aba::<T, Fixed<N>>(
            &self.model,
            q.as_slice(),
            qd.as_slice(),
            tau.as_slice(),
            self.gravity_vec(),
            qdd.as_mut_slice(),
        );
        qdd
    }
}
