//! # dynctl-codegen
//!
//! Robot descriptions in, closed-form dynamics code out: parses URDF and dynctl's YAML format
//! into a validated [`Model`], traces the generic algorithms of
//! `dynctl-runtime` on a symbolic scalar, optimises the expression graphs and prints Rust.
//!
//! ```
//! let urdf = r#"<robot name="pendulum">
//!   <link name="base"/>
//!   <link name="arm"><inertial><mass value="1"/>
//!     <inertia ixx="0.1" iyy="0.1" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
//!   <joint name="hinge" type="continuous"><parent link="base"/><child link="arm"/>
//!     <axis xyz="0 1 0"/></joint>
//! </robot>"#;
//! let model = dynctl_codegen::parse_urdf(urdf, "pendulum.urdf").unwrap();
//! assert_eq!(model.dof(), 1);
//! ```
#![warn(missing_docs)]

pub mod description;
pub mod emit;
pub mod generate;
pub mod stats;
pub mod sym;
pub mod trace;

pub use description::{
    load_model, load_model_with, parse, parse_urdf, parse_with, parse_yaml, Error, ErrorKind,
    Format, Limits, ParseOptions, Parsed, Warning,
};
pub use dynctl_runtime::registry::{Function, Group};
pub use dynctl_runtime::Model;
pub use generate::{generate, Builder, Generated, Options};
