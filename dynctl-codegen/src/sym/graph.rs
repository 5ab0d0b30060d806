//! The hash-consed expression graph and its simplifying constructors.

use super::node::{FxBuild, InputKind, Node, NodeId};
use std::collections::HashMap;

/// A hash-consed expression DAG: an arena of [`Node`]s, children before parents, in which
/// structurally equal nodes are one node.
///
/// Nodes are only created through the simplifying constructors ([`add`](Self::add),
/// [`mul`](Self::mul), …), which apply cheap local rules at construction:
/// - constants fold; `x·0 = 0`, `x·1 = x`, `x+0 = x`, `x−0 = x`, `0−x = −x`, `x−x = 0`,
///   `−(−x) = x`, `x/1 = x`, `0/x = 0`, `x/x = 1`, `x/c = x·(1/c)`;
/// - the operands of `+` and `·` are put in ascending id order, so `a·b` and `b·a` are one
///   node;
/// - `x·(−1) = −x`; negation is pulled out of products and quotients (`(−a)·b = −(a·b)`,
///   `(−a)(−b) = ab`), absorbed by sums (`a + (−b) = a − b`, `a − (−b) = a + b`,
///   `−(a − b) = b − a`) and pushed into constants (`−(c·x) = (−c)·x`); `c₁·(c₂·x) =
///   (c₁c₂)·x`;
/// - `sin q[i]` and `cos q[i]` are leaves ([`Node::Sin`], [`Node::Cos`]), one per joint, and
///   `sin²q[i] + cos²q[i] = 1` where that sum appears literally.
///
/// Nothing more expensive (expansion, factoring) is attempted.
#[derive(Clone, Debug)]
pub struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Node, NodeId, FxBuild>,
}

impl Default for Graph {
    fn default() -> Self {
        Self::new()
    }
}

impl Graph {
    /// An empty graph holding only the constants 0 and 1 (ids 0 and 1).
    pub fn new() -> Self {
        let mut g = Graph {
            nodes: Vec::new(),
            index: HashMap::default(),
        };
        g.intern(Node::Const(0.0));
        g.intern(Node::Const(1.0));
        g
    }

    /// The constant 0 (always id 0).
    pub const ZERO: NodeId = NodeId(0);
    /// The constant 1 (always id 1).
    pub const ONE: NodeId = NodeId(1);

    /// Number of nodes, live or not.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the graph holds no nodes (never true: 0 and 1 are always present).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Every node, by id.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The node `id`.
    ///
    /// # Panics
    /// If `id` is not a node of this graph.
    #[inline]
    pub fn node(&self, id: NodeId) -> Node {
        self.nodes[id.index()]
    }

    /// The node `id`, or `None` when the id is out of range.
    pub fn get(&self, id: NodeId) -> Option<Node> {
        self.nodes.get(id.index()).copied()
    }

    /// The constant value of `id`, when it is a constant.
    #[inline]
    pub fn const_value(&self, id: NodeId) -> Option<f64> {
        match self.nodes[id.index()] {
            Node::Const(x) => Some(x),
            _ => None,
        }
    }

    /// Whether `id` is the constant 0 (a structural zero, which carries no code).
    #[inline]
    pub fn is_zero(&self, id: NodeId) -> bool {
        id == Self::ZERO
    }

    /// The node for `node`, creating it if it does not exist yet (no simplification).
    fn intern(&mut self, node: Node) -> NodeId {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id =
            NodeId(u32::try_from(self.nodes.len()).expect("expression graph exceeds 2³² nodes"));
        self.nodes.push(node);
        self.index.insert(node, id);
        id
    }

    /// The constant `x`.
    pub fn constant(&mut self, x: f64) -> NodeId {
        // One zero: −0.0 and 0.0 are the same node.
        let x = if x == 0.0 { 0.0 } else { x };
        self.intern(Node::Const(x))
    }

