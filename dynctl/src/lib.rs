//! # dynctl
//!
//! One dependency for users: everything of [`dynctl_runtime`] (models, the
//! [`RobotModel`] trait, generic algorithms, controllers, trajectories, simulator) plus the
//! [`robot_model!`] macro, whose generated code then names this crate.
//!
//! ```
//! dynctl::robot_model!("../robots/planar_2r.urdf", name = Arm, tip = "tool");
//!
//! use dynctl::nalgebra::SVector;
//! use dynctl::RobotModel;
//! let q = SVector::<f64, 2>::new(0.3, -0.5);
//! let m = Arm.mass_matrix(&q);
//! assert!(m[(0, 0)] > m[(1, 1)] && (m - m.transpose()).norm() < 1e-12);
//! ```
#![cfg_attr(not(feature = "std"), no_std)]

pub use dynctl_runtime::*;

#[doc(hidden)]
pub use dynctl_macros as __macros;

/// Generates the closed-form dynamics type of a robot description; see
/// [`dynctl_macros::robot_model!`] for the options. Paths are relative to the calling crate's
/// `CARGO_MANIFEST_DIR`.
///
/// A missing file, a bad description or option is a compile error at the token it is about
/// (each case's message and span: the unit tests of `dynctl-macros`, `src/compile_errors.rs`):
///
/// ```compile_fail
/// dynctl::robot_model!("robots/does_not_exist.urdf");
/// ```
#[macro_export]
macro_rules! robot_model {
    ($($args:tt)*) => {
        $crate::__macros::robot_model!(@runtime $crate, $($args)*);
    };
}
