//! The cross-crate tests, one binary: the generated models are expanded once
//! ([`robots`]) and shared by every module; `cargo test -p dynctl-tests --test it lanes::`
//! runs one module.

mod robots;
mod robots_core;
// The runtime tests' counting allocator (per thread), for the allocation-free tests here.
#[path = "../../../dynctl-runtime/tests/it/alloc_support/mod.rs"]
mod alloc_support;

mod allocation_free_wbc;
mod builder;
mod constraints;
mod control_panda;
mod floating_groups;
mod frames_centroidal;
mod generated;
mod generated_core;
mod ground_contact;
mod lanes;
mod lanes_core;
mod pinocchio_conformance;
mod whole_body;
mod xacro_conformance;