    /// Element `index` of input vector `kind`.
    pub fn input(&mut self, kind: InputKind, index: usize) -> NodeId {
        self.intern(Node::Input(kind, index as u32))
    }

    /// `sin q[i]`.
    pub fn sin_q(&mut self, i: usize) -> NodeId {
        self.intern(Node::Sin(i as u32))
    }

    /// `cos q[i]`.
    pub fn cos_q(&mut self, i: usize) -> NodeId {
        self.intern(Node::Cos(i as u32))
    }

    /// `a + b`, simplified.
    pub fn add(&mut self, a: NodeId, b: NodeId) -> NodeId {
        match (self.const_value(a), self.const_value(b)) {
            (Some(x), Some(y)) => return self.constant(x + y),
            (Some(0.0), None) => return b,
            (None, Some(0.0)) => return a,
            _ => {}
        }
        if self.is_sin2_plus_cos2(a, b) {
            return Self::ONE;
        }
        match (self.node(a), self.node(b)) {
            // a + (−b) = a − b ;  (−a) + b = b − a
            (_, Node::Neg(nb)) => return self.sub(a, nb),
            (Node::Neg(na), _) => return self.sub(b, na),
            _ => {}
        }
        let (x, y) = ordered(a, b);
        self.intern(Node::Add(x, y))
    }

    /// `a − b`, simplified.
    pub fn sub(&mut self, a: NodeId, b: NodeId) -> NodeId {
        match (self.const_value(a), self.const_value(b)) {
            (Some(x), Some(y)) => return self.constant(x - y),
            (None, Some(0.0)) => return a,
            (Some(0.0), None) => return self.neg(b),
            _ => {}
        }
        if a == b {
            return Self::ZERO;
        }
        match (self.node(a), self.node(b)) {
            // a − (−b) = a + b ;  (−a) − b = −(a + b)
            (_, Node::Neg(nb)) => return self.add(a, nb),
            (Node::Neg(na), _) => {
                let s = self.add(na, b);
                return self.neg(s);
            }
            _ => {}
        }
        self.intern(Node::Sub(a, b))
    }

