//! The kinematics of a [`ConstraintSet`] at one state: its Jacobian `Jc`, the acceleration
//! drift `γ` (so the constraint acceleration is `Jc q̈ + γ`), its velocity `Jc v` and the
//! Baumgarte correction, in Pinocchio's conventions (`constraintDynamics`), from the frames'
//! poses, Jacobians and `J̇ v` of [`FramesDynamicsTerms`] (world axes, classical linear
//! acceleration).

use super::model::{Anchor, ConstraintSet, ContactType, ReferenceFrame, RigidConstraintModel};
use crate::nalgebra::{IsometryMatrix3, Matrix3, SMatrix, SVector, Vector3, Vector6};
use crate::{Dual, Float, FramesDynamicsTerms, Real};

/// Angles below which `log₆`'s translation coefficient takes its Taylor series (rad): the
/// closed form `(1 − θ sin θ / (2 (1 − cos θ))) / θ²` cancels to nothing in f64 there.
const LOG_SERIES_ANGLE: f64 = 1e-4;

/// The constraint quantities of a [`ConstraintSet`] of `K` rows on a robot of `NV` velocity
/// entries, each constraint's rows in its [`ReferenceFrame`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstraintKinematics<T: Real, const K: usize, const NV: usize> {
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

/// A contact frame's pose, twist and classical acceleration (world axes, at its origin), and
/// where its Jacobian comes from: frame `frame` of the terms and the world offset from that
/// frame's origin to the contact point (none for a fixed pose).
struct Point<T: ConstraintScalar> {
    rotation: Matrix3<T>,
    position: Vector3<T>,
    frame: Option<usize>,
    offset: Vector3<T>,
    twist: Vector6<T>,
    acceleration: Vector6<T>,
}

/// `pose` converted to `T`: rotation and translation.
fn pose_of<T: ConstraintScalar>(pose: &IsometryMatrix3<f64>) -> (Matrix3<T>, Vector3<T>) {
    let r = pose.rotation.matrix().map(<T as Real>::from_f64);
    (r, pose.translation.vector.map(<T as Real>::from_f64))
}

/// `[x]×`, the matrix of `x × ·` (nalgebra's `cross_matrix` asks for a `Field`).
fn skew<T: ConstraintScalar>(x: &Vector3<T>) -> Matrix3<T> {
    let z = <T as Real>::zero();
    Matrix3::new(z, -x.z, x.y, x.z, z, -x.x, -x.y, x.x, z)
}

fn lin<T: ConstraintScalar>(x: &Vector6<T>) -> Vector3<T> {
    x.fixed_rows::<3>(0).into_owned()
}

fn ang<T: ConstraintScalar>(x: &Vector6<T>) -> Vector3<T> {
    x.fixed_rows::<3>(3).into_owned()
}

fn stack<T: ConstraintScalar>(l: Vector3<T>, a: Vector3<T>) -> Vector6<T> {
    Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
}

impl<T: ConstraintScalar> Point<T> {
    /// The contact frame at `placement` in frame `k` of `terms`, at velocity `v`.
    fn of<const NV: usize, const F: usize>(
        terms: &FramesDynamicsTerms<T, NV, F>,
        v: &SVector<T, NV>,
        k: usize,
        placement: &IsometryMatrix3<f64>,
    ) -> Self {
        let pose = &terms.poses[k];
        let rf = *pose.rotation.matrix();
        let (ro, to) = pose_of::<T>(placement);
        let r = rf * to;
        let twist: Vector6<T> = terms.jacobians[k] * v;
        let (w, a) = (ang(&twist), &terms.jacobian_dot_qdots[k]);
        let accel = lin(a) + ang(a).cross(&r) + w.cross(&w.cross(&r));
        Point {
            rotation: rf * ro,
            position: pose.translation.vector + r,
            frame: Some(k),
            offset: r,
            twist: stack(lin(&twist) + w.cross(&r), w),
            acceleration: stack(accel, ang(a)),
        }
    }

    /// A fixed pose in the world.
    fn fixed(pose: &IsometryMatrix3<f64>) -> Self {
        let (rotation, position) = pose_of::<T>(pose);
        Point {
            rotation,
            position,
            frame: None,
            offset: Vector3::zeros(),
            twist: Vector6::zeros(),
            acceleration: Vector6::zeros(),
        }
    }

    /// The side of the Jacobian of this body's point at `at` (world), if the body moves.
    fn side_at(&self, at: &Vector3<T>) -> Option<Side<T>> {
        self.frame.map(|frame| Side {
            frame,
            offset: self.offset + (at - self.position),
        })
    }

