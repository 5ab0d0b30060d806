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
//! `∂𝒜/∂vₖ = Sₖ × (V − V_b)`. A point `c` of the body moves by `dc = s.lin + s.ang × c` (`s`
//! the axis `Sₖ` along `qₖ` on the support, zero along `vₖ`), and its velocity
//! `v_c = V.lin + ω × c` and classical acceleration `a_c = 𝒜.lin + α × c + ω × v_c` by the
//! chain rule. Each constraint's residual `r₂` (see [`Rate`]) is, in world axes, the points'
//! accelerations and Baumgarte terms (3D) or the world-origin motion `U` of frame 1 relative
//! to body 2 seen at frame 1's origin (6D), turned into frame 1's axes for `Local`, so its
//! tangent along each direction on the constraint's support is a handful of cross products:
//! no Jacobian products, no dual numbers (but for the 6D position error, `log₆` on one
//! [`Dual`] per direction).
//!
//! `Jcᵀ λ = Σₛ Sₛᵀ Fₛ`: the constraint forces as world spatial forces `Fₛ` on the bodies of the
//! constraints' frames, so `∂(Jcᵀ λ)ⱼ/∂qₖ = Sⱼ · ∂Fₛ/∂qₖ − [k ≤ j or k base] Sⱼ · (Sₖ ×* Fₛ)`,
//! `∂Fₛ` that of a force whose direction turns with frame 1 (`Local`) or not
//! (`LocalWorldAligned`), applied at a point moving with its body.

use super::kinematics::log6;
use super::model::{Anchor, ConstraintSet, ContactType, ReferenceFrame, RigidConstraintModel};
use crate::nalgebra::{IsometryMatrix3, Matrix3, SMatrix, SVector, Vector3, Vector6};
use crate::spatial::{Force, Mat3, Motion, Vec3};
use crate::{Dual, Float, FramesDynamicsTerms, Real};

/// The tangent of one body's motion along one direction, at the world origin in world axes:
/// the twist `s` its pose moves by (zero along a `v` direction) and the tangents of its
/// velocity `V` and acceleration `𝒜`.
#[derive(Clone, Copy)]
struct BodyTangent<T> {
    pose: Motion<T>,
    vel: Motion<T>,
    acc: Motion<T>,
}

impl<T: Real> BodyTangent<T> {
    fn zero() -> Self {
        BodyTangent {
            pose: Motion::zero(),
            vel: Motion::zero(),
            acc: Motion::zero(),
        }
    }
}

/// One frame's body at the solution, walked from the last velocity entry to the first: its
/// velocity `V` and acceleration `𝒜` at `q̈` (world origin, world axes), its axes `Sₖ`, the
/// prefix sums `Pₖ` and the suffix sums `(Vₖ⁺, Qₖ⁺, Aₖ⁺)` of the entries walked so far.
struct FrameWalk<T, const NV: usize> {
    vel: Motion<T>,
    acc: Motion<T>,
    axes: [Motion<T>; NV],
    prefix: [Motion<T>; NV],
    support: [bool; NV],
    base: usize,
    v_b: Motion<T>,
    after: [Motion<T>; 3],
}

