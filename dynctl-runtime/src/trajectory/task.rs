//! Task-space trajectories: straight lines for position, geodesics on SO(3) for orientation.

use super::{JointReference, QuinticScaling, Trajectory};
use crate::nalgebra::{IsometryMatrix3, Translation3, UnitQuaternion, Vector3};
use crate::{Error, RobotModel};

/// A desired tip motion in the base frame: pose, twist and its derivative.
///
/// Velocities follow the Jacobian convention of [`RobotModel`](crate::RobotModel): linear
/// velocity of the tip origin and angular velocity, both in base-frame axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskReference {
    /// Desired tip origin `p_d` (m).
    pub position: Vector3<f64>,
    /// Desired tip orientation `R_d`.
    pub orientation: UnitQuaternion<f64>,
    /// Desired linear velocity `ṗ_d` (m/s).
    pub linear_velocity: Vector3<f64>,
    /// Desired angular velocity `ω_d` (rad/s).
    pub angular_velocity: Vector3<f64>,
    /// Desired linear acceleration `p̈_d` (m/s²).
    pub linear_acceleration: Vector3<f64>,
    /// Desired angular acceleration `ω̇_d` (rad/s²).
    pub angular_acceleration: Vector3<f64>,
}

impl TaskReference {
    /// A set point: hold `pose` (e.g. the current tip pose) at rest.
    pub fn hold(pose: &IsometryMatrix3<f64>) -> Self {
        TaskReference {
            position: pose.translation.vector,
            orientation: UnitQuaternion::from_rotation_matrix(&pose.rotation),
            linear_velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
            linear_acceleration: Vector3::zeros(),
            angular_acceleration: Vector3::zeros(),
        }
    }

    /// The desired pose, in the representation of
    /// [`RobotModel::forward_kinematics`](crate::RobotModel::forward_kinematics).
    pub fn pose(&self) -> IsometryMatrix3<f64> {
        IsometryMatrix3::from_parts(
            Translation3::from(self.position),
            self.orientation.to_rotation_matrix(),
        )
    }
}

/// A desired tip motion together with the desired joint motion that produces it: what
/// [`TaskComputedTorque::at_desired_state`](crate::control::TaskComputedTorque::at_desired_state)
/// tracks (it evaluates `J` and `J̇q̇` at `joint`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskJointReference<const N: usize> {
    /// The desired tip motion.
    pub task: TaskReference,
    /// The desired joint motion (from inverse kinematics, or the joint trajectory `task` was
    /// made from).
    pub joint: JointReference<N>,
}

impl<const N: usize> TaskJointReference<N> {
    /// The tip motion of the joint motion `joint` on `robot`: pose `FK(q_d)`, twist
    /// `J(q_d) q̇_d` and its derivative `J(q_d) q̈_d + J̇(q_d, q̇_d) q̇_d` (classical linear
    /// acceleration of the tip origin, base frame).
    pub fn from_joint<R: RobotModel<N>>(robot: &R, joint: &JointReference<N>) -> Self {
        let mut task = TaskReference::hold(&robot.forward_kinematics(&joint.pos));
        let jac = robot.jacobian(&joint.pos);
        let twist = jac * joint.vel;
        let acc = jac * joint.acc + robot.jacobian_dot_qdot(&joint.pos, &joint.vel);
        task.linear_velocity = twist.fixed_rows::<3>(0).into_owned();
        task.angular_velocity = twist.fixed_rows::<3>(3).into_owned();
        task.linear_acceleration = acc.fixed_rows::<3>(0).into_owned();
        task.angular_acceleration = acc.fixed_rows::<3>(3).into_owned();
        TaskJointReference {
            task,
            joint: *joint,
        }
    }
}

/// A straight line `p(t) = p₀ + s(t)(p₁ − p₀)` with the [`QuinticScaling`] `s`: starts and
/// ends at rest. Samples are `(p, ṗ, p̈)`.
///
/// ```
/// use dynctl_runtime::nalgebra::Vector3;
/// use dynctl_runtime::trajectory::{LinearPath, Trajectory};
/// let line = LinearPath::new(Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0), 2.0).unwrap();
/// let (p, v, _) = line.sample(1.0);
/// assert_eq!(p, Vector3::new(0.5, 0.0, 0.0));
/// assert_eq!(v, Vector3::new(0.9375, 0.0, 0.0)); // 15/8 · (1 m / 2 s)
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearPath {
    start: Vector3<f64>,
    end: Vector3<f64>,
    scaling: QuinticScaling,
}

impl LinearPath {
    /// The line from `start` to `end` (m, base frame) in `duration` seconds.
    pub fn new(start: Vector3<f64>, end: Vector3<f64>, duration: f64) -> Result<Self, Error> {
        Ok(LinearPath {
            start,
            end,
            scaling: QuinticScaling::new(duration)?,
        })
    }
}

impl Trajectory for LinearPath {
    type Output = (Vector3<f64>, Vector3<f64>, Vector3<f64>);

