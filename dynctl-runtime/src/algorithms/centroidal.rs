//! The centre of mass, its Jacobian and the centroidal momentum: the momentum of the whole
//! robot about its centre of mass, `h_G = A_G(q) q̇` (Orin & Goswami; Pinocchio's `ccrba`).
//!
//! Spatial forces are `(angular, linear)` inside the algorithms; the outputs follow
//! Pinocchio's layout `[linear; angular]` (momentum, then angular momentum about the centre of
//! mass), in base-frame axes.

use super::rnea::{body_force, BodyMotion};
use crate::model::Model;
use crate::spatial::{Force, Inertia, Vec3};
use crate::{Real, Storage};

/// The total mass of the model's bodies (kg).
pub fn total_mass(model: &Model) -> f64 {
    model.joints.iter().map(|j| j.inertia.mass).sum()
}

/// `1 / M`, or 0 for a massless model (whose centre of mass is then taken at the base origin
/// and whose centroidal quantities are all zero), so no function divides by zero.
fn inverse_mass(model: &Model) -> f64 {
    match total_mass(model) {
        m if m > 0.0 => 1.0 / m,
        _ => 0.0,
    }
}

/// The centre of mass in the base frame, `c = Σᵢ mᵢ cᵢ / M` with `mᵢ cᵢ = Rᵢ hᵢ + mᵢ pᵢ`
/// (body i's first moment `hᵢ` carried to the base).
pub fn centre_of_mass<T: Real, S: Storage>(model: &Model, q: &[T]) -> [T; 3] {
    let o_m = super::body_placements::<T, S>(model, q);
    let mut first_moment = Vec3::zero();
    for (i, joint) in model.joints.iter().enumerate() {
        let inertia = Inertia::<T>::from_f64(&joint.inertia);
        first_moment += o_m[i].rot * inertia.h + o_m[i].trans.scale(inertia.mass);
    }
    first_moment.scale(T::from_f64(inverse_mass(model))).0
}

/// A spatial force about the base origin carried to the point `c` (same axes), written
/// `[linear; angular]`: `n_c = n_O − c × f`.
fn at_point<T: Real>(f: Force<T>, c: Vec3<T>) -> [T; 6] {
    let n = f.ang - c.cross(f.lin);
    [f.lin.0[0], f.lin.0[1], f.lin.0[2], n.0[0], n.0[1], n.0[2]]
}

/// The momentum of the subtree of each joint `i` moving with unit `q̇ᵢ`, about the base
/// origin in base axes: `oXᵢ* (I^cᵢ Sᵢ)`, `I^cᵢ` the composite inertia of CRBA; `visit(i, h)`
/// is called from the leaves to the root.
fn subtree_momenta<T: Real, S: Storage>(
    model: &Model,
    q: &[T],
    mut visit: impl FnMut(usize, Force<T>),
) {
    let n = model.dof();
    let o_m = super::body_placements::<T, S>(model, q);
    let mut i_c = S::filled(n, Inertia::zero());
    for (i, joint) in model.joints.iter().enumerate() {
        i_c[i] = Inertia::from_f64(&joint.inertia);
    }
    for (i, joint) in model.joints.iter().enumerate().rev() {
        // I^c_λ += λXᵢ* I^cᵢ ᵢX_λ ;  hᵢ = oXᵢ* I^cᵢ Sᵢ
        if let Some(p) = joint.parent {
            let i_p = joint.body_pose(q[i]).act_inertia(&i_c[i]);
            i_c[p] += i_p;
        }
        visit(
            i,
            o_m[i].act_force(i_c[i].mul_motion(joint.motion_subspace())),
        );
    }
}

/// The centroidal momentum matrix `A_G(q)`, 6×n column-major into `out`: column `i` is the
/// momentum `[p; L_G]` of the subtree of joint `i` moving with unit `q̇ᵢ`, carried to the
/// centre of mass. With the base fixed, `A_G q̇ = h_G`.
pub fn centroidal_momentum_matrix<T: Real, S: Storage>(model: &Model, q: &[T], out: &mut [T]) {
    let c = Vec3(centre_of_mass::<T, S>(model, q));
    subtree_momenta::<T, S>(model, q, |i, h| {
        out[6 * i..6 * i + 6].copy_from_slice(&at_point(h, c));
    });
}

/// The Jacobian of the centre of mass, 3×n column-major into `out`: the linear rows of
/// [`centroidal_momentum_matrix`] over the total mass (`M ċ = p`).
pub fn centre_of_mass_jacobian<T: Real, S: Storage>(model: &Model, q: &[T], out: &mut [T]) {
    let inv_m = T::from_f64(inverse_mass(model));
    subtree_momenta::<T, S>(model, q, |i, h| {
        let v = h.lin.scale(inv_m);
        out[3 * i..3 * i + 3].copy_from_slice(&v.0);
    });
}

/// The centroidal momentum's bias rate `Ȧ_G q̇` (`ḣ_G` at `q̈ = 0`), `[ṗ; L̇_G]`: the sum of the
/// Newton–Euler forces of the bodies (RNEA's forward pass without gravity, `fᵢ = İᵢvᵢ`, the
/// rate of each body's momentum) carried to the base origin and then to the centre of mass
/// (`ċ × p = 0`, so carrying the rate is the rate of the carried momentum).
pub fn centroidal_momentum_bias<T: Real, S: Storage>(model: &Model, q: &[T], qd: &[T]) -> [T; 6] {
    let n = model.dof();
    let c = Vec3(centre_of_mass::<T, S>(model, q));
    let motion = BodyMotion::<T, S>::new(model, q, qd, None, Vec3::zero());
    let mut f = S::filled(n, Force::zero());
    for (i, joint) in model.joints.iter().enumerate() {
        let inertia = Inertia::from_f64(&joint.inertia);
        f[i] = body_force(&inertia, motion.w[i], motion.alpha[i], motion.acc[i]);
    }
    let mut total = Force::zero();
    for (i, joint) in model.joints.iter().enumerate().rev() {
        // f_λ += λXᵢ* fᵢ, the roots' sums into the base
        let f_i = motion.x_up[i].act_force(f[i]);
        match joint.parent {
            Some(p) => f[p] += f_i,
            None => total += f_i,
        }
    }
    at_point(total, c)
}