fn v3<T: Real>(x: &Vector6<T>, at: usize) -> Vec3<T> {
    Vec3([x[at], x[at + 1], x[at + 2]])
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

fn neg<T: Real>(m: Motion<T>) -> Motion<T> {
    m.scale(-<T as Real>::one())
}

fn sub<T: Real>(a: Motion<T>, b: Motion<T>) -> Motion<T> {
    Motion {
        ang: a.ang - b.ang,
        lin: a.lin - b.lin,
    }
}

impl<T: Float, const NV: usize> FrameWalk<T, NV> {
    /// Frame `f` of `terms` at the velocity `v` and the acceleration `qdd`, `base` the number
    /// of base axes (the first columns; 6 or 0).
    #[inline]
    fn new<const F: usize>(
        terms: &FramesDynamicsTerms<T, NV, F>,
        f: usize,
        (v, qdd): (&SVector<T, NV>, &SVector<T, NV>),
        base: usize,
    ) -> Self {
        let j = &terms.jacobians[f];
        let p = position(terms, f);
        let twist: Vector6<T> = j * v;
        let acceleration: Vector6<T> = j * qdd + terms.jacobian_dot_qdots[f];
        // V and 𝒜 at the world origin: V.lin = v_p − ω × p ; 𝒜.lin = a_p − α × p − ω × v_p
        let (v_p, w) = (v3(&twist, 0), v3(&twist, 3));
        let (a_p, alpha) = (v3(&acceleration, 0), v3(&acceleration, 3));
        let axes = axes(j, p);
        // Pₖ = Σᵢ₍ᵢ₋ₖ₎ Sᵢ vᵢ, and V_b = P_b
        let mut prefix = [Motion::zero(); NV];
        let mut run = Motion::zero();
        for k in 0..NV {
            prefix[k] = run;
            run = run + axes[k].scale(v[k]);
        }
        FrameWalk {
            vel: Motion {
                ang: w,
                lin: v_p - w.cross(p),
            },
            acc: Motion {
                ang: alpha,
                lin: a_p - alpha.cross(p) - w.cross(v_p),
            },
            axes,
            prefix,
            support: core::array::from_fn(|k| k < base || moves(j, k)),
            base,
            v_b: if base < NV { prefix[base] } else { run },
            after: [Motion::zero(); 3],
        }
    }

    /// The body's tangents along `qₖ` and along `vₖ` (`None` off the frame's support), for
    /// `k` from `NV − 1` down to 0 in turn (the suffix sums are those of the entries after `k`;
    /// off the support `Sₖ = 0` adds nothing).
    fn step(
        &mut self,
        k: usize,
        (v, qdd): (&SVector<T, NV>, &SVector<T, NV>),
    ) -> Option<(BodyTangent<T>, BodyTangent<T>)> {
        if !self.support[k] {
            return None;
        }
        let (sk, [v_after, q_after, a_after]) = (self.axes[k], self.after);
        let (d_vel_q, d_acc_q, d_acc_v) = if k < self.base {
            (
                sk.cross_motion(self.vel),
                sk.cross_motion(self.acc),
                sk.cross_motion(sub(self.vel, self.v_b)),
            )
        } else {
            let pk = self.prefix[k];
            let d_acc_q =
                sk.cross_motion(q_after + a_after) + neg(sk.cross_motion(pk).cross_motion(v_after));
            let d_acc_v = pk.cross_motion(sk) + sk.cross_motion(v_after);
            self.after = [
                v_after + sk.scale(v[k]),
                q_after + sk.scale(qdd[k]),
                a_after + pk.cross_motion(sk).scale(v[k]),
            ];
            (sk.cross_motion(v_after), d_acc_q, d_acc_v)
        };
        let by_q = BodyTangent {
            pose: sk,
            vel: d_vel_q,
            acc: d_acc_q,
        };
        let by_v = BodyTangent {
            pose: Motion::zero(),
            vel: sk,
            acc: d_acc_v,
        };
        Some((by_q, by_v))
    }
}

/// Whether column `c` of the frame Jacobian `j` is in the frame's support: a joint's column
/// is its unit axis (angular for a revolute joint, linear for a prismatic one, the base's
/// six unit twists), never zero, and off the support it is the structural zero.
fn moves<T: Float, const NV: usize>(j: &SMatrix<T, 6, NV>, c: usize) -> bool {
    (0..6).any(|r| j[(r, c)] != <T as Real>::zero())
}

fn position<T: Float, const NV: usize, const F: usize>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    f: usize,
) -> Vec3<T> {
    let t = &terms.poses[f].translation.vector;
    Vec3([t.x, t.y, t.z])
}

fn mat3<T: Float>(m: &Matrix3<T>) -> Mat3<T> {
    Mat3(core::array::from_fn(|i| {
        core::array::from_fn(|k| m[(i, k)])
    }))
}

