//! [`GenericFloatingModel`]: the run-time algorithms behind [`FloatingModel`] and
//! [`FloatingFramesModel`].

use super::fixed::frames_dynamics_terms;
use crate::model::Model;
use crate::nalgebra::{IsometryMatrix3, SMatrix, SVector};
use crate::registry::{Context, Function, Inputs};
use crate::traits::{FloatingCentroidalModel, FloatingFramesModel, FloatingModel};
use crate::{Bounded, Error, ErrorKind, FrameId, FramesDynamicsTerms, Real};
use alloc::format;

/// A free-flying-base model evaluated by the generic algorithms at run time (the registry's
/// compositions, as [`GenericModel`](crate::GenericModel) for a fixed base): `NQ = n + 7`,
/// `NV = n + 6` for `n` joints. Per-call temporaries live on the stack ([`Bounded<NV>`]), so
/// no call allocates.
#[derive(Clone, Debug, PartialEq)]
pub struct GenericFloatingModel<const NQ: usize, const NV: usize> {
    model: Model,
}

impl<const NQ: usize, const NV: usize> GenericFloatingModel<NQ, NV> {
    /// Wraps `model`, which must have a free-flying root ([`Root::FreeFlyer`](crate::Root))
    /// and `NQ − 7 = NV − 6` joints.
    pub fn new(model: Model) -> Result<Self, Error> {
        model.validate()?;
        let fail = |what: &str| {
            Err(Error::new(
                ErrorKind::Model,
                format!("model `{}` {what}", model.name),
            ))
        };
        if !model.is_floating() {
            return fail("has a fixed base; GenericFloatingModel needs a free-flying one");
        }
        if model.nq() != NQ || model.nv() != NV {
            return fail(&format!(
                "has nq = {}, nv = {} ({} joints), GenericFloatingModel was instantiated with \
                 NQ = {NQ}, NV = {NV}",
                model.nq(),
                model.nv(),
                model.dof()
            ));
        }
        Ok(GenericFloatingModel { model })
    }

    /// The underlying model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// This model with the frames `names` (frame names of the model, e.g. the feet); fails
    /// naming the first that is not a frame of the model.
    pub fn with_frames<const F: usize>(
        self,
        names: [&str; F],
    ) -> Result<GenericFloatingFramesModel<NQ, NV, F>, Error> {
        let frames = self.model.frame_indices(names)?;
        Ok(GenericFloatingFramesModel {
            generic: self,
            frames,
        })
    }

    /// `f`'s one result (a matrix or vector of `R × C`) at `inputs`, with `tip` as the frame.
    #[inline(always)]
    fn matrix<T: Real, const R: usize, const C: usize>(
        &self,
        f: Function,
        tip: usize,
        inputs: &[&[T]],
    ) -> SMatrix<T, R, C> {
        self.matrix_in(&Context::new(&self.model, tip), f, inputs)
    }

    /// `f`'s one result (`R × C`) at `inputs` in `cx` (a context of this model).
    #[inline(always)]
    pub(super) fn matrix_in<T: Real, const R: usize, const C: usize>(
        &self,
        cx: &Context<'_>,
        f: Function,
        inputs: &[&[T]],
    ) -> SMatrix<T, R, C> {
        let mut m = SMatrix::<T, R, C>::from_element(T::zero());
        f.evaluate::<T, Bounded<NV>>(
            f.spec().methods[0],
            cx,
            &Inputs::new(f.spec().inputs, inputs),
            &mut [m.as_mut_slice()],
        );
        m
    }
}

/// The base frame (frame 0 is unused by the joint-space functions).
pub(super) const NO_TIP: usize = 0;

impl<const NQ: usize, const NV: usize> FloatingModel<NQ, NV> for GenericFloatingModel<NQ, NV> {
    fn joint_names(&self) -> impl ExactSizeIterator<Item = &str> {
        self.model.joints.iter().map(|j| j.name.as_str())
    }

    fn mass_matrix<T: Real>(&self, q: &SVector<T, NQ>) -> SMatrix<T, NV, NV> {
        self.matrix(Function::MassMatrix, NO_TIP, &[q.as_slice()])
    }

    fn mass_matrix_inverse<T: Real>(&self, q: &SVector<T, NQ>) -> SMatrix<T, NV, NV> {
        self.matrix(Function::MassMatrixInverse, NO_TIP, &[q.as_slice()])
    }

