//! Minimum-time scaling of a joint path under velocity and acceleration limits, and the
//! limit check of a planned trajectory.

use super::lspb::check_limits;
use super::{JointReference, Trajectory};
use crate::nalgebra::SVector;
use crate::{Error, ErrorKind, Model};
use alloc::vec::Vec;

/// The largest `ṡ²` the scaling considers where no limit bounds it (a point where the path's
/// tangent vanishes): `ṡ ≤ 10⁶ /s`, far beyond any real motion of `s ∈ [0, 1]`.
const X_CAP: f64 = 1e12;

/// Bisection steps for the largest feasible `ṡ²` at a grid point: halves the bracket 60
/// times, to 1e-18 of `X_CAP` — below f64's resolution of any realistic `ṡ²`.
const BISECTIONS: usize = 60;

/// A geometric path `q(s)`, `s ∈ [0, 1]`: [`derivatives`](Self::derivatives) gives
/// `(q, q′, q″)` (derivatives in `s`).
pub trait JointPath<const N: usize> {
    /// `(q(s), dq/ds, d²q/ds²)`.
    fn derivatives(&self, s: f64) -> [SVector<f64, N>; 3];
}

/// A planned joint trajectory used as a path: `s = t/T` (its timing is discarded), so
/// `q′ = T q̇`, `q″ = T² q̈`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrajectoryPath<T>(pub T);

impl<T: Trajectory<Output = JointReference<N>>, const N: usize> JointPath<N> for TrajectoryPath<T> {
    fn derivatives(&self, s: f64) -> [SVector<f64, N>; 3] {
        let d = self.0.duration();
        let r = self.0.sample(s * d);
        [r.pos, r.vel * d, r.acc * (d * d)]
    }
}