/// The velocity and the classical acceleration of the point at `c` of the body moving by
/// `(vel, acc)` (world origin): `v_c = V.lin + ω × c`, `a_c = 𝒜.lin + α × c + ω × v_c`.
fn point<T: Float>((vel, acc): (&Motion<T>, &Motion<T>), c: Vec3<T>) -> (Vec3<T>, Vec3<T>) {
    let v_c = vel.lin + vel.ang.cross(c);
    (v_c, acc.lin + acc.ang.cross(c) + vel.ang.cross(v_c))
}

/// The tangents `(dc, dv_c, da_c)` of the point `c` of that body and of its velocity and
/// classical acceleration along the body tangent `t`: the point moves with the pose.
fn point_tangent<T: Float>(
    (vel, acc): (&Motion<T>, &Motion<T>),
    t: &BodyTangent<T>,
    c: Vec3<T>,
) -> (Vec3<T>, Vec3<T>, Vec3<T>) {
    let dc = t.pose.lin + t.pose.ang.cross(c);
    let v_c = vel.lin + vel.ang.cross(c);
    let dv = t.vel.lin + t.vel.ang.cross(c) + vel.ang.cross(dc);
    let da = t.acc.lin
        + t.acc.ang.cross(c)
        + acc.ang.cross(dc)
        + t.vel.ang.cross(v_c)
        + vel.ang.cross(dv);
    (dc, dv, da)
}

/// One side of a constraint: the contact frame's rotation and origin, and the motion
/// `(V, 𝒜)` of the body it moves with (zero in the world).
struct Held<T> {
    rotation: Mat3<T>,
    point: Vec3<T>,
    motion: (Motion<T>, Motion<T>),
}

/// The world side of a constraint held to the world: its anchor's pose (the identity if none),
/// not moving.
fn world<T: Float, const F: usize>(anchor: Anchor<F>) -> Held<T> {
    let pose = match anchor {
        Anchor::World(Some(pose)) => pose,
        _ => IsometryMatrix3::identity(),
    };
    let t = pose.translation.vector;
    Held {
        rotation: Mat3::from_f64(core::array::from_fn(|i| {
            core::array::from_fn(|k| pose.rotation.matrix()[(i, k)])
        })),
        point: Vec3::from_f64([t.x, t.y, t.z]),
        motion: (Motion::zero(), Motion::zero()),
    }
}

/// A constraint's acceleration residual `r₂ = Jc q̈ + γ + Kp e + Kd Jc v` at the solution,
/// ready to be differentiated along each direction: in world axes (frame 1's origin for 6D),
/// `w` is `a₁ − a₂ + Kp (c₁ − c₂) + Kd (v₁ − v₂)` for a point contact (classical
/// accelerations of the two points) and, for a 6D one, the world-origin motion
/// `U = 𝒜₁ − 𝒜₂ + Kd (V₁ − V₂) [+ (V₁ − V₂) × V₂ for Local: the rows' moving axes]`, whose
/// rows are `y = X(c₁) U` (`X(c) M = [M.lin + M.ang × c; M.ang]`, which commutes with the
/// motion cross product, as `R₁ᵀ` does). `r₂` is `w` or `y` (world-aligned) or `R₁ᵀ` of it
/// (`Local`), plus `Kp e` for 6D (`e = −log₆(R₁ᵀ R₂, R₁ᵀ (c₂ − c₁))` in frame 1's axes).
struct Rate<T> {
    kind: ContactType,
    local: bool,
    gains: (T, T),
    one: Held<T>,
    two: Held<T>,
    /// 3D: `w`; 6D: `U.lin`, `U.ang` in the two halves (world origin).
    w: Motion<T>,
    /// 6D: `V₁ − V₂` and `V₂`.
    rel: Motion<T>,
    v2: Motion<T>,
    /// Whether side 2 is a frame of the robot (a loop closure), not the still world.
    closure: bool,
}

