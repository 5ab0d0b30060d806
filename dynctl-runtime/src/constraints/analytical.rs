//! The analytical route of
//! [`constraint_dynamics_derivatives`](super::constraint_dynamics_derivatives): the residuals'
//! partials of the KKT system from the model's inverse-dynamics derivatives (`∂/∂x RNEA(q, v,
//! q̈)`), the derivative of the constraint forces' effort `Jcᵀ λ` (λ held) and of the
//! constraint acceleration `Jc q̈ + γ` and its Baumgarte target (q̈ held), the last two from the
//! frames' Jacobians alone (Pinocchio's `getFrameAccelerationDerivatives` and the RNEA
//! derivatives with the contact forces as external forces).
//!
//! Every spatial quantity of a frame is taken in world axes at the world origin, where a
//! frame's Jacobian column `j` is the joint's axis `Sⱼ` (zero off the frame's support, whose
//! joints are ordered root to tip: parents are numbered before children). Moving `qₖ` turns
//! what `k` carries about `Sₖ`: `∂Sⱼ/∂qₖ = Sₖ × Sⱼ` for `k ≤ j` or `k` a base axis (the base's
//! six axes, one joint, all move with each: Pinocchio's tangent `q ⊕ ε eₖ` turns the whole
//! robot about the base axis `Sₖ`), zero for `k > j`. With the frame's velocity
//! `V = Σ Sⱼ vⱼ`, the prefix sums `Pⱼ = Σᵢ₍ᵢ₋ⱼ₎ Sᵢ vᵢ`, the spatial acceleration at `q̈`,
//! `𝒜 = Σ Sⱼ q̈ⱼ + Σⱼ₍ⱼ ≥ b₎ (Pⱼ × Sⱼ) vⱼ` (`b` the base axes, whose own bias terms sum to
//! `V_b × V_b = 0`), and the suffix sums over joints `j > k`, `Vₖ⁺ = Σ Sⱼ vⱼ`,
//! `Qₖ⁺ = Σ Sⱼ q̈ⱼ`, `Aₖ⁺ = Σ (Pⱼ × Sⱼ) vⱼ`: for a joint `k`,
//!
//! - `∂V/∂qₖ = Sₖ × Vₖ⁺`, `∂𝒜/∂qₖ = Sₖ × (Qₖ⁺ + Aₖ⁺) − (Sₖ × Pₖ) × Vₖ⁺` (Jacobi's identity on
//!   `∂(Pⱼ × Sⱼ)/∂qₖ = Sₖ × (Pⱼ × Sⱼ) − (Sₖ × Pₖ) × Sⱼ`);
//! - `∂V/∂vₖ = Sₖ`, `∂𝒜/∂vₖ = Pₖ × Sₖ + Sₖ × Vₖ⁺`;
//!
//! and for a base axis `k`: `∂V/∂qₖ = Sₖ × V`, `∂𝒜/∂qₖ = Sₖ × 𝒜`, `∂V/∂vₖ = Sₖ`,
//! `∂𝒜/∂vₖ = Sₖ × (V − V_b)`. The frame's pose, twist `[v; ω]` and classical acceleration at
//! its origin follow by the chain rule; seeded as [`Dual`]s into frames terms with one
//! velocity entry (the twist as the Jacobian, the acceleration as `J̇ v`), the constraint
//! kinematics ([`ConstraintSet::kinematics`], every constraint type and frame) return
//! `∂(Jc q̈ + γ)` and `∂(Baumgarte target)` along each direction at the cost of a
//! one-column Jacobian.
//!
//! `Jcᵀ λ = Σₛ Sₛᵀ Fₛ`: the constraint forces as world spatial forces `Fₛ` on the bodies of the
//! constraints' frames, so `∂(Jcᵀ λ)ⱼ/∂qₖ = Sⱼ · ∂Fₛ/∂qₖ − [k ≤ j or k base] Sⱼ · (Sₖ ×* Fₛ)`,
//! `∂Fₛ` that of a force whose direction turns with frame 1 (`Local`) or not
//! (`LocalWorldAligned`), applied at a point moving with its body.

use super::model::{Anchor, ConstraintSet, ContactType, ReferenceFrame};
use crate::nalgebra::{IsometryMatrix3, Matrix3, Rotation3, SMatrix, SVector, Translation3};
use crate::nalgebra::{Vector3, Vector6};
use crate::spatial::{Force, Motion, Vec3};
use crate::{Dual, Float, FramesDynamicsTerms, Real};

