//! The analytical derivatives of inverse dynamics (Carpentier & Mansard 2018, "Analytical
//! derivatives of rigid body dynamics algorithms", RSS): `∂τ/∂q` and `∂τ/∂q̇` in one forward and
//! one backward pass, with every spatial quantity in one inertial frame (Featherstone's spatial
//! coordinates at its origin).
//!
//! In such a frame a body quantity does not need a chain of transforms to be differentiated:
//! moving `qₖ` turns the whole subtree of k about the world axis `Sₖ`, so a quantity attached to
//! it changes by a cross product with `Sₖ` (`∂Sⱼ/∂qₖ = Sₖ × Sⱼ`,
//! `∂Iᵢ/∂qₖ = Sₖ ×* Iᵢ − Iᵢ Sₖ×`), and the quantities that do not move rigidly (velocities
//! and accelerations, which also depend on the parent's motion) differ from that by terms of
//! k's own: with `δvₖ = v_λ(k) × Sₖ` (`= Ṡₖ`) and `γₖ = a_λ(k) × Sₖ + v_λ(k) × δvₖ`,
//!
//! - `∂fᵢ/∂qₖ = Sₖ ×* fᵢ + Iᵢ γₖ + Bᵢ δvₖ` and `∂fᵢ/∂q̇ₖ = 2 Iᵢ δvₖ + Bᵢ Sₖ` for i in the subtree
//!   of k, where `Bᵢ m = İᵢ m + m ×* hᵢ` (the body's Coriolis operator: `İᵢ = vᵢ ×* Iᵢ − Iᵢ vᵢ×`,
//!   `hᵢ = Iᵢ vᵢ`);
//! - so with the subtree sums `Iᶜ`, `İᶜ`, `Hᶜ = Σ hᵢ` and `Fᶜ = Σ fᵢ` (`τⱼ = Sⱼ · Fᶜⱼ`) — plain
//!   sums, the frame being common — for j an ancestor of k or k itself:
//!   `∂τⱼ/∂qₖ = Sⱼ · (Sₖ ×* Fᶜₖ + Iᶜₖ γₖ + Bᶜₖ δvₖ)`, `∂τⱼ/∂q̇ₖ = Sⱼ · (2 Iᶜₖ δvₖ + Bᶜₖ Sₖ)`;
//!   for k a strict ancestor of j (the terms in `∂Sⱼ/∂qₖ` and `Sₖ ×* Fᶜⱼ` cancel):
//!   `∂τⱼ/∂qₖ = (IᶜⱼSⱼ) · γₖ + (BᶜⱼᵀSⱼ) · δvₖ`, `∂τⱼ/∂q̇ₖ = 2 (IᶜⱼSⱼ) · δvₖ + (BᶜⱼᵀSⱼ) · Sₖ`,
//!   with `BᶜⱼᵀSⱼ = İᶜⱼ Sⱼ − Sⱼ ×* Hᶜⱼ`.
//!
//! Gravity enters as the base acceleration `a₀ = (0, −g)`; the armature's `I_a q̈` does not
//! depend on `(q, q̇)`. Every formula is covariant and every result a pairing of a motion with a
//! force, which no change of frame alters, so the frame can be the base's placed anywhere: the
//! pass works in the frame of each subtree's root body at its current `q`, where that body's
//! axis and inertia are the model's constants (one dense rotation fewer per body than the base
//! frame). Matrices are written column-major, n×n.
//!
//! A free-flying base is one more joint at the root, its six axes `S₀ₖ` the base frame's unit
//! twists (Pinocchio's tangent `q ⊕ ε eₖ` turns the whole robot about `S₀ₖ`), its parent the
//! world at rest in the gravity field: `δv₀ₖ = 0`, `γ₀ₖ = a_g × S₀ₖ` with `a_g = (0, −Rᵀ g)`.
//! The whole tree is one subtree, so the pass works in the base frame (the base body's inertia
//! and axes constant there). The base axes all move with each of them (`∂S₀ᵣ/∂q₀ₖ = S₀ₖ × S₀ᵣ`),
//! which cancels `Sₖ ×* Fᶜ` in the base block: `∂τ₀ᵣ/∂q₀ₖ = S₀ᵣ · Iᶜ₀ γ₀ₖ`. The base axes
//! being one joint, `v₀` enters the joints' `δv` but no `δv₀ₖ`, so in `∂/∂v` the base's
//! `2 δv₀ₖ` becomes `v₀ × S₀ₖ`: `∂τ₀ᵣ/∂v₀ₖ = S₀ᵣ · (Iᶜ₀ (v₀ × S₀ₖ) + Bᶜ₀ S₀ₖ)`. Between the base
//! and a joint the formulas above hold with the base as the ancestor (and that `2 δv₀ₖ`).
//! Matrices are then nv×nv.