impl<T: Float> Rate<T> {
    /// Constraint `c` of `terms` at the solution, from the walks of its frames' bodies (frame
    /// 2's for a loop closure; made by the caller, where they stay: a walk is two arrays of
    /// NV motions, not to be moved).
    fn new<const NV: usize, const F: usize>(
        terms: &FramesDynamicsTerms<T, NV, F>,
        c: &RigidConstraintModel<F>,
        (walk1, walk2): (&FrameWalk<T, NV>, Option<&FrameWalk<T, NV>>),
    ) -> Self {
        let held = |f: usize, placement: &IsometryMatrix3<f64>, walk: &FrameWalk<T, NV>| {
            let (r, t) = contact(terms, f, placement);
            Held {
                rotation: mat3(&r),
                point: t,
                motion: (walk.vel, walk.acc),
            }
        };
        let (frame1, placement1) = c.frame();
        let one = held(frame1.index(), &placement1, walk1);
        let two = match (c.anchor(), walk2) {
            (Anchor::Frame(f2, placement2), Some(walk)) => held(f2.index(), &placement2, walk),
            (anchor, _) => world(anchor),
        };
        let (kp, kd) = c.baumgarte().map_or((0.0, 0.0), |b| (b.kp(), b.kd()));
        let gains = (<T as Real>::from_f64(kp), <T as Real>::from_f64(kd));
        let local = c.reference() == ReferenceFrame::Local;
        let ((vel1, acc1), (vel2, acc2)) = (one.motion, two.motion);
        let rel = sub(vel1, vel2);
        let w = match c.kind() {
            ContactType::Contact3D => {
                let (v1, a1) = point((&vel1, &acc1), one.point);
                let (v2, a2) = point((&vel2, &acc2), two.point);
                let lin =
                    a1 - a2 + (one.point - two.point).scale(gains.0) + (v1 - v2).scale(gains.1);
                Motion {
                    ang: Vec3::zero(),
                    lin,
                }
            }
            ContactType::Contact6D => {
                let u = sub(acc1, acc2) + rel.scale(gains.1);
                if local {
                    u + rel.cross_motion(vel2)
                } else {
                    u
                }
            }
        };
        Rate {
            kind: c.kind(),
            local,
            gains,
            one,
            two,
            w,
            rel,
            v2: vel2,
            closure: walk2.is_some(),
        }
    }

    /// `∂r₂` along the direction the bodies move by `t1` and `t2` (the first `dimension`
    /// rows).
    fn along(&self, t1: &BodyTangent<T>, t2: &BodyTangent<T>) -> [T; 6] {
        let turn = t1.pose.ang;
        match self.kind {
            ContactType::Contact3D => {
                let ((vel1, acc1), (vel2, acc2)) = (self.one.motion, self.two.motion);
                let (dc1, dv1, da1) = point_tangent((&vel1, &acc1), t1, self.one.point);
                // The world's point does not move: no tangent to add.
                let (dc2, dv2, da2) = if self.closure {
                    point_tangent((&vel2, &acc2), t2, self.two.point)
                } else {
                    (Vec3::zero(), Vec3::zero(), Vec3::zero())
                };
                let (kp, kd) = self.gains;
                let dw = da1 - da2 + (dc1 - dc2).scale(kp) + (dv1 - dv2).scale(kd);
                let d = if self.local {
                    self.one.rotation.tr_mul(dw - turn.cross(self.w.lin))
                } else {
                    dw
                };
                let z = <T as Real>::zero();
                [d.0[0], d.0[1], d.0[2], z, z, z]
            }
            ContactType::Contact6D => self.along_6d(t1, t2),
        }
    }

    /// [`along`](Self::along) for a 6D constraint.
    fn along_6d(&self, t1: &BodyTangent<T>, t2: &BodyTangent<T>) -> [T; 6] {
        let (c1, turn) = (self.one.point, t1.pose.ang);
        let d_rel = sub(t1.vel, t2.vel);
        let mut du = sub(t1.acc, t2.acc) + d_rel.scale(self.gains.1);
        if self.local {
            du = du + d_rel.cross_motion(self.v2) + self.rel.cross_motion(t2.vel);
        }
        let dc1 = t1.pose.lin + turn.cross(c1);
        // y = X(c₁) U ;  dy = X(c₁) dU + [U.ang × dc₁; 0]
        let y = (self.w.lin + self.w.ang.cross(c1), self.w.ang);
        let dy = (du.lin + du.ang.cross(c1) + self.w.ang.cross(dc1), du.ang);
        let r1 = self.one.rotation;
        let (lin, ang) = if self.local {
            (
                r1.tr_mul(dy.0 - turn.cross(y.0)),
                r1.tr_mul(dy.1 - turn.cross(y.1)),
            )
        } else {
            dy
        };
        let mut out = [lin.0[0], lin.0[1], lin.0[2], ang.0[0], ang.0[1], ang.0[2]];
        if self.gains.0 != <T as Real>::zero() {
            let de = self.error_tangent(t1, t2);
            for (o, d) in out.iter_mut().zip(de) {
                *o += self.gains.0 * d;
            }
        }
        out
    }

