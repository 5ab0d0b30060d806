//! External wrenches on the plant, at its tip or at any listed frame ([`Site`]): a push, a
//! compliant wall, and the simulator runs that apply them (`M q̈ + n = τ + J_sᵀ w`, `J_s` the
//! site's Jacobian) and hand them to a force/torque sensor.

use super::{Simulator, TrackingReference};
use crate::control::{Controller, ForceFeedback};
use crate::nalgebra::{IsometryMatrix3, SMatrix, SVector, Unit, Vector3};
use crate::{Error, ErrorKind, FrameId, FramesModel, Record, RobotModel};

/// A wrench `w = [f; n]` (N, N·m, base frame; `n` about the frame's origin) that the
/// environment exerts on the plant's tip frame.
pub trait Environment {
    /// The wrench at time `t` (s) on the tip at `pose`, moving with the twist `[v; ω]`
    /// (m/s, rad/s, base frame, as `J q̇`).
    fn wrench(
        &self,
        t: f64,
        pose: &IsometryMatrix3<f64>,
        twist: &SVector<f64, 6>,
    ) -> SVector<f64, 6>;
}

/// Two environments acting together: the sum of their wrenches.
impl<A: Environment, B: Environment> Environment for (A, B) {
    fn wrench(
        &self,
        t: f64,
        pose: &IsometryMatrix3<f64>,
        twist: &SVector<f64, 6>,
    ) -> SVector<f64, 6> {
        self.0.wrench(t, pose, twist) + self.1.wrench(t, pose, twist)
    }
}

/// A push: the force `force` (N, base frame) on the tip's origin from `start` to `end` (s),
/// switched on and off along a smooth step `3σ² − 2σ³` over `ramp` seconds (0: a step).
///
/// ```
/// use dynctl_runtime::nalgebra::{IsometryMatrix3, SVector, Vector3};
/// use dynctl_runtime::sim::{Environment, Push};
/// let push = Push::new(Vector3::new(0.0, 0.0, -5.0), 1.0, 3.0, 0.2).unwrap();
/// let at = |t| push.wrench(t, &IsometryMatrix3::identity(), &SVector::zeros())[2];
/// assert_eq!((at(0.5), at(2.0), at(3.5)), (0.0, -5.0, 0.0));
/// assert!((at(1.1) + 2.5).abs() < 1e-12); // half way up the ramp
/// assert!(Push::new(Vector3::x(), 1.0, 0.5, 0.0).is_err()); // ends before it starts
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Push {
    /// The force at full strength (N, base frame).
    pub force: Vector3<f64>,
    /// When the push starts (s).
    pub start: f64,
    /// When it ends (s).
    pub end: f64,
    /// The duration of the smooth step on and off (s).
    pub ramp: f64,
}

impl Push {
    /// A push of `force` from `start` to `end` with ramps of `ramp` seconds: everything
    /// finite, `0 ≤ ramp ≤ (end − start)/2`, else an error.
    pub fn new(force: Vector3<f64>, start: f64, end: f64, ramp: f64) -> Result<Self, Error> {
        let finite = force.iter().all(|f| f.is_finite()) && start.is_finite() && end.is_finite();
        if !(finite && ramp >= 0.0 && 2.0 * ramp <= end - start) {
            return Err(Error::new(
                ErrorKind::Sim,
                alloc::format!(
                    "push: force {force:?} from {start} s to {end} s with ramp {ramp} s needs \
                     finite values and 0 ≤ ramp ≤ (end − start)/2"
                ),
            ));
        }
        Ok(Push {
            force,
            start,
            end,
            ramp,
        })
    }

    /// The strength in `[0, 1]` at time `t`.
    pub fn profile(&self, t: f64) -> f64 {
        let rise = |x: f64| {
            if self.ramp == 0.0 {
                if x >= 0.0 {
                    1.0
                } else {
                    0.0
                }
            } else {
                let s = (x / self.ramp).clamp(0.0, 1.0);
                s * s * (3.0 - 2.0 * s)
            }
        };
        rise(t - self.start) * (1.0 - rise(t - self.end + self.ramp))
    }
}

