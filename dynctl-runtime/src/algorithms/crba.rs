//! Composite-rigid-body algorithm for the mass matrix.

use super::at;
use super::inertias::{Inertias, ModelInertias};
use super::root::{self, Offsets};
use crate::model::{Joint, Model};
use crate::spatial::{Inertia, Pose};
use crate::{Real, Storage};

/// The joint-space mass matrix `M(q)` by the composite-rigid-body algorithm, written
/// column-major into `m` (n×n, both triangles). The armature adds `I_a` to the diagonal.
///
/// With a free-flying base `q` has `nq` entries and `m` is nv×nv: the composite inertias are
/// carried one step further, into the base, so `M[0..6, 0..6]` is the whole robot's inertia
/// `I^c₀` in base coordinates and `M[0..6, 6 + i] = ₀Xᵢ* I^cᵢ Sᵢ`, both in Pinocchio's
/// `[lin; ang]` order (the base's `S` is the identity).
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
    let (n, off) = (model.dof(), Offsets::of(model));
    let nv = model.nv();
    let mut x_up = S::filled(n, Pose::identity());
    let mut i_c = S::filled(n, Inertia::zero());
    for (i, joint) in model.joints.iter().enumerate() {
        x_up[i] = joint.body_pose(q[off.q + i]);
        i_c[i] = inertias.inertia(model, i);
    }
    let mut i_c0 = inertias.base(model);
    m.iter_mut().for_each(|x| *x = T::zero());
    for (i, joint) in model.joints.iter().enumerate().rev() {
        // I^c_λ += λXᵢ* I^c_ᵢ ᵢX_λ (into the base I^c₀ for a root of a free-flying base)
        match (joint.parent, &mut i_c0) {
            (Some(p), _) => {
                let i_p = x_up[i].act_inertia(&i_c[i]);
                i_c[p] += i_p;
            }
            (None, Some(i_c0)) => *i_c0 += x_up[i].act_inertia(&i_c[i]),
            (None, None) => {}
        }
        // F = I^c_ᵢ Sᵢ ;  Mᵢᵢ = Sᵢᵀ F ;  then Mᵢⱼ = Sⱼᵀ (jXᵢ* F) up the support
        let (ii, mut f) = (off.v + i, i_c[i].mul_motion(joint.motion_subspace()));
        m[at(nv, ii, ii)] = joint.motion_subspace::<T>().dot(f) + armature(joint);
        let mut j = i;
        while let Some(p) = model.joints[j].parent {
            f = x_up[j].act_force(f);
            j = p;
            let m_ij = model.joints[j].motion_subspace::<T>().dot(f);
            m[at(nv, ii, off.v + j)] = m_ij;
            m[at(nv, off.v + j, ii)] = m_ij;
        }
        // M[0..6, i] = S₀ᵀ (₀X_root* F)
        if i_c0.is_some() {
            let f_0 = root::base_components(x_up[j].act_force(f));
            for (k, m_ki) in f_0.into_iter().enumerate() {
                m[at(nv, k, ii)] = m_ki;
                m[at(nv, ii, k)] = m_ki;
            }
        }
    }
    // M[0..6, 0..6] = S₀ᵀ I^c₀ S₀
    if let Some(i_c0) = i_c0 {
        for c in 0..6 {
            let col = root::base_components(i_c0.mul_motion(root::base_axis(c)));
            m[at(nv, 0, c)..at(nv, 6, c)].copy_from_slice(&col);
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
