//! The regressor and run-time-parameter groups of [`GenericFloatingModel`], and
//! [`GenericFloatingBaseModel`] for the base regressor.

use super::floating::{delegate_floating_model, forward, NO_TIP};
use crate::algorithms::base_parameters::BaseParameters;
use crate::algorithms::{self, parameter_count, BODY_PARAMETERS};
use crate::model::Actuator;
use crate::nalgebra::{SMatrix, SVector};
use crate::registry::{Context, Function};
use crate::traits::{
    FloatingBaseRegressorModel, FloatingModel, FloatingParameterModel, FloatingRegressorModel,
};
use crate::{Error, ErrorKind, GenericFloatingModel, Real};
use alloc::format;

/// `P = 10 (NV − 5)`: ten parameters for each of the `NV − 6` joints' bodies and the base's.
const fn floating_parameters(nv: usize) -> usize {
    BODY_PARAMETERS * (nv - 5)
}

impl<const NQ: usize, const NV: usize, const P: usize> FloatingRegressorModel<NQ, NV, P>
    for GenericFloatingModel<NQ, NV>
{
    fn parameters(&self) -> SVector<f64, P> {
        const { assert!(P == floating_parameters(NV), "P must be 10 (NV - 5)") };
        let mut pi = SVector::<f64, P>::zeros();
        algorithms::model_parameters(self.model(), pi.as_mut_slice());
        pi
    }

    fn regressor<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
        a: &SVector<T, NV>,
    ) -> SMatrix<T, NV, P> {
        const { assert!(P == floating_parameters(NV), "P must be 10 (NV - 5)") };
        let x = [q.as_slice(), v.as_slice(), a.as_slice()];
        self.matrix_in(&Context::new(self.model(), NO_TIP), Function::Regressor, &x)
    }

    fn regressor_reference<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
        v_r: &SVector<T, NV>,
        a_r: &SVector<T, NV>,
    ) -> SMatrix<T, NV, P> {
        const { assert!(P == floating_parameters(NV), "P must be 10 (NV - 5)") };
        let x = [q.as_slice(), v.as_slice(), v_r.as_slice(), a_r.as_slice()];
        let cx = Context::new(self.model(), NO_TIP);
        self.matrix_in(&cx, Function::RegressorReference, &x)
    }

    fn actuators(&self) -> impl ExactSizeIterator<Item = Actuator> {
        self.model().joints.iter().map(|j| j.actuator)
    }
}

impl<const NQ: usize, const NV: usize, const P: usize> FloatingParameterModel<NQ, NV, P>
    for GenericFloatingModel<NQ, NV>
{
    fn mass_matrix_with<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        pi: &SVector<T, P>,
    ) -> SMatrix<T, NV, NV> {
        const { assert!(P == floating_parameters(NV), "P must be 10 (NV - 5)") };
        let (cx, x) = (
            Context::new(self.model(), NO_TIP),
            [q.as_slice(), pi.as_slice()],
        );
        self.matrix_in(&cx, Function::MassMatrixWith, &x)
    }

    fn nonlinear_effects_with<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
        pi: &SVector<T, P>,
    ) -> SVector<T, NV> {
        const { assert!(P == floating_parameters(NV), "P must be 10 (NV - 5)") };
        let x = [q.as_slice(), v.as_slice(), pi.as_slice()];
        let cx = Context::new(self.model(), NO_TIP);
        self.matrix_in(&cx, Function::NonlinearEffectsWith, &x)
    }

    fn inverse_dynamics_with<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
        a: &SVector<T, NV>,
        pi: &SVector<T, P>,
    ) -> SVector<T, NV> {
        const { assert!(P == floating_parameters(NV), "P must be 10 (NV - 5)") };
        let x = [q.as_slice(), v.as_slice(), a.as_slice(), pi.as_slice()];
        let cx = Context::new(self.model(), NO_TIP);
        self.matrix_in(&cx, Function::InverseDynamicsWith, &x)
    }
}

/// A [`GenericFloatingModel`] with its [`BaseParameters`] (the base body's included): the
/// run-time [`FloatingBaseRegressorModel`] with `B` base parameters (checked against the
/// model's when it is made: [`GenericFloatingModel::with_base_parameters`]).
#[derive(Clone, Debug, PartialEq)]
pub struct GenericFloatingBaseModel<const NQ: usize, const NV: usize, const B: usize> {
    generic: GenericFloatingModel<NQ, NV>,
    base: BaseParameters,
    nominal: SVector<f64, B>,
}