    /// The tangent of the 6D position error `e` in the rows' axes along the bodies' tangents:
    /// `log₆` on [`Dual`]s at the relative pose `(R₁ᵀ R₂, R₁ᵀ (c₂ − c₁))` moving by
    /// `R₁ᵀ ([ω₂]× − [ω₁]×) R₂` and `R₁ᵀ (dc₂ − dc₁ − ω₁ × (c₂ − c₁))`, turned to world axes
    /// (`d(R₁ e) = ω₁ × R₁ e + R₁ de`) for world-aligned rows.
    fn error_tangent(&self, t1: &BodyTangent<T>, t2: &BodyTangent<T>) -> [T; 6] {
        let (r1, r2) = (self.one.rotation, self.two.rotation);
        let (w1, w2) = (t1.pose.ang, t2.pose.ang);
        let (c1, c2) = (self.one.point, self.two.point);
        let (dc1, dc2) = (t1.pose.lin + w1.cross(c1), t2.pose.lin + w2.cross(c2));
        let r12 = r1.transpose() * r2;
        // R₁ᵀ (ω₂ − ω₁) × R₂, column by column
        let dw = w2 - w1;
        let dr12 = Mat3(core::array::from_fn(|i| {
            core::array::from_fn(|k| r1.col(i).dot(dw.cross(r2.col(k))))
        }));
        let gap = c2 - c1;
        let (p12, dp12) = (r1.tr_mul(gap), r1.tr_mul(dc2 - dc1 - w1.cross(gap)));
        let rot = Matrix3::from_fn(|i, k| dual(r12.0[i][k], dr12.0[i][k]));
        let p = Vector3::from_fn(|i, _| dual(p12.0[i], dp12.0[i]));
        let log = log6(&rot, &p);
        let e = Vector6::from_fn(|i, _| -log[i].re);
        let de = Vector6::from_fn(|i, _| -log[i].eps);
        if self.local {
            return core::array::from_fn(|i| de[i]);
        }
        let (el, ea) = (v3(&e, 0), v3(&e, 3));
        let (dl, da) = (
            r1 * v3(&de, 0) + w1.cross(r1 * el),
            r1 * v3(&de, 3) + w1.cross(r1 * ea),
        );
        [dl.0[0], dl.0[1], dl.0[2], da.0[0], da.0[1], da.0[2]]
    }
}

fn dual<T: Float>(re: T, eps: T) -> Dual<T> {
    Dual { re, eps }
}

