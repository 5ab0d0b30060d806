//! Where the algorithms take the body inertias from: the model, or a parameter vector.

use crate::model::Model;
use crate::spatial::Inertia;
use crate::Real;

/// The number of inertial parameters of one body (Pinocchio's dynamic-parameter layout,
/// `[m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]`, inertia about the body frame
/// origin in body axes).
pub const BODY_PARAMETERS: usize = 10;

/// A source of body inertias for the algorithms that take one (`rnea_with`, `crba_with`, …).
/// The algorithms are linear in what it returns.
pub trait Inertias<T: Real> {
    /// The inertia of body `i` of `model`, about its frame origin in body axes.
    fn inertia(&self, model: &Model, i: usize) -> Inertia<T>;
}

/// The model's own (constant) inertias.
#[derive(Clone, Copy, Debug, Default)]
pub struct ModelInertias;

impl<T: Real> Inertias<T> for ModelInertias {
    #[inline(always)]
    fn inertia(&self, model: &Model, i: usize) -> Inertia<T> {
        Inertia::from_f64(&model.joints[i].inertia)
    }
}

/// Inertias from a parameter vector π: [`BODY_PARAMETERS`] per body in joint order, in
/// Pinocchio's layout (see [`Inertia::from_parameters`]); `π.len()` is `10 · dof`.
#[derive(Clone, Copy, Debug)]
pub struct Parameters<'a, T>(pub &'a [T]);

impl<T: Real> Inertias<T> for Parameters<'_, T> {
    #[inline(always)]
    fn inertia(&self, _: &Model, i: usize) -> Inertia<T> {
        Inertia::from_parameters(&self.0[BODY_PARAMETERS * i..BODY_PARAMETERS * (i + 1)])
    }
}

/// The nominal parameter vector π of `model` (see [`Parameters`]), written into `pi`
/// (`10 · dof` entries).
pub fn model_parameters(model: &Model, pi: &mut [f64]) {
    for (i, joint) in model.joints.iter().enumerate() {
        let p = joint.inertia.to_parameters();
        pi[BODY_PARAMETERS * i..BODY_PARAMETERS * (i + 1)].copy_from_slice(&p);
    }
}