    /// This body's motion seen at the point `at` (world): twist and spatial acceleration of
    /// the body point there.
    fn body_at(&self, at: &Vector3<T>) -> (Vector6<T>, Vector6<T>) {
        let d = at - self.position;
        let (v, w) = (lin(&self.twist), ang(&self.twist));
        let (a, alpha) = (lin(&self.acceleration), ang(&self.acceleration));
        let spatial = a - w.cross(&v) + alpha.cross(&d);
        (stack(v + w.cross(&d), w), stack(spatial, alpha))
    }
}

/// One side of a constraint's Jacobian: a frame of the terms and the world offset `s` from its
/// origin to the point its linear rows are taken at, so that its column `k` is
/// `[vₖ + ωₖ × s; ωₖ]` for the frame's column `[vₖ; ωₖ]`.
struct Side<T: ConstraintScalar> {
    frame: usize,
    offset: Vector3<T>,
}

/// How one constraint's Jacobian columns are made from the frames' Jacobians: frame 1's side
/// minus frame 2's (none for the world), the first `dimension` rows, rotated into frame 1's
/// axes by `axes` (`R₁ᵀ`, for `Local`).
struct Columns<T: ConstraintScalar> {
    first: Side<T>,
    second: Option<Side<T>>,
    axes: Option<Matrix3<T>>,
    dimension: usize,
}

/// Column `k` of one side: `[v + ω × s; ω]` from the frame's column `[v; ω]` (`j`, six
/// entries) and the offset `s`.
#[inline(always)]
fn side_column<T: ConstraintScalar>(j: &[T], s: &Vector3<T>) -> [T; 6] {
    let (w0, w1, w2) = (j[3], j[4], j[5]);
    [
        j[0] + (w1 * s.z - w2 * s.y),
        j[1] + (w2 * s.x - w0 * s.z),
        j[2] + (w0 * s.y - w1 * s.x),
        w0,
        w1,
        w2,
    ]
}

impl<T: ConstraintScalar> Columns<T> {
    /// Writes the constraint's Jacobian into its `dimension` rows from `row` of `jacobian`
    /// (K×NV, column-major) and returns its velocity `Jc v` (the first `dimension` entries
    /// used): column by column, each frame's column read where it is nonzero (a joint off
    /// both frames' supports written as zero without arithmetic).
    #[inline]
    fn write<const NV: usize, const F: usize, const K: usize>(
        &self,
        terms: &FramesDynamicsTerms<T, NV, F>,
        v: &SVector<T, NV>,
        (jacobian, row): (&mut SMatrix<T, K, NV>, usize),
    ) -> Vector6<T> {
        let zero = <T as Real>::zero();
        let side = |s: &Side<T>, k: usize| {
            let j = &terms.jacobians[s.frame].as_slice()[6 * k..6 * k + 6];
            (!j.iter().all(|x| *x == zero)).then(|| side_column(j, &s.offset))
        };
        let mut velocity = Vector6::<T>::zeros();
        for k in 0..NV {
            let target = &mut jacobian.as_mut_slice()[k * K + row..][..self.dimension];
            let first = side(&self.first, k);
            let second = self.second.as_ref().and_then(|s| side(s, k));
            let column = match (first, second) {
                (None, None) => {
                    target.fill(zero);
                    continue;
                }
                (Some(a), None) => Vector6::from(a),
                (None, Some(b)) => -Vector6::from(b),
                (Some(a), Some(b)) => Vector6::from(a) - Vector6::from(b),
            };
            let column = match (&self.axes, self.dimension) {
                (Some(r), 3) => stack(r * lin(&column), Vector3::zeros()),
                (Some(r), _) => rotate(r, &column),
                (None, _) => column,
            };
            target.copy_from_slice(&column.as_slice()[..self.dimension]);
            velocity += column * v[k];
        }
        velocity
    }
}

/// The scalar the constraint kinematics run on: every [`Float`] (`f64`, `f32`), and the
/// forward-mode [`Dual`] over one, on which
/// [`constraint_dynamics_derivatives`](super::constraint_dynamics_derivatives) runs them for
/// their tangents. Beyond the field operations, nalgebra's products (`Zero`, `One`) and the
/// two functions of `log₆`.
pub trait ConstraintScalar: Real + num_traits::Zero + num_traits::One {
    /// `√x`, for `x > 0`.
    fn sqrt(self) -> Self;
    /// The angle of the point `(x, y)`: `atan2(y, x)`, for `(x, y) ≠ 0`.
    fn atan2(self, x: Self) -> Self;
    /// Whether the value (a dual's real part) is below `bound`: the one branch of `log₆`,
    /// between its closed form and its series.
    fn below(self, bound: f64) -> bool;
}