/// `∂r₂ = ∂(Jc q̈ + γ) − ∂(Baumgarte target)` along every `q` and every `v` direction in
/// closed form ([`Rate`]), written into `r2q`, `r2v` (zero on entry): each constraint along
/// the directions that move one of its frames, walked from the last to the first.
fn acceleration_partials<T: Float, const NV: usize, const F: usize, const K: usize>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    x: (&SVector<T, NV>, &SVector<T, NV>),
    (constraints, base): (&ConstraintSet<F, K>, usize),
    (r2q, r2v): (&mut SMatrix<T, K, NV>, &mut SMatrix<T, K, NV>),
) {
    for (row, c) in constraints.with_rows() {
        let mut one = FrameWalk::new(terms, c.frame().0.index(), x, base);
        let mut two = match c.anchor() {
            Anchor::Frame(f2, _) => Some(FrameWalk::new(terms, f2.index(), x, base)),
            Anchor::World(_) => None,
        };
        let rate = Rate::new(terms, c, (&one, two.as_ref()));
        let still = (BodyTangent::zero(), BodyTangent::zero());
        for k in (0..NV).rev() {
            let (t1, t2) = (one.step(k, x), two.as_mut().and_then(|w| w.step(k, x)));
            if t1.is_none() && t2.is_none() {
                continue;
            }
            let (t1, t2) = (t1.unwrap_or(still), t2.unwrap_or(still));
            for (out, (a, b)) in [(&mut *r2q, (t1.0, t2.0)), (&mut *r2v, (t1.1, t2.1))] {
                let d = rate.along(&a, &b);
                for (i, x) in d.iter().take(c.dimension()).enumerate() {
                    out[(row + i, k)] = *x;
                }
            }
        }
    }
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

/// The contact frame at `placement` in frame `f` of `terms`: its rotation and origin (world).
fn contact<T: Float, const NV: usize, const F: usize>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    f: usize,
    placement: &IsometryMatrix3<f64>,
) -> (Matrix3<T>, Vec3<T>) {
    let pose = &terms.poses[f];
    let r = pose.rotation.matrix();
    let t = placement.translation.vector.map(<T as Real>::from_f64);
    let ro = placement.rotation.matrix().map(<T as Real>::from_f64);
    let c = pose.translation.vector + r * t;
    (r * ro, Vec3([c.x, c.y, c.z]))
}

/// Each constraint's forces `λ` as the [`Side`]s they act on (at most two per constraint).
fn sides<T: Float, const NV: usize, const F: usize, const K: usize>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    constraints: &ConstraintSet<F, K>,
    lambda: &SVector<T, K>,
    mut visit: impl FnMut(Side<T>),
) {
    let contact = |f: usize, p: &IsometryMatrix3<f64>| contact(terms, f, p);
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

/// `out −= ∂(Jcᵀ λ)/∂q` with `λ` held (NV×NV, column k along the tangent `eₖ`), `base` the
/// number of base axes.
fn force_partials<T: Float, const NV: usize, const F: usize, const K: usize>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    constraints: &ConstraintSet<F, K>,
    lambda: &SVector<T, K>,
    base: usize,
    out: &mut SMatrix<T, NV, NV>,
) {
    sides(terms, constraints, lambda, |side| {
        let position = |f: usize| position(terms, f);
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
                out[(j, k)] -= d;
            }
        }
    });
}

