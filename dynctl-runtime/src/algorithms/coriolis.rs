//! The Christoffel-consistent Coriolis matrix.

use super::at;
use super::root::{self, Offsets};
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
///
/// With a free-flying base `q` has `nq` entries and `c` is nv×nv: the base is one more node on
/// every support chain, with six columns `S₀ = 1` (Pinocchio's `[lin; ang]` order) and
/// `Ṡ₀ = v₀ × S₀` in base coordinates; the subtree sums run into it.
pub fn coriolis_matrix<T: Real, S: Storage>(model: &Model, q: &[T], qd: &[T], c: &mut [T]) {
    let (n, off, nv) = (model.dof(), Offsets::of(model), model.nv());
    let mut x_up = S::filled(n, Pose::identity());
    let mut v = S::filled(n, Motion::zero());
    let mut s_dot = S::filled(n, Motion::zero());
    let mut i_c = S::filled(n, Inertia::zero());
    // ½İ^c and ½h^c: the ½ of B folds into the constant inertias.
    let mut half_i_dot_c = S::filled(n, Inertia::zero());
    let mut half_h_c = S::filled(n, Force::zero());
    // The free-flying base: its velocity v₀ and its subtree sums (I^c₀, ½İ^c₀, ½h^c₀).
    let mut base = root::base_inertia::<T>(model).map(|i_0| {
        let v_0 = root::base_motion(qd);
        (v_0, Composite::of(i_0, v_0))
    });
    for (i, joint) in model.joints.iter().enumerate() {
        // λ(i)Xᵢ(q)
        x_up[i] = joint.body_pose(q[off.q + i]);
        let s = joint.motion_subspace::<T>();
        // vᵢ = ᵢX_λ v_λ + Sᵢ q̇ᵢ ;  Ṡᵢ = vᵢ × Sᵢ
        let v_p = match (joint.parent, &base) {
            (Some(p), _) => x_up[i].inv_act_motion(v[p]),
            (None, Some((v_0, _))) => x_up[i].inv_act_motion(*v_0),
            (None, None) => Motion::zero(),
        };
        v[i] = v_p + s.scale(qd[off.v + i]);
        s_dot[i] = v[i].cross_motion(s);
        let body = Composite::of(Inertia::<T>::from_f64(&joint.inertia), v[i]);
        (i_c[i], half_i_dot_c[i], half_h_c[i]) = (body.i_c, body.half_i_dot_c, body.half_h_c);
    }
    c.iter_mut().for_each(|x| *x = T::zero());
    for (j, joint) in model.joints.iter().enumerate().rev() {
        // The children (numbered after j) have added their subtrees into i_c[j] & co.
        let jj = off.v + j;
        let s_j = joint.motion_subspace::<T>();
        let here = Composite {
            i_c: i_c[j],
            half_i_dot_c: half_i_dot_c[j],
            half_h_c: half_h_c[j],
        };
        let (mut f, mut g, mut e) = here.columns(s_j, s_dot[j]);
        c[at(nv, jj, jj)] = s_j.dot(f);
        // Up the support, in frame k: C_kj = S_kᵀ f ;  C_jk = S_kᵀ g + Ṡ_kᵀ e
        let mut k = j;
        while let Some(p) = model.joints[k].parent {
            let x = &x_up[k];
            (f, g, e) = (x.act_force(f), x.act_force(g), x.act_force(e));
            k = p;
            let s_k = model.joints[k].motion_subspace::<T>();
            c[at(nv, off.v + k, jj)] = s_k.dot(f);
            c[at(nv, jj, off.v + k)] = s_k.dot(g) + s_dot[k].dot(e);
        }
        // The chain goes on from the root k into the free-flying base: its six columns.
        if let Some((v_0, _)) = &base {
            let x_k = &x_up[k];
            (f, g, e) = (x_k.act_force(f), x_k.act_force(g), x_k.act_force(e));
            for b in 0..6 {
                let s_b = root::base_axis::<T>(b);
                c[at(nv, b, jj)] = s_b.dot(f);
                c[at(nv, jj, b)] = s_b.dot(g) + v_0.cross_motion(s_b).dot(e);
            }
        }
        let x = &x_up[j];
        match (joint.parent, &mut base) {
            // I^c_λ += λXⱼ* I^c_j ⱼX_λ ;  İ^c_λ likewise ;  h^c_λ += λXⱼ* h^c_j
            (Some(p), _) => {
                let (i_p, i_dot_p, h_p) = (
                    x.act_inertia(&i_c[j]),
                    x.act_inertia(&half_i_dot_c[j]),
                    x.act_force(half_h_c[j]),
                );
                i_c[p] += i_p;
                half_i_dot_c[p] += i_dot_p;
                half_h_c[p] += h_p;
            }
            // A root's sums go into the free-flying base's.
            (None, Some((_, c_0))) => c_0.add(x, &here),
            (None, None) => {}
        }
    }
    if let Some((v_0, c_0)) = base {
        base_block(v_0, &c_0, nv, c);
    }
}