use super::at;
use super::root::{self, Offsets};
use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion, Pose, Vec3};
use crate::{Real, Storage};

/// What the backward pass needs of one body from the forward pass, all in its root body's
/// frame.
#[derive(Clone, Copy)]
struct BodyTerms<T> {
    /// The joint's motion subspace `Sᵢ`.
    s: Motion<T>,
    /// `δvᵢ = v_λ(i) × Sᵢ` (`= Ṡᵢ`).
    dv: Motion<T>,
    /// `γᵢ = a_λ(i) × Sᵢ + v_λ(i) × δvᵢ`.
    gamma: Motion<T>,
}

/// A subtree's sums: `Iᶜ`, `İᶜ` (an inertia of mass 0), the momentum `Hᶜ` and the force `Fᶜ`.
#[derive(Clone, Copy)]
struct Composite<T> {
    i: Inertia<T>,
    rate: Inertia<T>,
    h: Force<T>,
    f: Force<T>,
}

impl<T: Real> Composite<T> {
    fn zero() -> Self {
        Composite {
            i: Inertia::zero(),
            rate: Inertia::zero(),
            h: Force::zero(),
            f: Force::zero(),
        }
    }

    /// `Bᶜ m = İᶜ m + m ×* Hᶜ`.
    #[inline(always)]
    fn coriolis(&self, m: Motion<T>) -> Force<T> {
        self.rate.mul_motion(m) + m.cross_force(self.h)
    }
}

/// The root's motion for [`forward_pass`]: a fixed base (its acceleration `a₀ = (0, −g)`; each
/// root body's frame is its subtree's), or a free-flying base in its own frame, the frame of
/// the whole tree: its velocity `v₀`, acceleration `a₀`, the gravity field's acceleration
/// `a_g = (0, −Rᵀ g)` in its frame, and its own [`Composite`] terms.
#[derive(Clone, Copy)]
enum RootMotion<T> {
    Fixed(Motion<T>),
    Floating([Motion<T>; 3], Composite<T>),
}

impl<T: Real> RootMotion<T> {
    /// The root motion of `model` at `(q, v, a)` with gravity `gravity` (world).
    fn of(model: &Model, [q, qd, qdd]: [&[T]; 3], gravity: [T; 3]) -> Self {
        let g_0 = |r: Option<crate::spatial::Mat3<T>>| Motion {
            ang: Vec3::zero(),
            lin: -r.map_or(Vec3(gravity), |r| r.tr_mul(Vec3(gravity))),
        };
        let Some(inertia) = root::base_inertia::<T>(model) else {
            return RootMotion::Fixed(g_0(None));
        };
        // v₀ = v[0..6] ;  a₀ = (0, −Rᵀ g) + a[0..6] (both in the base frame)
        let (v, a_g) = (root::base_motion(qd), g_0(Some(root::base_rotation(q))));
        let a = a_g + root::base_motion(qdd);
        let h = inertia.mul_motion(v);
        let own = Composite {
            i: inertia,
            rate: inertia.rate(v),
            h,
            f: inertia.mul_motion(a) + v.cross_force(h),
        };
        RootMotion::Floating([v, a, a_g], own)
    }
}

