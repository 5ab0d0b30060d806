//! Liveness, topological order, use counts, operation counts, dead-node removal,
//! evaluation and differentiation.

use super::graph::Graph;
use super::node::{InputKind, Node, NodeId};
use std::collections::{BTreeMap, BTreeSet};

/// What a division costs in [`OpCounts::cost`], in additions: a double-precision division has
/// about four times the latency of a multiply-add on current x86-64 and aarch64 cores.
pub const DIV_COST: usize = 4;

/// What one step of a function's critical path costs in [`Graph::choice_cost`], in
/// operations: what an out-of-order core can issue while a chain waits one dependent
/// operation (two floating-point pipes × a multiply-add's four cycles of latency on current
/// x86-64 and aarch64 cores). `operations + 8 · path` is Brent's bound on the time,
/// `operations / P + path · L`, in units of operations.
pub const CRITICAL_PATH_WEIGHT: usize = 8;

/// Operation counts of the live part of a graph.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct OpCounts {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Negations (kept separate; usually folded into a subtraction by the compiler).
    pub neg: usize,
    /// `sin_cos` evaluations: one per distinct joint whose sine or cosine is used.
    pub sin_cos: usize,
}

impl OpCounts {
    /// A scalar cost used to choose between algorithms: one per add, mul and neg,
    /// [`DIV_COST`] per division (`sin_cos` is the same for every algorithm of a function and
    /// is ignored).
    pub fn cost(&self) -> usize {
        self.add + self.mul + self.neg + DIV_COST * self.div
    }

    /// Additions, subtractions and negations: the "add" of the `@generated` stamp, the
    /// method docs and `stats` (a negation folds into a subtraction or a negated
    /// multiply-add, so it is counted as one).
    pub fn adds(&self) -> usize {
        self.add + self.neg
    }

    /// All arithmetic operations, `sin_cos` counted once each.
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div + self.neg + self.sin_cos
    }
}

/// Numeric values for the inputs of a graph, one vector per [`InputKind`] (an input whose
/// vector is absent or too short reads as 0).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct InputValues {
    values: BTreeMap<InputKind, Vec<f64>>,
}

impl InputValues {
    /// No values (every input reads as 0).
    pub fn new() -> Self {
        Self::default()
    }

    /// These values with vector `kind` set to `values`.
    pub fn with(mut self, kind: InputKind, values: Vec<f64>) -> Self {
        self.set(kind, values);
        self
    }

    /// Sets vector `kind`.
    pub fn set(&mut self, kind: InputKind, values: Vec<f64>) {
        self.values.insert(kind, values);
    }

    /// Vector `kind` (empty when not set).
    pub fn vector(&self, kind: InputKind) -> &[f64] {
        self.values.get(&kind).map_or(&[], Vec::as_slice)
    }

    /// Vector `kind`, mutably (created empty when not set).
    pub fn vector_mut(&mut self, kind: InputKind) -> &mut Vec<f64> {
        self.values.entry(kind).or_default()
    }

    /// The value of input `kind[index]`.
    pub fn get(&self, kind: InputKind, index: usize) -> f64 {
        self.vector(kind).get(index).copied().unwrap_or(0.0)
    }
}

impl Graph {
    /// Which nodes the `outputs` depend on, as a mask indexed by node id.
    pub fn live(&self, outputs: &[NodeId]) -> Vec<bool> {
        let mut live = vec![false; self.len()];
        for &o in outputs {
            live[o.index()] = true;
        }
        // Parents come after children: one descending sweep marks every ancestor's operands.
        for id in (0..self.len()).rev() {
            if live[id] {
                for c in self.nodes()[id].operands() {
                    live[c.index()] = true;
                }
            }
        }
        live
    }

    /// The live nodes of `outputs` in a topological order (ascending id: operands before the
    /// nodes using them), leaves (constants, inputs, `sin`/`cos` leaves) included.
    pub fn topo_order(&self, outputs: &[NodeId]) -> Vec<NodeId> {
        self.live(outputs)
            .iter()
            .enumerate()
            .filter(|(_, &l)| l)
            .map(|(i, _)| NodeId(i as u32))
            .collect()
    }

    /// The longest chain of dependent operations from the inputs to any of `outputs`: each
    /// addition, multiplication or negation one step, a division [`DIV_COST`].
    pub fn critical_path(&self, outputs: &[NodeId]) -> usize {
        let live = self.live(outputs);
        let mut depth = vec![0usize; self.len()];
        for (id, node) in self.nodes().iter().enumerate() {
            if !live[id] || node.is_leaf() {
                continue;
            }
            let step = match node {
                Node::Div(..) => DIV_COST,
                _ => 1,
            };
            depth[id] = step + node.operands().map(|o| depth[o.index()]).max().unwrap_or(0);
        }
        outputs.iter().map(|o| depth[o.index()]).max().unwrap_or(0)
    }

    /// What the tracer minimises among a function's algorithms: [`OpCounts::cost`] plus
    /// [`CRITICAL_PATH_WEIGHT`] per step of the [`critical_path`](Graph::critical_path).
    pub fn choice_cost(&self, outputs: &[NodeId]) -> usize {
        self.op_counts(outputs).cost() + CRITICAL_PATH_WEIGHT * self.critical_path(outputs)
    }

