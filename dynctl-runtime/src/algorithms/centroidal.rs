//! The centre of mass, its Jacobian and the centroidal momentum: the momentum of the whole
//! robot about its centre of mass, `h_G = A_G(q) q̇` (Orin & Goswami; Pinocchio's `ccrba`).
//!
//! Spatial forces are `(angular, linear)` inside the algorithms; the outputs follow
//! Pinocchio's layout `[linear; angular]` (momentum, then angular momentum about the centre of
//! mass), in base-frame axes — in the world's on a free-flying base, whose six columns come
//! first (its own inertia is part of the total, its twist moves everything).

use super::rnea::{body_force, BodyMotion, ParentMotion};
use super::root::{self, Offsets};
use crate::model::{Model, Root};
use crate::spatial::{Force, Inertia, Mat3, Vec3};
use crate::{Real, Storage};

/// The total mass of the model's bodies (kg), a free-flying base's included.
pub fn total_mass(model: &Model) -> f64 {
    let base = match &model.root {
        Root::Fixed => 0.0,
        Root::FreeFlyer { inertia } => inertia.mass,
    };
    model.joints.iter().map(|j| j.inertia.mass).sum::<f64>() + base
}

/// The free-flying base's rotation `R` (`None` for a fixed base, whose frame is the world).
fn world_rotation<T: Real>(model: &Model, q: &[T]) -> Option<Mat3<T>> {
    model.is_floating().then(|| root::base_rotation(q))
}

