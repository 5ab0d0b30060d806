//! The configuration space of a free-flying base, in the conventions of Pinocchio's
//! `JointModelFreeFlyer` (the first part of a floating-base model's `q` and `v`; see
//! `docs/floating-base.md` for the whole design):
//!
//! - configuration `q ∈ ℝ⁷`: the base position in the world `(x, y, z)`, then its orientation
//!   as a unit quaternion `(x, y, z, w)` (scalar last);
//! - velocity `v ∈ ℝ⁶`: the base origin's linear velocity, then its angular velocity, both in
//!   the base frame (Pinocchio's LOCAL convention for the free flyer).
//!
//! `q ⊕ v = M(q) · exp₆(v)` ([`integrate`]) and `q₁ ⊖ q₀ = log₆(M(q₀)⁻¹ M(q₁))`
//! ([`difference`]) use the SE(3) exponential, as `pin.integrate` and `pin.difference` do; the
//! integrated quaternion stays on the hemisphere of the first, as Pinocchio's does.

use crate::nalgebra::{
    Isometry3, Matrix3, Quaternion, SVector, Translation3, UnitQuaternion, Vector3,
};
use crate::{Error, ErrorKind, Float, Real};

/// Entries of the free flyer's configuration: position (3) and quaternion (4).
pub const NQ: usize = 7;
/// Entries of its velocity: linear (3) and angular (3).
pub const NV: usize = 6;

/// Below this rotation angle (rad) the coefficients of the SE(3) exponential and logarithm are
/// evaluated by their Taylor series: `(θ − sin θ)/θ³` loses all its digits to cancellation
/// near 0, while the series' first omitted term is below 1e-17 here.
const SMALL_ANGLE: f64 = 1e-4;

/// The pose `M(q)` of configuration `q`, its quaternion normalised. A quaternion that is zero
/// or not finite defines no rotation: an error ([`ErrorKind::Model`]) naming it, never the
/// identity.
pub fn pose<T: Float>(q: &SVector<T, NQ>) -> Result<Isometry3<T>, Error> {
    check_quaternion(q)?;
    let t = Translation3::new(q[0], q[1], q[2]);
    Ok(Isometry3::from_parts(t, rotation(q)))
}

/// Checks that `q`'s quaternion `(x, y, z, w)` is finite and non-zero (it is normalised where
/// it is used), naming it otherwise.
pub fn check_quaternion<T: Float>(q: &SVector<T, NQ>) -> Result<(), Error> {
    let quat = Quaternion::new(q[6], q[3], q[4], q[5]);
    let norm = quat.norm();
    if norm.clone().is_finite() && norm > <T as Real>::zero() {
        Ok(())
    } else {
        Err(Error::new(
            ErrorKind::Model,
            alloc::format!(
                "free-flyer quaternion (x, y, z, w) = ({}, {}, {}, {}) must be finite and \
                 non-zero",
                q[3],
                q[4],
                q[5],
                q[6]
            ),
        ))
    }
}

/// The unit quaternion of `q`: NaN for a zero quaternion (never the identity; the public
/// entry points check it first).
fn rotation<T: Float>(q: &SVector<T, NQ>) -> UnitQuaternion<T> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]))
}

/// The pose of `q` without the check (NaN for a zero quaternion).
fn unchecked_pose<T: Float>(q: &SVector<T, NQ>) -> Isometry3<T> {
    let t = Translation3::new(q[0], q[1], q[2]);
    Isometry3::from_parts(t, rotation(q))
}

/// The configuration of pose `m` with quaternion `r` (scalar last).
fn configuration<T: Float>(p: &Vector3<T>, r: &UnitQuaternion<T>) -> SVector<T, NQ> {
    let c = r.coords; // nalgebra stores (i, j, k, w)
    SVector::<T, NQ>::from([p[0], p[1], p[2], c[0], c[1], c[2], c[3]])
}

/// `q` with its quaternion normalised; a zero or non-finite quaternion is an error (see
/// [`check_quaternion`]).
pub fn normalize<T: Float>(q: &SVector<T, NQ>) -> Result<SVector<T, NQ>, Error> {
    check_quaternion(q)?;
    Ok(configuration(&Vector3::new(q[0], q[1], q[2]), &rotation(q)))
}

/// The coefficients `(sin θ / θ, (1 − cos θ)/θ², (θ − sin θ)/θ³)` of `θ = |ω|`.
fn coefficients<T: Float>(theta: T) -> (T, T, T) {
    let t2 = theta * theta;
    let k = |x: f64| <T as Real>::from_f64(x);
    if theta < k(SMALL_ANGLE) {
        (
            <T as Real>::one() - t2 / k(6.0),
            k(0.5) - t2 / k(24.0),
            k(1.0 / 6.0) - t2 / k(120.0),
        )
    } else {
        let (s, c) = <T as Real>::sin_cos(theta);
        (
            s / theta,
            (<T as Real>::one() - c) / t2,
            (theta - s) / (t2 * theta),
        )
    }
}

