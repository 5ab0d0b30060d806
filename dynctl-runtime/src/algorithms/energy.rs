//! Kinetic and potential energy of the bodies.

use super::body_placements;
use super::root::{self, Offsets};
use crate::model::Model;
use crate::spatial::{Inertia, Motion, Vec3};
use crate::{Real, Storage};

/// Kinetic energy `½ Σᵢ vᵢᵀ Iᵢ vᵢ` of all bodies, computed from their spatial velocities
/// (independently of `M`); a free-flying base's own `½ v₀ᵀ I₀ v₀` included.
pub fn kinetic_energy<T: Real, S: Storage>(model: &Model, q: &[T], qd: &[T]) -> T {
    let (n, off) = (model.dof(), Offsets::of(model));
    let mut v = S::filled(n, Motion::zero());
    let base = root::base_inertia::<T>(model).map(|i_0| (root::base_motion(qd), i_0));
    let mut e = match &base {
        Some((v_0, i_0)) => v_0.dot(i_0.mul_motion(*v_0)),
        None => T::zero(),
    };
    for (i, joint) in model.joints.iter().enumerate() {
        let x = joint.body_pose(q[off.q + i]);
        let v_j = joint.motion_subspace::<T>().scale(qd[off.v + i]);
        v[i] = match (joint.parent, &base) {
            (Some(p), _) => x.inv_act_motion(v[p]) + v_j,
            (None, Some((v_0, _))) => x.inv_act_motion(*v_0) + v_j,
            (None, None) => v_j,
        };
        let inertia = Inertia::<T>::from_f64(&joint.inertia);
        e += v[i].dot(inertia.mul_motion(v[i]));
    }
    e * T::from_f64(0.5)
}

/// Potential energy `−Σᵢ mᵢ gᵀ cᵢ` of all bodies in the gravity field `gravity` (base frame),
/// `cᵢ` the centre of mass in the base frame. On a free-flying base gravity and the centres of
/// mass are in the world, `cᵢ = p₀ + R c⁰ᵢ`, and the base's own mass counts.
pub fn potential_energy<T: Real, S: Storage>(model: &Model, q: &[T], gravity: [T; 3]) -> T {
    let o_m = body_placements::<T, S>(model, q);
    let g = Vec3(gravity);
    let mut e = T::zero();
    // Σ mᵢ cᵢ in base coordinates, for a free-flying base (which adds its own h₀).
    let mut first_moment = root::base_inertia::<T>(model).map(|i_0| i_0.h);
    for (i, joint) in model.joints.iter().enumerate() {
        // m c (base) = m p + R h
        let h = Vec3::from_f64(joint.inertia.h.0);
        let m = T::from_f64(joint.inertia.mass);
        let mc = o_m[i].trans.scale(m) + o_m[i].rot * h;
        match &mut first_moment {
            Some(sum) => *sum += mc,
            None => e -= g.dot(mc),
        }
    }
    if let Some(sum) = first_moment {
        // Σ mᵢ (p₀ + R c⁰ᵢ) = M p₀ + R Σ mᵢ c⁰ᵢ
        let mass = T::from_f64(super::total_mass(model));
        let mc = root::base_position(q).scale(mass) + root::base_rotation(q) * sum;
        e -= g.dot(mc);
    }
    e
}