    /// For every node, how many times it is used by live nodes of `outputs` as an operand,
    /// plus how many times it appears among the `outputs` themselves (0 for dead nodes).
    pub fn use_counts(&self, outputs: &[NodeId]) -> Vec<u32> {
        let live = self.live(outputs);
        let mut uses = vec![0u32; self.len()];
        for (id, node) in self.nodes().iter().enumerate() {
            if live[id] {
                for c in node.operands() {
                    uses[c.index()] += 1;
                }
            }
        }
        for &o in outputs {
            uses[o.index()] += 1;
        }
        uses
    }

    /// The input vectors the `outputs` actually read (`sin`/`cos` leaves read `q`).
    pub fn inputs_used(&self, outputs: &[NodeId]) -> BTreeSet<InputKind> {
        let live = self.live(outputs);
        let mut used = BTreeSet::new();
        for (id, node) in self.nodes().iter().enumerate() {
            if live[id] {
                match *node {
                    Node::Input(k, _) => {
                        used.insert(k);
                    }
                    Node::Sin(_) | Node::Cos(_) => {
                        used.insert(InputKind::Q);
                    }
                    _ => {}
                }
            }
        }
        used
    }

    /// Operation counts of the live nodes of `outputs`.
    pub fn op_counts(&self, outputs: &[NodeId]) -> OpCounts {
        let live = self.live(outputs);
        let mut c = OpCounts::default();
        let mut trig = BTreeSet::new();
        for (id, node) in self.nodes().iter().enumerate() {
            if !live[id] {
                continue;
            }
            match *node {
                Node::Const(_) | Node::Input(..) => {}
                Node::Sin(i) | Node::Cos(i) => {
                    trig.insert(i);
                }
                Node::Add(..) | Node::Sub(..) => c.add += 1,
                Node::Mul(..) => c.mul += 1,
                Node::Div(..) => c.div += 1,
                Node::Neg(_) => c.neg += 1,
            }
        }
        c.sin_cos = trig.len();
        c
    }

    /// Dead-node removal: a new graph holding only what `outputs` need (constants 0 and 1
    /// always), in the same relative order, and the outputs' ids in it.
    pub fn compact(&self, outputs: &[NodeId]) -> (Graph, Vec<NodeId>) {
        let live = self.live(outputs);
        let mut g = Graph::new();
        let mut map = vec![Graph::ZERO; self.len()];
        for (id, node) in self.nodes().iter().enumerate() {
            if live[id] {
                map[id] = g.rebuild(*node, |c| map[c.index()]);
            }
        }
        let outs = outputs.iter().map(|o| map[o.index()]).collect();
        (g, outs)
    }

    /// Evaluates `outputs` at numeric `inputs` (only live nodes are computed).
    pub fn eval(&self, outputs: &[NodeId], inputs: &InputValues) -> Vec<f64> {
        let live = self.live(outputs);
        let mut val = vec![0.0f64; self.len()];
        for (id, node) in self.nodes().iter().enumerate() {
            if !live[id] {
                continue;
            }
            let v = |a: NodeId| val[a.index()];
            val[id] = match *node {
                Node::Const(x) => x,
                Node::Input(k, i) => inputs.get(k, i as usize),
                Node::Sin(i) => inputs.get(InputKind::Q, i as usize).sin(),
                Node::Cos(i) => inputs.get(InputKind::Q, i as usize).cos(),
                Node::Add(a, b) => v(a) + v(b),
                Node::Sub(a, b) => v(a) - v(b),
                Node::Mul(a, b) => v(a) * v(b),
                Node::Div(a, b) => v(a) / v(b),
                Node::Neg(a) => -v(a),
            };
        }
        outputs.iter().map(|o| val[o.index()]).collect()
    }

    /// Symbolic derivatives `∂ outputs / ∂ kind[index]`, added to this graph (memoised over
    /// the shared subexpressions: each live node is differentiated once).
    pub fn derivative(&mut self, outputs: &[NodeId], kind: InputKind, index: usize) -> Vec<NodeId> {
        let live = self.live(outputs);
        let n = live.len();
        let mut d = vec![Graph::ZERO; n];
        for id in 0..n {
            if !live[id] {
                continue;
            }
            let node = self.nodes()[id];
            let da = |a: NodeId| d[a.index()];
            d[id] = match node {
                Node::Const(_) => Graph::ZERO,
                Node::Input(k, i) => {
                    if k == kind && i as usize == index {
                        Graph::ONE
                    } else {
                        Graph::ZERO
                    }
                }
                Node::Sin(i) => {
                    if kind == InputKind::Q && i as usize == index {
                        self.cos_q(index)
                    } else {
                        Graph::ZERO
                    }
                }
                Node::Cos(i) => {
                    if kind == InputKind::Q && i as usize == index {
                        let s = self.sin_q(index);
                        self.neg(s)
                    } else {
                        Graph::ZERO
                    }
                }
                Node::Add(a, b) => self.add(da(a), da(b)),
                Node::Sub(a, b) => self.sub(da(a), da(b)),
                Node::Mul(a, b) => {
                    let x = self.mul(da(a), b);
                    let y = self.mul(a, da(b));
                    self.add(x, y)
                }
                Node::Div(a, b) => {
                    // (a/b)' = (a' − (a/b) b') / b
                    let q = NodeId(id as u32);
                    let t = self.mul(q, da(b));
                    let num = self.sub(da(a), t);
                    self.div(num, b)
                }
                Node::Neg(a) => self.neg(da(a)),
            };
        }
        outputs.iter().map(|o| d[o.index()]).collect()
    }
}