/// The tangent of one frame's pose, twist and acceleration along one direction: the rotation
/// increment `ω` (`Ṙ = [ω]× R`), the origin's velocity, and the tangents of the twist `[v; ω]`
/// and of the classical acceleration `[a; α]` at the origin (world axes).
#[derive(Clone, Copy)]
struct Tangent<T> {
    turn: Vec3<T>,
    shift: Vec3<T>,
    twist: Vector6<T>,
    acceleration: Vector6<T>,
}

/// One frame at the solution: its origin, twist `[v; ω]` and acceleration `[a; α]` (at `q̈`),
/// and the tangents of its pose, twist and acceleration along each `q` and each `v`
/// direction.
struct FrameDerivatives<T, const NV: usize> {
    twist: Vector6<T>,
    acceleration: Vector6<T>,
    dq: [Tangent<T>; NV],
    dv: [Tangent<T>; NV],
}

fn v3<T: Real>(x: &Vector6<T>, at: usize) -> Vec3<T> {
    Vec3([x[at], x[at + 1], x[at + 2]])
}

fn six<T: Float>(l: Vec3<T>, a: Vec3<T>) -> Vector6<T> {
    Vector6::new(l.0[0], l.0[1], l.0[2], a.0[0], a.0[1], a.0[2])
}

/// Frame `f`'s axes `Sⱼ` (world origin, world axes) from its Jacobian `j` and origin `p`.
fn axes<T: Float, const NV: usize>(j: &SMatrix<T, 6, NV>, p: Vec3<T>) -> [Motion<T>; NV] {
    core::array::from_fn(|c| {
        let (lin, ang) = (
            Vec3([j[(0, c)], j[(1, c)], j[(2, c)]]),
            Vec3([j[(3, c)], j[(4, c)], j[(5, c)]]),
        );
        Motion {
            ang,
            lin: lin - ang.cross(p),
        }
    })
}

/// The tangent of the frame at `p` (velocity `vel`, acceleration `acc`, world-origin spatial)
/// whose pose moves by the axis `s` (zero for a `v` direction) and whose velocity and
/// acceleration move by `d_vel`, `d_acc`.
fn at_origin<T: Float>(
    p: Vec3<T>,
    (vel, acc): (Motion<T>, Motion<T>),
    s: Motion<T>,
    (d_vel, d_acc): (Motion<T>, Motion<T>),
) -> Tangent<T> {
    let dp = s.lin + s.ang.cross(p);
    // v_p = V.lin + ω × p ;  a_p = 𝒜.lin + α × p + ω × v_p
    let v_p = vel.lin + vel.ang.cross(p);
    let dv_p = d_vel.lin + d_vel.ang.cross(p) + vel.ang.cross(dp);
    let da_p = d_acc.lin
        + d_acc.ang.cross(p)
        + acc.ang.cross(dp)
        + d_vel.ang.cross(v_p)
        + vel.ang.cross(dv_p);
    Tangent {
        turn: s.ang,
        shift: dp,
        twist: six(dv_p, d_vel.ang),
        acceleration: six(da_p, d_acc.ang),
    }
}