    fn sample(&self, t: f64) -> Self::Output {
        let (s, sd, sdd) = self.scaling.eval(t);
        let d = self.end - self.start;
        (self.start + d * s, d * sd, d * sdd)
    }

    fn duration(&self) -> f64 {
        self.scaling.duration()
    }
}

/// The geodesic on SO(3) from `R₀` to `R₁` (spherical linear interpolation) with quintic time
/// scaling: `R(t) = exp(s(t) [θa]×) R₀`, where `θa = log(R₁ R₀ᵀ)` is the rotation vector of
/// the shortest rotation taking `R₀` to `R₁` (`θ ∈ [0, π]`, base-frame axis `a`).
///
/// The angular velocity is then constant in direction: `ω = ṡ θ a`, `ω̇ = s̈ θ a` (base frame).
/// Samples are `(R, ω, ω̇)`.
///
/// ```
/// use dynctl_runtime::nalgebra::{UnitQuaternion, Vector3};
/// use dynctl_runtime::trajectory::{Slerp, Trajectory};
/// let r0 = UnitQuaternion::identity();
/// let r1 = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.0);
/// let slerp = Slerp::new(r0, r1, 1.0).unwrap();
/// let (r, w, _) = slerp.sample(0.5);
/// assert!((r.angle() - 0.5).abs() < 1e-12);
/// assert!((w - Vector3::new(0.0, 0.0, 1.875)).norm() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slerp {
    start: UnitQuaternion<f64>,
    end: UnitQuaternion<f64>,
    rotation: Vector3<f64>,
    scaling: QuinticScaling,
}

impl Slerp {
    /// The geodesic from `start` to `end` in `duration` seconds.
    pub fn new(
        start: UnitQuaternion<f64>,
        end: UnitQuaternion<f64>,
        duration: f64,
    ) -> Result<Self, Error> {
        // θa = log(R₁ R₀ᵀ); nalgebra returns the angle in [0, π] (the shortest way).
        let rotation = (end * start.inverse()).scaled_axis();
        Ok(Slerp {
            start,
            end,
            rotation,
            scaling: QuinticScaling::new(duration)?,
        })
    }

    /// The rotation vector `θa = log(R₁ R₀ᵀ)` (base frame).
    pub fn rotation_vector(&self) -> Vector3<f64> {
        self.rotation
    }
}

impl Trajectory for Slerp {
    type Output = (UnitQuaternion<f64>, Vector3<f64>, Vector3<f64>);

    fn sample(&self, t: f64) -> Self::Output {
        let (s, sd, sdd) = self.scaling.eval(t);
        // The end exactly at s = 1 (no round-off through exp ∘ log).
        let r = if s >= 1.0 {
            self.end
        } else {
            UnitQuaternion::from_scaled_axis(self.rotation * s) * self.start
        };
        (r, self.rotation * sd, self.rotation * sdd)
    }

    fn duration(&self) -> f64 {
        self.scaling.duration()
    }
}

/// A full tip-pose trajectory: a [`LinearPath`] for the origin and a [`Slerp`] for the
/// orientation over the same duration, sampled as [`TaskReference`]s.
///
/// ```
/// use dynctl_runtime::nalgebra::{IsometryMatrix3, Vector3};
/// use dynctl_runtime::trajectory::{PoseTrajectory, Trajectory};
/// let a = IsometryMatrix3::translation(0.5, 0.0, 0.3);
/// let b = IsometryMatrix3::new(Vector3::new(0.5, 0.2, 0.4), Vector3::new(0.0, 0.0, 0.5));
/// let traj = PoseTrajectory::new(&a, &b, 2.0).unwrap();
/// assert_eq!(traj.sample(-1.0).pose(), a);
/// assert!((traj.sample(2.0).position - b.translation.vector).norm() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseTrajectory {
    line: LinearPath,
    slerp: Slerp,
}

impl PoseTrajectory {
    /// From tip pose `start` to `end` (base frame) in `duration` seconds.
    pub fn new(
        start: &IsometryMatrix3<f64>,
        end: &IsometryMatrix3<f64>,
        duration: f64,
    ) -> Result<Self, Error> {
        Ok(PoseTrajectory {
            line: LinearPath::new(start.translation.vector, end.translation.vector, duration)?,
            slerp: Slerp::new(
                UnitQuaternion::from_rotation_matrix(&start.rotation),
                UnitQuaternion::from_rotation_matrix(&end.rotation),
                duration,
            )?,
        })
    }
}

impl Trajectory for PoseTrajectory {
    type Output = TaskReference;

    fn sample(&self, t: f64) -> TaskReference {
        let (position, linear_velocity, linear_acceleration) = self.line.sample(t);
        let (orientation, angular_velocity, angular_acceleration) = self.slerp.sample(t);
        TaskReference {
            position,
            orientation,
            linear_velocity,
            angular_velocity,
            linear_acceleration,
            angular_acceleration,
        }
    }

    fn duration(&self) -> f64 {
        self.line.duration()
    }
}
