//! Recursive Newton–Euler inverse dynamics.

use super::inertias::{Inertias, ModelInertias};
use super::root::{self, Offsets};
use crate::model::{Joint, Model};
use crate::spatial::{Force, Inertia, Pose, Vec3};
use crate::{JointKind, Real, Storage};

/// Inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` by the recursive Newton–Euler algorithm,
/// in body coordinates, with gravity `gravity` (base frame, m/s²) entering as a fictitious base
/// acceleration `a₀ = −g`. `tau` receives n efforts.
///
/// Calling it with `q̇ = 0, q̈ = 0` gives `g(q)`; with zero gravity and `q̈ = 0`, `C(q, q̇) q̇`.
///
/// With a free-flying base `q` has `nq` entries, `q̇`, `q̈`, `τ` `nv`, gravity is in the world,
/// and `τ[0..6]` is the wrench on the base `[f; n]` in the base frame (the backward pass carried
/// into the base body).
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
    let (n, off) = (model.dof(), Offsets::of(model).v);
    let motion = BodyMotion::<T, S>::new(model, q, qd, Some(qdd), -Vec3(gravity));
    let mut f = S::filled(n, Force::zero());
    for i in 0..n {
        let inertia = inertias.inertia(model, i);
        f[i] = body_force(&inertia, motion.w[i], motion.alpha[i], motion.acc[i]);
    }
    // The free-flying base's own Newton–Euler force, the roots' forces added below.
    let mut f_0 = match (inertias.base(model), motion.root) {
        (Some(i_0), ParentMotion::Body(w, alpha, acc)) => Some(body_force(&i_0, w, alpha, acc)),
        _ => None,
    };
    for (i, joint) in model.joints.iter().enumerate().rev() {
        // τᵢ = Sᵀ fᵢ ;  f_λ += λXᵢ* fᵢ
        tau[off + i] =
            joint.motion_subspace::<T>().dot(f[i]) + armature_effort(joint, qdd[off + i]);
        match (joint.parent, &mut f_0) {
            (Some(p), _) => {
                let f_i = motion.x_up[i].act_force(f[i]);
                f[p] += f_i;
            }
            (None, Some(f_0)) => *f_0 += motion.x_up[i].act_force(f[i]),
            (None, None) => {}
        }
    }
    // τ_base = Sᵀ f₀ = [f; n]
    if let Some(f_0) = f_0 {
        tau[..6].copy_from_slice(&root::base_components(f_0));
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
    /// What the root bodies see as their parent: the fixed base's acceleration `a₀`, or the
    /// free-flying base's `(ω₀, α₀, a₀)` in base coordinates.
    pub root: ParentMotion<T>,
}

impl<T: Real, S: Storage> BodyMotion<T, S> {
    /// One forward pass at `(q, q̇, q̈)` (`q̈ = 0` when `None`). `a0` is the fictitious
    /// acceleration `−g` (0 for `J̇ q̇`): the fixed base's origin acceleration, in the world
    /// (= base) frame. A free-flying base moves: ω₀ = `v[3..6]`, α₀ = `q̈[3..6]`, and its
    /// classical origin acceleration `a₀ = q̈[0..3] + ω₀ × v₀ + Rᵀ a0` (gravity turned into
    /// base coordinates by the quaternion's R).
    pub fn new(model: &Model, q: &[T], qd: &[T], qdd: Option<&[T]>, a0: Vec3<T>) -> Self {
        let (n, off) = (model.dof(), Offsets::of(model));
        let mut x_up = S::filled(n, Pose::identity());
        let mut w = S::filled(n, Vec3::zero());
        let mut alpha = S::filled(n, Vec3::zero());
        let mut acc = S::filled(n, Vec3::zero());
        let root = root_motion(model, q, qd, qdd, a0);
        for (i, joint) in model.joints.iter().enumerate() {
            // λ(i)Xᵢ(q) = (R, p)
            x_up[i] = joint.body_pose(q[off.q + i]);
            let parent = match joint.parent {
                Some(l) => ParentMotion::Body(w[l], alpha[l], acc[l]),
                None => root,
            };
            let qdd_i = qdd.map(|qdd| qdd[off.v + i]);
            (w[i], alpha[i], acc[i]) = joint_step(joint, &x_up[i], parent, qd[off.v + i], qdd_i);
        }
        BodyMotion {
            x_up,
            w,
            alpha,
            acc,
            root,
        }
    }
}

/// The motion of the root's body as the root joints see it (see [`BodyMotion::new`]).
#[inline(always)]
fn root_motion<T: Real>(
    model: &Model,
    q: &[T],
    qd: &[T],
    qdd: Option<&[T]>,
    a0: Vec3<T>,
) -> ParentMotion<T> {
    if !model.is_floating() {
        return ParentMotion::Base(a0);
    }
    let v_0 = root::base_motion(qd);
    let (lin, ang) = match qdd {
        Some(a) => (Vec3([a[0], a[1], a[2]]), Vec3([a[3], a[4], a[5]])),
        None => (Vec3::zero(), Vec3::zero()),
    };
    // a₀ = v̇ + ω₀ × v₀ + Rᵀ a0
    let r = root::base_rotation(q);
    let acc = lin + v_0.ang.cross(v_0.lin) + r.tr_mul(a0);
    ParentMotion::Body(v_0.ang, ang, acc)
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