impl<T: Float, const NV: usize> FrameDerivatives<T, NV> {
    /// Frame `f` of `terms` at the velocity `v` and the acceleration `qdd`, `base` the number
    /// of base axes (the first columns; 6 or 0).
    fn of<const F: usize>(
        terms: &FramesDynamicsTerms<T, NV, F>,
        f: usize,
        (v, qdd): (&SVector<T, NV>, &SVector<T, NV>),
        base: usize,
    ) -> Self {
        let j = &terms.jacobians[f];
        let t = &terms.poses[f].translation.vector;
        let p = Vec3([t.x, t.y, t.z]);
        let s = axes(j, p);
        let twist: Vector6<T> = j * v;
        let acceleration: Vector6<T> = j * qdd + terms.jacobian_dot_qdots[f];
        // V and 𝒜 at the world origin: V.lin = v_p − ω × p ; 𝒜.lin = a_p − α × p − ω × v_p
        let (v_p, w) = (v3(&twist, 0), v3(&twist, 3));
        let (a_p, alpha) = (v3(&acceleration, 0), v3(&acceleration, 3));
        let vel = Motion {
            ang: w,
            lin: v_p - w.cross(p),
        };
        let acc = Motion {
            ang: alpha,
            lin: a_p - alpha.cross(p) - w.cross(v_p),
        };
        let zero = Tangent {
            turn: Vec3::zero(),
            shift: Vec3::zero(),
            twist: Vector6::zeros(),
            acceleration: Vector6::zeros(),
        };
        let (mut dq, mut dv) = ([zero; NV], [zero; NV]);
        // Pₖ = Σᵢ₍ᵢ₋ₖ₎ Sᵢ vᵢ, and V_b = P_b
        let mut prefix = [Motion::zero(); NV];
        let mut run = Motion::zero();
        for k in 0..NV {
            prefix[k] = run;
            run = run + s[k].scale(v[k]);
        }
        let v_b = if base < NV { prefix[base] } else { run };
        let neg = |m: Motion<T>| m.scale(-<T as Real>::one());
        // Vₖ⁺, Qₖ⁺ and Aₖ⁺ over the joints after k
        let (mut v_after, mut q_after, mut a_after) =
            (Motion::zero(), Motion::zero(), Motion::zero());
        for k in (0..NV).rev() {
            let sk = s[k];
            let (d_vel_q, d_acc_q, d_acc_v) = if k < base {
                let rel = vel + neg(v_b);
                (
                    sk.cross_motion(vel),
                    sk.cross_motion(acc),
                    sk.cross_motion(rel),
                )
            } else {
                let pk = prefix[k];
                let d_acc_q = sk.cross_motion(q_after + a_after)
                    + neg(sk.cross_motion(pk).cross_motion(v_after));
                let d_acc_v = pk.cross_motion(sk) + sk.cross_motion(v_after);
                let out = (sk.cross_motion(v_after), d_acc_q, d_acc_v);
                v_after = v_after + sk.scale(v[k]);
                q_after = q_after + sk.scale(qdd[k]);
                a_after = a_after + pk.cross_motion(sk).scale(v[k]);
                out
            };
            dq[k] = at_origin(p, (vel, acc), sk, (d_vel_q, d_acc_q));
            dv[k] = at_origin(p, (vel, acc), Motion::zero(), (sk, d_acc_v));
        }
        FrameDerivatives {
            twist,
            acceleration,
            dq,
            dv,
        }
    }
}

/// Whether column `c` of the frame Jacobian `j` is in the frame's support: a joint's column
/// is its unit axis (angular for a revolute joint, linear for a prismatic one, the base's
/// six unit twists), never zero, and off the support it is the structural zero.
fn moves<T: Float, const NV: usize>(j: &SMatrix<T, 6, NV>, c: usize) -> bool {
    (0..6).any(|r| j[(r, c)] != <T as Real>::zero())
}

/// `[x]×`.
fn skew<T: Float>(x: Vec3<T>) -> Matrix3<T> {
    let [a, b, c] = x.0;
    let z = <T as Real>::zero();
    Matrix3::new(z, -c, b, c, z, -a, -b, a, z)
}

fn dual<T: Float>(re: T, eps: T) -> Dual<T> {
    Dual { re, eps }
}

/// The frames terms with one velocity entry whose kinematics at `v = 1` are the constraint
/// kinematics at the solution along one direction: each frame's pose, its twist as the
/// Jacobian and its acceleration at `q̈` as `J̇ v`, seeded with `tangent(f)`.
fn seeded_terms<T: Float, const NV: usize, const F: usize>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    frames: &[FrameDerivatives<T, NV>; F],
    tangent: impl Fn(usize) -> Tangent<T>,
) -> FramesDynamicsTerms<Dual<T>, 1, F> {
    let pose = |f: usize| {
        let (pose, d) = (&terms.poses[f], tangent(f));
        let r = pose.rotation.matrix();
        let dr = skew(d.turn) * r;
        let t = &pose.translation.vector;
        let rotation = Matrix3::from_fn(|i, k| dual(r[(i, k)], dr[(i, k)]));
        let translation = Vector3::from_fn(|i, _| dual(t[i], d.shift.0[i]));
        // The fields, not `from_parts`: that wants a `RealField`, which `Dual` is not.
        IsometryMatrix3 {
            rotation: Rotation3::from_matrix_unchecked(rotation),
            translation: Translation3::from(translation),
        }
    };
    let column =
        |x: &Vector6<T>, dx: &Vector6<T>| SVector::<Dual<T>, 6>::from_fn(|i, _| dual(x[i], dx[i]));
    FramesDynamicsTerms {
        poses: core::array::from_fn(pose),
        jacobians: core::array::from_fn(|f| column(&frames[f].twist, &tangent(f).twist)),
        jacobian_dot_qdots: core::array::from_fn(|f| {
            column(&frames[f].acceleration, &tangent(f).acceleration)
        }),
        mass_matrix: SMatrix::zeros(),
        nonlinear_effects: SVector::zeros(),
    }
}