    /// `a · b`, simplified.
    pub fn mul(&mut self, a: NodeId, b: NodeId) -> NodeId {
        let (ca, cb) = (self.const_value(a), self.const_value(b));
        match (ca, cb) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(c), None) | (None, Some(c)) => {
                let other = if ca.is_some() { b } else { a };
                if c == 0.0 {
                    return Self::ZERO;
                }
                if c == 1.0 {
                    return other;
                }
                if c == -1.0 {
                    return self.neg(other);
                }
                match self.node(other) {
                    // c·(−x) = (−c)·x
                    Node::Neg(x) => {
                        let k = self.constant(-c);
                        return self.mul(k, x);
                    }
                    // c₁·(c₂·x) = (c₁c₂)·x
                    Node::Mul(..) => {
                        if let Some((c2, x)) = self.const_factor(other) {
                            let k = self.constant(c * c2);
                            return self.mul(k, x);
                        }
                    }
                    _ => {}
                }
            }
            _ => {}
        }
        match (self.node(a), self.node(b)) {
            (Node::Neg(x), Node::Neg(y)) => return self.mul(x, y),
            (Node::Neg(x), _) => {
                let p = self.mul(x, b);
                return self.neg(p);
            }
            (_, Node::Neg(y)) => {
                let p = self.mul(a, y);
                return self.neg(p);
            }
            _ => {}
        }
        let (x, y) = ordered(a, b);
        self.intern(Node::Mul(x, y))
    }

    /// `a / b`, simplified (division by a constant becomes multiplication by its reciprocal).
    pub fn div(&mut self, a: NodeId, b: NodeId) -> NodeId {
        match (self.const_value(a), self.const_value(b)) {
            (Some(x), Some(y)) => return self.constant(x / y),
            (Some(0.0), None) => return Self::ZERO,
            (_, Some(y)) if y != 0.0 => {
                let r = self.constant(1.0 / y);
                return self.mul(a, r);
            }
            _ => {}
        }
        if a == b {
            return Self::ONE;
        }
        match (self.node(a), self.node(b)) {
            (Node::Neg(x), Node::Neg(y)) => return self.div(x, y),
            (Node::Neg(x), _) => {
                let q = self.div(x, b);
                return self.neg(q);
            }
            (_, Node::Neg(y)) => {
                let q = self.div(a, y);
                return self.neg(q);
            }
            _ => {}
        }
        self.intern(Node::Div(a, b))
    }

    /// `−a`, simplified.
    pub fn neg(&mut self, a: NodeId) -> NodeId {
        match self.node(a) {
            Node::Const(x) => self.constant(-x),
            Node::Neg(x) => x,
            // −(x − y) = y − x
            Node::Sub(x, y) => self.sub(y, x),
            // −(c·x) = (−c)·x ;  −(c/x) = (−c)/x
            Node::Mul(..) if self.const_factor(a).is_some() => {
                let (c, x) = self.const_factor(a).unwrap_or((1.0, a));
                let k = self.constant(-c);
                self.mul(k, x)
            }
            Node::Div(p, x) if self.const_value(p).is_some() => {
                let k = self.constant(-self.const_value(p).unwrap_or(0.0));
                self.div(k, x)
            }
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// `(sin a, cos a)` for a constant or a joint position (the leaves [`Node::Sin`] and
    /// [`Node::Cos`]); `None` for any other expression, which the algorithms never take the
    /// sine of.
    pub fn sin_cos(&mut self, a: NodeId) -> Option<(NodeId, NodeId)> {
        match self.node(a) {
            Node::Const(x) => {
                let (s, c) = x.sin_cos();
                Some((self.constant(s), self.constant(c)))
            }
            Node::Input(InputKind::Q, i) => {
                Some((self.intern(Node::Sin(i)), self.intern(Node::Cos(i))))
            }
            _ => None,
        }
    }

    /// `(c, x)` when `id` is the product `c·x` of a constant and a non-constant.
    fn const_factor(&self, id: NodeId) -> Option<(f64, NodeId)> {
        match self.node(id) {
            Node::Mul(a, b) => match (self.const_value(a), self.const_value(b)) {
                (Some(c), None) => Some((c, b)),
                (None, Some(c)) => Some((c, a)),
                _ => None,
            },
            _ => None,
        }
    }

    /// Whether `a + b` is literally `sin²x + cos²x` (in either order).
    fn is_sin2_plus_cos2(&self, a: NodeId, b: NodeId) -> bool {
        let square_of = |id: NodeId| match self.node(id) {
            Node::Mul(x, y) if x == y => Some(self.node(x)),
            _ => None,
        };
        match (square_of(a), square_of(b)) {
            (Some(Node::Sin(i)), Some(Node::Cos(j))) | (Some(Node::Cos(j)), Some(Node::Sin(i))) => {
                i == j
            }
            _ => false,
        }
    }

    /// Recomputes a node of another graph's kind in this graph through the simplifying
    /// constructors, with operands already mapped.
    pub(crate) fn rebuild(&mut self, node: Node, map: impl Fn(NodeId) -> NodeId) -> NodeId {
        match node {
            Node::Const(x) => self.constant(x),
            Node::Input(k, i) => self.input(k, i as usize),
            Node::Sin(i) => self.sin_q(i as usize),
            Node::Cos(i) => self.cos_q(i as usize),
            Node::Add(a, b) => self.add(map(a), map(b)),
            Node::Sub(a, b) => self.sub(map(a), map(b)),
            Node::Mul(a, b) => self.mul(map(a), map(b)),
            Node::Div(a, b) => self.div(map(a), map(b)),
            Node::Neg(a) => self.neg(map(a)),
        }
    }
}

#[inline]
fn ordered(a: NodeId, b: NodeId) -> (NodeId, NodeId) {
    if a <= b {
        (a, b)
    } else {
        (b, a)
    }
}
