//! Articulated-body forward dynamics.

use super::root::{self, Offsets};
use crate::model::Model;
use crate::spatial::{Force, Inertia, Mat6, Motion, Pose, Vec3};
use crate::{Real, Storage};

/// Forward dynamics `q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q))` by the articulated-body algorithm,
/// gravity `gravity` in the base frame. `qdd` receives n accelerations.
///
/// With a free-flying base (`q` of nq, the rest of nv entries, gravity in the world) the
/// backward pass runs on into the base (Featherstone §9.4): its articulated inertia `I^A₀` and
/// bias `p^A₀` give `ã₀ = (I^A₀)⁻¹ (τ₀ − p^A₀)` by a dense 6×6 `LDLᵀ`, the fictitious base
/// acceleration with gravity folded in; `q̈[0..6] = ã₀ + (0, Rᵀ g)` in `[lin; ang]`.
pub fn aba<T: Real, S: Storage>(
    model: &Model,
    q: &[T],
    qd: &[T],
    tau: &[T],
    gravity: [T; 3],
    qdd: &mut [T],
) {
    let (n, off) = (model.dof(), Offsets::of(model));
    let p = Passes::<T, S>::articulate(model, q, qd, tau);
    // The roots' parent acceleration: −g on a fixed base, the base's ã₀ on a free-flying one.
    let a_0 = match p.base {
        None => Motion {
            ang: Vec3::zero(),
            lin: -Vec3(gravity),
        },
        Some((i_a0, p_a0)) => {
            let tau_0 = Force {
                ang: Vec3([tau[3], tau[4], tau[5]]),
                lin: Vec3([tau[0], tau[1], tau[2]]),
            };
            let a_0 = Motion::from_array(solve_spd6(&i_a0, (tau_0 - p_a0).to_array()));
            // q̈₀ = ã₀ + (0, Rᵀ g)
            let g_0 = root::base_rotation(q).tr_mul(Vec3(gravity));
            let acc = Motion {
                ang: a_0.ang,
                lin: a_0.lin + g_0,
            };
            qdd[..6].copy_from_slice(&root::base_components(Force {
                ang: acc.ang,
                lin: acc.lin,
            }));
            a_0
        }
    };
    let mut a = S::filled(n, Motion::zero());
    for (i, joint) in model.joints.iter().enumerate() {
        // aᵢ' = ᵢX_λ a_λ + cᵢ ;  q̈ᵢ = (u − Uᵀ aᵢ') / d ;  aᵢ = aᵢ' + S q̈ᵢ
        let a_p = match joint.parent {
            Some(l) => a[l],
            None => a_0,
        };
        let a_i = p.x_up[i].inv_act_motion(a_p) + p.c[i];
        let qdd_i = (p.u[i] - a_i.dot(p.u_vec[i])) * p.d_inv[i];
        qdd[off.v + i] = qdd_i;
        a[i] = a_i + joint.motion_subspace::<T>().scale(qdd_i);
    }
}

/// The first two passes of [`aba`]: velocities, articulated inertias and biases.
struct Passes<T: Real, S: Storage> {
    x_up: S::Array<Pose<T>>,
    c: S::Array<Motion<T>>,
    u_vec: S::Array<Force<T>>,
    d_inv: S::Array<T>,
    u: S::Array<T>,
    /// The free-flying base's articulated inertia and bias `(I^A₀, p^A₀)`.
    base: Option<(Mat6<T>, Force<T>)>,
}