/// `∂r₂ = ∂(Jc q̈ + γ) − ∂(Baumgarte target)` along every `q` and every `v` direction, from
/// the constraint kinematics on the seeded one-column terms of each direction.
fn acceleration_partials<T: Float, const NV: usize, const F: usize, const K: usize>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    frames: &[FrameDerivatives<T, NV>; F],
    constraints: &ConstraintSet<F, K>,
) -> (SMatrix<T, K, NV>, SMatrix<T, K, NV>) {
    let (mut r2q, mut r2v) = (SMatrix::zeros(), SMatrix::zeros());
    let one = SVector::<Dual<T>, 1>::from_element(dual(<T as Real>::one(), <T as Real>::zero()));
    // A direction that moves none of the frames leaves the constraints alone: zero columns.
    for k in (0..NV).filter(|&k| terms.jacobians.iter().any(|j| moves(j, k))) {
        for (out, by_v) in [(&mut r2q, false), (&mut r2v, true)] {
            let tangent = |f: usize| {
                let fr = &frames[f];
                if by_v {
                    fr.dv[k]
                } else {
                    fr.dq[k]
                }
            };
            let kin = constraints.kinematics(&seeded_terms(terms, frames, tangent), &one);
            for i in 0..K {
                out[(i, k)] = kin.drift[i].eps - kin.correction[i].eps;
            }
        }
    }
    (r2q, r2v)
}

/// A constraint force on one body: its world spatial force `F` (world origin), the frame whose
/// Jacobian moves the body, the point it acts at and the frame that point moves with, and
/// the frame its direction turns with (`None`: world-aligned).
struct Side<T> {
    force: Force<T>,
    body: usize,
    point: Vec3<T>,
    carrier: usize,
    turns_with: Option<usize>,
}

/// The force `(f, n)` (`n` about `point`) as a world spatial force.
fn spatial<T: Float>(f: Vec3<T>, n: Vec3<T>, point: Vec3<T>) -> Force<T> {
    Force {
        ang: n + point.cross(f),
        lin: f,
    }
}

/// Each constraint's forces `λ` as the [`Side`]s they act on (at most two per constraint).
fn sides<T: Float, const NV: usize, const F: usize, const K: usize>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    constraints: &ConstraintSet<F, K>,
    lambda: &SVector<T, K>,
    mut visit: impl FnMut(Side<T>),
) {
    let contact = |f: usize, placement: &IsometryMatrix3<f64>| {
        let pose = &terms.poses[f];
        let r = pose.rotation.matrix();
        let t = placement.translation.vector.map(<T as Real>::from_f64);
        let ro = placement.rotation.matrix().map(<T as Real>::from_f64);
        let c = pose.translation.vector + r * t;
        (r * ro, Vec3([c.x, c.y, c.z]))
    };
    let v = |x: Vector3<T>| Vec3([x.x, x.y, x.z]);
    for (row, c) in constraints.with_rows() {
        let (frame1, placement1) = c.frame();
        let (r1, c1) = contact(frame1.index(), &placement1);
        let (reference, turns_with) = match c.reference() {
            ReferenceFrame::Local => (r1, Some(frame1.index())),
            ReferenceFrame::LocalWorldAligned => (Matrix3::identity(), None),
        };
        let part = |at: usize| {
            reference * Vector3::new(lambda[row + at], lambda[row + at + 1], lambda[row + at + 2])
        };
        let f = v(part(0));
        let n = match c.kind() {
            ContactType::Contact3D => Vec3::zero(),
            ContactType::Contact6D => v(part(3)),
        };
        visit(Side {
            force: spatial(f, n, c1),
            body: frame1.index(),
            point: c1,
            carrier: frame1.index(),
            turns_with,
        });
        if let Anchor::Frame(frame2, placement2) = c.anchor() {
            // 3D: −f at point 2 of body 2 ; 6D: −(f, n) at point 1, which moves with body 1
            let (point, carrier) = match c.kind() {
                ContactType::Contact3D => (contact(frame2.index(), &placement2).1, frame2.index()),
                ContactType::Contact6D => (c1, frame1.index()),
            };
            visit(Side {
                force: spatial(-f, -n, point),
                body: frame2.index(),
                point,
                carrier,
                turns_with,
            });
        }
    }
}

