//! Run-time models: the generic algorithms behind the generated traits, for a fixed and for a
//! free-flying base.

mod derivatives;
mod fixed;
mod floating;
mod floating_parameters;

pub use fixed::{GenericBaseModel, GenericFramesModel, GenericModel};
pub use floating::{GenericFloatingFramesModel, GenericFloatingModel};
pub use floating_parameters::GenericFloatingBaseModel;
