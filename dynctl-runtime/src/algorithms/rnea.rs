//! Recursive Newton–Euler inverse dynamics.

use super::inertias::{Inertias, ModelInertias};
use crate::model::{Joint, Model};
use crate::spatial::{Force, Inertia, Pose, Vec3};
use crate::{JointKind, Real, Storage};

/// Inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` by the recursive Newton–Euler algorithm,
/// in body coordinates, with gravity `gravity` (base frame, m/s²) entering as a fictitious base
/// acceleration `a₀ = −g`. `tau` receives n efforts.
///
/// Calling it with `q̇ = 0, q̈ = 0` gives `g(q)`; with zero gravity and `q̈ = 0`, `C(q, q̇) q̇`.
///
/// The forward pass propagates the angular velocity ωᵢ, the angular acceleration αᵢ and the
/// *classical* acceleration aᵢ of each body origin (Luh–Walker–Paul), never the linear
/// velocity: with the spatial acceleration `a_sp = (α, a − ω × v)`, the spatial force
/// `I a_sp + v ×* I v` reduces (Jacobi identity) to
/// `fᵢ = (Ī α + h × a + ω × Ī ω,  m a − h × α − ω × (h × ω))`, which costs fewer operations.
pub fn rnea<T: Real, S: Storage>(
    model: &Model,
    q: &[T],
    qd: &[T],
    qdd: &[T],
    gravity: [T; 3],
    tau: &mut [T],
) {
    rnea_with::<T, S>(model, &ModelInertias, q, qd, qdd, gravity, tau)
}

/// [`rnea`] with the body inertias taken from `inertias` (the model's, or a parameter vector
/// π: [`Parameters`](super::Parameters)). The model's armature (rotor inertia) adds `I_a q̈` to each joint's
/// effort, as Pinocchio's `rnea` does with `model.armature`.
pub fn rnea_with<T: Real, S: Storage>(
    model: &Model,
    inertias: &impl Inertias<T>,
    q: &[T],
    qd: &[T],
    qdd: &[T],
    gravity: [T; 3],
    tau: &mut [T],
) {
    let n = model.dof();
    let motion = BodyMotion::<T, S>::new(model, q, qd, Some(qdd), -Vec3(gravity));
    let mut f = S::filled(n, Force::zero());
    for i in 0..n {
        let inertia = inertias.inertia(model, i);
        f[i] = body_force(&inertia, motion.w[i], motion.alpha[i], motion.acc[i]);
    }
    for (i, joint) in model.joints.iter().enumerate().rev() {
        // τᵢ = Sᵀ fᵢ ;  f_λ += λXᵢ* fᵢ
        tau[i] = joint.motion_subspace::<T>().dot(f[i]) + armature_effort(joint, qdd[i]);
        if let Some(p) = joint.parent {
            let f_i = motion.x_up[i].act_force(f[i]);
            f[p] += f_i;
        }
    }
}

/// The Newton–Euler force of one body with inertia `inertia`, angular velocity ω, angular
/// acceleration α and classical origin acceleration a (all in body coordinates):
/// `f = (Ī α + h × a + ω × Ī ω,  m a − h × α − ω × (h × ω))`. Linear in the inertia, so the
/// regressor evaluates it at unit parameters.
#[inline(always)]
pub(crate) fn body_force<T: Real>(
    inertia: &Inertia<T>,
    w: Vec3<T>,
    alpha: Vec3<T>,
    acc: Vec3<T>,
) -> Force<T> {
    let (h, ibar) = (inertia.h, inertia.ibar);
    Force {
        ang: ibar.mul_vec(alpha) + h.cross(acc) + w.cross(ibar.mul_vec(w)),
        lin: acc.scale(inertia.mass) - h.cross(alpha) - w.cross(h.cross(w)),
    }
}

/// The armature's effort `I_a q̈` of a joint (nothing when the joint has no armature, so
/// models without one trace exactly as before).
#[inline(always)]
pub(crate) fn armature_effort<T: Real>(joint: &Joint, qdd: T) -> T {
    match joint.actuator.armature {
        0.0 => T::zero(),
        a => T::from_f64(a) * qdd,
    }
}