/// `∂(Jcᵀ λ)/∂q` with `λ` held (NV×NV, column k along the tangent `eₖ`), `base` the number
/// of base axes.
fn force_partials<T: Float, const NV: usize, const F: usize, const K: usize>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    constraints: &ConstraintSet<F, K>,
    lambda: &SVector<T, K>,
    base: usize,
) -> SMatrix<T, NV, NV> {
    let mut out = SMatrix::<T, NV, NV>::zeros();
    sides(terms, constraints, lambda, |side| {
        let position = |f: usize| {
            let t = &terms.poses[f].translation.vector;
            Vec3([t.x, t.y, t.z])
        };
        let s = axes(&terms.jacobians[side.body], position(side.body));
        let (jc, pc) = (&terms.jacobians[side.carrier], position(side.carrier));
        let (f, n_c) = (
            side.force.lin,
            side.force.ang - side.point.cross(side.force.lin),
        );
        let (jb, jr) = (
            &terms.jacobians[side.body],
            side.turns_with.map(|r| &terms.jacobians[r]),
        );
        // Only the support of the body (the axes Sⱼ) pairs with the force, and only the joints
        // that move the body, the point or the direction move it.
        let rows: [bool; NV] = core::array::from_fn(|j| moves(jb, j));
        let cols =
            (0..NV).filter(|&k| rows[k] || moves(jc, k) || jr.is_some_and(|jr| moves(jr, k)));
        for k in cols {
            // ∂F/∂qₖ: the direction turns by ω (frame 1's, for Local), the point moves by u
            let omega = side.turns_with.map_or(Vec3::zero(), |r| {
                let jr = &terms.jacobians[r];
                Vec3([jr[(3, k)], jr[(4, k)], jr[(5, k)]])
            });
            let ang = Vec3([jc[(3, k)], jc[(4, k)], jc[(5, k)]]);
            let u = Vec3([jc[(0, k)], jc[(1, k)], jc[(2, k)]]) + ang.cross(side.point - pc);
            let df = omega.cross(f);
            let d_force = Force {
                ang: omega.cross(n_c) + u.cross(f) + side.point.cross(df),
                lin: df,
            };
            let moved = s[k].cross_force(side.force);
            for (j, sj) in s.iter().enumerate().filter(|&(j, _)| rows[j]) {
                let axis_moves = k < base || k <= j;
                let mut d = sj.dot(d_force);
                if axis_moves {
                    d -= sj.dot(moved);
                }
                out[(j, k)] += d;
            }
        }
    });
    out
}

/// The residuals' partials of the analytical route: `(∂r₁/∂q, ∂r₂/∂q, ∂r₁/∂v, ∂r₂/∂v)` at
/// the solution `(q̈, λ)`, given `∂τ/∂q`, `∂τ/∂v` of inverse dynamics at `(q, v, q̈)`.
#[allow(clippy::type_complexity)]
pub(super) fn residual_partials<T: Float, const NV: usize, const F: usize, const K: usize>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    (v, qdd, lambda): (&SVector<T, NV>, &SVector<T, NV>, &SVector<T, K>),
    constraints: &ConstraintSet<F, K>,
    (dtau_dq, dtau_dv): (SMatrix<T, NV, NV>, SMatrix<T, NV, NV>),
    base: usize,
) -> (
    SMatrix<T, NV, NV>,
    SMatrix<T, K, NV>,
    SMatrix<T, NV, NV>,
    SMatrix<T, K, NV>,
) {
    let frames: [FrameDerivatives<T, NV>; F] =
        core::array::from_fn(|f| FrameDerivatives::of(terms, f, (v, qdd), base));
    let (r2q, r2v) = acceleration_partials(terms, &frames, constraints);
    let r1q = dtau_dq - force_partials(terms, constraints, lambda, base);
    (r1q, r2q, dtau_dv, r2v)
}