    fn coriolis_matrix<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
    ) -> SMatrix<T, NV, NV> {
        let x = [q.as_slice(), v.as_slice()];
        self.matrix(Function::CoriolisMatrix, NO_TIP, &x)
    }

    fn coriolis<T: Real>(&self, q: &SVector<T, NQ>, v: &SVector<T, NV>) -> SVector<T, NV> {
        self.matrix(Function::Coriolis, NO_TIP, &[q.as_slice(), v.as_slice()])
    }

    fn gravity<T: Real>(&self, q: &SVector<T, NQ>) -> SVector<T, NV> {
        self.matrix(Function::Gravity, NO_TIP, &[q.as_slice()])
    }

    fn nonlinear_effects<T: Real>(&self, q: &SVector<T, NQ>, v: &SVector<T, NV>) -> SVector<T, NV> {
        let x = [q.as_slice(), v.as_slice()];
        self.matrix(Function::NonlinearEffects, NO_TIP, &x)
    }

    fn inverse_dynamics<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
        a: &SVector<T, NV>,
    ) -> SVector<T, NV> {
        let x = [q.as_slice(), v.as_slice(), a.as_slice()];
        self.matrix(Function::InverseDynamics, NO_TIP, &x)
    }

    fn forward_dynamics<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
        tau: &SVector<T, NV>,
    ) -> SVector<T, NV> {
        let x = [q.as_slice(), v.as_slice(), tau.as_slice()];
        self.matrix(Function::ForwardDynamics, NO_TIP, &x)
    }
}

impl<const NQ: usize, const NV: usize> FloatingCentroidalModel<NQ, NV>
    for GenericFloatingModel<NQ, NV>
{
    fn total_mass(&self) -> f64 {
        crate::algorithms::total_mass(&self.model)
    }

    fn centre_of_mass<T: Real>(&self, q: &SVector<T, NQ>) -> SVector<T, 3> {
        self.matrix(Function::CentreOfMass, NO_TIP, &[q.as_slice()])
    }

    fn centre_of_mass_jacobian<T: Real>(&self, q: &SVector<T, NQ>) -> SMatrix<T, 3, NV> {
        self.matrix(Function::CentreOfMassJacobian, NO_TIP, &[q.as_slice()])
    }

    fn centroidal_momentum_matrix<T: Real>(&self, q: &SVector<T, NQ>) -> SMatrix<T, 6, NV> {
        self.matrix(Function::CentroidalMomentumMatrix, NO_TIP, &[q.as_slice()])
    }

    fn centroidal_momentum_bias<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
    ) -> SVector<T, 6> {
        let x = [q.as_slice(), v.as_slice()];
        self.matrix(Function::CentroidalMomentumBias, NO_TIP, &x)
    }
}

/// A [`GenericFloatingModel`] with `F` frames: the run-time [`FloatingFramesModel`] (made by
/// [`GenericFloatingModel::with_frames`]).
#[derive(Clone, Debug, PartialEq)]
pub struct GenericFloatingFramesModel<const NQ: usize, const NV: usize, const F: usize> {
    generic: GenericFloatingModel<NQ, NV>,
    /// Each frame's index in `model.frames`.
    frames: [usize; F],
}

impl<const NQ: usize, const NV: usize, const F: usize> GenericFloatingFramesModel<NQ, NV, F> {
    /// The generic model.
    pub fn generic(&self) -> &GenericFloatingModel<NQ, NV> {
        &self.generic
    }

    /// The model frame (index into `model().frames`) of `frame`.
    pub fn frame_index(&self, frame: FrameId<F>) -> usize {
        self.frames[frame.index()]
    }
}

impl<const NQ: usize, const NV: usize, const F: usize> core::ops::Deref
    for GenericFloatingFramesModel<NQ, NV, F>
{
    type Target = GenericFloatingModel<NQ, NV>;
    fn deref(&self) -> &GenericFloatingModel<NQ, NV> {
        &self.generic
    }
}

