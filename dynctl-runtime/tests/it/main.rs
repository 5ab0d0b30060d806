//! The runtime's integration tests, one binary (one link, the shared modules compiled once).
//! Each module is one subject; `cargo test -p dynctl-runtime --test it control_joint::` runs
//! one of them.

// Shared by the modules below.
mod alloc_support;
mod control_support;
mod tree_support;

mod algorithms;
mod allocation_free;
mod allocation_free_constraints;
mod allocation_free_contacts;
mod allocation_free_interaction;
mod constraint_structure;
mod control_adaptive;
mod control_friction;
mod control_interaction;
mod control_joint;
mod control_operational;
mod control_sim;
mod control_sliding;
mod control_task;
mod control_trajectory;
mod floating_base;
mod floating_derivatives;
mod floating_parameters;
mod free_flyer;
mod friction;
#[cfg(feature = "identification")]
mod identification;
mod linearization;
mod trajectory_timing;