/// The residuals' partials of the analytical route at the solution `(q̈, λ)`, in place: `r1q`
/// holds `∂τ/∂q` of inverse dynamics at `(q, v, q̈)` on entry and `∂r₁/∂q` on return
/// (`∂r₁/∂v` is `∂τ/∂v` itself), `r2q`, `r2v` (zero on entry) receive `∂r₂/∂q`, `∂r₂/∂v`.
#[allow(clippy::type_complexity)]
pub(super) fn residual_partials<T: Float, const NV: usize, const F: usize, const K: usize>(
    terms: &FramesDynamicsTerms<T, NV, F>,
    (v, qdd, lambda): (&SVector<T, NV>, &SVector<T, NV>, &SVector<T, K>),
    (constraints, base): (&ConstraintSet<F, K>, usize),
    (r1q, r2q, r2v): (
        &mut SMatrix<T, NV, NV>,
        &mut SMatrix<T, K, NV>,
        &mut SMatrix<T, K, NV>,
    ),
) {
    acceleration_partials(terms, (v, qdd), (constraints, base), (r2q, r2v));
    force_partials(terms, constraints, lambda, base, r1q);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraints::{Baumgarte, RigidConstraintModel};
    use crate::model::{body_inertia, Frame, Joint, JointKind, Model, Root, DEFAULT_GRAVITY};
    use crate::nalgebra::{Rotation3, Translation3};
    use crate::spatial::Pose;
    use crate::{FloatingFramesModel, FloatingModel, FrameId, GenericFloatingFramesModel};
    use alloc::string::String;
    use alloc::vec;
    use alloc::vec::Vec;
    use dynctl_test_rng::Rng;

    /// A free-flying body with two legs of a revolute and a prismatic joint each (axes in
    /// different directions, so every partial is exercised), a foot frame on each leg's
    /// last body, off its origin.
    fn two_legs() -> GenericFloatingFramesModel<11, 10, 2> {
        let inertia = |m: f64, c: [f64; 3]| {
            body_inertia(
                m,
                c,
                Mat3::identity(),
                [0.02, 0.03, 0.025, 0.001, -0.002, 0.0015],
            )
        };
        let at = |t: [f64; 3]| Pose {
            rot: Mat3::from_f64([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
            trans: Vec3(t),
        };
        let joint = |name: &str, parent, kind, axis, placement| Joint {
            name: name.into(),
            body: alloc::format!("{name}_link"),
            parent,
            kind,
            axis,
            placement,
            inertia: inertia(0.7, [0.05, -0.02, 0.1]),
            limits: None,
            mimic: None,
            actuator: Default::default(),
        };
        let s = 1.0 / 3.0_f64.sqrt();
        let foot = |name: &str, body, t| Frame {
            name: name.into(),
            body: Some(body),
            placement: at(t),
        };
        let model = Model {
            name: String::from("two_legs"),
            base: String::from("trunk"),
            joints: vec![
                joint(
                    "a1",
                    None,
                    JointKind::Revolute,
                    [1.0, 0.0, 0.0],
                    at([0.2, 0.1, 0.0]),
                ),
                joint(
                    "a2",
                    Some(0),
                    JointKind::Prismatic,
                    [s, s, s],
                    at([0.0, 0.0, -0.2]),
                ),
                joint(
                    "b1",
                    None,
                    JointKind::Revolute,
                    [0.0, 0.6, 0.8],
                    at([-0.2, 0.1, 0.0]),
                ),
                joint(
                    "b2",
                    Some(2),
                    JointKind::Revolute,
                    [0.0, 1.0, 0.0],
                    at([0.1, 0.0, -0.2]),
                ),
            ],
            frames: vec![
                foot("a_foot", 1, [0.03, 0.01, -0.15]),
                foot("b_foot", 3, [-0.02, 0.04, -0.2]),
            ],
            gravity: DEFAULT_GRAVITY,
            root: Root::FreeFlyer {
                inertia: inertia(3.0, [0.01, 0.02, -0.03]),
            },
        };
        crate::GenericFloatingModel::<11, 10>::new(model)
            .and_then(|m| m.with_frames(["a_foot", "b_foot"]))
            .expect("a valid model")
    }

    fn offset(x: f64) -> IsometryMatrix3<f64> {
        IsometryMatrix3::from_parts(
            Translation3::new(x, -0.5 * x, 0.02),
            Rotation3::from_euler_angles(0.1, x, -0.2),
        )
    }

    /// The constraint sets of the test, `K` rows: each foot held to the world, anchored off
    /// its pose with Baumgarte gains, or the two feet held to each other.
    fn sets<const K: usize>(
        robot: &GenericFloatingFramesModel<11, 10, 2>,
        q: &SVector<f64, 11>,
        kind: ContactType,
        reference: ReferenceFrame,
    ) -> Vec<ConstraintSet<2, K>> {
        let gains = Baumgarte::new(30.0, 6.0).expect("valid");
        let [a, b] = FrameId::<2>::all();
        let world = |f: FrameId<2>| {
            let pose = robot.frame_pose(f, q) * offset(0.01);
            RigidConstraintModel::to_world(kind, f, reference)
                .with_placements(offset(0.03), offset(0.0))
                .anchored_at(pose)
                .with_baumgarte(gains)
        };
        let held = RigidConstraintModel::between(kind, a, b, reference)
            .with_placements(offset(0.03), offset(-0.01))
            .with_baumgarte(gains);
        let plain = |f| RigidConstraintModel::to_world(kind, f, reference);
        let all = [
            vec![world(a), world(b)],
            vec![held],
            vec![plain(a), plain(b)],
        ];
        all.into_iter()
            .filter_map(|c| ConstraintSet::new(c).ok())
            .collect()
    }

    /// `r₂ = Jc q̈ + γ − (Baumgarte target)` and `Jcᵀ λ` at `(q, v)`, `q̈` and `λ` held.
    fn residuals<const K: usize>(
        robot: &GenericFloatingFramesModel<11, 10, 2>,
        set: &ConstraintSet<2, K>,
        (q, v): (&SVector<f64, 11>, &SVector<f64, 10>),
        (qdd, lambda): (&SVector<f64, 10>, &SVector<f64, K>),
    ) -> (SVector<f64, K>, SVector<f64, 10>) {
        let kin = set.kinematics(&robot.frames_dynamics_terms(q, v), v);
        let r2 = kin.jacobian * qdd + kin.drift - kin.correction;
        (r2, kin.jacobian.transpose() * lambda)
    }

    /// The closed forms of the analytical route against central differences of the
    /// constraint kinematics: `∂r₂/∂q`, `∂r₂/∂v` and `∂(Jcᵀ λ)/∂q` on seeded states, for
    /// every constraint type, reference frame, Baumgarte term and a loop between two frames.
    fn check<const K: usize>(kind: ContactType, rng: &mut Rng) {
        let robot = two_legs();
        let h = 1e-6;
        for _ in 0..3 {
            let mut q = SVector::<f64, 11>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
            let quat = q.fixed_rows::<4>(3).normalize();
            q.fixed_rows_mut::<4>(3).copy_from(&quat);
            let v = SVector::<f64, 10>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
            let qdd = SVector::<f64, 10>::from_fn(|_, _| rng.uniform(-2.0, 2.0));
            let lambda = SVector::<f64, K>::from_fn(|_, _| rng.uniform(-5.0, 5.0));
            let terms = robot.frames_dynamics_terms(&q, &v);
            for reference in [ReferenceFrame::Local, ReferenceFrame::LocalWorldAligned] {
                for set in sets::<K>(&robot, &q, kind, reference) {
                    let (mut r1q, mut r2q, mut r2v) =
                        (SMatrix::zeros(), SMatrix::zeros(), SMatrix::zeros());
                    let out = (&mut r1q, &mut r2q, &mut r2v);
                    residual_partials(&terms, (&v, &qdd, &lambda), (&set, 6), out);
                    let at = |q: &SVector<f64, 11>, v: &SVector<f64, 10>| {
                        residuals(&robot, &set, (q, v), (&qdd, &lambda))
                    };
                    for k in 0..10 {
                        let e = SVector::<f64, 10>::from_fn(|i, _| if i == k { h } else { 0.0 });
                        let (qp, qm) =
                            (robot.integrate(&q, &e, 1.0), robot.integrate(&q, &-e, 1.0));
                        let ((r2p, fp), (r2m, fm)) = (at(&qp, &v), at(&qm, &v));
                        let ((r2vp, _), (r2vm, _)) = (at(&q, &(v + e)), at(&q, &(v - e)));
                        let label = alloc::format!(
                            "{kind:?} {reference:?} {:?} column {k}",
                            set.constraints()[0].anchor()
                        );
                        let close = |a: SVector<f64, K>, b: SVector<f64, K>| {
                            (a - b).amax() < 1e-6 * (1.0 + b.amax())
                        };
                        assert!(
                            close(r2q.column(k).into(), (r2p - r2m) / (2.0 * h)),
                            "∂r₂/∂q {label}"
                        );
                        assert!(
                            close(r2v.column(k).into(), (r2vp - r2vm) / (2.0 * h)),
                            "∂r₂/∂v {label}"
                        );
                        let df: SVector<f64, 10> = (fp - fm) / (2.0 * h);
                        let ours: SVector<f64, 10> = -r1q.column(k);
                        assert!(
                            (ours - df).amax() < 1e-6 * (1.0 + df.amax()),
                            "∂(Jcᵀλ)/∂q {label}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn closed_form_partials_match_finite_differences_3d() {
        check::<6>(ContactType::Contact3D, &mut Rng::new(27));
        check::<3>(ContactType::Contact3D, &mut Rng::new(28));
    }

    #[test]
    fn closed_form_partials_match_finite_differences_6d() {
        check::<12>(ContactType::Contact6D, &mut Rng::new(29));
        check::<6>(ContactType::Contact6D, &mut Rng::new(30));
    }
}
