//! Where the algorithms take the body inertias from: the model, or a parameter vector.

use crate::model::{Model, Root};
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

    /// The free-flying base body's inertia about its origin in base axes, `None` for a fixed
    /// base.
    fn base(&self, model: &Model) -> Option<Inertia<T>>;
}

/// The bodies that carry inertial parameters: the joints' bodies, and the free-flying base
/// first when the root is one (Pinocchio's `model.inertias[1..]` on a `JointModelFreeFlyer`
/// model).
#[inline(always)]
pub fn parameter_bodies(model: &Model) -> usize {
    model.dof() + usize::from(model.is_floating())
}

/// The number of inertial parameters P of `model`: 10 per body, the free-flying base's
/// included (`10 (n + 1)` on a floating base, `10 n` on a fixed one).
#[inline(always)]
pub fn parameter_count(model: &Model) -> usize {
    BODY_PARAMETERS * parameter_bodies(model)
}

/// The index in π of joint `i`'s body's first parameter: `10 i`, or `10 (i + 1)` after the
/// free-flying base's ten.
#[inline(always)]
pub(crate) fn body_parameter_start(model: &Model, i: usize) -> usize {
    BODY_PARAMETERS * (i + usize::from(model.is_floating()))
}

/// The model's own (constant) inertias.
#[derive(Clone, Copy, Debug, Default)]
pub struct ModelInertias;

impl<T: Real> Inertias<T> for ModelInertias {
    #[inline(always)]
    fn inertia(&self, model: &Model, i: usize) -> Inertia<T> {
        Inertia::from_f64(&model.joints[i].inertia)
    }

    #[inline(always)]
    fn base(&self, model: &Model) -> Option<Inertia<T>> {
        super::root::base_inertia(model)
    }
}

/// Inertias from a parameter vector π: [`BODY_PARAMETERS`] per body in joint order, in
/// Pinocchio's layout (see [`Inertia::from_parameters`]); `π.len()` is [`parameter_count`]:
/// `10 · dof`, or on a free-flying base `10 (dof + 1)` with the base body's ten first.
#[derive(Clone, Copy, Debug)]
pub struct Parameters<'a, T>(pub &'a [T]);

impl<T: Real> Inertias<T> for Parameters<'_, T> {
    #[inline(always)]
    fn inertia(&self, model: &Model, i: usize) -> Inertia<T> {
        let k = body_parameter_start(model, i);
        Inertia::from_parameters(&self.0[k..k + BODY_PARAMETERS])
    }

    #[inline(always)]
    fn base(&self, model: &Model) -> Option<Inertia<T>> {
        model
            .is_floating()
            .then(|| Inertia::from_parameters(&self.0[..BODY_PARAMETERS]))
    }
}

/// The nominal parameter vector π of `model` (see [`Parameters`]), written into `pi`
/// ([`parameter_count`] entries: a free-flying base's ten first).
pub fn model_parameters(model: &Model, pi: &mut [f64]) {
    if let Root::FreeFlyer { inertia } = &model.root {
        pi[..BODY_PARAMETERS].copy_from_slice(&inertia.to_parameters());
    }
    for (i, joint) in model.joints.iter().enumerate() {
        let (k, p) = (
            body_parameter_start(model, i),
            joint.inertia.to_parameters(),
        );
        pi[k..k + BODY_PARAMETERS].copy_from_slice(&p);
    }
}
