//! The derivative group of [`GenericFloatingModel`].

use super::floating::NO_TIP;
use crate::nalgebra::{SMatrix, SVector};
use crate::registry::{Context, Function, Inputs};
use crate::traits::FloatingDerivativeModel;
use crate::{Bounded, GenericFloatingModel, Real};

impl<const NQ: usize, const NV: usize> GenericFloatingModel<NQ, NV> {
    /// `f` at `inputs` into `out` (its blocks) by its first method. The storage holds NQ
    /// entries: the dual configuration of the derivatives has NQ, one more than NV.
    #[inline(always)]
    fn eval_derivative<T: Real>(&self, f: Function, inputs: &[&[T]], out: &mut [&mut [T]]) {
        let cx = Context::new(self.model(), NO_TIP);
        let x = Inputs::new(f.spec().inputs, inputs);
        f.evaluate::<T, Bounded<NQ>>(f.spec().methods[0], &cx, &x, out);
    }
}

impl<const NQ: usize, const NV: usize> FloatingDerivativeModel<NQ, NV>
    for GenericFloatingModel<NQ, NV>
{
    fn inverse_dynamics_derivatives<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
        a: &SVector<T, NV>,
    ) -> (SMatrix<T, NV, NV>, SMatrix<T, NV, NV>) {
        let mut dq = SMatrix::<T, NV, NV>::from_element(T::zero());
        let mut dv = dq;
        let x = [q.as_slice(), v.as_slice(), a.as_slice()];
        let out = &mut [dq.as_mut_slice(), dv.as_mut_slice()];
        self.eval_derivative(Function::InverseDynamicsDerivatives, &x, out);
        (dq, dv)
    }

    fn forward_dynamics_derivatives<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
        tau: &SVector<T, NV>,
    ) -> (SMatrix<T, NV, NV>, SMatrix<T, NV, NV>, SMatrix<T, NV, NV>) {
        let mut dq = SMatrix::<T, NV, NV>::from_element(T::zero());
        let (mut dv, mut minv) = (dq, dq);
        let x = [q.as_slice(), v.as_slice(), tau.as_slice()];
        let out = &mut [dq.as_mut_slice(), dv.as_mut_slice(), minv.as_mut_slice()];
        self.eval_derivative(Function::ForwardDynamicsDerivatives, &x, out);
        (dq, dv, minv)
    }

    fn mass_matrix_dot<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
    ) -> SMatrix<T, NV, NV> {
        let mut m = SMatrix::<T, NV, NV>::from_element(T::zero());
        let x = [q.as_slice(), v.as_slice()];
        self.eval_derivative(Function::MassMatrixDot, &x, &mut [m.as_mut_slice()]);
        m
    }

    fn gravity_derivative<T: Real>(&self, q: &SVector<T, NQ>) -> SMatrix<T, NV, NV> {
        let mut m = SMatrix::<T, NV, NV>::from_element(T::zero());
        let x = [q.as_slice()];
        self.eval_derivative(Function::GravityDerivative, &x, &mut [m.as_mut_slice()]);
        m
    }
}
