//! The runtime's error type: what went wrong ([`ErrorKind`]) and a message saying so.

use alloc::string::String;
use core::fmt;

/// What an [`Error`] is about (for callers and tests that branch on it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorKind {
    /// A model that breaks an invariant of [`Model::validate`](crate::Model::validate), or a
    /// frame, tip or payload a model does not have or cannot take, or a configuration that
    /// defines no pose (a zero free-flyer quaternion).
    Model,
    /// Data that define no trajectory (a non-positive duration, too few or unordered points).
    Trajectory,
    /// Simulation settings that cannot be run (a non-positive step, a control period that is
    /// not a whole number of steps).
    Sim,
    /// A plot that could not be drawn or written (feature `plot`).
    Plot,
    /// Controller settings that define no law (a negative or NaN effort or integral limit, a
    /// joint a model does not have).
    Control,
    /// Identification inputs that cannot be used: a CSV file with a bad line or column,
    /// samples that are not uniform in time, too few samples, limits that define no
    /// excitation, data that do not excite every parameter.
    Identification,
    /// A batch call (`<function>_batch`) whose slices hold different numbers of states.
    Batch,
    /// Constraints or a constrained-dynamics problem that cannot be set up or solved: invalid
    /// Baumgarte gains, proximal settings or restitution, a constraint frame a model does not
    /// have, a constraint set whose rows are not `K`, a singular Delassus matrix without
    /// damping, constraints that cannot be satisfied (`constraints`).
    Constraint,
}

/// An error of the runtime: its [`ErrorKind`] and a human-readable message naming what is
/// wrong. Displays as the message.
///
/// ```
/// use dynctl_runtime::{Error, ErrorKind};
/// let e = Error::new(ErrorKind::Trajectory, "duration must be positive, got 0");
/// assert_eq!(e.kind(), ErrorKind::Trajectory);
/// assert_eq!(e.to_string(), "duration must be positive, got 0");
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    kind: ErrorKind,
    message: String,
}

impl Error {
    /// An error of `kind` saying `message`.
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        Error {
            kind,
            message: message.into(),
        }
    }

    /// What the error is about.
    pub fn kind(&self) -> ErrorKind {
        self.kind
    }

    /// The message (the same text as `Display`).
    pub fn message(&self) -> &str {
        &self.message
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl core::error::Error for Error {}
