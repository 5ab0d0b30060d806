//! The Christoffel-consistent Coriolis matrix.

use super::at;
use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion, Pose};
use crate::{Real, Storage};

/// The Coriolis matrix `C(q, q̇)` built from the Christoffel symbols of `M`, written
/// column-major into `c` (n×n). `Ṁ − 2C` is skew-symmetric and `C q̇` is the Coriolis and
/// centrifugal effort.
///
/// `M = Σₖ Jₖᵀ Iₖ Jₖ` and `C = Σₖ Jₖᵀ (Iₖ J̇ₖ + Bₖ Jₖ)` with `Ṡᵢ = vᵢ × Sᵢ` and the body
/// Coriolis operator `Bₖ m = ½ [İₖ m + m ×* hₖ]`, `İₖ = vₖ ×* Iₖ − Iₖ vₖ×`, `hₖ = Iₖ vₖ`
/// (Echeandia & Wensing, 2021); `Bₖ + Bₖᵀ = İₖ` gives `C + Cᵀ = Ṁ`, and `Bₖ vₖ = vₖ ×* Iₖ vₖ`
/// gives the Newton–Euler bias. Summing over subtrees (I^c, İ^c, h^c), for k on the support of
/// j, `C_kj = S_kᵀ (I^c_j Ṡ_j + B^c_j S_j)` and `C_jk = S_jᵀ (I^c_j Ṡ_k + B^c_j S_k)`; entries
/// off a common chain are zero.
///
/// Everything is in body coordinates, where Iₖ is constant, Sₖ a unit axis and `İₖ` an
/// [`Inertia::rate`]. `B` is only applied to `Sⱼ`: with `m ↦ m ×* h` skew,
/// `B^cⱼᵀ Sⱼ = ½ [İ^cⱼ Sⱼ − Sⱼ ×* h^cⱼ]`, so `C_kj = S_kᵀ f` and `C_jk = S_kᵀ g + Ṡ_kᵀ e` with
/// `f = I^cⱼ Ṡⱼ + B^cⱼ Sⱼ`, `g = B^cⱼᵀ Sⱼ` and `e = I^cⱼ Sⱼ` carried up the support from frame
/// j to frame k as the CRBA carries `I^cⱼ Sⱼ` (force–motion pairings are frame-invariant).
pub fn coriolis_matrix<T: Real, S: Storage>(model: &Model, q: &[T], qd: &[T], c: &mut [T]) {
    let n = model.dof();
    let mut x_up = S::filled(n, Pose::identity());
    let mut v = S::filled(n, Motion::zero());
    let mut s_dot = S::filled(n, Motion::zero());
    let mut i_c = S::filled(n, Inertia::zero());
    // ½İ^c and ½h^c: the ½ of B folds into the constant inertias.
    let mut half_i_dot_c = S::filled(n, Inertia::zero());
    let mut half_h_c = S::filled(n, Force::zero());
    let half = T::from_f64(0.5);
    for (i, joint) in model.joints.iter().enumerate() {
        // λ(i)Xᵢ(q)
        x_up[i] = joint.body_pose(q[i]);
        let s = joint.motion_subspace::<T>();
        // vᵢ = ᵢX_λ v_λ + Sᵢ q̇ᵢ ;  Ṡᵢ = vᵢ × Sᵢ
        let v_p = match joint.parent {
            Some(p) => x_up[i].inv_act_motion(v[p]),
            None => Motion::zero(),
        };
        v[i] = v_p + s.scale(qd[i]);
        s_dot[i] = v[i].cross_motion(s);
        // ½hᵢ = (½Iᵢ) vᵢ ;  ½İᵢ = vᵢ ×* (½Iᵢ) − (½Iᵢ) vᵢ×
        let inertia = Inertia::<T>::from_f64(&joint.inertia);
        let half_inertia = Inertia {
            mass: inertia.mass * half,
            h: inertia.h.scale(half),
            ibar: inertia.ibar.scale(half),
        };
        half_h_c[i] = half_inertia.mul_motion(v[i]);
        half_i_dot_c[i] = half_inertia.rate(v[i]);
        i_c[i] = inertia;
    }
    c.iter_mut().for_each(|x| *x = T::zero());
    for (j, joint) in model.joints.iter().enumerate().rev() {
        // The children (numbered after j) have added their subtrees into i_c[j] & co.
        let s_j = joint.motion_subspace::<T>();
        // e = I^c S ;  a = ½İ^c S ;  b = ½ S ×* h^c
        let mut e = i_c[j].mul_motion(s_j);
        let a = half_i_dot_c[j].mul_motion(s_j);
        let b = s_j.cross_force(half_h_c[j]);
        // f = I^c Ṡ + B^c S = I^c Ṡ + a + b ;  g = B^cᵀ S = a − b ;  C_jj = Sᵀ f
        let mut f = i_c[j].mul_motion(s_dot[j]) + a + b;
        let mut g = a - b;
        c[at(n, j, j)] = s_j.dot(f);
        // Up the support, in frame k: C_kj = S_kᵀ f ;  C_jk = S_kᵀ g + Ṡ_kᵀ e
        let mut k = j;
        while let Some(p) = model.joints[k].parent {
            let x = &x_up[k];
            (f, g, e) = (x.act_force(f), x.act_force(g), x.act_force(e));
            k = p;
            let s_k = model.joints[k].motion_subspace::<T>();
            c[at(n, k, j)] = s_k.dot(f);
            c[at(n, j, k)] = s_k.dot(g) + s_dot[k].dot(e);
        }
        if let Some(p) = joint.parent {
            // I^c_λ += λXⱼ* I^c_j ⱼX_λ ;  İ^c_λ likewise ;  h^c_λ += λXⱼ* h^c_j
            let x = &x_up[j];
            let (i_p, i_dot_p, h_p) = (
                x.act_inertia(&i_c[j]),
                x.act_inertia(&half_i_dot_c[j]),
                x.act_force(half_h_c[j]),
            );
            i_c[p] += i_p;
            half_i_dot_c[p] += i_dot_p;
            half_h_c[p] += h_p;
        }
    }
}
