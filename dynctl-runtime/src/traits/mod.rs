//! The traits generated code implements, one file per group, and the contract version that
//! generated code checks.

mod batched;
mod centroidal;
mod contract;
mod derivatives;
mod floating;
mod frames;
mod regressor;
mod robot;

pub use centroidal::CentroidalModel;
pub use contract::{check_generated_code_contract, GENERATED_CODE_CONTRACT};
pub use derivatives::{DerivativeModel, FloatingDerivativeModel};
pub use floating::{FloatingCentroidalModel, FloatingFramesModel, FloatingModel};
pub use frames::{FrameId, FramesDynamicsTerms, FramesModel};
pub use regressor::{
    BaseRegressorModel, FloatingBaseRegressorModel, FloatingParameterModel, FloatingRegressorModel,
    ParameterModel, RegressorModel,
};
pub use robot::{DynamicsTerms, RobotModel};