/// The forward pass of [`rnea`], in body coordinates: every body's placement in its parent,
/// angular velocity ωᵢ, angular acceleration αᵢ and classical origin acceleration aᵢ
/// (Luh–Walker–Paul). Shared by RNEA and `J̇ q̇`, so fused functions share its nodes.
pub(crate) struct BodyMotion<T: Real, S: Storage> {
    /// λ(i)Xᵢ(q) = (R, p): body i's placement in its parent.
    pub x_up: S::Array<Pose<T>>,
    /// ωᵢ.
    pub w: S::Array<Vec3<T>>,
    /// αᵢ.
    pub alpha: S::Array<Vec3<T>>,
    /// aᵢ, the classical acceleration of body i's origin.
    pub acc: S::Array<Vec3<T>>,
}

impl<T: Real, S: Storage> BodyMotion<T, S> {
    /// One forward pass at `(q, q̇, q̈)` (`q̈ = 0` when `None`) with base angular velocity and
    /// acceleration zero and base origin acceleration `a0` (`−g` for RNEA, 0 for `J̇ q̇`).
    pub fn new(model: &Model, q: &[T], qd: &[T], qdd: Option<&[T]>, a0: Vec3<T>) -> Self {
        let n = model.dof();
        let mut x_up = S::filled(n, Pose::identity());
        let mut w = S::filled(n, Vec3::zero());
        let mut alpha = S::filled(n, Vec3::zero());
        let mut acc = S::filled(n, Vec3::zero());
        for (i, joint) in model.joints.iter().enumerate() {
            // λ(i)Xᵢ(q) = (R, p)
            x_up[i] = joint.body_pose(q[i]);
            let parent = match joint.parent {
                Some(l) => ParentMotion::Body(w[l], alpha[l], acc[l]),
                None => ParentMotion::Base(a0),
            };
            let qdd_i = qdd.map(|qdd| qdd[i]);
            (w[i], alpha[i], acc[i]) = joint_step(joint, &x_up[i], parent, qd[i], qdd_i);
        }
        BodyMotion {
            x_up,
            w,
            alpha,
            acc,
        }
    }
}

/// The motion of a body's parent in [`joint_step`].
#[derive(Clone, Copy)]
pub(crate) enum ParentMotion<T> {
    /// A body with angular velocity ω_λ, angular acceleration α_λ and origin acceleration a_λ.
    Body(Vec3<T>, Vec3<T>, Vec3<T>),
    /// The base: ω = α = 0 and origin acceleration a₀.
    Base(Vec3<T>),
}

/// One step of the forward pass: the body's `(ω, α, a)` in the frame `x = (R, p)` placed in
/// its parent (the body frame when `x = λXᵢ(q)`).
#[inline(always)]
pub(crate) fn joint_step<T: Real>(
    joint: &Joint,
    x: &Pose<T>,
    parent: ParentMotion<T>,
    qd: T,
    qdd: Option<T>,
) -> (Vec3<T>, Vec3<T>, Vec3<T>) {
    let (rot, p) = (x.rot, x.trans);
    let (w_p, alpha_p, acc_p) = match parent {
        ParentMotion::Body(w, alpha, acc) => (w, alpha, acc + alpha.cross(p) + w.cross(w.cross(p))),
        ParentMotion::Base(a0) => (Vec3::zero(), Vec3::zero(), a0),
    };
    // ω' = Rᵀ ω_λ ;  α' = Rᵀ α_λ ;  a' = Rᵀ (a_λ + α_λ × p + ω_λ × (ω_λ × p))
    let (w_in, alpha_in, acc_in) = (rot.tr_mul(w_p), rot.tr_mul(alpha_p), rot.tr_mul(acc_p));
    let axis = Vec3::from_f64(joint.axis);
    let axis_qd = axis.scale(qd);
    let axis_qdd = match qdd {
        Some(qdd) => axis.scale(qdd),
        None => Vec3::zero(),
    };
    match joint.kind {
        // ωᵢ = ω' + k q̇ ;  αᵢ = α' + ω' × k q̇ + k q̈ ;  aᵢ = a'
        JointKind::Revolute => (
            w_in + axis_qd,
            alpha_in + w_in.cross(axis_qd) + axis_qdd,
            acc_in,
        ),
        // ωᵢ = ω' ;  αᵢ = α' ;  aᵢ = a' + 2 ω' × k q̇ + k q̈
        JointKind::Prismatic => (
            w_in,
            alpha_in,
            acc_in + w_in.cross(axis_qd).scale(T::from_f64(2.0)) + axis_qdd,
        ),
    }
}
