//! Trajectory planners: desired position, velocity and acceleration as functions of time.
//!
//! Every planner implements [`Trajectory`]: [`sample`](Trajectory::sample) gives the desired
//! state at a time `t`, holding the start before `t = 0` and the end after
//! [`duration`](Trajectory::duration): a held end is at rest (zero velocity and acceleration),
//! whatever velocity or acceleration the motion had when it got there.
//!
//! - Joint space ([`JointReference`]): [`Polynomial`] (cubic or quintic between two
//!   [`JointReference`]s) and [`ViaPoints`] (piecewise cubic or quintic through via points).
//! - Task space ([`TaskReference`]): [`LinearPath`] (a straight line with quintic time
//!   scaling), [`Slerp`] (the geodesic on SO(3) with quintic time scaling) and [`PoseTrajectory`]
//!   (both together).
//! - Timing under limits: [`Trapezoidal`] (a synchronised trapezoidal velocity profile,
//!   [`Lspb`]) and [`MinimumTimeScaling`] (the fastest timing of a [`JointPath`] under joint
//!   velocity and acceleration limits); [`first_violation`] checks a planned trajectory
//!   against [`JointBounds`] and names the first joint, time and value out of bounds.

mod lspb;
mod polynomial;
mod task;
mod time_scaling;
mod via_points;

pub use lspb::{Lspb, Trapezoidal};
pub use polynomial::{Polynomial, QuinticScaling};
pub use task::{LinearPath, PoseTrajectory, Slerp, TaskJointReference, TaskReference};
pub use time_scaling::{
    first_violation, JointBounds, JointPath, LimitKind, LimitViolation, MinimumTimeScaling,
    TrajectoryPath,
};
pub use via_points::{Interpolation, ViaPoints};

use crate::nalgebra::SVector;
use crate::{Error, ErrorKind};

/// A desired motion, sampled at any time.
pub trait Trajectory {
    /// What a sample gives: [`JointReference`], [`TaskReference`], …
    type Output;

    /// The desired state at time `t` (s); for `t < 0` the start and for `t > duration()` the
    /// end, held at rest (zero velocity and acceleration).
    fn sample(&self, t: f64) -> Self::Output;

    /// The time (s) at which the motion ends.
    fn duration(&self) -> f64;
}

/// A desired joint-space state: position, velocity and acceleration of every joint. Also the
/// boundary states of a [`Polynomial`] and what joint-space trajectories sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointReference<const N: usize> {
    /// Desired positions `q_d` (rad or m).
    pub pos: SVector<f64, N>,
    /// Desired velocities `q̇_d`.
    pub vel: SVector<f64, N>,
    /// Desired accelerations `q̈_d` (a cubic's boundary ignores them).
    pub acc: SVector<f64, N>,
}

impl<const N: usize> JointReference<N> {
    /// A set point, or a state at rest: `q_d = pos`, zero velocity and acceleration.
    pub fn hold(pos: SVector<f64, N>) -> Self {
        JointReference {
            pos,
            vel: SVector::zeros(),
            acc: SVector::zeros(),
        }
    }
}

/// Checks a segment duration: finite and positive.
pub(crate) fn check_duration(duration: f64) -> Result<(), Error> {
    if duration.is_finite() && duration > 0.0 {
        Ok(())
    } else {
        Err(Error::new(
            ErrorKind::Trajectory,
            alloc::format!("trajectory duration must be finite and positive, got {duration}"),
        ))
    }
}

/// Checks that a segment's derived quantities (polynomial coefficients, scaling factors) are
/// finite: a duration that is positive but so short that they overflow (e.g. `1/T⁵` for
/// `T = 1e-70`) or lose all precision defines no trajectory.
pub(crate) fn check_finite_terms<'a>(
    terms: impl IntoIterator<Item = &'a f64>,
    duration: f64,
) -> Result<(), Error> {
    if terms.into_iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Error::new(
            ErrorKind::Trajectory,
            alloc::format!(
                "trajectory duration {duration:e} s is too short: its coefficients are not finite"
            ),
        ))
    }
}
