//! dynctl-codegen's integration tests, one binary (one link, `sym_support` compiled once).
//! `cargo test -p dynctl-codegen --test it emit::` runs one module.

// Shared by the modules below.
mod sym_support;

mod derivatives;
mod descriptions;
mod doc_op_counts;
mod emit;
mod floating;
mod limits;
mod massless;
mod mjcf;
mod nonphysical;
mod regressor;
mod sym_floating;
mod sym_floating_solo12;
mod sym_graph;
mod sym_random_trees;
mod sym_robots;
mod sym_trace;
mod xacro;