/// The forward pass at `(q, q̇, q̈)` from the `root`'s motion: every body's [`BodyTerms`]
/// and its own (not yet summed) [`Composite`] terms.
fn forward_pass<T: Real, S: Storage>(
    model: &Model,
    x: [&[T]; 3],
    root: RootMotion<T>,
) -> (S::Array<BodyTerms<T>>, S::Array<Composite<T>>) {
    let [q, qd, qdd] = x;
    let (n, off) = (model.dof(), Offsets::of(model));
    let mut pose = S::filled(n, Pose::identity());
    let mut motion = S::filled(n, (Motion::zero(), Motion::zero()));
    let zero = BodyTerms {
        s: Motion::zero(),
        dv: Motion::zero(),
        gamma: Motion::zero(),
    };
    let mut terms = S::filled(n, zero);
    let mut body = S::filled(n, Composite::zero());
    for (i, joint) in model.joints.iter().enumerate() {
        // ʳMᵢ = ʳM_λ ∘ λMᵢ(qᵢ) in the frame of the subtree's root body r (ʳMᵣ = 1), where the
        // base's (v, a) = (0, a₀) is (0, ʳX₀ a₀)
        // (on a free-flying base, the base frame for all: ⁰Mᵢ, from the base's (v₀, a₀))
        let q_i = q[off.q + i];
        let (o_m, (v_p, a_p)) = match (joint.parent, root) {
            (Some(p), _) => (pose[p].compose(&joint.body_pose(q_i)), motion[p]),
            (None, RootMotion::Fixed(a0)) => {
                let a_r = joint.body_pose(q_i).inv_act_motion(a0);
                (Pose::identity(), (Motion::zero(), a_r))
            }
            (None, RootMotion::Floating([v0, a0, _], _)) => (joint.body_pose(q_i), (v0, a0)),
        };
        // Sᵢ = ⁰Xᵢ S ;  δvᵢ = v_λ × Sᵢ ;  γᵢ = a_λ × Sᵢ + v_λ × δvᵢ
        let s = o_m.act_motion(joint.motion_subspace());
        let dv = v_p.cross_motion(s);
        let gamma = a_p.cross_motion(s) + v_p.cross_motion(dv);
        // vᵢ = v_λ + Sᵢ q̇ᵢ ;  aᵢ = a_λ + Sᵢ q̈ᵢ + δvᵢ q̇ᵢ
        let (qd_i, qdd_i) = (qd[off.v + i], qdd[off.v + i]);
        let v = v_p + s.scale(qd_i);
        let a = a_p + s.scale(qdd_i) + dv.scale(qd_i);
        // Iᵢ = ⁰Xᵢ* I ⁱX₀ ;  hᵢ = Iᵢ vᵢ ;  fᵢ = Iᵢ aᵢ + vᵢ ×* hᵢ ;  İᵢ = vᵢ ×* Iᵢ − Iᵢ vᵢ×
        let inertia = o_m.act_inertia(&Inertia::from_f64(&joint.inertia));
        let h = inertia.mul_motion(v);
        body[i] = Composite {
            i: inertia,
            rate: inertia.rate(v),
            h,
            f: inertia.mul_motion(a) + v.cross_force(h),
        };
        (pose[i], motion[i], terms[i]) = (o_m, (v, a), BodyTerms { s, dv, gamma });
    }
    (terms, body)
}

