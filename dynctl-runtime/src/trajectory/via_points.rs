//! Multi-point joint trajectories: piecewise polynomials through via points.

use super::{check_duration, JointReference, Polynomial, Trajectory};
use crate::nalgebra::SVector;
use crate::{Error, ErrorKind};
use alloc::vec::Vec;

/// The polynomial used for each segment of a [`ViaPoints`] trajectory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// Cubic segments: continuous position and velocity (accelerations jump at via points).
    Cubic,
    /// Quintic segments: continuous position, velocity and acceleration.
    Quintic,
}

/// A joint trajectory through via points `p₀ … pₘ₋₁`, at rest at the first and last, one
/// polynomial segment between consecutive points.
///
/// The velocities at interior via points follow the standard heuristic (Craig, *Introduction
/// to Robotics*, §7.3), per joint: with the segment slopes `dₖ = (pₖ₊₁ − pₖ)/hₖ`,
/// `vₖ = (dₖ₋₁ + dₖ)/2` when `dₖ₋₁` and `dₖ` have the same strict sign, else `vₖ = 0` (the
/// joint stops where it turns around, so it never overshoots a via point). For quintic
/// segments the accelerations at interior via points are chosen by the same rule applied to
/// the velocities: with `eₖ = (vₖ₊₁ − vₖ)/hₖ`, `aₖ = (eₖ₋₁ + eₖ)/2` when they have the same
/// strict sign, else 0. Velocities and accelerations are zero at both ends.
///
/// Construction allocates (one polynomial per segment); sampling does not.
///
/// ```
/// use dynctl_runtime::nalgebra::Vector1;
/// use dynctl_runtime::trajectory::{Interpolation, Trajectory, ViaPoints};
///
/// let pts = [Vector1::new(0.0), Vector1::new(1.0), Vector1::new(3.0), Vector1::new(2.0)];
/// let traj = ViaPoints::new(&pts, &[1.0, 1.0, 1.0], Interpolation::Quintic).unwrap();
/// assert_eq!(traj.sample(1.0).pos[0], 1.0);
/// assert_eq!(traj.sample(1.0).vel[0], 1.5); // average of slopes 1 and 2
/// assert_eq!(traj.sample(2.0).vel[0], 0.0); // turns around at 3
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ViaPoints<const N: usize> {
    /// Start time of each segment (the first is 0).
    starts: Vec<f64>,
    segments: Vec<Polynomial<N>>,
}

/// The heuristic of [`ViaPoints`]: the average of neighbouring slopes when they agree in sign.
fn heuristic(a: f64, b: f64) -> f64 {
    if a * b > 0.0 {
        0.5 * (a + b)
    } else {
        0.0
    }
}

impl<const N: usize> ViaPoints<N> {
    /// The trajectory through `points` (at least two), segment `k` from `points[k]` to
    /// `points[k + 1]` taking `durations[k]` seconds (`durations.len() == points.len() − 1`).
    pub fn new(
        points: &[SVector<f64, N>],
        durations: &[f64],
        interpolation: Interpolation,
    ) -> Result<Self, Error> {
        let m = points.len();
        if m < 2 {
            return Err(Error::new(
                ErrorKind::Trajectory,
                alloc::format!("a via-point trajectory needs at least 2 points, got {m}"),
            ));
        }
        if durations.len() != m - 1 {
            return Err(Error::new(
                ErrorKind::Trajectory,
                alloc::format!(
                    "{m} via points need {} segment durations, got {}",
                    m - 1,
                    durations.len()
                ),
            ));
        }
        for &h in durations {
            check_duration(h)?;
        }
        let slopes = |v: &[SVector<f64, N>]| -> Vec<SVector<f64, N>> {
            (0..m - 1)
                .map(|k| (v[k + 1] - v[k]) / durations[k])
                .collect()
        };
        let interior = |d: &[SVector<f64, N>]| -> Vec<SVector<f64, N>> {
            let mut out = alloc::vec![SVector::zeros(); m];
            for k in 1..m - 1 {
                out[k] = d[k - 1].zip_map(&d[k], heuristic);
            }
            out
        };
        let vel = interior(&slopes(points));
        let acc = match interpolation {
            Interpolation::Cubic => alloc::vec![SVector::zeros(); m],
            Interpolation::Quintic => interior(&slopes(&vel)),
        };
        let state = |k: usize| JointReference {
            pos: points[k],
            vel: vel[k],
            acc: acc[k],
        };
        let mut starts = Vec::with_capacity(m - 1);
        let mut segments = Vec::with_capacity(m - 1);
        let mut t0 = 0.0;
        for (k, &h) in durations.iter().enumerate() {
            let seg = match interpolation {
                Interpolation::Cubic => Polynomial::cubic(&state(k), &state(k + 1), h)?,
                Interpolation::Quintic => Polynomial::quintic(&state(k), &state(k + 1), h)?,
            };
            starts.push(t0);
            segments.push(seg);
            t0 += h;
        }
        Ok(ViaPoints { starts, segments })
    }

    /// The times (s) at which the trajectory passes each via point.
    pub fn via_times(&self) -> impl Iterator<Item = f64> + '_ {
        self.starts
            .iter()
            .copied()
            .chain(core::iter::once(self.duration()))
    }
}

impl<const N: usize> Trajectory for ViaPoints<N> {
    type Output = JointReference<N>;

    fn sample(&self, t: f64) -> JointReference<N> {
        // The last segment starting at or before t (the first one for t < 0).
        let k = self.starts.partition_point(|&s| s <= t).saturating_sub(1);
        let (seg, local) = (&self.segments[k], t - self.starts[k]);
        // Up to the end time itself the local time stays inside the segment (the subtraction
        // may round past its end); after it the last segment holds its end at rest.
        if t <= self.duration() {
            seg.sample(local.min(seg.duration()))
        } else if t > self.duration() {
            seg.sample(f64::INFINITY)
        } else {
            seg.sample(local) // NaN
        }
    }

    fn duration(&self) -> f64 {
        let k = self.segments.len() - 1;
        self.starts[k] + self.segments[k].duration()
    }
}
