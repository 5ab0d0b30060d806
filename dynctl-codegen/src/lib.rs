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
//!
//! ## Features
//!
//! - `generate` (default): the code generator — [`generate()`], [`Builder`], the tracer
//!   ([`trace`], [`sym`]), the emitter ([`emit`]) and [`stats`]. It brings `syn` and
//!   `prettyplease`.
//! - `cli` (default, implies `generate`): the `dynctl-codegen` binary (clap).
//!
//! ## The parser alone, for the run-time `GenericModel`
//!
//! With `dynctl-codegen = { version = "0.1", default-features = false }` the crate is the
//! description parser: [`load_model`] (a file), [`parse_urdf`], [`parse_mjcf`], [`parse_yaml`] and
//! [`parse_with`] (text, with [`ParseOptions`]) validate the description and return the
//! runtime's [`Model`], with errors naming the file, line and element ([`Error`]). No code
//! generator is compiled. The model drives `dynctl_runtime::GenericModel` (the generic
//! algorithms, evaluated at run time) directly:
//!
//! ```
//! use dynctl_runtime::nalgebra::SVector;
//! use dynctl_runtime::{GenericModel, RobotModel};
//! # let urdf = r#"<robot name="pendulum">
//! #   <link name="base"/>
//! #   <link name="arm"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
//! #     <inertia ixx="0.1" iyy="0.1" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
//! #   <joint name="hinge" type="continuous"><parent link="base"/><child link="arm"/>
//! #     <axis xyz="0 1 0"/></joint>
//! # </robot>"#;
//! // `load_model("robots/pendulum.urdf")` reads a file; here the text above.
//! let model = dynctl_codegen::parse_urdf(urdf, "pendulum.urdf")?;
//! let pendulum = GenericModel::<1>::new(model, None)?;
//! // The centre of mass 0.5 m from the axis: M = I_yy + m d² in every position; hanging,
//! // no gravity torque; horizontal, m g d.
//! let down = SVector::<f64, 1>::zeros();
//! let level = SVector::<f64, 1>::new(0.5 * std::f64::consts::PI);
//! assert!((pendulum.mass_matrix(&level)[(0, 0)] - (0.1 + 0.25)).abs() < 1e-12);
//! assert!(pendulum.gravity(&down)[0].abs() < 1e-12);
//! assert!((pendulum.gravity(&level)[0].abs() - 0.5 * 9.81).abs() < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod description;
#[cfg(feature = "generate")]
pub mod emit;
#[cfg(feature = "generate")]
pub mod generate;
#[cfg(feature = "generate")]
pub mod naming;
#[cfg(feature = "generate")]
pub mod stats;
#[cfg(feature = "generate")]
pub mod sym;
#[cfg(feature = "generate")]
pub mod trace;

pub use description::{
    is_xacro_macro_library, load_description, load_model, load_model_with, parse, parse_mjcf,
    parse_urdf, parse_with, parse_yaml, Constraint, ConstraintKind, Error, ErrorKind, Format,
    JointOrder, Limits, Loaded, ParseOptions, Parsed, Warning, XacroOptions,
};
pub use dynctl_runtime::registry::{Function, Group};
pub use dynctl_runtime::Model;
#[cfg(feature = "generate")]
pub use generate::{generate, Builder, Generated, Options};