/// The bounds on `u = s̈` at one grid point and `x = ṡ²`: `|q′ᵢ u + q″ᵢ x| ≤ aᵢ` for every
/// joint; `None` when a joint with `q′ᵢ = 0` already exceeds its limit through `q″ᵢ x`.
fn u_bounds<const N: usize>(
    d1: &SVector<f64, N>,
    d2: &SVector<f64, N>,
    acc: &SVector<f64, N>,
    x: f64,
) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for i in 0..N {
        let (a, b) = ((-acc[i] - d2[i] * x), (acc[i] - d2[i] * x));
        if d1[i] == 0.0 {
            if a > 0.0 || b < 0.0 {
                return None;
            }
        } else {
            let (l, h) = (a / d1[i], b / d1[i]);
            lo = lo.max(l.min(h));
            hi = hi.min(l.max(h));
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// The largest `x ∈ [0, upper]` with `feasible(x)`, for a feasible set that is an interval
/// containing 0.
fn largest_feasible(upper: f64, feasible: impl Fn(f64) -> bool) -> f64 {
    if feasible(upper) {
        return upper;
    }
    let (mut a, mut b) = (0.0, upper);
    for _ in 0..BISECTIONS {
        let m = 0.5 * (a + b);
        if feasible(m) {
            a = m;
        } else {
            b = m;
        }
    }
    a
}

/// The minimum-time timing `s(t)` of a path `q(s)` from rest to rest under
/// `|q̇ᵢ| ≤ vᵢ`, `|q̈ᵢ| ≤ aᵢ`, with `q̇ = q′ ṡ` and `q̈ = q′ s̈ + q″ ṡ²` (Bobrow, Dubowsky and
/// Gibson; Shin and McKay), on a grid of `K` intervals of `s` in the variable `x = ṡ²`
/// (`dx/ds = 2 s̈`):
///
/// 1. at each grid point the largest `x` for which some `s̈` meets every limit (and
///    `x ≤ minᵢ (vᵢ/|q′ᵢ|)²`);
/// 2. a backward pass from `x_K = 0` at the largest deceleration keeps the `x` from which
///    the end can still be reached;
/// 3. a forward pass from `x_0 = 0` at the largest acceleration, capped by the backward
///    curve: bang–bang in `s̈`, so along the way a velocity or an acceleration limit is
///    active (the motion is as fast as the limits allow) and none is exceeded at the grid
///    points.
///
/// `s̈` is constant on each interval; between grid points the limits hold to `O(1/K)` (the
/// tests sample 1 000 intervals densely and find them within 1 %). Where the path's tangent
/// vanishes (`q′ = 0`, e.g. the ends of a rest-to-rest trajectory used through
/// [`TrajectoryPath`]) nothing bounds `s̈` at that grid point, and the interval next to it is
/// only bounded at its other end: there the `O(1/K)` bound is weaker; prefer a path whose
/// tangent does not vanish (a straight line, a spline in arc length). The result is a
/// [`Trajectory`] of [`JointReference`]s.
///
/// ```
/// use dynctl_runtime::nalgebra::{SVector, Vector2};
/// use dynctl_runtime::trajectory::{JointPath, MinimumTimeScaling, Trajectory};
/// // A straight line: the result is the trapezoid of the slowest joint.
/// let line = |s: f64| [Vector2::new(2.0, 1.0) * s, Vector2::new(2.0, 1.0), Vector2::zeros()];
/// struct Line<F>(F);
/// impl<F: Fn(f64) -> [SVector<f64, 2>; 3]> JointPath<2> for Line<F> {
///     fn derivatives(&self, s: f64) -> [SVector<f64, 2>; 3] { (self.0)(s) }
/// }
/// let m = MinimumTimeScaling::new(Line(line), &Vector2::new(1.0, 1.0), &Vector2::new(4.0, 4.0), 400).unwrap();
/// assert!((m.duration() - (2.0 / 1.0 + 1.0 / 4.0)).abs() < 1e-2);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct MinimumTimeScaling<P, const N: usize> {
    path: P,
    /// `x_k = ṡ²` at the grid points `s_k = k/K`.
    x: Vec<f64>,
    /// The times of the grid points.
    t: Vec<f64>,
}

impl<P: JointPath<N>, const N: usize> MinimumTimeScaling<P, N> {
    /// The scaling of `path` under the per-joint limits (finite and > 0) on `intervals` grid
    /// intervals (≥ 2). Errors: bad limits or grid, a path that is not finite, a path that
    /// does not move, or a path no timing can follow (a point where a stationary joint's
    /// curvature exceeds its limit at any speed cannot occur: `x = 0` is always feasible).
    pub fn new(
        path: P,
        velocity: &SVector<f64, N>,
        acceleration: &SVector<f64, N>,
        intervals: usize,
    ) -> Result<Self, Error> {
        check_limits(velocity, acceleration)?;
        let err = |m: &str| Error::new(ErrorKind::Trajectory, alloc::format!("time scaling: {m}"));
        if intervals < 2 {
            return Err(err("needs at least 2 grid intervals"));
        }
        let ds = 1.0 / intervals as f64;
        let grid: Vec<[SVector<f64, N>; 3]> = (0..=intervals)
            .map(|k| path.derivatives(k as f64 * ds))
            .collect();
        if !grid
            .iter()
            .flatten()
            .flat_map(|v| v.iter())
            .all(|x| x.is_finite())
        {
            return Err(err("the path is not finite"));
        }
        if grid.iter().all(|[_, d1, _]| d1.iter().all(|x| *x == 0.0)) {
            return Err(err("the path does not move (q′ = 0 everywhere)"));
        }
        let bounds = |k: usize, x: f64| u_bounds(&grid[k][1], &grid[k][2], acceleration, x);
        let x_max: Vec<f64> = (0..=intervals)
            .map(|k| {
                let d1 = &grid[k][1];
                let xv = (0..N)
                    .filter(|&i| d1[i] != 0.0)
                    .map(|i| (velocity[i] / d1[i]) * (velocity[i] / d1[i]))
                    .fold(X_CAP, f64::min);
                largest_feasible(xv, |x| bounds(k, x).is_some())
            })
            .collect();
        // Backward: the largest x_k from which some deceleration lands at or below x_{k+1}.
        let mut back = alloc::vec![0.0; intervals + 1];
        for k in (0..intervals).rev() {
            let next = back[k + 1];
            back[k] = largest_feasible(x_max[k], |x| {
                bounds(k, x)
                    .is_some_and(|(lo, hi)| x + 2.0 * ds * lo <= next && x + 2.0 * ds * hi >= 0.0)
            });
        }
        // Forward: the largest acceleration, capped by the backward curve.
        let mut x = alloc::vec![0.0; intervals + 1];
        let mut t = alloc::vec![0.0; intervals + 1];
        for k in 0..intervals {
            let hi = bounds(k, x[k]).map_or(0.0, |(_, hi)| hi);
            x[k + 1] = (x[k] + 2.0 * ds * hi).min(back[k + 1]).max(0.0);
            let speed = libm::sqrt(x[k]) + libm::sqrt(x[k + 1]);
            if speed.is_nan() || speed <= 0.0 {
                return Err(err("no timing can leave a point of the path at rest"));
            }
            t[k + 1] = t[k] + 2.0 * ds / speed;
        }
        Ok(MinimumTimeScaling { path, x, t })
    }

    /// `(s, ṡ, s̈)` at time `t` (clamped to `[0, T]`, at rest outside it).
    pub fn scaling(&self, t: f64) -> (f64, f64, f64) {
        let last = self.t.len() - 1;
        if t.is_nan() || t <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        if t >= self.t[last] {
            return (1.0, 0.0, 0.0);
        }
        let ds = 1.0 / last as f64;
        let k = self
            .t
            .partition_point(|&tk| tk <= t)
            .saturating_sub(1)
            .min(last - 1);
        let u = (self.x[k + 1] - self.x[k]) / (2.0 * ds);
        let tau = t - self.t[k];
        let v0 = libm::sqrt(self.x[k]);
        let s = (k as f64 * ds + v0 * tau + 0.5 * u * tau * tau).min((k + 1) as f64 * ds);
        (s, (v0 + u * tau).max(0.0), u)
    }
}

impl<P: JointPath<N>, const N: usize> Trajectory for MinimumTimeScaling<P, N> {
    type Output = JointReference<N>;

    fn sample(&self, t: f64) -> JointReference<N> {
        let (s, sd, sdd) = self.scaling(t);
        let [q, d1, d2] = self.path.derivatives(s);
        JointReference {
            pos: q,
            vel: d1 * sd,
            acc: d1 * sdd + d2 * (sd * sd),
        }
    }

    fn duration(&self) -> f64 {
        self.t[self.t.len() - 1]
    }
}

/// Per-joint bounds a planned trajectory must respect (any may be infinite).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointBounds<const N: usize> {
    /// Lower position limits (rad or m).
    pub lower: SVector<f64, N>,
    /// Upper position limits.
    pub upper: SVector<f64, N>,
    /// Velocity limits `|q̇ᵢ| ≤ vᵢ`.
    pub velocity: SVector<f64, N>,
    /// Acceleration limits `|q̈ᵢ| ≤ aᵢ`.
    pub acceleration: SVector<f64, N>,
}

