//! The kinematics of a [`ConstraintSet`] at one state: its Jacobian `Jc`, the acceleration
//! drift `γ` (so the constraint acceleration is `Jc q̈ + γ`), its velocity `Jc v` and the
//! Baumgarte correction, in Pinocchio's conventions (`constraintDynamics`), from the frames'
//! poses, Jacobians and `J̇ v` of [`FramesDynamicsTerms`] (world axes, classical linear
//! acceleration).

use super::model::{Anchor, ConstraintSet, ContactType, ReferenceFrame, RigidConstraintModel};
use crate::nalgebra::{IsometryMatrix3, Matrix3, SMatrix, SVector, Vector3, Vector6};
use crate::Real;
use crate::{Float, FramesDynamicsTerms};

/// Angles below which `log₆`'s translation coefficient takes its Taylor series (rad): the
/// closed form `(1 − θ sin θ / (2 (1 − cos θ))) / θ²` cancels to nothing in f64 there.
const LOG_SERIES_ANGLE: f64 = 1e-4;

/// The constraint quantities of a [`ConstraintSet`] of `K` rows on a robot of `NV` velocity
/// entries, each constraint's rows in its [`ReferenceFrame`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstraintKinematics<T: Float, const K: usize, const NV: usize> {
    /// `Jc`, K×NV: the constraint velocity is `Jc v` (a 3D contact: the contact point's
    /// velocity, relative to point 2 in a loop; a 6D one: the twist `[v; ω]` at frame 1's
    /// origin, relative to frame 2's body).
    pub jacobian: SMatrix<T, K, NV>,
    /// `γ`: the constraint acceleration at `q̈ = 0`, so that it is `Jc q̈ + γ` (3D: the
    /// classical acceleration of the point; 6D: the spatial acceleration).
    pub drift: SVector<T, K>,
    /// `Jc v`.
    pub velocity: SVector<T, K>,
    /// The Baumgarte target of the constraint acceleration, `−Kp e − Kd Jc v` (zero without
    /// gains); `e` is the position error, in frame 1's axes for `Local`, world axes for
    /// `LocalWorldAligned`.
    pub correction: SVector<T, K>,
}

/// A contact frame's pose, Jacobian (6×NV, `[v; ω]` of its origin in world axes), twist and
/// classical acceleration.
struct Point<T: Float, const NV: usize> {
    rotation: Matrix3<T>,
    position: Vector3<T>,
    jacobian: SMatrix<T, 6, NV>,
    twist: Vector6<T>,
    acceleration: Vector6<T>,
}

/// `pose` converted to `T`: rotation and translation.
fn pose_of<T: Float>(pose: &IsometryMatrix3<f64>) -> (Matrix3<T>, Vector3<T>) {
    let r = pose.rotation.matrix().map(<T as Real>::from_f64);
    (r, pose.translation.vector.map(<T as Real>::from_f64))
}

fn lin<T: Float>(x: &Vector6<T>) -> Vector3<T> {
    x.fixed_rows::<3>(0).into_owned()
}

fn ang<T: Float>(x: &Vector6<T>) -> Vector3<T> {
    x.fixed_rows::<3>(3).into_owned()
}

fn stack<T: Float>(l: Vector3<T>, a: Vector3<T>) -> Vector6<T> {
    Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
}

impl<T: Float, const NV: usize> Point<T, NV> {
    /// The contact frame at `placement` in frame `k` of `terms`, at velocity `v`.
    fn of<const F: usize>(
        terms: &FramesDynamicsTerms<T, NV, F>,
        v: &SVector<T, NV>,
        k: usize,
        placement: &IsometryMatrix3<f64>,
    ) -> Self {
        let pose = &terms.poses[k];
        let rf = *pose.rotation.matrix();
        let (ro, to) = pose_of::<T>(placement);
        let r = rf * to;
        let j = &terms.jacobians[k];
        let mut jacobian = *j;
        let shift = -r.cross_matrix() * j.fixed_rows::<3>(3);
        let top = jacobian.fixed_rows::<3>(0) + shift;
        jacobian.fixed_rows_mut::<3>(0).copy_from(&top);
        let twist: Vector6<T> = j * v;
        let (w, a) = (ang(&twist), &terms.jacobian_dot_qdots[k]);
        let accel = lin(a) + ang(a).cross(&r) + w.cross(&w.cross(&r));
        Point {
            rotation: rf * ro,
            position: pose.translation.vector + r,
            twist: stack(lin(&twist) + w.cross(&r), w),
            acceleration: stack(accel, ang(a)),
            jacobian,
        }
    }

