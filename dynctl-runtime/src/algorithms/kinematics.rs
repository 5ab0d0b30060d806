//! Forward kinematics, the geometric Jacobian of a frame and `J̇ q̇`.

use super::rnea::{joint_step, BodyMotion, ParentMotion};
use super::root::{self, Offsets};
use crate::model::Model;
use crate::spatial::{Mat3, Pose, Vec3};
use crate::{JointKind, Real, Storage};

/// The placement of every body in the base frame: `oMᵢ = oM_λ(i) ∘ λ(i)Mᵢ(qᵢ)` (relative to
/// the base body for a free-flying base, whose own pose is `q[0..7]`).
pub fn body_placements<T: Real, S: Storage>(model: &Model, q: &[T]) -> S::Array<Pose<T>> {
    placements_and_offsets::<T, S>(model, q).0
}

/// The placement of frame `frame` (an index into `model.frames`) in the base frame (in the
/// world for a free-flying base: `oM_base(q[0..7]) ∘ baseM_frame`), computed along its
/// support chain only.
pub fn frame_placement<T: Real>(model: &Model, frame: usize, q: &[T]) -> Pose<T> {
    let f = &model.frames[frame];
    let off = Offsets::of(model).q;
    let placement = Pose::from_f64(&f.placement);
    let local = match f.body {
        // oM_frame = oM_b ∘ bM_frame
        Some(b) => {
            chain_placement(model, b, |i| model.joints[i].body_pose(q[off + i])).compose(&placement)
        }
        None => placement,
    };
    match model.is_floating() {
        true => base_pose(q).compose(&local),
        false => local,
    }
}

/// The free-flying base's pose in the world, `(R(quat), p)` from `q[0..7]`.
#[inline(always)]
fn base_pose<T: Real>(q: &[T]) -> Pose<T> {
    Pose {
        rot: root::base_rotation(q),
        trans: root::base_position(q),
    }
}

/// `R v` for a free-flying base (`rot` is `R`), `v` for a fixed one (no operation traced).
#[inline(always)]
fn to_world<T: Real>(rot: &Option<Mat3<T>>, v: Vec3<T>) -> Vec3<T> {
    match rot {
        Some(r) => *r * v,
        None => v,
    }
}

/// The placement `oM_b` of body `b` from the placements `λMᵢ` of the bodies on its support
/// chain (`x_up(i)`): `oMᵢ = oM_λ ∘ λMᵢ`, composed from the base towards the leaf — the
/// products [`body_placements`] forms, so fused functions share them.
fn chain_placement<T: Real>(model: &Model, b: usize, x_up: impl Fn(usize) -> Pose<T>) -> Pose<T> {
    let mut o_m: Option<Pose<T>> = None;
    for i in (0..=b).filter(|&i| supports(model, i, b)) {
        let li_m = x_up(i);
        o_m = Some(match o_m {
            Some(o_m) => o_m.compose(&li_m),
            None => li_m,
        });
    }
    o_m.unwrap_or_else(Pose::identity)
}

/// Whether joint `i` is on the support of body `b` (`b` itself included).
fn supports(model: &Model, i: usize, b: usize) -> bool {
    let mut k = Some(b);
    while let Some(j) = k {
        if j == i {
            return true;
        }
        if j < i {
            return false;
        }
        k = model.joints[j].parent;
    }
    false
}

/// Every body's placement `oMᵢ` and its origin's offset from its parent's,
/// `dᵢ = pᵢ − p_λ(i) = R_λ(i) · λpᵢ` in base axes (`dᵢ = pᵢ` for a root body), computed directly
/// rather than as a difference of positions so that sums of offsets carry no cancellation.
fn placements_and_offsets<T: Real, S: Storage>(
    model: &Model,
    q: &[T],
) -> (S::Array<Pose<T>>, S::Array<Vec3<T>>) {
    let (n, off) = (model.dof(), Offsets::of(model).q);
    let mut o_m = S::filled(n, Pose::identity());
    let mut d = S::filled(n, Vec3::zero());
    for (i, joint) in model.joints.iter().enumerate() {
        let li_m = joint.body_pose(q[off + i]);
        match joint.parent {
            Some(p) => {
                // oMᵢ = oM_λ ∘ λMᵢ ;  dᵢ = R_λ λpᵢ
                d[i] = o_m[p].rot * li_m.trans;
                o_m[i] = Pose {
                    rot: o_m[p].rot * li_m.rot,
                    trans: o_m[p].trans + d[i],
                };
            }
            None => {
                d[i] = li_m.trans;
                o_m[i] = li_m;
            }
        }
    }
    (o_m, d)
}