impl Environment for Push {
    fn wrench(&self, t: f64, _: &IsometryMatrix3<f64>, _: &SVector<f64, 6>) -> SVector<f64, 6> {
        let f = self.force * self.profile(t);
        SVector::<f64, 6>::new(f[0], f[1], f[2], 0.0, 0.0, 0.0)
    }
}

/// A compliant wall: the half-space behind the plane through `point` with outward normal
/// `normal`, a spring–damper on the tip's origin once it penetrates. With the penetration
/// `δ = (point − p)·n` and its rate `δ̇ = −v·n`, the force is
/// `f = max(0, k δ + c δ̇) n` for `δ > 0`, else zero: the wall pushes, never pulls (Hunt and
/// Crossley's clamp), and applies no moment.
///
/// ```
/// use dynctl_runtime::nalgebra::{IsometryMatrix3, SVector, Translation3, Vector3};
/// use dynctl_runtime::sim::{CompliantWall, Environment};
/// let wall = CompliantWall::new(Vector3::new(0.5, 0.0, 0.0), -Vector3::x(), 1e4, 10.0).unwrap();
/// let at = |x: f64| IsometryMatrix3::from_parts(Translation3::new(x, 0.0, 0.0), Default::default());
/// assert_eq!(wall.wrench(0.0, &at(0.4), &SVector::zeros())[0], 0.0); // in front of it
/// assert!((wall.wrench(0.0, &at(0.501), &SVector::zeros())[0] + 10.0).abs() < 1e-9); // 1 mm in
/// assert!(CompliantWall::new(Vector3::zeros(), Vector3::zeros(), 1e4, 10.0).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompliantWall {
    /// A point of the wall's surface (m, base frame).
    pub point: Vector3<f64>,
    /// The surface's outward normal (towards free space).
    pub normal: Unit<Vector3<f64>>,
    /// The stiffness `k` (N/m).
    pub stiffness: f64,
    /// The damping `c` (N·s/m).
    pub damping: f64,
}

impl CompliantWall {
    /// The wall through `point` with outward `normal` (non-zero, normalised here), stiffness
    /// `k > 0` and damping `c ≥ 0`, everything finite; else an error.
    pub fn new(
        point: Vector3<f64>,
        normal: Vector3<f64>,
        stiffness: f64,
        damping: f64,
    ) -> Result<Self, Error> {
        let finite = point.iter().chain(normal.iter()).all(|x| x.is_finite());
        let normal = Unit::try_new(normal, f64::MIN_POSITIVE);
        match normal {
            Some(normal)
                if finite
                    && stiffness.is_finite()
                    && stiffness > 0.0
                    && damping.is_finite()
                    && damping >= 0.0 =>
            {
                Ok(CompliantWall {
                    point,
                    normal,
                    stiffness,
                    damping,
                })
            }
            _ => Err(Error::new(
                ErrorKind::Sim,
                alloc::format!(
                    "compliant wall: point {point:?}, normal {normal:?}, stiffness {stiffness} N/m, \
                     damping {damping} N·s/m: needs finite values, a non-zero normal, k > 0, c ≥ 0"
                ),
            )),
        }
    }

    /// The penetration `δ = (point − p)·n` of the position `p` (m; positive inside).
    pub fn penetration(&self, p: &Vector3<f64>) -> f64 {
        (self.point - p).dot(&self.normal)
    }
}

impl Environment for CompliantWall {
    fn wrench(
        &self,
        _t: f64,
        pose: &IsometryMatrix3<f64>,
        twist: &SVector<f64, 6>,
    ) -> SVector<f64, 6> {
        let delta = self.penetration(&pose.translation.vector);
        if delta.is_nan() || delta <= 0.0 {
            return SVector::zeros();
        }
        let rate = -Vector3::new(twist[0], twist[1], twist[2]).dot(&self.normal);
        let f = self.normal.into_inner() * (self.stiffness * delta + self.damping * rate).max(0.0);
        SVector::<f64, 6>::new(f[0], f[1], f[2], 0.0, 0.0, 0.0)
    }
}