impl<const N: usize> JointBounds<N> {
    /// The position and velocity limits of `model`'s joints (a joint without limits, or a
    /// continuous one, is unbounded) and the acceleration limits `acceleration` (the
    /// descriptions do not give them). An error when the model does not have `N` joints.
    pub fn from_model(model: &Model, acceleration: SVector<f64, N>) -> Result<Self, Error> {
        if model.joints.len() != N {
            return Err(Error::new(
                ErrorKind::Trajectory,
                alloc::format!(
                    "joint bounds for {N} joints, the model has {}",
                    model.joints.len()
                ),
            ));
        }
        let limit = |i: usize| model.joints[i].limits;
        let inf = f64::INFINITY;
        Ok(JointBounds {
            lower: SVector::from_fn(|i, _| limit(i).map_or(-inf, |l| l.lower)),
            upper: SVector::from_fn(|i, _| limit(i).map_or(inf, |l| l.upper)),
            velocity: SVector::from_fn(|i, _| limit(i).map_or(inf, |l| l.velocity)),
            acceleration,
        })
    }
}

/// Which bound a [`LimitViolation`] broke.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitKind {
    /// Below the lower position limit.
    Lower,
    /// Above the upper position limit.
    Upper,
    /// `|q̇ᵢ|` above the velocity limit.
    Velocity,
    /// `|q̈ᵢ|` above the acceleration limit.
    Acceleration,
}

