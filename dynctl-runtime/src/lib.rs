//! # dynctl-runtime
//!
//! The run-time half of dynctl: robot models, generic rigid-body dynamics algorithms written
//! once over a scalar type, the [`RobotModel`] trait that generated code implements, and the
//! controllers, trajectory planners and simulator built on it.
//!
//! `no_std` (with `alloc`) when the default `std` feature is off.
//!
//! Generated models come from the `robot_model!` macro of `dynctl-macros`, from
//! `dynctl_codegen::Builder` in a build script, or from `dynctl-codegen generate`. The `dynctl`
//! facade crate re-exports this crate together with the macro, so one dependency suffices:
//! `dynctl::robot_model!("robots/ur5.urdf", tip = "tool0");` expands to a type implementing
//! [`RobotModel`] whose code names the facade.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

extern crate alloc;

pub use nalgebra;

pub mod algorithms;
pub mod base_parameters;
mod centroidal_model;
mod contract;
pub mod control;
mod derivative_model;
mod dual;
mod error;
mod floating_model;
mod frames_model;
pub mod free_flyer;
pub mod friction;
mod generic_floating_model;
mod generic_model;
#[cfg(feature = "identification")]
pub mod identification;
pub mod linearization;
pub mod model;
mod real;
pub mod registry;
mod regressor_model;
mod robot_model;
mod seeded;
pub mod sim;
pub mod spatial;
pub mod storage;
pub mod trajectory;
mod trig;

pub use base_parameters::BaseParameters;
pub use centroidal_model::CentroidalModel;
pub use contract::{check_generated_code_contract, GENERATED_CODE_CONTRACT};
pub use control::Controller;
pub use derivative_model::DerivativeModel;
pub use dual::Dual;
pub use error::{Error, ErrorKind};
pub use floating_model::{FloatingCentroidalModel, FloatingFramesModel, FloatingModel};
pub use frames_model::{FrameId, FramesDynamicsTerms, FramesModel};
pub use generic_floating_model::{GenericFloatingFramesModel, GenericFloatingModel};
pub use generic_model::{GenericBaseModel, GenericFramesModel, GenericModel};
pub use model::{
    Actuator, Frame, Joint, JointKind, JointLimits, Mimic, Model, Root, DEFAULT_GRAVITY,
};
pub use real::{Float, Real};
pub use registry::Function;
pub use regressor_model::{BaseRegressorModel, ParameterModel, RegressorModel};
pub use robot_model::{DynamicsTerms, RobotModel};
pub use sim::{Record, Simulator};
pub use storage::{Bounded, BoundedArray, BoundedSquare, Dynamic, Fixed, SquareArray, Storage};
pub use trajectory::{JointReference, TaskJointReference, TaskReference, Trajectory};