/// Where an environment's wrench acts on a plant `P`: a frame of the robot whose pose and
/// Jacobian (6 × N, rows `[v; ω]` of its origin in the base frame) the plant gives at `q`.
pub trait Site<P, const N: usize> {
    /// The site's pose in the base frame and its Jacobian at `q`.
    fn pose_and_jacobian(
        &self,
        plant: &P,
        q: &SVector<f64, N>,
    ) -> (IsometryMatrix3<f64>, SMatrix<f64, 6, N>);
}

/// The plant's tip ([`RobotModel::forward_kinematics`], [`RobotModel::jacobian`]): where
/// [`Simulator::run_with_environment`] applies the wrench.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tip;

impl<P: RobotModel<N>, const N: usize> Site<P, N> for Tip {
    fn pose_and_jacobian(
        &self,
        plant: &P,
        q: &SVector<f64, N>,
    ) -> (IsometryMatrix3<f64>, SMatrix<f64, 6, N>) {
        (plant.forward_kinematics(q), plant.jacobian(q))
    }
}

/// A listed frame of a plant with frames ([`FramesModel::frame_pose`],
/// [`FramesModel::frame_jacobian`]): a push on a link, a wall met by the elbow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AtFrame<const F: usize>(pub FrameId<F>);

impl<P: FramesModel<N, F>, const N: usize, const F: usize> Site<P, N> for AtFrame<F> {
    fn pose_and_jacobian(
        &self,
        plant: &P,
        q: &SVector<f64, N>,
    ) -> (IsometryMatrix3<f64>, SMatrix<f64, 6, N>) {
        (plant.frame_pose(self.0, q), plant.frame_jacobian(self.0, q))
    }
}

/// A law behind a force/torque sensor at a site: before each evaluation the sensor reads the
/// environment's wrench on the plant there and hands it to the law
/// ([`ForceFeedback::measure`]).
struct Sensed<'a, C, P, S, E> {
    law: &'a mut C,
    plant: &'a P,
    site: &'a S,
    environment: &'a E,
}

