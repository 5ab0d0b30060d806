//! What to print for one function: the fusion plan (which product each sum fuses into a
//! multiply-add) and the naming pass (which nodes get a `let`).

use super::print::leaf_len;
use crate::sym::{Graph, Node, NodeId};
use std::collections::BTreeSet;

/// The longest expression inlined into its single user.
pub(super) const INLINE_CHARS: usize = 30;

/// The longest product inlined into the sums that fuse it (`fma(a, b, c)`, `c` at most
/// [`INLINE_CHARS`]: the statement stays within 100 columns).
pub(super) const FUSED_CHARS: usize = 38;

/// The printed length of a reference to a named node (`x12345`).
const NAME_CHARS: usize = 6;

/// The printing plan of one function.
pub(super) struct Plan {
    /// The function's outputs.
    pub is_output: BTreeSet<NodeId>,
    /// For each sum, the product operand it fuses (`fma`), if any.
    pub fuse: Vec<Option<NodeId>>,
    /// The nodes that get a name, in topological order.
    pub named: Vec<NodeId>,
    /// The joints whose sine or cosine the function uses.
    pub sincos: BTreeSet<u32>,
}

impl Plan {
    /// Plans the function with these `outputs` of `g`.
    pub fn new(g: &Graph, outputs: &[NodeId]) -> Self {
        let order = g.topo_order(outputs);
        let uses = g.use_counts(outputs);
        let is_output: BTreeSet<NodeId> = outputs.iter().copied().collect();
        let (fuse, dissolved) = fusion(g, &order, &uses, &is_output);
        let named = naming(g, &order, &uses, &is_output, &dissolved);
        let sincos = order
            .iter()
            .filter_map(|&id| match g.node(id) {
                Node::Sin(i) | Node::Cos(i) => Some(i),
                _ => None,
            })
            .collect();
        Plan {
            is_output,
            fuse,
            named,
            sincos,
        }
    }
}

/// The product each sum fuses (`fma`), among its operands whose every use is as a term of a
/// sum: preferably one used more often. A product that every user fuses is never computed on
/// its own ("dissolved": each user multiplies again inside its FMA, for free). Returns the
/// choice per sum and the dissolved mask.
fn fusion(
    g: &Graph,
    order: &[NodeId],
    uses: &[u32],
    is_output: &BTreeSet<NodeId>,
) -> (Vec<Option<NodeId>>, Vec<bool>) {
    let mut term_uses = vec![0u32; g.len()];
    for &id in order {
        if let Node::Add(a, b) | Node::Sub(a, b) = g.node(id) {
            term_uses[a.index()] += 1;
            term_uses[b.index()] += 1;
        }
    }
    let candidate = |id: NodeId| {
        matches!(g.node(id), Node::Mul(..))
            && !is_output.contains(&id)
            && term_uses[id.index()] == uses[id.index()]
    };
    let mut fuse: Vec<Option<NodeId>> = vec![None; g.len()];
    let mut chosen = vec![0u32; g.len()];
    for &id in order {
        if let Node::Add(a, b) | Node::Sub(a, b) = g.node(id) {
            let pick = match (candidate(a), candidate(b)) {
                (true, true) if uses[b.index()] > uses[a.index()] => Some(b),
                (true, _) => Some(a),
                (false, true) => Some(b),
                (false, false) => None,
            };
            if let Some(p) = pick {
                chosen[p.index()] += 1;
            }
            fuse[id.index()] = pick;
        }
    }
    let dissolved = (0..g.len())
        .map(|i| {
            let id = NodeId(i as u32);
            uses[i] > 0 && candidate(id) && chosen[i] == uses[i]
        })
        .collect();
    (fuse, dissolved)
}

/// The nodes that need a name: not leaves, and used twice or more (unless dissolved), an
/// output, or too long to inline (every statement then fits on one line, which rustfmt and
/// prettyplease print alike). A dissolved product may be longer: its sums' statements still
/// fit.
fn naming(
    g: &Graph,
    order: &[NodeId],
    uses: &[u32],
    is_output: &BTreeSet<NodeId>,
    dissolved: &[bool],
) -> Vec<NodeId> {
    let mut inline_len = vec![0usize; g.len()];
    let mut named = Vec::new();
    for &id in order {
        let node = g.node(id);
        let len = leaf_len(&node).unwrap_or_else(|| {
            3 + node
                .operands()
                .map(|op| inline_len[op.index()] + 2)
                .sum::<usize>()
        });
        let (shared, limit) = if dissolved[id.index()] {
            (false, FUSED_CHARS)
        } else {
            (uses[id.index()] > 1, INLINE_CHARS)
        };
        if !node.is_leaf() && (shared || is_output.contains(&id) || len > limit) {
            named.push(id);
            inline_len[id.index()] = NAME_CHARS;
        } else {
            inline_len[id.index()] = len;
        }
    }
    named
}
