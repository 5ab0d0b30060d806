//! The dynamics written linearly in the inertial parameters: the joint-torque regressor
//! `Y(q, q̇, q̈)` and the Slotine–Li reference regressor `Y_r(q, q̇, q̇_r, q̈_r)`.
//!
//! A body's Newton–Euler force is linear in its own ten parameters (Pinocchio's layout, see
//! [`Inertia::from_parameters`]), so column `10 i + p` of a regressor is the force of body `i`
//! at the unit parameter `p`, projected on the joint axes of its support as RNEA's backward
//! pass projects it: one forward pass, then for every body ten forces carried up its support
//! (Pinocchio's `computeJointTorqueRegressor`). The body forces are the very formulas of
//! [`rnea`](super::rnea) and [`reference_torques`], evaluated at unit inertias.

use super::at;
use super::inertias::{body_parameter_start, Inertias, ModelInertias, BODY_PARAMETERS};
use super::rnea::{body_force, BodyMotion, ParentMotion};
use super::root::{self, Offsets};
use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion, Pose, Vec3};
use crate::{Real, Storage};

/// Which parameter columns a regressor writes.
#[derive(Clone, Copy, Debug)]
pub enum Columns<'a> {
    /// All P ([`parameter_count`](super::parameter_count)), in parameter order.
    All,
    /// Only these parameter indices (ascending), in this order (the base columns).
    Only(&'a [usize]),
}

impl Columns<'_> {
    /// The output column of parameter `k`, if it is written.
    #[inline(always)]
    fn of(&self, k: usize) -> Option<usize> {
        match self {
            Columns::All => Some(k),
            Columns::Only(list) => list.binary_search(&k).ok(),
        }
    }
}

/// The joint-torque regressor `Y(q, q̇, q̈)` with `Y π = τ` (the rigid-body effort of
/// [`rnea`](super::rnea) without the armature term), written column-major into `y`
/// (`nv × c`, `c` the number of `columns`); gravity `gravity` in the base frame (the world on
/// a free-flying base, whose body's ten parameters are π's first: Pinocchio's
/// `computeJointTorqueRegressor` on a `JointModelFreeFlyer` model).
pub fn joint_torque_regressor<T: Real, S: Storage>(
    model: &Model,
    q: &[T],
    qd: &[T],
    qdd: &[T],
    gravity: [T; 3],
    columns: Columns<'_>,
    y: &mut [T],
) {
    let motion = BodyMotion::<T, S>::new(model, q, qd, Some(qdd), -Vec3(gravity));
    project(model, &motion.x_up, columns, y, |body, unit| match body {
        Some(i) => body_force(unit, motion.w[i], motion.alpha[i], motion.acc[i]),
        None => match motion.root {
            ParentMotion::Body(w, alpha, acc) => body_force(unit, w, alpha, acc),
            ParentMotion::Base(_) => Force::zero(),
        },
    });
}

/// The Slotine–Li reference regressor `Y_r(q, q̇, q̇_r, q̈_r)` with
/// `Y_r π = M(q) q̈_r + C(q, q̇) q̇_r + g(q)`, `C` the Christoffel Coriolis matrix of
/// [`coriolis_matrix`](super::coriolis_matrix); written like [`joint_torque_regressor`].
pub fn reference_regressor<T: Real, S: Storage>(
    model: &Model,
    x: [&[T]; 4],
    gravity: [T; 3],
    columns: Columns<'_>,
    y: &mut [T],
) {
    let motion = ReferenceMotion::<T, S>::new(model, x, gravity);
    project(model, &motion.x_up, columns, y, |body, unit| match body {
        Some(i) => reference_force(unit, motion.v[i], motion.v_r[i], motion.a_r[i]),
        None => match motion.root {
            Some([v, v_r, a_r]) => reference_force(unit, v, v_r, a_r),
            None => Force::zero(),
        },
    });
}