/// `[ω]×`.
fn skew<T: Float>(w: &Vector3<T>) -> Matrix3<T> {
    w.cross_matrix()
}

/// The SE(3) exponential of the twist `(v, ω)` (linear, angular, in the moving frame): the
/// displacement after one unit of time at that constant body twist.
pub fn exp6<T: Float>(v: &Vector3<T>, w: &Vector3<T>) -> Isometry3<T> {
    let theta = w.norm();
    let (_, b, c) = coefficients(theta);
    let wx = skew(w);
    // p = V v,  V = 1 + b [ω]× + c [ω]×²
    let jac = Matrix3::identity() + wx * b + wx * wx * c;
    let r = UnitQuaternion::from_scaled_axis(*w);
    Isometry3::from_parts(Translation3::from(jac * v), r)
}

/// The SE(3) logarithm of `m`: the twist `(v, ω)` with `exp6(v, ω) = m`, `|ω| ≤ π`.
pub fn log6<T: Float>(m: &Isometry3<T>) -> (Vector3<T>, Vector3<T>) {
    let w = m.rotation.scaled_axis();
    let theta = w.norm();
    let (a, b, _) = coefficients(theta);
    let wx = skew(&w);
    // V⁻¹ = 1 − ½[ω]× + (1 − a / 2b)/θ² [ω]×², its last coefficient 1/12 + θ²/720 near 0
    let k = |x: f64| <T as Real>::from_f64(x);
    let d = if theta < k(SMALL_ANGLE) {
        k(1.0 / 12.0) + theta * theta / k(720.0)
    } else {
        (<T as Real>::one() - a / (k(2.0) * b)) / (theta * theta)
    };
    let v_inv = Matrix3::identity() - wx * k(0.5) + wx * wx * d;
    (v_inv * m.translation.vector, w)
}

/// `q ⊕ v dt`: the configuration after moving for `dt` at the constant base velocity `v`
/// (linear, angular, in the base frame), `M(q) · exp₆(v dt)`. The quaternion stays on the
/// hemisphere of `q`'s. `q`'s quaternion must be non-zero (the integrator's own output always
/// is; [`check_quaternion`] and the floating simulator's `run` check a user's): a zero one
/// gives NaN, never the identity.
pub fn integrate<T: Float>(q: &SVector<T, NQ>, v: &SVector<T, NV>, dt: T) -> SVector<T, NQ> {
    let m0 = unchecked_pose(q);
    let lin = Vector3::new(v[0], v[1], v[2]) * dt;
    let ang = Vector3::new(v[3], v[4], v[5]) * dt;
    let m1 = m0 * exp6(&lin, &ang);
    let mut r = m1.rotation;
    if r.coords.dot(&rotation(q).coords) < <T as Real>::zero() {
        r = UnitQuaternion::new_unchecked(-r.into_inner());
    }
    configuration(&m1.translation.vector, &r)
}

/// `q₁ ⊖ q₀`: the base velocity (linear, angular, in the base frame) that takes `q₀` to `q₁`
/// in unit time, `log₆(M(q₀)⁻¹ M(q₁))`. Both quaternions must be non-zero (NaN otherwise, as
/// for [`integrate`]).
pub fn difference<T: Float>(q0: &SVector<T, NQ>, q1: &SVector<T, NQ>) -> SVector<T, NV> {
    let (v, w) = log6(&(unchecked_pose(q0).inverse() * unchecked_pose(q1)));
    SVector::<T, NV>::from([v[0], v[1], v[2], w[0], w[1], w[2]])
}

/// The identity configuration: the base at the origin, the quaternion `(0, 0, 0, 1)`.
pub fn neutral() -> SVector<f64, NQ> {
    configuration(&Vector3::zeros(), &UnitQuaternion::identity())
}

/// A configuration from six numbers `u` uniform in `[0, 1)`: the position uniform in the box
/// `[lower, upper]`, the orientation uniform over the rotations (Shoemake's quaternion).
pub fn random_configuration(u: [f64; 6], lower: [f64; 3], upper: [f64; 3]) -> SVector<f64, NQ> {
    let p = Vector3::from_fn(|i, _| lower[i] + u[i] * (upper[i] - lower[i]));
    let (u1, u2, u3) = (u[3], u[4], u[5]);
    let tau = core::f64::consts::TAU;
    let (a, b) = (libm::sqrt(1.0 - u1), libm::sqrt(u1));
    let (s2, c2) = libm::sincos(tau * u2);
    let (s3, c3) = libm::sincos(tau * u3);
    let quat = Quaternion::new(b * c3, a * s2, a * c2, b * s3);
    configuration(&p, &UnitQuaternion::new_normalize(quat))
}