/// The environment's wrench on `plant` at `site` at `(t, q, q̇)`, and the site's Jacobian.
fn site_wrench<P, S: Site<P, N>, E: Environment, const N: usize>(
    plant: &P,
    site: &S,
    environment: &E,
    t: f64,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> (SVector<f64, 6>, SMatrix<f64, 6, N>) {
    let (pose, j) = site.pose_and_jacobian(plant, q);
    let w = environment.wrench(t, &pose, &(j * qd));
    (w, j)
}

impl<C, P, S, E, const N: usize> Controller<N> for Sensed<'_, C, P, S, E>
where
    C: Controller<N> + ForceFeedback,
    S: Site<P, N>,
    E: Environment,
{
    type Reference = C::Reference;

    fn torque(
        &mut self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        reference: &C::Reference,
    ) -> SVector<f64, N> {
        let (w, _) = site_wrench(self.plant, self.site, self.environment, t, q, qd);
        self.law.measure(&w);
        self.law.torque(t, q, qd, reference)
    }

    fn reset(&mut self) {
        self.law.reset();
    }

    fn effort_limited(
        &mut self,
        commanded: &SVector<f64, N>,
        applied: &SVector<f64, N>,
        limit: &SVector<f64, N>,
    ) {
        self.law.effort_limited(commanded, applied, limit);
    }
}

impl<P: RobotModel<N>, const N: usize> Simulator<P, N> {
    /// The joint effort `Jᵀ w` of `environment`'s wrench on the plant's tip at `(t, q, q̇)`
    /// (what the runs add to the controller's effort at every integrator stage; no
    /// allocation).
    pub fn external_effort<E: Environment>(
        &self,
        environment: &E,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        self.external_effort_at(&Tip, environment, t, q, qd)
    }

    /// [`external_effort`](Self::external_effort) with the wrench at `site`: `J_sᵀ w`.
    pub fn external_effort_at<S: Site<P, N>, E: Environment>(
        &self,
        site: &S,
        environment: &E,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        let (w, j) = site_wrench(&self.plant, site, environment, t, q, qd);
        j.transpose() * w
    }

    /// Simulates `duration` seconds from `(q0, qd0)` with `environment` acting on the
    /// plant's tip: `M q̈ + n = τ + Jᵀ w(t, p, J q̇)`, evaluated at every integrator stage
    /// (allocation-free per step). The controller sees no force; see
    /// [`run_with_sensor`](Self::run_with_sensor) for laws that measure it. The record is that
    /// of [`run`](Self::run) plus [`Record::wrench`], the wrench at each sample.
    pub fn run_with_environment<C, F, E>(
        &self,
        controller: &mut C,
        reference: F,
        environment: &E,
        q0: &SVector<f64, N>,
        qd0: &SVector<f64, N>,
        duration: f64,
    ) -> Result<Record<N>, Error>
    where
        C: Controller<N>,
        C::Reference: TrackingReference<N>,
        F: FnMut(f64) -> C::Reference,
        E: Environment,
    {
        self.run_with_environment_at(&Tip, controller, reference, environment, q0, qd0, duration)
    }

    /// [`run_with_environment`](Self::run_with_environment) with the wrench at `site`, e.g.
    /// [`AtFrame`] of a listed frame: `M q̈ + n = τ + J_sᵀ w(t, p_s, J_s q̇)`.
    #[allow(clippy::too_many_arguments)]
    pub fn run_with_environment_at<S, C, F, E>(
        &self,
        site: &S,
        controller: &mut C,
        reference: F,
        environment: &E,
        q0: &SVector<f64, N>,
        qd0: &SVector<f64, N>,
        duration: f64,
    ) -> Result<Record<N>, Error>
    where
        S: Site<P, N>,
        C: Controller<N>,
        C::Reference: TrackingReference<N>,
        F: FnMut(f64) -> C::Reference,
        E: Environment,
    {
        let external = |t: f64, q: &SVector<f64, N>, qd: &SVector<f64, N>| {
            self.external_effort_at(site, environment, t, q, qd)
        };
        let mut rec =
            self.run_with_disturbance(controller, reference, external, q0, qd0, duration)?;
        rec.wrench = (0..rec.len())
            .map(|k| {
                let (t, q, qd) = (rec.t[k], &rec.q[k], &rec.qd[k]);
                site_wrench(&self.plant, site, environment, t, q, qd).0
            })
            .collect();
        Ok(rec)
    }

    /// [`run_with_environment`](Self::run_with_environment) for a law with a force/torque
    /// sensor at the tip: each time the controller is evaluated it first receives the
    /// environment's wrench on the plant at that state ([`ForceFeedback::measure`]; an ideal
    /// sensor: no noise, no delay, no sensor dynamics).
    pub fn run_with_sensor<C, F, E>(
        &self,
        controller: &mut C,
        reference: F,
        environment: &E,
        q0: &SVector<f64, N>,
        qd0: &SVector<f64, N>,
        duration: f64,
    ) -> Result<Record<N>, Error>
    where
        C: Controller<N> + ForceFeedback,
        C::Reference: TrackingReference<N>,
        F: FnMut(f64) -> C::Reference,
        E: Environment,
    {
        self.run_with_sensor_at(&Tip, controller, reference, environment, q0, qd0, duration)
    }

    /// [`run_with_sensor`](Self::run_with_sensor) with the wrench, and the sensor, at `site`.
    #[allow(clippy::too_many_arguments)]
    pub fn run_with_sensor_at<S, C, F, E>(
        &self,
        site: &S,
        controller: &mut C,
        reference: F,
        environment: &E,
        q0: &SVector<f64, N>,
        qd0: &SVector<f64, N>,
        duration: f64,
    ) -> Result<Record<N>, Error>
    where
        S: Site<P, N>,
        C: Controller<N> + ForceFeedback,
        C::Reference: TrackingReference<N>,
        F: FnMut(f64) -> C::Reference,
        E: Environment,
    {
        let mut sensed = Sensed {
            law: controller,
            plant: &self.plant,
            site,
            environment,
        };
        self.run_with_environment_at(site, &mut sensed, reference, environment, q0, qd0, duration)
    }
}