impl<T: Real, S: Storage> Passes<T, S> {
    fn articulate(model: &Model, q: &[T], qd: &[T], tau: &[T]) -> Self {
        let (n, off) = (model.dof(), Offsets::of(model));
        let mut x_up = S::filled(n, Pose::identity());
        let mut v = S::filled(n, Motion::zero());
        let mut c = S::filled(n, Motion::zero());
        let mut i_a = S::filled(n, Mat6::zero());
        let mut p_a = S::filled(n, Force::zero());
        let mut u_vec = S::filled(n, Force::zero());
        let mut d_inv = S::filled(n, T::zero());
        let mut u = S::filled(n, T::zero());
        // The base: I^A₀ = I₀ ;  p^A₀ = v₀ ×* I₀ v₀
        let v_0 = model.is_floating().then(|| root::base_motion(qd));
        let mut base = root::base_inertia::<T>(model).zip(v_0).map(|(i_0, v_0)| {
            let p_0 = v_0.cross_force(i_0.mul_motion(v_0));
            (Mat6::from_inertia(&i_0), p_0)
        });
        for (i, joint) in model.joints.iter().enumerate() {
            x_up[i] = joint.body_pose(q[off.q + i]);
            let v_j = joint.motion_subspace::<T>().scale(qd[off.v + i]);
            // vᵢ = ᵢX_λ v_λ + v_J ;  cᵢ = vᵢ × v_J
            v[i] = match (joint.parent, v_0) {
                (Some(p), _) => x_up[i].inv_act_motion(v[p]) + v_j,
                (None, Some(v_0)) => x_up[i].inv_act_motion(v_0) + v_j,
                (None, None) => v_j,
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
            u[i] = tau[off.v + i] - s.dot(p_a[i]);
            if joint.parent.is_none() && base.is_none() {
                continue;
            }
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
            match (joint.parent, &mut base) {
                (Some(p), _) => {
                    i_a[p] += i_p;
                    p_a[p] += x.act_force(p_art);
                }
                (None, Some((i_a0, p_a0))) => {
                    *i_a0 += i_p;
                    *p_a0 += x.act_force(p_art);
                }
                (None, None) => {}
            }
        }
        Passes {
            x_up,
            c,
            u_vec,
            d_inv,
            u,
            base,
        }
    }
}

/// `x = A⁻¹ b` for a symmetric positive definite 6×6 `A` by a dense `LDLᵀ` (straight-line:
/// one reciprocal per pivot, no pivoting, as the articulated inertia of a body with mass
/// needs none).
fn solve_spd6<T: Real>(a: &Mat6<T>, b: [T; 6]) -> [T; 6] {
    let mut l = [[T::zero(); 6]; 6];
    let (mut d, mut d_inv) = ([T::zero(); 6], [T::zero(); 6]);
    for j in 0..6 {
        // d_j = a_jj − Σ_k L_jk² d_k ;  L_ij = (a_ij − Σ_k L_ik L_jk d_k) / d_j
        let mut d_j = a.0[j][j];
        for k in 0..j {
            d_j -= l[j][k] * l[j][k] * d[k];
        }
        (d[j], d_inv[j]) = (d_j, T::one() / d_j);
        for i in j + 1..6 {
            let mut x = a.0[i][j];
            for k in 0..j {
                x -= l[i][k] * l[j][k] * d[k];
            }
            l[i][j] = x * d_inv[j];
        }
    }
    // L y = b ;  z = D⁻¹ y ;  Lᵀ x = z
    let mut x = b;
    for i in 0..6 {
        for k in 0..i {
            let x_k = x[k];
            x[i] -= l[i][k] * x_k;
        }
    }
    for (x_i, d) in x.iter_mut().zip(d_inv) {
        *x_i *= d;
    }
    for i in (0..6).rev() {
        for k in i + 1..6 {
            let x_k = x[k];
            x[i] -= l[k][i] * x_k;
        }
    }
    x
}

/// `M(q)⁻¹` column by column with [`aba`]: column k is `q̈` for `τ = e_k` at `q̇ = 0` without
/// gravity (the passes share the articulated inertias). Written column-major into `out`
/// (n×n); the lower triangle is kept and mirrored, so the result is exactly symmetric. The
/// alternative to [`mass_matrix_inverse`](super::mass_matrix_inverse).
pub fn mass_matrix_inverse_aba<T: Real, S: Storage>(model: &Model, q: &[T], out: &mut [T]) {
    let n = model.nv();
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
