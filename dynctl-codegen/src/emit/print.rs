//! The expression printer: one node as Rust text, given where every named node lives.

use crate::sym::{Graph, Node, NodeId};

/// The printed length of a leaf (`None` for operations).
pub(super) fn leaf_len(node: &Node) -> Option<usize> {
    match node {
        Node::Const(x) => Some(float(*x).len() + 3),
        Node::Input(kind, i) => Some(kind.name().len() + 2 + i.to_string().len()),
        Node::Sin(i) | Node::Cos(i) => Some(1 + i.to_string().len()),
        _ => None,
    }
}

/// Where a node's value lives while printing.
#[derive(Clone, Debug)]
pub(super) enum Place {
    /// Printed inline at its single use.
    Inline,
    /// A local `let`.
    Local(String),
    /// A slot of the workspace arrays of a split function ([`slot`]).
    Slot(usize),
}

/// The most slots one workspace array of a split function holds (2 KiB of `f64`): glibc's
/// `memset`, which zeroes a larger local array, switches to `rep stosb` from 2 KiB, slower
/// than its vector loop on AMD Zen 3 (docs/benchmarks.md, "The sine/cosine kernel", its
/// `WORKSPACE_CHUNK` entry). Slot k is entry `k % WORKSPACE_CHUNK` of array
/// `k / WORKSPACE_CHUNK` (`w`, `w1`, `w2`, …).
pub(super) const WORKSPACE_CHUNK: usize = 256;

/// The name of the `k`-th workspace array.
pub(super) fn workspace(k: usize) -> String {
    match k {
        0 => "w".to_string(),
        k => format!("w{k}"),
    }
}

/// Workspace slot `k`, as an expression.
pub(super) fn slot(k: usize) -> String {
    format!(
        "{}[{}]",
        workspace(k / WORKSPACE_CHUNK),
        k % WORKSPACE_CHUNK
    )
}

/// Operator precedence for minimal parentheses.
fn precedence(node: &Node) -> u8 {
    match node {
        Node::Add(..) | Node::Sub(..) => 1,
        Node::Mul(..) | Node::Div(..) => 2,
        Node::Neg(_) => 3,
        _ => 4,
    }
}

/// The expression of node `id`; `top` prints the node itself even when it has a name.
pub(super) fn expr(
    g: &Graph,
    id: NodeId,
    places: &[Place],
    fuse: &[Option<NodeId>],
    top: bool,
) -> String {
    let node = g.node(id);
    if !top {
        match &places[id.index()] {
            Place::Local(s) => return s.clone(),
            Place::Slot(k) => return slot(*k),
            Place::Inline => {}
        }
    }
    let operand = |op: NodeId, min_prec: u8| {
        let s = expr(g, op, places, fuse, false);
        let inline = matches!(places[op.index()], Place::Inline);
        if inline && precedence(&g.node(op)) < min_prec {
            format!("({s})")
        } else {
            s
        }
    };
    match node {
        Node::Const(x) => format!("k({})", float(x)),
        Node::Input(kind, i) => format!("{}[{i}]", kind.name()),
        Node::Sin(i) => format!("s{i}"),
        Node::Cos(i) => format!("c{i}"),
        // a·b ± c with an inlined product (the sum's chosen one, else any): one fused
        // multiply-add.
        Node::Add(a, b) | Node::Sub(a, b) => {
            let sub = matches!(node, Node::Sub(..));
            let inline_product = |p: NodeId| match (g.node(p), &places[p.index()]) {
                (Node::Mul(x, y), Place::Inline) => Some((p, x, y)),
                _ => None,
            };
            let pick = fuse[id.index()]
                .and_then(inline_product)
                .or_else(|| inline_product(a))
                .or_else(|| inline_product(b));
            let negated = |op: NodeId| format!("-{}", operand(op, 4));
            match pick {
                Some((p, x, y)) if p == a => {
                    let c = if sub { negated(b) } else { operand(b, 0) };
                    format!("fma({}, {}, {c})", operand(x, 0), operand(y, 0))
                }
                Some((_, x, y)) => {
                    let x = if sub { negated(x) } else { operand(x, 0) };
                    format!("fma({x}, {}, {})", operand(y, 0), operand(a, 0))
                }
                None if sub => format!("{} - {}", operand(a, 1), operand(b, 2)),
                None => format!("{} + {}", operand(a, 1), operand(b, 1)),
            }
        }
        Node::Mul(a, b) => format!("{} * {}", operand(a, 2), operand(b, 2)),
        Node::Div(a, b) => format!("{} / {}", operand(a, 2), operand(b, 3)),
        Node::Neg(a) => format!("-{}", operand(a, 4)),
    }
}

/// A float literal that round-trips and always has a decimal point or exponent.
pub(super) fn float(x: f64) -> String {
    // Constants folded from extreme (finite) descriptions can overflow: `{:?}` would print
    // `inf` / `NaN`, which are not Rust.
    if x.is_nan() {
        return "f64::NAN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 {
            "f64::INFINITY"
        } else {
            "f64::NEG_INFINITY"
        }
        .into();
    }
    let s = format!("{x:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}