/// A force in base coordinates in world axes (`R f`, `R n`; unchanged on a fixed base).
fn to_world<T: Real>(rot: &Option<Mat3<T>>, f: Force<T>) -> Force<T> {
    match rot {
        Some(r) => Force {
            ang: *r * f.ang,
            lin: *r * f.lin,
        },
        None => f,
    }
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
/// (body i's first moment `hᵢ` carried to the base). On a free-flying base: in the world,
/// `p₀ + R c₀` with `c₀` the base-frame centre of mass (the base's own `h₀` included).
pub fn centre_of_mass<T: Real, S: Storage>(model: &Model, q: &[T]) -> [T; 3] {
    let c = com_offset::<T, S>(model, q);
    match model.is_floating() {
        true => (root::base_position(q) + c).0,
        false => c.0,
    }
}

/// The centre of mass relative to the base origin in world axes (`c` itself on a fixed
/// base, `R c₀` on a free-flying one).
fn com_offset<T: Real, S: Storage>(model: &Model, q: &[T]) -> Vec3<T> {
    let o_m = super::body_placements::<T, S>(model, q);
    let mut first_moment = match root::base_inertia::<T>(model) {
        Some(i_0) => i_0.h,
        None => Vec3::zero(),
    };
    for (i, joint) in model.joints.iter().enumerate() {
        let inertia = Inertia::<T>::from_f64(&joint.inertia);
        first_moment += o_m[i].rot * inertia.h + o_m[i].trans.scale(inertia.mass);
    }
    let c = first_moment.scale(T::from_f64(inverse_mass(model)));
    match world_rotation(model, q) {
        Some(r) => r * c,
        None => c,
    }
}

/// A spatial force about the base origin carried to the point `c` (same axes), written
/// `[linear; angular]`: `n_c = n_O − c × f`.
fn at_point<T: Real>(f: Force<T>, c: Vec3<T>) -> [T; 6] {
    let n = f.ang - c.cross(f.lin);
    [f.lin.0[0], f.lin.0[1], f.lin.0[2], n.0[0], n.0[1], n.0[2]]
}

/// The momentum of the subtree of each joint `i` moving with unit `q̇ᵢ`, about the base
/// origin in base axes: `oXᵢ* (I^cᵢ Sᵢ)`, `I^cᵢ` the composite inertia of CRBA; `visit(k, h)`
/// is called from the leaves to the root with `k` the velocity index (`6 + i` on a
/// free-flying base, whose six columns `I^c₀ S₀` of the whole robot come last).
fn subtree_momenta<T: Real, S: Storage>(
    model: &Model,
    q: &[T],
    mut visit: impl FnMut(usize, Force<T>),
) {
    let (n, off) = (model.dof(), Offsets::of(model));
    let o_m = super::body_placements::<T, S>(model, q);
    let mut i_c = S::filled(n, Inertia::zero());
    for (i, joint) in model.joints.iter().enumerate() {
        i_c[i] = Inertia::from_f64(&joint.inertia);
    }
    let mut i_c0 = root::base_inertia::<T>(model);
    for (i, joint) in model.joints.iter().enumerate().rev() {
        // I^c_λ += λXᵢ* I^cᵢ ᵢX_λ ;  hᵢ = oXᵢ* I^cᵢ Sᵢ
        match (joint.parent, &mut i_c0) {
            (Some(p), _) => {
                let i_p = joint.body_pose(q[off.q + i]).act_inertia(&i_c[i]);
                i_c[p] += i_p;
            }
            (None, Some(i_c0)) => *i_c0 += joint.body_pose(q[off.q + i]).act_inertia(&i_c[i]),
            (None, None) => {}
        }
        visit(
            off.v + i,
            o_m[i].act_force(i_c[i].mul_motion(joint.motion_subspace())),
        );
    }
    if let Some(i_c0) = i_c0 {
        for k in 0..6 {
            visit(k, i_c0.mul_motion(root::base_axis(k)));
        }
    }
}

/// The centroidal momentum matrix `A_G(q)`, 6×n column-major into `out`: column `i` is the
/// momentum `[p; L_G]` of the subtree of joint `i` moving with unit `q̇ᵢ`, carried to the
/// centre of mass. With the base fixed, `A_G q̇ = h_G`. On a free-flying base `out` is 6×nv in
/// world axes and `A_G v = h_G` (Pinocchio's `ccrba`).
pub fn centroidal_momentum_matrix<T: Real, S: Storage>(model: &Model, q: &[T], out: &mut [T]) {
    let c = com_offset::<T, S>(model, q);
    let rot = world_rotation(model, q);
    subtree_momenta::<T, S>(model, q, |k, h| {
        out[6 * k..6 * k + 6].copy_from_slice(&at_point(to_world(&rot, h), c));
    });
}

/// The Jacobian of the centre of mass, 3×n column-major into `out`: the linear rows of
/// [`centroidal_momentum_matrix`] over the total mass (`M ċ = p`); 3×nv in world axes on a
/// free-flying base.
pub fn centre_of_mass_jacobian<T: Real, S: Storage>(model: &Model, q: &[T], out: &mut [T]) {
    let inv_m = T::from_f64(inverse_mass(model));
    let rot = world_rotation(model, q);
    subtree_momenta::<T, S>(model, q, |k, h| {
        let v = to_world(&rot, h).lin.scale(inv_m);
        out[3 * k..3 * k + 3].copy_from_slice(&v.0);
    });
}

/// The centroidal momentum's bias rate `Ȧ_G q̇` (`ḣ_G` at `q̈ = 0`), `[ṗ; L̇_G]`: the sum of the
/// Newton–Euler forces of the bodies (RNEA's forward pass without gravity, `fᵢ = İᵢvᵢ`, the
/// rate of each body's momentum) carried to the base origin and then to the centre of mass
/// (`ċ × p = 0`, so carrying the rate is the rate of the carried momentum).
pub fn centroidal_momentum_bias<T: Real, S: Storage>(model: &Model, q: &[T], qd: &[T]) -> [T; 6] {
    let n = model.dof();
    let c = com_offset::<T, S>(model, q);
    let motion = BodyMotion::<T, S>::new(model, q, qd, None, Vec3::zero());
    let mut f = S::filled(n, Force::zero());
    for (i, joint) in model.joints.iter().enumerate() {
        let inertia = Inertia::from_f64(&joint.inertia);
        f[i] = body_force(&inertia, motion.w[i], motion.alpha[i], motion.acc[i]);
    }
    // A free-flying base's own rate of momentum starts the sum.
    let mut total = match (root::base_inertia::<T>(model), motion.root) {
        (Some(i_0), ParentMotion::Body(w, alpha, acc)) => body_force(&i_0, w, alpha, acc),
        _ => Force::zero(),
    };
    for (i, joint) in model.joints.iter().enumerate().rev() {
        // f_λ += λXᵢ* fᵢ, the roots' sums into the base
        let f_i = motion.x_up[i].act_force(f[i]);
        match joint.parent {
            Some(p) => f[p] += f_i,
            None => total += f_i,
        }
    }
    at_point(to_world(&world_rotation(model, q), total), c)
}