/// Forwards the [`FloatingModel`] methods to the wrapped generic model.
macro_rules! forward {
    ($($name:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {
        $(fn $name<T: Real>(&self, $($arg: $ty),*) -> $ret {
            self.generic.$name($($arg),*)
        })*
    };
}

/// Implements [`FloatingModel`] for a wrapper (`$ty<NQ, NV, $k>`) of the
/// [`GenericFloatingModel`] in its `generic` field, every method forwarded.
macro_rules! delegate_floating_model {
    ($ty:ident<NQ, NV, $k:ident>) => {
        impl<const NQ: usize, const NV: usize, const $k: usize> FloatingModel<NQ, NV>
            for $ty<NQ, NV, $k>
        {
            fn joint_names(&self) -> impl ExactSizeIterator<Item = &str> {
                self.generic.joint_names()
            }
            forward! {
                mass_matrix(q: &SVector<T, NQ>) -> SMatrix<T, NV, NV>;
                mass_matrix_inverse(q: &SVector<T, NQ>) -> SMatrix<T, NV, NV>;
                coriolis_matrix(q: &SVector<T, NQ>, v: &SVector<T, NV>) -> SMatrix<T, NV, NV>;
                coriolis(q: &SVector<T, NQ>, v: &SVector<T, NV>) -> SVector<T, NV>;
                gravity(q: &SVector<T, NQ>) -> SVector<T, NV>;
                nonlinear_effects(q: &SVector<T, NQ>, v: &SVector<T, NV>) -> SVector<T, NV>;
                inverse_dynamics(q: &SVector<T, NQ>, v: &SVector<T, NV>, a: &SVector<T, NV>)
                    -> SVector<T, NV>;
                forward_dynamics(q: &SVector<T, NQ>, v: &SVector<T, NV>, tau: &SVector<T, NV>)
                    -> SVector<T, NV>;
            }
        }
    };
}
pub(super) use {delegate_floating_model, forward};

delegate_floating_model!(GenericFloatingFramesModel<NQ, NV, F>);

impl<const NQ: usize, const NV: usize, const F: usize> FloatingCentroidalModel<NQ, NV>
    for GenericFloatingFramesModel<NQ, NV, F>
{
    fn total_mass(&self) -> f64 {
        self.generic.total_mass()
    }
    forward! {
        centre_of_mass(q: &SVector<T, NQ>) -> SVector<T, 3>;
        centre_of_mass_jacobian(q: &SVector<T, NQ>) -> SMatrix<T, 3, NV>;
        centroidal_momentum_matrix(q: &SVector<T, NQ>) -> SMatrix<T, 6, NV>;
        centroidal_momentum_bias(q: &SVector<T, NQ>, v: &SVector<T, NV>) -> SVector<T, 6>;
    }
}

impl<const NQ: usize, const NV: usize, const F: usize> FloatingFramesModel<NQ, NV, F>
    for GenericFloatingFramesModel<NQ, NV, F>
{
    fn frame_names(&self) -> [&str; F] {
        core::array::from_fn(|k| self.generic.model.frames[self.frames[k]].name.as_str())
    }

    fn frame_pose<T: Real>(&self, frame: FrameId<F>, q: &SVector<T, NQ>) -> IsometryMatrix3<T> {
        let zero = <T as crate::Real>::zero();
        let (mut t, mut r) = ([zero; 3], [zero; 9]);
        let cx = Context::new(&self.generic.model, self.frame_index(frame));
        let f = Function::FramePose;
        let out: &mut [&mut [T]] = &mut [&mut t, &mut r];
        f.evaluate::<T, Bounded<NV>>(
            f.spec().methods[0],
            &cx,
            &Inputs::new(f.spec().inputs, &[q.as_slice()]),
            out,
        );
        crate::generic::fixed::isometry(t, &r)
    }

    fn frame_jacobian<T: Real>(&self, frame: FrameId<F>, q: &SVector<T, NQ>) -> SMatrix<T, 6, NV> {
        let tip = self.frame_index(frame);
        self.generic
            .matrix(Function::FrameJacobian, tip, &[q.as_slice()])
    }

    fn frame_jacobian_dot_qdot<T: Real>(
        &self,
        frame: FrameId<F>,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
    ) -> SVector<T, 6> {
        let (tip, x) = (self.frame_index(frame), [q.as_slice(), v.as_slice()]);
        self.generic.matrix(Function::FrameJacobianDotQdot, tip, &x)
    }

    fn frames_dynamics_terms<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
    ) -> FramesDynamicsTerms<T, NV, F> {
        let cx = Context {
            frames: &self.frames,
            ..Context::new(&self.generic.model, NO_TIP)
        };
        frames_dynamics_terms::<T, Bounded<NV>, NV, F>(&cx, &[q.as_slice(), v.as_slice()])
    }
}
