//! Forward kinematics, the geometric Jacobian of a frame and `J̇ q̇`.

use crate::model::Model;
use crate::spatial::{Pose, Vec3};
use crate::{JointKind, Real, Storage};

/// The placement of every body in the base frame: `oMᵢ = oM_λ(i) ∘ λ(i)Mᵢ(qᵢ)`.
pub fn body_placements<T: Real, S: Storage>(model: &Model, q: &[T]) -> S::Array<Pose<T>> {
    let mut o_m = S::filled(model.dof(), Pose::identity());
    for (i, joint) in model.joints.iter().enumerate() {
        let li_m = joint.body_pose(q[i]);
        o_m[i] = match joint.parent {
            Some(p) => o_m[p].compose(&li_m),
            None => li_m,
        };
    }
    o_m
}

/// The placement of frame `frame` (an index into `model.frames`) in the base frame, computed
/// along its support chain only.
pub fn frame_placement<T: Real>(model: &Model, frame: usize, q: &[T]) -> Pose<T> {
    let f = &model.frames[frame];
    // oM_frame = λMᵢ(qᵢ) ∘ … ∘ iM_frame, composed from the leaf towards the base.
    let mut pose = Pose::from_f64(&f.placement);
    let mut body = f.body;
    while let Some(i) = body {
        let joint = &model.joints[i];
        pose = joint.body_pose(q[i]).compose(&pose);
        body = joint.parent;
    }
    pose
}

/// Every body's placement `oMᵢ` and its origin's offset from its parent's,
/// `dᵢ = pᵢ − p_λ(i) = R_λ(i) · λpᵢ` in base axes (`dᵢ = pᵢ` for a root body), computed directly
/// rather than as a difference of positions so that sums of offsets carry no cancellation.
fn placements_and_offsets<T: Real, S: Storage>(
    model: &Model,
    q: &[T],
) -> (S::Array<Pose<T>>, S::Array<Vec3<T>>) {
    let n = model.dof();
    let mut o_m = S::filled(n, Pose::identity());
    let mut d = S::filled(n, Vec3::zero());
    for (i, joint) in model.joints.iter().enumerate() {
        let li_m = joint.body_pose(q[i]);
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
pub fn frame_jacobian<T: Real, S: Storage>(model: &Model, frame: usize, q: &[T], out: &mut [T]) {
    let (o_m, d) = placements_and_offsets::<T, S>(model, q);
    let f = &model.frames[frame];
    out.iter_mut().for_each(|x| *x = T::zero());
    // r = p_tip − p_b = R_b · bp_tip for the frame's body b
    let mut r = match f.body {
        Some(b) => o_m[b].rot * Vec3::from_f64(f.placement.trans.0),
        None => Vec3::zero(),
    };
    let mut body = f.body;
    while let Some(i) = body {
        let joint = &model.joints[i];
        let a = o_m[i].rot * Vec3::from_f64(joint.axis);
        let (lin, ang) = match joint.kind {
            JointKind::Revolute => (a.cross(r), a),
            JointKind::Prismatic => (a, Vec3::zero()),
        };
        out[6 * i..6 * i + 3].copy_from_slice(&lin.0);
        out[6 * i + 3..6 * i + 6].copy_from_slice(&ang.0);
        // p_tip − p_λ = (p_tip − pᵢ) + dᵢ
        r += d[i];
        body = joint.parent;
    }
}

/// `J̇ q̇` of frame `frame`: the tip's acceleration at `q̈ = 0`, `[a; α]` in the base frame,
/// `a` the classical acceleration of the tip origin.
///
/// One forward pass in base-frame axes at each body origin `pᵢ` (r = pᵢ − p_λ(i)):
/// `ωᵢ = ω_λ + aᵢq̇ᵢ`, `αᵢ = α_λ + ω_λ × aᵢq̇ᵢ` (revolute);
/// `ṗᵢ = ṗ_λ + ω_λ × r (+ aᵢq̇ᵢ)`, `p̈ᵢ = p̈_λ + α_λ × r + ω_λ × (ω_λ × r) (+ 2ω_λ × aᵢq̇ᵢ)`
/// (prismatic terms in parentheses).
pub fn frame_jacobian_dot_qdot<T: Real, S: Storage>(
    model: &Model,
    frame: usize,
    q: &[T],
    qd: &[T],
) -> [T; 6] {
    let n = model.dof();
    let (o_m, d) = placements_and_offsets::<T, S>(model, q);
    let mut w = S::filled(n, Vec3::zero());
    let mut alpha = S::filled(n, Vec3::zero());
    let mut acc = S::filled(n, Vec3::zero());
    for (i, joint) in model.joints.iter().enumerate() {
        let (w_p, alpha_p, acc_p) = match joint.parent {
            Some(p) => (w[p], alpha[p], acc[p]),
            None => (Vec3::zero(), Vec3::zero(), Vec3::zero()),
        };
        let r = d[i];
        let a_qd = (o_m[i].rot * Vec3::from_f64(joint.axis)).scale(qd[i]);
        acc[i] = acc_p + alpha_p.cross(r) + w_p.cross(w_p.cross(r));
        match joint.kind {
            JointKind::Revolute => {
                w[i] = w_p + a_qd;
                alpha[i] = alpha_p + w_p.cross(a_qd);
            }
            JointKind::Prismatic => {
                w[i] = w_p;
                alpha[i] = alpha_p;
                acc[i] += w_p.cross(a_qd).scale(T::from_f64(2.0));
            }
        }
    }
    let f = &model.frames[frame];
    let (lin, ang) = match f.body {
        Some(b) => {
            let r = o_m[b].rot * Vec3::from_f64(f.placement.trans.0);
            (
                acc[b] + alpha[b].cross(r) + w[b].cross(w[b].cross(r)),
                alpha[b],
            )
        }
        None => (Vec3::zero(), Vec3::zero()),
    };
    [lin.0[0], lin.0[1], lin.0[2], ang.0[0], ang.0[1], ang.0[2]]
}
