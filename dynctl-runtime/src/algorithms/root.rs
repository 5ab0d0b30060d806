//! The root of the tree: a fixed base, or a free-flying base body ("body −1") whose six-DoF
//! joint has the identity motion subspace in base coordinates (Pinocchio's
//! `JointModelFreeFlyer`; `docs/floating-base.md`).
//!
//! With a free-flying base `q = [p; quat (x, y, z, w); q_joints]` and
//! `v = [v_lin; ω; q̇_joints]`, the base velocity in the base frame. Every algorithm runs its
//! loops over the joints unchanged, reading joint i at `q[7 + i]`, `v[6 + i]`
//! ([`Offsets`]); the root is one case at the start of the forward pass and at the end of the
//! backward pass. For a fixed base the offsets are 0 and nothing else happens.

use crate::model::{Model, Root};
use crate::spatial::{Force, Inertia, Mat3, Motion, Vec3};
use crate::Real;

/// Where the joints' entries start: in `q` (0, or 7 after the base position and quaternion)
/// and in `v`, `q̈`, `τ` (0, or 6 after the base twist).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Offsets {
    /// Joint i's coordinate is `q[q + i]`.
    pub q: usize,
    /// Joint i's velocity (acceleration, effort) is `v[v + i]`.
    pub v: usize,
}

impl Offsets {
    /// The offsets of `model`'s root.
    #[inline(always)]
    pub fn of(model: &Model) -> Self {
        Offsets {
            q: model.nq() - model.dof(),
            v: model.nv() - model.dof(),
        }
    }
}

/// The base body's inertia about its origin, `None` for a fixed base.
#[inline(always)]
pub(crate) fn base_inertia<T: Real>(model: &Model) -> Option<Inertia<T>> {
    match &model.root {
        Root::Fixed => None,
        Root::FreeFlyer { inertia } => Some(Inertia::from_f64(inertia)),
    }
}

/// The base rotation `R` (base to world) of a free-flyer configuration, from its unit
/// quaternion `(u, w) = q[3..7]` as the polynomial `R = 1 + 2w[u]× + 2[u]×²` (no
/// trigonometry, so the traced graph needs no new leaf; the quaternion must be unit, as
/// Pinocchio assumes).
#[inline(always)]
pub(crate) fn base_rotation<T: Real>(q: &[T]) -> Mat3<T> {
    let (x, y, z, w) = (q[3], q[4], q[5], q[6]);
    let two = T::from_f64(2.0);
    let (xx, yy, zz) = (x * x, y * y, z * z);
    let (xy, xz, yz) = (x * y, x * z, y * z);
    let (wx, wy, wz) = (w * x, w * y, w * z);
    let one = T::one();
    Mat3([
        [one - two * (yy + zz), two * (xy - wz), two * (xz + wy)],
        [two * (xy + wz), one - two * (xx + zz), two * (yz - wx)],
        [two * (xz - wy), two * (yz + wx), one - two * (xx + yy)],
    ])
}

/// The base position in the world, `q[0..3]`.
#[inline(always)]
pub(crate) fn base_position<T: Real>(q: &[T]) -> Vec3<T> {
    Vec3([q[0], q[1], q[2]])
}

/// The base twist `v[0..6] = [v_lin; ω]` as a spatial motion (angular first).
#[inline(always)]
pub(crate) fn base_motion<T: Real>(v: &[T]) -> Motion<T> {
    Motion {
        ang: Vec3([v[3], v[4], v[5]]),
        lin: Vec3([v[0], v[1], v[2]]),
    }
}

/// Column `k` of the base's motion subspace (the identity in Pinocchio's `[lin; ang]` order):
/// the unit linear motion along axis k for k < 3, the unit rotation about axis k − 3 after.
#[inline(always)]
pub(crate) fn base_axis<T: Real>(k: usize) -> Motion<T> {
    // Motion::unit counts (angular, linear).
    Motion::unit((k + 3) % 6)
}

/// `Sᵀ f` for the base: a force in base coordinates in Pinocchio's order `[f; n]`.
#[inline(always)]
pub(crate) fn base_components<T: Real>(f: Force<T>) -> [T; 6] {
    let (n, l) = (f.ang.0, f.lin.0);
    [l[0], l[1], l[2], n[0], n[1], n[2]]
}

/// The tangent `d/dε (q ⊕ ε δ)` at `ε = 0` of the configuration `q` (nq entries) along the
/// velocity-space direction `δ` (nv entries), into `out` (nq): for a fixed base `δ` itself;
/// on a free-flying base (Pinocchio's `integrate`, `q ⊕ δ = M(q) exp₆(δ)`, the increment in the
/// base frame) the base position moves by `R δ_lin`, the quaternion by `½ quat ⊗ (δ_ang, 0)`
/// and the joints by `δ[6..]`.
///
/// Seeding the `eps` of a [`Dual`](crate::Dual) configuration with it differentiates any
/// function of `q` along `δ` in the tangent space (Pinocchio's convention for `∂/∂q`): the
/// algorithms' rotation is a polynomial of the quaternion that is exact on unit quaternions, and
/// the tangent stays on the unit sphere to first order.
#[inline(always)]
pub fn configuration_tangent<T: Real>(model: &Model, q: &[T], delta: &[T], out: &mut [T]) {
    let off = Offsets::of(model);
    for i in 0..model.dof() {
        out[off.q + i] = delta[off.v + i];
    }
    if !model.is_floating() {
        return;
    }
    // ṗ = R δ_lin
    let r = base_rotation(q);
    let p = r * Vec3([delta[0], delta[1], delta[2]]);
    out[..3].copy_from_slice(&p.0);
    // quat' = ½ quat ⊗ (ω, 0) = ½ (w ω + u × ω, −u · ω)
    let (u, w, omega) = (
        Vec3([q[3], q[4], q[5]]),
        q[6],
        Vec3([delta[3], delta[4], delta[5]]),
    );
    let half = T::from_f64(0.5);
    let vec = (omega.scale(w) + u.cross(omega)).scale(half);
    out[3..6].copy_from_slice(&vec.0);
    out[6] = -(u.dot(omega) * half);
}

/// The parent of velocity index `k` in the tree the factorisations see: the joints' parent
/// array, with a free-flying base expanded into a chain of six virtual nodes `0 → 1 → … → 5`
/// under which the root joints hang (so `LᵀDL` keeps the floating-base sparsity).
#[inline(always)]
pub(crate) fn tree_parent(model: &Model, k: usize) -> Option<usize> {
    let off = Offsets::of(model).v;
    match k.checked_sub(off) {
        Some(i) => match model.joints[i].parent {
            Some(p) => Some(p + off),
            None => off.checked_sub(1),
        },
        None => k.checked_sub(1),
    }
}