/// The first bound a trajectory breaks: the joint, the time, the value and the limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitViolation {
    /// The joint's index.
    pub joint: usize,
    /// The sample time (s).
    pub time: f64,
    /// The position, velocity or acceleration at that time.
    pub value: f64,
    /// The bound it broke (signed for positions, the magnitude for rates).
    pub limit: f64,
    /// Which bound.
    pub kind: LimitKind,
}

/// The first violation of `bounds` by `trajectory`, sampled every `step` seconds from 0 to
/// its duration (the end included), or `None`. Checks, per sample and joint in order,
/// position, velocity, acceleration; a non-finite sample is a violation of the bound it
/// cannot meet. An error for a step that is not finite and positive. Between samples
/// nothing is checked: choose `step` below the motion's shortest feature.
///
/// ```
/// use dynctl_runtime::nalgebra::Vector1;
/// use dynctl_runtime::trajectory::{first_violation, JointBounds, LimitKind, Trapezoidal};
/// let t = Trapezoidal::new(&Vector1::new(0.0), &Vector1::new(1.0), &Vector1::new(2.0), &Vector1::new(4.0)).unwrap();
/// let inf = Vector1::new(f64::INFINITY);
/// let bounds = JointBounds { lower: -inf, upper: inf, velocity: Vector1::new(1.5), acceleration: inf };
/// let v = first_violation(&t, &bounds, 1e-3).unwrap().unwrap();
/// assert_eq!((v.joint, v.kind), (0, LimitKind::Velocity));
/// assert!((v.time - 1.5 / 4.0).abs() < 2e-3 && v.value > 1.5);
/// ```
pub fn first_violation<T, const N: usize>(
    trajectory: &T,
    bounds: &JointBounds<N>,
    step: f64,
) -> Result<Option<LimitViolation>, Error>
where
    T: Trajectory<Output = JointReference<N>>,
{
    if !(step.is_finite() && step > 0.0) {
        return Err(Error::new(
            ErrorKind::Trajectory,
            alloc::format!("limit check: the sampling step must be finite and > 0, got {step}"),
        ));
    }
    let end = trajectory.duration();
    let samples = libm::ceil(end / step).max(0.0) as usize;
    for k in 0..=samples {
        let time = (k as f64 * step).min(end);
        let r = trajectory.sample(time);
        for i in 0..N {
            let b = bounds;
            let checks = [
                (
                    r.pos[i],
                    b.lower[i],
                    r.pos[i].is_nan() || r.pos[i] < b.lower[i],
                    LimitKind::Lower,
                ),
                (
                    r.pos[i],
                    b.upper[i],
                    r.pos[i].is_nan() || r.pos[i] > b.upper[i],
                    LimitKind::Upper,
                ),
                (
                    r.vel[i],
                    b.velocity[i],
                    r.vel[i].is_nan() || r.vel[i].abs() > b.velocity[i],
                    LimitKind::Velocity,
                ),
                (
                    r.acc[i],
                    b.acceleration[i],
                    r.acc[i].is_nan() || r.acc[i].abs() > b.acceleration[i],
                    LimitKind::Acceleration,
                ),
            ];
            if let Some(&(value, limit, _, kind)) = checks.iter().find(|c| c.2) {
                return Ok(Some(LimitViolation {
                    joint: i,
                    time,
                    value,
                    limit,
                    kind,
                }));
            }
        }
    }
    Ok(None)
}