/// `M(q) q̈_r + C(q, q̇) q̇_r + g(q)` (Christoffel `C`) in one Newton–Euler pass, with the
/// body inertias of `inertias`; `x = [q, q̇, q̇_r, q̈_r]`. `q̇_r = q̇` gives inverse dynamics.
/// The armature adds `I_a q̈_r`. On a free-flying base `τ[0..6]` is the base wrench.
pub fn reference_torques<T: Real, S: Storage>(
    model: &Model,
    inertias: &impl Inertias<T>,
    x: [&[T]; 4],
    gravity: [T; 3],
    tau: &mut [T],
) {
    let (n, off) = (model.dof(), Offsets::of(model).v);
    let motion = ReferenceMotion::<T, S>::new(model, x, gravity);
    let mut f = S::filled(n, Force::zero());
    for i in 0..n {
        let inertia = inertias.inertia(model, i);
        f[i] = reference_force(&inertia, motion.v[i], motion.v_r[i], motion.a_r[i]);
    }
    let mut f_0 = match (inertias.base(model), motion.root) {
        (Some(i_0), Some([v, v_r, a_r])) => Some(reference_force(&i_0, v, v_r, a_r)),
        _ => None,
    };
    for (i, joint) in model.joints.iter().enumerate().rev() {
        // τᵢ = Sᵢᵀ fᵢ ;  f_λ += λXᵢ* fᵢ (into the base's f₀ for a root of a free-flying base)
        tau[off + i] = joint.motion_subspace::<T>().dot(f[i])
            + super::rnea::armature_effort(joint, x[3][off + i]);
        match (joint.parent, &mut f_0) {
            (Some(p), _) => {
                let f_i = motion.x_up[i].act_force(f[i]);
                f[p] += f_i;
            }
            (None, Some(f_0)) => *f_0 += motion.x_up[i].act_force(f[i]),
            (None, None) => {}
        }
    }
    if let Some(f_0) = f_0 {
        tau[..6].copy_from_slice(&root::base_components(f_0));
    }
}

/// [`reference_torques`] with the model's inertias.
pub fn reference_torques_model<T: Real, S: Storage>(
    model: &Model,
    x: [&[T]; 4],
    gravity: [T; 3],
    tau: &mut [T],
) {
    reference_torques::<T, S>(model, &ModelInertias, x, gravity, tau)
}

/// The backward pass of a regressor: for every body `i` and parameter `p`, the body force
/// `force(Some(i), unit p)` is carried up the support, `Y[k, 10 i + p] = S_kᵀ (ᵏXᵢ* f)`, and
/// on a free-flying base on into the base, `Y[0..6, ·] = S₀ᵀ (⁰Xᵢ* f)`; the base body's own
/// columns (π's first ten there) are `S₀ᵀ force(None, unit p)`.
#[inline(always)]
fn project<T: Real>(
    model: &Model,
    x_up: &impl AsRef<[Pose<T>]>,
    columns: Columns<'_>,
    y: &mut [T],
    force: impl Fn(Option<usize>, &Inertia<T>) -> Force<T>,
) {
    let (n, nv, off) = (model.dof(), model.nv(), Offsets::of(model).v);
    let x_up = x_up.as_ref();
    let floating = model.is_floating();
    // τ_base = S₀ᵀ f₀ = [f; n], rows 0..6 of the column
    let base_rows = |y: &mut [T], col: usize, f: Force<T>| {
        y[at(nv, 0, col)..at(nv, 6, col)].copy_from_slice(&root::base_components(f));
    };
    y.iter_mut().for_each(|e| *e = T::zero());
    for p in (0..BODY_PARAMETERS).filter(|_| floating) {
        if let Some(col) = columns.of(p) {
            base_rows(y, col, force(None, &Inertia::unit_parameter(p)));
        }
    }
    for i in 0..n {
        for p in 0..BODY_PARAMETERS {
            let Some(col) = columns.of(body_parameter_start(model, i) + p) else {
                continue;
            };
            let mut f = force(Some(i), &Inertia::unit_parameter(p));
            y[at(nv, off + i, col)] = model.joints[i].motion_subspace::<T>().dot(f);
            let mut k = i;
            while let Some(parent) = model.joints[k].parent {
                // f in frame λ(k): λXₖ* f
                f = x_up[k].act_force(f);
                k = parent;
                y[at(nv, off + k, col)] = model.joints[k].motion_subspace::<T>().dot(f);
            }
            if floating {
                base_rows(y, col, x_up[k].act_force(f));
            }
        }
    }
}