impl<const NQ: usize, const NV: usize> GenericFloatingModel<NQ, NV> {
    /// This model with its base parameters computed ([`BaseParameters::of`]); fails when the
    /// model has not exactly `B` (the error says which B it has).
    pub fn with_base_parameters<const B: usize>(
        self,
    ) -> Result<GenericFloatingBaseModel<NQ, NV, B>, Error> {
        let base = BaseParameters::of(self.model());
        if base.count() != B {
            return Err(Error::new(
                ErrorKind::Model,
                format!(
                    "model `{}` has {} base parameters, GenericFloatingBaseModel was \
                     instantiated with B = {B}",
                    self.model().name,
                    base.count()
                ),
            ));
        }
        let mut pi = alloc::vec![0.0; parameter_count(self.model())];
        algorithms::model_parameters(self.model(), &mut pi);
        let nominal = SVector::from_column_slice(&base.apply(&pi));
        Ok(GenericFloatingBaseModel {
            generic: self,
            base,
            nominal,
        })
    }
}

impl<const NQ: usize, const NV: usize, const B: usize> GenericFloatingBaseModel<NQ, NV, B> {
    /// The generic model.
    pub fn generic(&self) -> &GenericFloatingModel<NQ, NV> {
        &self.generic
    }

    /// The base parameters.
    pub fn base(&self) -> &BaseParameters {
        &self.base
    }

    /// `f`'s NV × B result (a base regressor) at `inputs`.
    fn base_matrix<T: Real>(&self, f: Function, inputs: &[&[T]]) -> SMatrix<T, NV, B> {
        let cx = Context {
            base: self.base.independent(),
            ..Context::new(self.generic.model(), NO_TIP)
        };
        self.generic.matrix_in(&cx, f, inputs)
    }
}

impl<const NQ: usize, const NV: usize, const B: usize> core::ops::Deref
    for GenericFloatingBaseModel<NQ, NV, B>
{
    type Target = GenericFloatingModel<NQ, NV>;
    fn deref(&self) -> &GenericFloatingModel<NQ, NV> {
        &self.generic
    }
}

delegate_floating_model!(GenericFloatingBaseModel<NQ, NV, B>);

impl<const NQ: usize, const NV: usize, const B: usize> FloatingBaseRegressorModel<NQ, NV, B>
    for GenericFloatingBaseModel<NQ, NV, B>
{
    fn base_parameters(&self) -> SVector<f64, B> {
        self.nominal
    }

    fn base_regressor<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
        a: &SVector<T, NV>,
    ) -> SMatrix<T, NV, B> {
        let x = [q.as_slice(), v.as_slice(), a.as_slice()];
        self.base_matrix(Function::BaseRegressor, &x)
    }

    fn base_regressor_reference<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
        v_r: &SVector<T, NV>,
        a_r: &SVector<T, NV>,
    ) -> SMatrix<T, NV, B> {
        let x = [q.as_slice(), v.as_slice(), v_r.as_slice(), a_r.as_slice()];
        self.base_matrix(Function::BaseRegressorReference, &x)
    }

    fn base_parameter_names(&self) -> [&str; B] {
        core::array::from_fn(|b| self.base.names()[b].as_str())
    }

    fn base_parameter_indices(&self) -> [usize; B] {
        core::array::from_fn(|b| self.base.independent()[b])
    }

    fn base_parameter_map<const P: usize>(&self) -> SMatrix<f64, B, P> {
        const { assert!(P == floating_parameters(NV), "P must be 10 (NV - 5)") };
        SMatrix::from_fn(|b, k| self.base.coefficient(b, k))
    }
}

impl<const NQ: usize, const NV: usize, const B: usize, const P: usize>
    FloatingRegressorModel<NQ, NV, P> for GenericFloatingBaseModel<NQ, NV, B>
{
    fn parameters(&self) -> SVector<f64, P> {
        FloatingRegressorModel::<NQ, NV, P>::parameters(&self.generic)
    }
    forward! {
        regressor(q: &SVector<T, NQ>, v: &SVector<T, NV>, a: &SVector<T, NV>)
            -> SMatrix<T, NV, P>;
        regressor_reference(
            q: &SVector<T, NQ>, v: &SVector<T, NV>, v_r: &SVector<T, NV>, a_r: &SVector<T, NV>
        ) -> SMatrix<T, NV, P>;
    }
    fn actuators(&self) -> impl ExactSizeIterator<Item = Actuator> {
        FloatingRegressorModel::<NQ, NV, P>::actuators(&self.generic)
    }
}