impl<T: Float> ConstraintScalar for T {
    fn sqrt(self) -> Self {
        crate::nalgebra::ComplexField::sqrt(self)
    }
    fn atan2(self, x: Self) -> Self {
        crate::nalgebra::RealField::atan2(self, x)
    }
    fn below(self, bound: f64) -> bool {
        self < <T as Real>::from_f64(bound)
    }
}

impl<T: Float> ConstraintScalar for Dual<T> {
    // d√x = dx / (2 √x)
    fn sqrt(self) -> Self {
        let re = ConstraintScalar::sqrt(self.re);
        Dual {
            re,
            eps: self.eps / (re + re),
        }
    }
    // d atan2(y, x) = (x dy − y dx) / (x² + y²)
    fn atan2(self, x: Self) -> Self {
        let y = self;
        Dual {
            re: ConstraintScalar::atan2(y.re, x.re),
            eps: (x.re * y.eps - y.re * x.eps) / (x.re * x.re + y.re * y.re),
        }
    }
    fn below(self, bound: f64) -> bool {
        self.re.below(bound)
    }
}

/// `log₆` of the pose `(r, p)`: the twist `[v; ω]` whose exponential it is (Pinocchio's
/// `log6`), for rotation angles below π. With `a = vee(R − Rᵀ) / 2 = sin θ · axis` and
/// `cos θ = (tr R − 1) / 2`: `ω = θ a / sin θ`, `v = p − ½ [ω]× p + c [ω]×² p`,
/// `c = (1 − θ sin θ / (2 (1 − cos θ))) / θ²`; below [`LOG_SERIES_ANGLE`] both take their
/// series (`θ / sin θ = 1 + sin² θ / 6`, `c = 1/12 + θ² / 720`).
pub(super) fn log6<T: ConstraintScalar>(r: &Matrix3<T>, p: &Vector3<T>) -> Vector6<T> {
    let half = <T as Real>::from_f64(0.5);
    let a = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * half;
    let sin2 = a.dot(&a);
    let cos = (r[(0, 0)] + r[(1, 1)] + r[(2, 2)] - <T as Real>::one()) * half;
    let small = sin2.below(LOG_SERIES_ANGLE * LOG_SERIES_ANGLE) && !cos.below(0.0);
    let (w, c) = if small {
        let w = a * (<T as Real>::one() + sin2 / <T as Real>::from_f64(6.0));
        (
            w,
            <T as Real>::from_f64(1.0 / 12.0) + sin2 / <T as Real>::from_f64(720.0),
        )
    } else {
        let sin = sin2.sqrt();
        let theta = sin.atan2(cos);
        let two = <T as Real>::from_f64(2.0);
        let c = (<T as Real>::one() - theta * sin / (two * (<T as Real>::one() - cos)))
            / (theta * theta);
        (a * (theta / sin), c)
    };
    let wx = skew(&w);
    let v = p - wx * p * half + wx * wx * p * c;
    stack(v, w)
}

/// The motion cross product `a × b` of twists `[v; ω]`.
fn motion_cross<T: ConstraintScalar>(a: &Vector6<T>, b: &Vector6<T>) -> Vector6<T> {
    let (va, wa, vb, wb) = (lin(a), ang(a), lin(b), ang(b));
    stack(wa.cross(&vb) + va.cross(&wb), wa.cross(&wb))
}

/// One constraint's rows: how its Jacobian's columns are made, `γ` and the position error `e`
/// in the reference frame.
struct Rows<T: ConstraintScalar> {
    columns: Columns<T>,
    drift: Vector6<T>,
    error: Vector6<T>,
}

/// `R x` on both halves of a 6-vector.
fn rotate<T: ConstraintScalar>(r: &Matrix3<T>, x: &Vector6<T>) -> Vector6<T> {
    stack(r * lin(x), r * ang(x))
}