    /// A fixed pose in the world.
    fn fixed(pose: &IsometryMatrix3<f64>) -> Self {
        let (rotation, position) = pose_of::<T>(pose);
        Point {
            rotation,
            position,
            jacobian: SMatrix::zeros(),
            twist: Vector6::zeros(),
            acceleration: Vector6::zeros(),
        }
    }

    /// This body's motion seen at the point `at` (world): Jacobian, twist and spatial
    /// acceleration of the body point there.
    fn body_at(&self, at: &Vector3<T>) -> (SMatrix<T, 6, NV>, Vector6<T>, Vector6<T>) {
        let d = at - self.position;
        let mut j = self.jacobian;
        let shift = -d.cross_matrix() * self.jacobian.fixed_rows::<3>(3);
        let top = j.fixed_rows::<3>(0) + shift;
        j.fixed_rows_mut::<3>(0).copy_from(&top);
        let (v, w) = (lin(&self.twist), ang(&self.twist));
        let (a, alpha) = (lin(&self.acceleration), ang(&self.acceleration));
        let spatial = a - w.cross(&v) + alpha.cross(&d);
        (j, stack(v + w.cross(&d), w), stack(spatial, alpha))
    }
}

/// `log₆` of the pose `(r, p)`: the twist `[v; ω]` whose exponential it is (Pinocchio's
/// `log6`).
fn log6<T: Float>(r: &Matrix3<T>, p: &Vector3<T>) -> Vector6<T> {
    let w = crate::nalgebra::Rotation3::from_matrix_unchecked(*r).scaled_axis();
    let theta = w.norm();
    let half = <T as Real>::from_f64(0.5);
    // V⁻¹ = I − ½ [ω]× + c [ω]×², c = (1 − θ sin θ / (2 (1 − cos θ))) / θ².
    let c = if theta < <T as Real>::from_f64(LOG_SERIES_ANGLE) {
        <T as Real>::from_f64(1.0 / 12.0) + theta * theta / <T as Real>::from_f64(720.0)
    } else {
        let (s, co) = (theta.sin(), theta.cos());
        (<T as Real>::one() - theta * s / (<T as Real>::from_f64(2.0) * (<T as Real>::one() - co)))
            / (theta * theta)
    };
    let wx = w.cross_matrix();
    let v = p - wx * p * half + wx * wx * p * c;
    stack(v, w)
}

/// The motion cross product `a × b` of twists `[v; ω]`.
fn motion_cross<T: Float>(a: &Vector6<T>, b: &Vector6<T>) -> Vector6<T> {
    let (va, wa, vb, wb) = (lin(a), ang(a), lin(b), ang(b));
    stack(wa.cross(&vb) + va.cross(&wb), wa.cross(&wb))
}

/// One constraint's rows: `Jc` (6×NV, the first `dimension` rows used), `γ`, `Jc v` and the
/// position error `e` in the reference frame.
struct Rows<T: Float, const NV: usize> {
    jacobian: SMatrix<T, 6, NV>,
    drift: Vector6<T>,
    velocity: Vector6<T>,
    error: Vector6<T>,
}

/// `R x` on both halves of a 6-vector.
fn rotate<T: Float>(r: &Matrix3<T>, x: &Vector6<T>) -> Vector6<T> {
    stack(r * lin(x), r * ang(x))
}

