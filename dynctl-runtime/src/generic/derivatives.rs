//! The derivative groups of [`GenericModel`] and [`GenericFloatingModel`]: one declaration of
//! the impl (`derivative_impl!`) over the sizes, instantiated for both bases.

use super::floating::NO_TIP;
use crate::nalgebra::{SMatrix, SVector};
use crate::registry::{Context, Function, Inputs};
use crate::traits::{DerivativeModel, FloatingDerivativeModel};
use crate::{Bounded, GenericFloatingModel, GenericModel, Real};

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

/// Implements the derivative trait `$trait<$tg…>` for `$ty<$yg…>` (generic over `$g…`) by the
/// registry's compositions, `self.$eval(f, inputs, out)` evaluating each: configurations of
/// `$nq` entries, velocities and results of `$nv` (both `N` on a fixed base).
macro_rules! derivative_impl {
    ([$(const $g:ident: usize),+] $trait:ident<$($tg:ident),+> for $ty:ident<$($yg:ident),+>,
        $nq:ident, $nv:ident, $eval:ident) => {
        impl<$(const $g: usize),+> $trait<$($tg),+> for $ty<$($yg),+> {
            fn inverse_dynamics_derivatives<T: Real>(
                &self,
                q: &SVector<T, $nq>,
                v: &SVector<T, $nv>,
                a: &SVector<T, $nv>,
            ) -> (SMatrix<T, $nv, $nv>, SMatrix<T, $nv, $nv>) {
                let mut dq = SMatrix::<T, $nv, $nv>::from_element(T::zero());
                let mut dv = dq;
                let x = [q.as_slice(), v.as_slice(), a.as_slice()];
                let out = &mut [dq.as_mut_slice(), dv.as_mut_slice()];
                self.$eval(Function::InverseDynamicsDerivatives, &x, out);
                (dq, dv)
            }

            fn forward_dynamics_derivatives<T: Real>(
                &self,
                q: &SVector<T, $nq>,
                v: &SVector<T, $nv>,
                tau: &SVector<T, $nv>,
            ) -> (SMatrix<T, $nv, $nv>, SMatrix<T, $nv, $nv>, SMatrix<T, $nv, $nv>) {
                let mut dq = SMatrix::<T, $nv, $nv>::from_element(T::zero());
                let (mut dv, mut minv) = (dq, dq);
                let x = [q.as_slice(), v.as_slice(), tau.as_slice()];
                let out = &mut [dq.as_mut_slice(), dv.as_mut_slice(), minv.as_mut_slice()];
                self.$eval(Function::ForwardDynamicsDerivatives, &x, out);
                (dq, dv, minv)
            }

            fn mass_matrix_dot<T: Real>(
                &self,
                q: &SVector<T, $nq>,
                v: &SVector<T, $nv>,
            ) -> SMatrix<T, $nv, $nv> {
                let mut m = SMatrix::<T, $nv, $nv>::from_element(T::zero());
                let x = [q.as_slice(), v.as_slice()];
                self.$eval(Function::MassMatrixDot, &x, &mut [m.as_mut_slice()]);
                m
            }

            fn gravity_derivative<T: Real>(&self, q: &SVector<T, $nq>) -> SMatrix<T, $nv, $nv> {
                let mut m = SMatrix::<T, $nv, $nv>::from_element(T::zero());
                let x = [q.as_slice()];
                self.$eval(Function::GravityDerivative, &x, &mut [m.as_mut_slice()]);
                m
            }
        }
    };
}

derivative_impl!([const N: usize] DerivativeModel<N> for GenericModel<N>, N, N, eval);
derivative_impl!(
    [const NQ: usize, const NV: usize] FloatingDerivativeModel<NQ, NV>
        for GenericFloatingModel<NQ, NV>,
    NQ,
    NV,
    eval_derivative
);
