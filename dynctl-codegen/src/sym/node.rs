//! Node identifiers and node kinds of the expression graph.

use std::hash::{Hash, Hasher};

/// The index of a node in a [`Graph`](super::Graph)'s arena.
///
/// Children always have smaller ids than their parents, so ascending id order is a
/// topological order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub u32);

impl NodeId {
    /// The id as an index into [`Graph::nodes`](super::Graph::nodes).
    #[inline]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Which argument vector of a dynamics function an input belongs to (the registry's).
pub use dynctl_runtime::registry::InputKind;

/// One node of the expression graph. Operands are [`NodeId`]s of earlier nodes.
///
/// Commutative operations (`Add`, `Mul`) store their operands in ascending id order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Node {
    /// A constant (never `-0.0`: zero is normalised to `+0.0`).
    Const(f64),
    /// Element `index` of the argument vector `kind`.
    Input(InputKind, u32),
    /// `sin q[i]`: a leaf, computed once per joint together with [`Node::Cos`].
    Sin(u32),
    /// `cos q[i]`: a leaf, computed once per joint together with [`Node::Sin`].
    Cos(u32),
    /// `a + b`.
    Add(NodeId, NodeId),
    /// `a − b`.
    Sub(NodeId, NodeId),
    /// `a · b`.
    Mul(NodeId, NodeId),
    /// `a / b`.
    Div(NodeId, NodeId),
    /// `−a`.
    Neg(NodeId),
}

impl Node {
    /// The operands of this node (empty for leaves).
    pub fn operands(&self) -> impl Iterator<Item = NodeId> {
        let (a, b) = match *self {
            Node::Const(_) | Node::Input(..) | Node::Sin(_) | Node::Cos(_) => (None, None),
            Node::Neg(a) => (Some(a), None),
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
                (Some(a), Some(b))
            }
        };
        a.into_iter().chain(b)
    }

    /// Whether the node is a leaf (constant, input or joint sin/cos), i.e. carries no
    /// arithmetic of its own beyond the per-joint `sin_cos`.
    pub fn is_leaf(&self) -> bool {
        matches!(
            self,
            Node::Const(_) | Node::Input(..) | Node::Sin(_) | Node::Cos(_)
        )
    }
}

impl Eq for Node {}

impl Hash for Node {
    fn hash<H: Hasher>(&self, state: &mut H) {
        std::mem::discriminant(self).hash(state);
        match *self {
            Node::Const(x) => x.to_bits().hash(state),
            Node::Input(k, i) => {
                k.hash(state);
                i.hash(state);
            }
            Node::Sin(i) | Node::Cos(i) => i.hash(state),
            Node::Neg(a) => a.hash(state),
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
                a.hash(state);
                b.hash(state);
            }
        }
    }
}

/// A small, fast, deterministic hasher (the FxHash mixing step) for the hash-consing table.
#[derive(Default, Clone, Copy)]
pub(crate) struct FxHasher(u64);

impl Hasher for FxHasher {
    #[inline]
    fn finish(&self) -> u64 {
        self.0
    }
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    #[inline]
    fn write_u8(&mut self, i: u8) {
        self.write_u64(i as u64);
    }
    #[inline]
    fn write_u32(&mut self, i: u32) {
        self.write_u64(i as u64);
    }
    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    #[inline]
    fn write_usize(&mut self, i: usize) {
        self.write_u64(i as u64);
    }
    #[inline]
    fn write_isize(&mut self, i: isize) {
        self.write_u64(i as u64);
    }
}

/// `BuildHasher` for [`FxHasher`].
pub(crate) type FxBuild = std::hash::BuildHasherDefault<FxHasher>;
