//! The cross-crate tests, one binary: the generated models are expanded once
//! ([`robots`]) and shared by every module; `cargo test -p dynctl-tests --test it lanes::`
//! runs one module.

mod robots;

mod builder;
mod constraints;
mod floating_groups;
mod control_panda;
mod frames_centroidal;
mod generated;
mod ground_contact;
mod lanes;
mod pinocchio_conformance;
mod xacro_conformance;
