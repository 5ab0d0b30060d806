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

use super::at;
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

/// The forward pass at `(q, q̇, q̈)` with base acceleration `a0`: every body's [`BodyTerms`]
/// and its own (not yet summed) [`Composite`] terms.
fn forward_pass<T: Real, S: Storage>(
    model: &Model,
    x: [&[T]; 3],
    a0: Motion<T>,
) -> (S::Array<BodyTerms<T>>, S::Array<Composite<T>>) {
    let [q, qd, qdd] = x;
    let n = model.dof();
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
        let (o_m, (v_p, a_p)) = match joint.parent {
            Some(p) => (pose[p].compose(&joint.body_pose(q[i])), motion[p]),
            None => {
                let a_r = joint.body_pose(q[i]).inv_act_motion(a0);
                (Pose::identity(), (Motion::zero(), a_r))
            }
        };
        // Sᵢ = ⁰Xᵢ S ;  δvᵢ = v_λ × Sᵢ ;  γᵢ = a_λ × Sᵢ + v_λ × δvᵢ
        let s = o_m.act_motion(joint.motion_subspace());
        let dv = v_p.cross_motion(s);
        let gamma = a_p.cross_motion(s) + v_p.cross_motion(dv);
        // vᵢ = v_λ + Sᵢ q̇ᵢ ;  aᵢ = a_λ + Sᵢ q̈ᵢ + δvᵢ q̇ᵢ
        let v = v_p + s.scale(qd[i]);
        let a = a_p + s.scale(qdd[i]) + dv.scale(qd[i]);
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
/// recursion of the module docs, into `dq` and `dqd` (n×n each). The same as
/// [`rnea_derivatives`](super::rnea_derivatives), by one forward and one backward pass.
pub fn rnea_derivatives_analytical<T: Real, S: Storage>(
    model: &Model,
    x: [&[T]; 3],
    gravity: [T; 3],
    dq: &mut [T],
    dqd: &mut [T],
) {
    let n = model.dof();
    let a0 = Motion {
        ang: Vec3::zero(),
        lin: -Vec3(gravity),
    };
    let (terms, mut c) = forward_pass::<T, S>(model, x, a0);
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
        dq[at(n, j, j)] = s.dot(u);
        dqd[at(n, j, j)] = s.dot(w);
        let mut k = joint.parent;
        while let Some(a) = k {
            let t = terms[a];
            // ∂τₖ/∂qⱼ = Sₖ · uⱼ ;  ∂τₖ/∂q̇ⱼ = Sₖ · wⱼ
            dq[at(n, a, j)] = t.s.dot(u);
            dqd[at(n, a, j)] = t.s.dot(w);
            // ∂τⱼ/∂qₖ = F₁ · γₖ + F₂ · δvₖ ;  ∂τⱼ/∂q̇ₖ = 2 F₁ · δvₖ + F₂ · Sₖ
            dq[at(n, j, a)] = t.gamma.dot(f1) + t.dv.dot(f2);
            dqd[at(n, j, a)] = t.dv.dot(f1) * two + t.s.dot(f2);
            k = model.joints[a].parent;
        }
        if let Some(p) = joint.parent {
            // Iᶜ_λ += Iᶜⱼ, İᶜ_λ += İᶜⱼ, Hᶜ_λ += Hᶜⱼ, Fᶜ_λ += Fᶜⱼ
            let cp = &mut c[p];
            cp.i += cj.i;
            cp.rate += cj.rate;
            cp.h += cj.h;
            cp.f += cj.f;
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
    let n = model.dof();
    let zero = S::filled(n, T::zero());
    let mut dqd = S::square(n, T::zero());
    let x = [q, zero.as_ref(), zero.as_ref()];
    rnea_derivatives_analytical::<T, S>(model, x, gravity, out, dqd.as_mut());
}
