//! Articulated-body forward dynamics.

use crate::model::Model;
use crate::spatial::{Force, Inertia, Mat6, Motion, Pose, Vec3};
use crate::{Real, Storage};

/// Forward dynamics `q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q))` by the articulated-body algorithm,
/// gravity `gravity` in the base frame. `qdd` receives n accelerations.
pub fn aba<T: Real, S: Storage>(
    model: &Model,
    q: &[T],
    qd: &[T],
    tau: &[T],
    gravity: [T; 3],
    qdd: &mut [T],
) {
    let n = model.dof();
    let mut x_up = S::filled(n, Pose::identity());
    let mut v = S::filled(n, Motion::zero());
    let mut c = S::filled(n, Motion::zero());
    let mut i_a = S::filled(n, Mat6::zero());
    let mut p_a = S::filled(n, Force::zero());
    let mut u_vec = S::filled(n, Force::zero());
    let mut d_inv = S::filled(n, T::zero());
    let mut u = S::filled(n, T::zero());
    for (i, joint) in model.joints.iter().enumerate() {
        x_up[i] = joint.body_pose(q[i]);
        let v_j = joint.motion_subspace::<T>().scale(qd[i]);
        // vᵢ = ᵢX_λ v_λ + v_J ;  cᵢ = vᵢ × v_J
        v[i] = match joint.parent {
            Some(p) => x_up[i].inv_act_motion(v[p]) + v_j,
            None => v_j,
        };
        c[i] = v[i].cross_motion(v_j);
        // I^A = Iᵢ ;  p^A = vᵢ ×* Iᵢ vᵢ
        let inertia = Inertia::<T>::from_f64(&joint.inertia);
        i_a[i] = Mat6::from_inertia(&inertia);
        p_a[i] = v[i].cross_force(inertia.mul_motion(v[i]));
    }
    for (i, joint) in model.joints.iter().enumerate().rev() {
        let s = joint.motion_subspace::<T>();
        // U = I^A S ;  d = Sᵀ U (kept as 1/d) ;  u = τ − Sᵀ p^A
        u_vec[i] = i_a[i].mul_motion(s);
        // D = Sᵀ U + I_a (the armature, as Pinocchio's ABA)
        d_inv[i] = T::one() / (s.dot(u_vec[i]) + super::crba::armature(joint));
        u[i] = tau[i] - s.dot(p_a[i]);
        if let Some(p) = joint.parent {
            // I^a = I^A − U Uᵀ / d ;  p^a = p^A + I^a c + U u / d
            let inv_d = d_inv[i];
            let uu = u_vec[i].to_array();
            let mut i_art = i_a[i];
            for (r, row) in i_art.0.iter_mut().enumerate() {
                let ur = uu[r] * inv_d;
                for (k, e) in row.iter_mut().enumerate() {
                    *e -= ur * uu[k];
                }
            }
            let p_art = p_a[i] + i_art.mul_motion(c[i]) + u_vec[i].scale(u[i] * inv_d);
            // I^A_λ += λXᵢ* I^a ᵢX_λ ;  p^A_λ += λXᵢ* p^a
            let x = x_up[i];
            let i_p = Mat6::from_columns(|m| x.act_force(i_art.mul_motion(x.inv_act_motion(m))));
            i_a[p] += i_p;
            p_a[p] += x.act_force(p_art);
        }
    }
    let a_0 = Motion {
        ang: Vec3::zero(),
        lin: -Vec3(gravity),
    };
    let mut a = S::filled(n, Motion::zero());
    for (i, joint) in model.joints.iter().enumerate() {
        // aᵢ' = ᵢX_λ a_λ + cᵢ ;  q̈ᵢ = (u − Uᵀ aᵢ') / d ;  aᵢ = aᵢ' + S q̈ᵢ
        let a_p = match joint.parent {
            Some(p) => a[p],
            None => a_0,
        };
        let a_i = x_up[i].inv_act_motion(a_p) + c[i];
        qdd[i] = (u[i] - a_i.dot(u_vec[i])) * d_inv[i];
        a[i] = a_i + joint.motion_subspace::<T>().scale(qdd[i]);
    }
}

/// `M(q)⁻¹` column by column with [`aba`]: column k is `q̈` for `τ = e_k` at `q̇ = 0` without
/// gravity (the passes share the articulated inertias). Written column-major into `out`
/// (n×n); the lower triangle is kept and mirrored, so the result is exactly symmetric. The
/// alternative to [`mass_matrix_inverse`](super::mass_matrix_inverse).
pub fn mass_matrix_inverse_aba<T: Real, S: Storage>(model: &Model, q: &[T], out: &mut [T]) {
    let n = model.dof();
    let zero = S::filled(n, T::zero());
    let mut e = S::filled(n, T::zero());
    for k in 0..n {
        e[k] = T::one();
        aba::<T, S>(
            model,
            q,
            zero.as_ref(),
            e.as_ref(),
            [T::zero(); 3],
            &mut out[k * n..(k + 1) * n],
        );
        e[k] = T::zero();
    }
    super::mirror_lower(n, out);
}