/// The base's own 6×6 block: `C_ab = S_aᵀ (I^c₀ Ṡ_b + B^c₀ S_b)` over its six columns.
fn base_block<T: Real>(v_0: Motion<T>, c_0: &Composite<T>, nv: usize, c: &mut [T]) {
    for b in 0..6 {
        let s_b = root::base_axis::<T>(b);
        let (f, _, _) = c_0.columns(s_b, v_0.cross_motion(s_b));
        for a in 0..6 {
            c[at(nv, a, b)] = root::base_axis::<T>(a).dot(f);
        }
    }
}

/// A subtree's sums in one body's coordinates: `I^c`, `½İ^c` and `½h^c`.
#[derive(Clone, Copy)]
struct Composite<T> {
    i_c: Inertia<T>,
    half_i_dot_c: Inertia<T>,
    half_h_c: Force<T>,
}

impl<T: Real> Composite<T> {
    /// One body of inertia I moving at v: `(I, ½İ, ½h)` with `½h = (½I) v` and
    /// `½İ = v ×* (½I) − (½I) v×`.
    #[inline(always)]
    fn of(inertia: Inertia<T>, v: Motion<T>) -> Self {
        let half = T::from_f64(0.5);
        let half_inertia = Inertia {
            mass: inertia.mass * half,
            h: inertia.h.scale(half),
            ibar: inertia.ibar.scale(half),
        };
        let half_h_c = half_inertia.mul_motion(v);
        let half_i_dot_c = half_inertia.rate(v);
        Composite {
            i_c: inertia,
            half_i_dot_c,
            half_h_c,
        }
    }

    /// Adds the sums `child` of a body placed at `x` in this one.
    #[inline(always)]
    fn add(&mut self, x: &Pose<T>, child: &Self) {
        let (i_p, i_dot_p, h_p) = (
            x.act_inertia(&child.i_c),
            x.act_inertia(&child.half_i_dot_c),
            x.act_force(child.half_h_c),
        );
        self.i_c += i_p;
        self.half_i_dot_c += i_dot_p;
        self.half_h_c += h_p;
    }

    /// For a column S with rate Ṡ: `f = I^c Ṡ + B^c S`, `g = B^cᵀ S`, `e = I^c S`, with
    /// `B^c S = a + b`, `B^cᵀ S = a − b`, `a = ½İ^c S`, `b = ½ S ×* h^c`.
    #[inline(always)]
    fn columns(&self, s: Motion<T>, s_dot: Motion<T>) -> (Force<T>, Force<T>, Force<T>) {
        let e = self.i_c.mul_motion(s);
        let a = self.half_i_dot_c.mul_motion(s);
        let b = s.cross_force(self.half_h_c);
        let f = self.i_c.mul_motion(s_dot) + a + b;
        (f, a - b, e)
    }
}
