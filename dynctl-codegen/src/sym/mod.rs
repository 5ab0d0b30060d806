//! The symbolic engine: a scalar whose arithmetic records a hash-consed expression graph.
//!
//! Running a generic algorithm of `dynctl-runtime` with `T = `[`Sym`] inside a [`Recorder`]
//! session records exactly the arithmetic it performs, simplified at construction (see
//! [`Graph`]), with every common subexpression one node. The resulting [`Graph`] can be
//! pruned to what chosen outputs need ([`Graph::compact`]), walked in topological order
//! ([`Graph::topo_order`], [`Graph::use_counts`]), evaluated ([`Graph::eval`]), counted
//! ([`Graph::op_counts`]) and differentiated ([`Graph::derivative`]).

mod analysis;
mod graph;
mod node;
mod scalar;

pub use analysis::{InputValues, OpCounts, CRITICAL_PATH_WEIGHT, DIV_COST};
pub use graph::Graph;
pub use node::{InputKind, Node, NodeId};
pub use scalar::{Recorder, Sym};