/// The Slotine–Li body force with velocity `v`, reference velocity `v_r` and reference
/// acceleration `a_r` (spatial, body coordinates): `f = I a_r + B(v) v_r` with the
/// Christoffel-consistent body Coriolis operator `B(v) m = ½ [İ m + m ×* (I v)]`,
/// `İ = v ×* I − I v×`, i.e. `f = I (a_r − ½ v × v_r) + ½ [v ×* (I v_r) + v_r ×* (I v)]`.
/// Linear in the inertia; `v_r = v` gives the Newton–Euler force `I a + v ×* I v`.
#[inline(always)]
fn reference_force<T: Real>(
    inertia: &Inertia<T>,
    v: Motion<T>,
    v_r: Motion<T>,
    a_r: Motion<T>,
) -> Force<T> {
    let half = T::from_f64(0.5);
    let a = a_r + v.cross_motion(v_r).scale(-half);
    let b = v.cross_force(inertia.mul_motion(v_r)) + v_r.cross_force(inertia.mul_motion(v));
    inertia.mul_motion(a) + b.scale(half)
}

/// The forward pass of the reference quantities, in body coordinates: placements, the
/// velocity `vᵢ = ᵢX_λ v_λ + Sᵢ q̇ᵢ`, the reference velocity `v_rᵢ = ᵢX_λ v_rλ + Sᵢ q̇_rᵢ` and
/// the reference acceleration `a_rᵢ = ᵢX_λ a_rλ + Sᵢ q̈_rᵢ + vᵢ × Sᵢ q̇_rᵢ` (`= J q̈_r + J̇ q̇_r`,
/// with `Ṡᵢ = vᵢ × Sᵢ` as in the Coriolis matrix), from `a_r₀ = (0, −g)`. A free-flying base is
/// the first such joint (`S₀ = 1` in base coordinates, its parent the world at `(0, −g)`):
/// `v₀ = v[0..6]`, `v_r₀ = q̇_r[0..6]`, `a_r₀ = q̈_r[0..6] + (0, −Rᵀ g) + v₀ × v_r₀`.
struct ReferenceMotion<T: Real, S: Storage> {
    x_up: S::Array<Pose<T>>,
    v: S::Array<Motion<T>>,
    v_r: S::Array<Motion<T>>,
    a_r: S::Array<Motion<T>>,
    /// `[v₀, v_r₀, a_r₀]` of a free-flying base.
    root: Option<[Motion<T>; 3]>,
}

impl<T: Real, S: Storage> ReferenceMotion<T, S> {
    fn new(model: &Model, x: [&[T]; 4], gravity: [T; 3]) -> Self {
        let [q, qd, qd_r, qdd_r] = x;
        let (n, off) = (model.dof(), Offsets::of(model));
        let mut x_up = S::filled(n, Pose::identity());
        let mut v = S::filled(n, Motion::zero());
        let mut v_r = S::filled(n, Motion::zero());
        let mut a_r = S::filled(n, Motion::zero());
        let root = model.is_floating().then(|| {
            let (v_0, v_r0) = (root::base_motion(qd), root::base_motion(qd_r));
            let mut a_r0 = root::base_motion(qdd_r) + v_0.cross_motion(v_r0);
            a_r0.lin = a_r0.lin - root::base_rotation(q).tr_mul(Vec3(gravity));
            [v_0, v_r0, a_r0]
        });
        let a_0 = Motion {
            ang: Vec3::zero(),
            lin: -Vec3(gravity),
        };
        let [v_root, v_r_root, a_r_root] = root.unwrap_or([Motion::zero(), Motion::zero(), a_0]);
        for (i, joint) in model.joints.iter().enumerate() {
            x_up[i] = joint.body_pose(q[off.q + i]);
            let s = joint.motion_subspace::<T>();
            let (v_p, v_rp, a_rp) = match joint.parent {
                Some(p) => (v[p], v_r[p], a_r[p]),
                None => (v_root, v_r_root, a_r_root),
            };
            let x = &x_up[i];
            let s_qd_r = s.scale(qd_r[off.v + i]);
            v[i] = x.inv_act_motion(v_p) + s.scale(qd[off.v + i]);
            v_r[i] = x.inv_act_motion(v_rp) + s_qd_r;
            a_r[i] = x.inv_act_motion(a_rp) + s.scale(qdd_r[off.v + i]) + v[i].cross_motion(s_qd_r);
        }
        ReferenceMotion {
            x_up,
            v,
            v_r,
            a_r,
            root,
        }
    }
}
