//! Composite-rigid-body algorithm for the mass matrix.

use super::at;
use super::inertias::{Inertias, ModelInertias};
use crate::model::{Joint, Model};
use crate::spatial::{Inertia, Pose};
use crate::{Real, Storage};

/// The joint-space mass matrix `M(q)` by the composite-rigid-body algorithm, written
/// column-major into `m` (n×n, both triangles). The armature adds `I_a` to the diagonal.
pub fn crba<T: Real, S: Storage>(model: &Model, q: &[T], m: &mut [T]) {
    crba_with::<T, S>(model, &ModelInertias, q, m)
}

/// [`crba`] with the body inertias taken from `inertias`.
pub fn crba_with<T: Real, S: Storage>(
    model: &Model,
    inertias: &impl Inertias<T>,
    q: &[T],
    m: &mut [T],
) {
    let n = model.dof();
    let mut x_up = S::filled(n, Pose::identity());
    let mut i_c = S::filled(n, Inertia::zero());
    for (i, joint) in model.joints.iter().enumerate() {
        x_up[i] = joint.body_pose(q[i]);
        i_c[i] = inertias.inertia(model, i);
    }
    m.iter_mut().for_each(|x| *x = T::zero());
    for (i, joint) in model.joints.iter().enumerate().rev() {
        // I^c_λ += λXᵢ* I^c_ᵢ ᵢX_λ
        if let Some(p) = joint.parent {
            let i_p = x_up[i].act_inertia(&i_c[i]);
            i_c[p] += i_p;
        }
        // F = I^c_ᵢ Sᵢ ;  Mᵢᵢ = Sᵢᵀ F ;  then Mᵢⱼ = Sⱼᵀ (jXᵢ* F) up the support
        let mut f = i_c[i].mul_motion(joint.motion_subspace());
        m[at(n, i, i)] = joint.motion_subspace::<T>().dot(f) + armature(joint);
        let mut j = i;
        while let Some(p) = model.joints[j].parent {
            f = x_up[j].act_force(f);
            j = p;
            let m_ij = model.joints[j].motion_subspace::<T>().dot(f);
            m[at(n, i, j)] = m_ij;
            m[at(n, j, i)] = m_ij;
        }
    }
}

/// The joint's armature `I_a` (0 when it has none).
#[inline(always)]
pub(crate) fn armature<T: Real>(joint: &Joint) -> T {
    match joint.actuator.armature {
        0.0 => T::zero(),
        a => T::from_f64(a),
    }
}
