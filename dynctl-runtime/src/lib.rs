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
pub mod constraints;
pub mod control;
mod error;
mod generic;
#[cfg(feature = "identification")]
pub mod identification;
pub mod model;
pub mod registry;
mod scalar;
mod seeded;
pub mod sim;
pub mod spatial;
pub mod storage;
mod traits;
pub mod trajectory;

// Modules that live in a folder of their layer but keep their top-level user paths.
pub use algorithms::base_parameters;
pub use control::linearization;
pub use model::{free_flyer, friction};

pub use base_parameters::BaseParameters;
pub use constraints::constraint_dynamics_derivatives;
pub use constraints::RigidConstraintModel;
pub use constraints::{constraint_dynamics, contact_inverse_dynamics, impulse_dynamics};
pub use constraints::{ConstraintSet, ContactType, ProximalSettings, ReferenceFrame};
pub use control::Controller;
pub use error::{Error, ErrorKind};
pub use generic::{GenericBaseModel, GenericFramesModel, GenericModel};
pub use generic::{GenericFloatingBaseModel, GenericFloatingFramesModel, GenericFloatingModel};
pub use model::{
    Actuator, Frame, Joint, JointKind, JointLimits, Mimic, Model, Root, DEFAULT_GRAVITY,
};
pub use registry::Function;
pub use scalar::batch;
pub use scalar::Dual;
pub use scalar::{BatchScalar, F32x8, F64x4, F64x8, Lanes};
pub use scalar::{Float, Real};
pub use sim::{Record, Simulator};
pub use storage::{Bounded, BoundedArray, BoundedSquare, Dynamic, Fixed, SquareArray, Storage};
pub use traits::CentroidalModel;
pub use traits::DerivativeModel;
pub use traits::FloatingDerivativeModel;
pub use traits::{check_generated_code_contract, GENERATED_CODE_CONTRACT};
pub use traits::{BaseRegressorModel, ParameterModel, RegressorModel};
pub use traits::{DynamicsTerms, RobotModel};
pub use traits::{FloatingBaseRegressorModel, FloatingParameterModel, FloatingRegressorModel};
pub use traits::{FloatingCentroidalModel, FloatingFramesModel, FloatingModel};
pub use traits::{FrameId, FramesDynamicsTerms, FramesModel};
pub use trajectory::{JointReference, TaskJointReference, TaskReference, Trajectory};