/// The geometric Jacobian of frame `frame`, written column-major into `out` (6×n): column `i`
/// is `[aᵢ × (p_tip − pᵢ); aᵢ]` for a revolute joint and `[aᵢ; 0]` for a prismatic one, with
/// `aᵢ` the joint axis and `pᵢ` the joint origin in the base frame; zero off the support.
///
/// `p_tip − pᵢ` is accumulated from the tip towards the base, `r ← r + dᵢ` with the body
/// offsets `dᵢ = pᵢ − p_λ(i)`, so no column subtracts two large positions.
///
/// With a free-flying base `out` is 6×nv in the world frame (LOCAL_WORLD_ALIGNED): the joint
/// columns rotated by the base's R, and the base's six columns `[R, −[r]× R; 0, R]` with
/// `r = p_tip − p_base` in the world (the base velocity is in base coordinates).
pub fn frame_jacobian<T: Real, S: Storage>(model: &Model, frame: usize, q: &[T], out: &mut [T]) {
    let (o_m, d) = placements_and_offsets::<T, S>(model, q);
    let off = Offsets::of(model).v;
    let rot = model.is_floating().then(|| root::base_rotation(q));
    let f = &model.frames[frame];
    out.iter_mut().for_each(|x| *x = T::zero());
    // r = p_tip − p_b = R_b · bp_tip for the frame's body b
    let mut r = match f.body {
        Some(b) => o_m[b].rot * Vec3::from_f64(f.placement.trans.0),
        None => Vec3::from_f64(f.placement.trans.0),
    };
    let mut body = f.body;
    while let Some(i) = body {
        let joint = &model.joints[i];
        let a = o_m[i].rot * Vec3::from_f64(joint.axis);
        let (lin, ang) = match joint.kind {
            JointKind::Revolute => (a.cross(r), a),
            JointKind::Prismatic => (a, Vec3::zero()),
        };
        let col = 6 * (off + i);
        out[col..col + 3].copy_from_slice(&to_world(&rot, lin).0);
        out[col + 3..col + 6].copy_from_slice(&to_world(&rot, ang).0);
        // p_tip − p_λ = (p_tip − pᵢ) + dᵢ
        r += d[i];
        body = joint.parent;
    }
    // The base's columns: ∂v_tip/∂v₀ = R, ∂v_tip/∂ω₀ = −[R r]× R = [R eₖ × R r]ₖ, ∂ω/∂ω₀ = R
    if let Some(rot) = rot {
        let r_world = rot * r;
        for k in 0..3 {
            let e_k = rot.col(k);
            out[6 * k..6 * k + 3].copy_from_slice(&e_k.0);
            out[6 * (k + 3)..6 * (k + 3) + 3].copy_from_slice(&e_k.cross(r_world).0);
            out[6 * (k + 3) + 3..6 * (k + 4)].copy_from_slice(&e_k.0);
        }
    }
}

/// `J̇ q̇` of frame `frame`: the tip's acceleration at `q̈ = 0`, `[a; α]` in the base frame,
/// `a` the classical acceleration of the tip origin.
///
/// The forward pass of RNEA in body coordinates without gravity (ωᵢ, αᵢ and the classical
/// origin acceleration aᵢ at `q̈ = 0`, shared with RNEA in fused functions). At the frame's
/// body b, with r the tip origin and (ω, α, a) the body's motion, all in one frame of
/// orientation R in the base: `a_tip = R (a + α × r + ω × (ω × r))`, `α_tip = R α`. For a
/// revolute b that frame is b's joint frame (the body frame before the joint rotation
/// `R_J(q_b)`, which leaves the joint axis fixed), so a tip on the axis does not depend on q_b.
pub fn frame_jacobian_dot_qdot<T: Real, S: Storage>(
    model: &Model,
    frame: usize,
    q: &[T],
    qd: &[T],
) -> [T; 6] {
    let f = &model.frames[frame];
    let off = Offsets::of(model);
    let rot = model.is_floating().then(|| root::base_rotation(q));
    let local = Pose::<T>::from_f64(&f.placement);
    let Some(b) = f.body else {
        // On a fixed base nothing moves; on a free-flying one the frame moves with the base.
        let base = match model.is_floating() {
            true => BodyMotion::<T, S>::new(model, q, qd, None, Vec3::zero()).root,
            false => ParentMotion::Base(Vec3::zero()),
        };
        return match base {
            ParentMotion::Body(w, alpha, acc) => {
                tip_acceleration((w, alpha, acc), &rot, Mat3::identity(), local.trans)
            }
            ParentMotion::Base(_) => [T::zero(); 6],
        };
    };
    let motion = BodyMotion::<T, S>::new(model, q, qd, None, Vec3::zero());
    let joint = &model.joints[b];
    let (motion_b, o_r, r) = match joint.kind {
        JointKind::Revolute => {
            // The joint frame λX_T: (ω, α, a) = R_J (ω_b, α_b, a_b) ;  r = R_J · bp_tip
            let x_t = Pose::<T>::from_f64(&joint.placement);
            let parent = match joint.parent {
                Some(l) => ParentMotion::Body(motion.w[l], motion.alpha[l], motion.acc[l]),
                None => motion.root,
            };
            let o_r = match joint.parent {
                Some(l) => chain_placement(model, l, |i| motion.x_up[i]).rot * x_t.rot,
                None => x_t.rot,
            };
            let r = joint.joint_pose(q[off.q + b]).act_point(local.trans);
            let qd_b = qd[off.v + b];
            (joint_step(joint, &x_t, parent, qd_b, None), o_r, r)
        }
        JointKind::Prismatic => {
            let motion_b = (motion.w[b], motion.alpha[b], motion.acc[b]);
            let o_r = chain_placement(model, b, |i| motion.x_up[i]).rot;
            (motion_b, o_r, local.trans)
        }
    };
    tip_acceleration(motion_b, &rot, o_r, r)
}

/// `[a_tip; α_tip]` of a point `r` of a body moving with `(ω, α, a)`, all in a frame of
/// orientation `o_r` in the base: `a_tip = R (a + α × r + ω × (ω × r))`, `α_tip = R α`, then
/// turned into the world by the free-flying base's rotation `rot`.
#[inline(always)]
fn tip_acceleration<T: Real>(
    (w, alpha, acc): (Vec3<T>, Vec3<T>, Vec3<T>),
    rot: &Option<Mat3<T>>,
    o_r: Mat3<T>,
    r: Vec3<T>,
) -> [T; 6] {
    let lin = to_world(rot, o_r * (acc + alpha.cross(r) + w.cross(w.cross(r))));
    let ang = to_world(rot, o_r * alpha);
    [lin.0[0], lin.0[1], lin.0[2], ang.0[0], ang.0[1], ang.0[2]]
}