fn rows<T: ConstraintScalar, const NV: usize, const F: usize>(
    c: &RigidConstraintModel<F>,
    terms: &FramesDynamicsTerms<T, NV, F>,
    v: &SVector<T, NV>,
) -> Rows<T> {
    let (frame, placement) = c.frame();
    let p1 = Point::of(terms, v, frame.index(), &placement);
    let p2 = match c.anchor() {
        Anchor::World(pose) => Point::fixed(&pose.unwrap_or(IsometryMatrix3::identity())),
        Anchor::Frame(f2, placement2) => Point::of(terms, v, f2.index(), &placement2),
    };
    let r1t = p1.rotation.transpose();
    let first = Side {
        frame: frame.index(),
        offset: p1.offset,
    };
    // World-aligned rows at frame 1's origin, and the position error in frame 1's axes.
    let (second, mut drift, error) = match c.kind() {
        ContactType::Contact3D => {
            let drift = lin(&p1.acceleration) - lin(&p2.acceleration);
            let e = r1t * (p1.position - p2.position);
            (
                p2.side_at(&p2.position),
                stack(drift, Vector3::zeros()),
                stack(e, Vector3::zeros()),
            )
        }
        ContactType::Contact6D => {
            let (_, a2) = p2.body_at(&p1.position);
            let (v1, w1) = (lin(&p1.twist), ang(&p1.twist));
            let a1 = stack(lin(&p1.acceleration) - w1.cross(&v1), ang(&p1.acceleration));
            let (r12, p12) = (r1t * p2.rotation, r1t * (p2.position - p1.position));
            (p2.side_at(&p1.position), a1 - a2, -log6(&r12, &p12))
        }
    };
    let (axes, error) = match c.reference() {
        ReferenceFrame::Local => {
            let world_drift = drift;
            drift = rotate(&r1t, &world_drift);
            if c.kind() == ContactType::Contact6D {
                // The derivative of the twist in frame 1's moving axes.
                let (v2, _) = p2.body_at(&p1.position);
                let (rel, v2_local) = (rotate(&r1t, &(p1.twist - v2)), rotate(&r1t, &v2));
                drift += motion_cross(&rel, &v2_local);
            }
            (Some(r1t), error)
        }
        ReferenceFrame::LocalWorldAligned => (None, rotate(&p1.rotation, &error)),
    };
    Rows {
        columns: Columns {
            first,
            second,
            axes,
            dimension: c.dimension(),
        },
        drift,
        error,
    }
}

impl<T: Real, const K: usize, const NV: usize> ConstraintKinematics<T, K, NV> {
    /// All zero: the workspace [`ConstraintSet::kinematics_into`] writes.
    pub fn zeros() -> Self {
        ConstraintKinematics {
            jacobian: SMatrix::from_element(<T as Real>::zero()),
            drift: SVector::from_element(<T as Real>::zero()),
            velocity: SVector::from_element(<T as Real>::zero()),
            correction: SVector::from_element(<T as Real>::zero()),
        }
    }
}

impl<const F: usize, const K: usize> ConstraintSet<F, K> {
    /// The constraints' [`ConstraintKinematics`] at the state `(q, v)` of `terms` (a model's
    /// `frames_dynamics_terms(q, v)`, fixed or floating base).
    pub fn kinematics<T: ConstraintScalar, const NV: usize>(
        &self,
        terms: &FramesDynamicsTerms<T, NV, F>,
        v: &SVector<T, NV>,
    ) -> ConstraintKinematics<T, K, NV> {
        let mut out = ConstraintKinematics::zeros();
        self.kinematics_into(terms, v, &mut out);
        out
    }

    /// [`kinematics`](Self::kinematics) written into `out` (every entry overwritten), without
    /// moving the K×NV Jacobian: each constraint's `Jc` is built column by column from its
    /// frames' Jacobian columns (a column that is zero in the frames' Jacobians, a joint off
    /// their supports, is written as zero without arithmetic), and `Jc v` is summed over the
    /// same columns.
    pub fn kinematics_into<T: ConstraintScalar, const NV: usize>(
        &self,
        terms: &FramesDynamicsTerms<T, NV, F>,
        v: &SVector<T, NV>,
        out: &mut ConstraintKinematics<T, K, NV>,
    ) {
        for (row, c) in self.with_rows() {
            let r = rows(c, terms, v);
            let dimension = c.dimension();
            let velocity = r.columns.write(terms, v, (&mut out.jacobian, row));
            let gains = c.baumgarte();
            let (kp, kd) = gains.map_or((0.0, 0.0), |b| (b.kp(), b.kd()));
            let (kp, kd) = (<T as Real>::from_f64(kp), <T as Real>::from_f64(kd));
            for i in 0..dimension {
                out.drift[row + i] = r.drift[i];
                out.velocity[row + i] = velocity[i];
                out.correction[row + i] = -(kp * r.error[i]) - kd * velocity[i];
            }
        }
    }
}
