//! Run-time models: the generic algorithms behind the generated traits, for a fixed and for a
//! free-flying base.

mod fixed;
mod floating;

pub use fixed::{GenericBaseModel, GenericFramesModel, GenericModel};
pub use floating::{GenericFloatingFramesModel, GenericFloatingModel};