/// `∂τ/∂q` and `∂τ/∂q̇` of inverse dynamics at `(q, q̇, q̈)` with gravity `gravity`, by the
/// recursion of the module docs, into `dq` and `dqd` (n×n each, nv×nv on a free-flying base).
/// The same as [`rnea_derivatives`](super::rnea_derivatives), by one forward and one backward
/// pass.
pub fn rnea_derivatives_analytical<T: Real, S: Storage>(
    model: &Model,
    x: [&[T]; 3],
    gravity: [T; 3],
    dq: &mut [T],
    dqd: &mut [T],
) {
    let (nv, off) = (model.nv(), Offsets::of(model).v);
    let root = RootMotion::of(model, x, gravity);
    let (terms, mut c) = forward_pass::<T, S>(model, x, root);
    // the free-flying base's subtree sums, and its axes' terms (δv₀ₖ = 0, γ₀ₖ = a_g × S₀ₖ)
    let (mut c_0, v_0, a_g) = match root {
        RootMotion::Floating([v_0, _, a_g], own) => (Some(own), v_0, a_g),
        RootMotion::Fixed(_) => (None, Motion::zero(), Motion::zero()),
    };
    // S₀ₖ, γ₀ₖ = a_g × S₀ₖ and v₀ × S₀ₖ (what `2 δv` is for the base axes in ∂/∂v: the base's
    // axes are one joint, so v₀ enters the joints' δv, not its own)
    let base_axis = |k: usize| {
        let s = root::base_axis::<T>(k);
        (s, a_g.cross_motion(s), v_0.cross_motion(s))
    };
    // entries off one branch (neither joint supports the other) are structurally zero
    dq.iter_mut()
        .chain(dqd.iter_mut())
        .for_each(|e| *e = T::zero());
    let two = T::from_f64(2.0);
    for (j, joint) in model.joints.iter().enumerate().rev() {
        // the subtree of j is complete: Iᶜⱼ, İᶜⱼ, Hᶜⱼ, Fᶜⱼ
        let (cj, BodyTerms { s, dv, gamma }) = (c[j], terms[j]);
        // uⱼ = Sⱼ ×* Fᶜⱼ + Iᶜⱼ γⱼ + Bᶜⱼ δvⱼ ;  wⱼ = 2 Iᶜⱼ δvⱼ + Bᶜⱼ Sⱼ
        let u = s.cross_force(cj.f) + cj.i.mul_motion(gamma) + cj.coriolis(dv);
        let w = cj.i.mul_motion(dv).scale(two) + cj.coriolis(s);
        // F₁ = Iᶜⱼ Sⱼ ;  F₂ = Bᶜⱼᵀ Sⱼ = İᶜⱼ Sⱼ − Sⱼ ×* Hᶜⱼ
        let f1 = cj.i.mul_motion(s);
        let f2 = cj.rate.mul_motion(s) - s.cross_force(cj.h);
        let jj = off + j;
        dq[at(nv, jj, jj)] = s.dot(u);
        dqd[at(nv, jj, jj)] = s.dot(w);
        let mut k = joint.parent;
        while let Some(a) = k {
            let (t, aa) = (terms[a], off + a);
            // ∂τₖ/∂qⱼ = Sₖ · uⱼ ;  ∂τₖ/∂q̇ⱼ = Sₖ · wⱼ
            dq[at(nv, aa, jj)] = t.s.dot(u);
            dqd[at(nv, aa, jj)] = t.s.dot(w);
            // ∂τⱼ/∂qₖ = F₁ · γₖ + F₂ · δvₖ ;  ∂τⱼ/∂q̇ₖ = 2 F₁ · δvₖ + F₂ · Sₖ
            dq[at(nv, jj, aa)] = t.gamma.dot(f1) + t.dv.dot(f2);
            dqd[at(nv, jj, aa)] = t.dv.dot(f1) * two + t.s.dot(f2);
            k = model.joints[a].parent;
        }
        if c_0.is_some() {
            // the base as the ancestor: ∂τ₀/∂qⱼ = S₀ᵀ uⱼ, ∂τ₀/∂q̇ⱼ = S₀ᵀ wⱼ ;
            // ∂τⱼ/∂q₀ₖ = F₁ · γ₀ₖ, ∂τⱼ/∂v₀ₖ = F₁ · (v₀ × S₀ₖ) + F₂ · S₀ₖ
            let (col_q, col_v) = (root::base_components(u), root::base_components(w));
            for r in 0..6 {
                let (s_r, gamma_r, v_s) = base_axis(r);
                (dq[at(nv, r, jj)], dqd[at(nv, r, jj)]) = (col_q[r], col_v[r]);
                dq[at(nv, jj, r)] = gamma_r.dot(f1);
                dqd[at(nv, jj, r)] = v_s.dot(f1) + s_r.dot(f2);
            }
        }
        // Iᶜ_λ += Iᶜⱼ, İᶜ_λ += İᶜⱼ, Hᶜ_λ += Hᶜⱼ, Fᶜ_λ += Fᶜⱼ (λ the base for a root of a
        // free-flying base)
        let cp = match joint.parent {
            Some(p) => Some(&mut c[p]),
            None => c_0.as_mut(),
        };
        if let Some(cp) = cp {
            cp.i += cj.i;
            cp.rate += cj.rate;
            cp.h += cj.h;
            cp.f += cj.f;
        }
    }
    if let Some(c_0) = c_0 {
        // ∂τ₀/∂q₀ₖ = S₀ᵀ Iᶜ₀ γ₀ₖ ;  ∂τ₀/∂v₀ₖ = S₀ᵀ (Iᶜ₀ (v₀ × S₀ₖ) + Bᶜ₀ S₀ₖ)
        for k in 0..6 {
            let (s_k, gamma_k, v_s) = base_axis(k);
            let col_q = root::base_components(c_0.i.mul_motion(gamma_k));
            let col_v = root::base_components(c_0.i.mul_motion(v_s) + c_0.coriolis(s_k));
            dq[at(nv, 0, k)..at(nv, 6, k)].copy_from_slice(&col_q);
            dqd[at(nv, 0, k)..at(nv, 6, k)].copy_from_slice(&col_v);
        }
    }
}

/// `∂g/∂q` of the gravity effort by [`rnea_derivatives_analytical`] at `q̇ = q̈ = 0` (n×n).
pub fn gravity_derivative_analytical<T: Real, S: Storage>(
    model: &Model,
    q: &[T],
    gravity: [T; 3],
    out: &mut [T],
) {
    let n = model.nv();
    let zero = S::filled(n, T::zero());
    let mut dqd = S::square(n, T::zero());
    let x = [q, zero.as_ref(), zero.as_ref()];
    rnea_derivatives_analytical::<T, S>(model, x, gravity, out, dqd.as_mut());
}