fn rows<T: Float, const NV: usize, const F: usize>(
    c: &RigidConstraintModel<F>,
    terms: &FramesDynamicsTerms<T, NV, F>,
    v: &SVector<T, NV>,
) -> Rows<T, NV> {
    let (frame, placement) = c.frame();
    let p1 = Point::of(terms, v, frame.index(), &placement);
    let p2 = match c.anchor() {
        Anchor::World(pose) => Point::fixed(&pose.unwrap_or(IsometryMatrix3::identity())),
        Anchor::Frame(f2, placement2) => Point::of(terms, v, f2.index(), &placement2),
    };
    let r1t = p1.rotation.transpose();
    // World-aligned rows at frame 1's origin, and the position error in frame 1's axes.
    let (mut jacobian, mut drift, error) = match c.kind() {
        ContactType::Contact3D => {
            let mut j = SMatrix::<T, 6, NV>::zeros();
            let dj = p1.jacobian.fixed_rows::<3>(0) - p2.jacobian.fixed_rows::<3>(0);
            j.fixed_rows_mut::<3>(0).copy_from(&dj);
            let drift = lin(&p1.acceleration) - lin(&p2.acceleration);
            let e = r1t * (p1.position - p2.position);
            (
                j,
                stack(drift, Vector3::zeros()),
                stack(e, Vector3::zeros()),
            )
        }
        ContactType::Contact6D => {
            let (j2, _, a2) = p2.body_at(&p1.position);
            let (v1, w1) = (lin(&p1.twist), ang(&p1.twist));
            let a1 = stack(lin(&p1.acceleration) - w1.cross(&v1), ang(&p1.acceleration));
            let (r12, p12) = (r1t * p2.rotation, r1t * (p2.position - p1.position));
            (p1.jacobian - j2, a1 - a2, -log6(&r12, &p12))
        }
    };
    let error = match c.reference() {
        ReferenceFrame::Local => {
            jacobian = SMatrix::from_fn(|i, k| {
                let (block, r) = (i / 3 * 3, i % 3);
                (0..3).fold(<T as Real>::zero(), |s, m| {
                    s + r1t[(r, m)] * jacobian[(block + m, k)]
                })
            });
            let world_drift = drift;
            drift = rotate(&r1t, &world_drift);
            if c.kind() == ContactType::Contact6D {
                // The derivative of the twist in frame 1's moving axes.
                let (_, v2, _) = p2.body_at(&p1.position);
                let (rel, v2_local) = (rotate(&r1t, &(p1.twist - v2)), rotate(&r1t, &v2));
                drift += motion_cross(&rel, &v2_local);
            }
            error
        }
        ReferenceFrame::LocalWorldAligned => rotate(&p1.rotation, &error),
    };
    let velocity = jacobian * v;
    Rows {
        jacobian,
        drift,
        velocity,
        error,
    }
}

impl<const F: usize, const K: usize> ConstraintSet<F, K> {
    /// The constraints' [`ConstraintKinematics`] at the state `(q, v)` of `terms` (a model's
    /// `frames_dynamics_terms(q, v)`, fixed or floating base).
    pub fn kinematics<T: Float, const NV: usize>(
        &self,
        terms: &FramesDynamicsTerms<T, NV, F>,
        v: &SVector<T, NV>,
    ) -> ConstraintKinematics<T, K, NV> {
        let mut out = ConstraintKinematics {
            jacobian: SMatrix::zeros(),
            drift: SVector::zeros(),
            velocity: SVector::zeros(),
            correction: SVector::zeros(),
        };
        for (row, c) in self.with_rows() {
            let r = rows(c, terms, v);
            let gains = c.baumgarte();
            let (kp, kd) = gains.map_or((0.0, 0.0), |b| (b.kp(), b.kd()));
            let (kp, kd) = (<T as Real>::from_f64(kp), <T as Real>::from_f64(kd));
            for i in 0..c.dimension() {
                for k in 0..NV {
                    out.jacobian[(row + i, k)] = r.jacobian[(i, k)];
                }
                out.drift[row + i] = r.drift[i];
                out.velocity[row + i] = r.velocity[i];
                out.correction[row + i] = -(kp * r.error[i]) - kd * r.velocity[i];
            }
        }
        out
    }
}
