//! The splitting plan: a function with more than [`PIECE_STATEMENTS`] named nodes becomes
//! `#[inline(never)]` pieces over a fixed-size workspace array `w`, called in order.

use super::plan::Plan;
use super::print::{expr, Place};
use super::{sin_cos_array, RT};
use crate::sym::{Graph, Node, NodeId};
use crate::trace::TracedFunction;
use dynctl_runtime::registry::Dims;
use std::collections::BTreeSet;
use std::fmt::Write;

/// The most statements one generated function (or piece) holds. rustc's debuginfo emission
/// recurses once per nested `let` scope: 3000 overflowed its stack in the test profile here,
/// 1500 compiles in every profile.
pub const PIECE_STATEMENTS: usize = 1500;

/// Which named node lives in which piece and which need a workspace slot.
struct Split<'a> {
    chunks: Vec<&'a [NodeId]>,
    /// The piece that names each node (`usize::MAX`: not named, printed inline).
    piece_of: Vec<usize>,
    slot_of: Vec<Option<usize>>,
    slots: usize,
}

impl<'a> Split<'a> {
    /// Named nodes in chunks of [`PIECE_STATEMENTS`]; a node used outside the piece that
    /// defines it (or an output) gets a slot.
    fn new(g: &Graph, plan: &'a Plan) -> Self {
        let chunks: Vec<&[NodeId]> = plan.named.chunks(PIECE_STATEMENTS).collect();
        let mut piece_of = vec![usize::MAX; g.len()];
        for (p, chunk) in chunks.iter().enumerate() {
            for &id in *chunk {
                piece_of[id.index()] = p;
            }
        }
        let mut needs_slot = vec![false; g.len()];
        for &id in &plan.is_output {
            needs_slot[id.index()] = !g.node(id).is_leaf();
        }
        // A node's inlined operands belong to the piece of their user; walk named nodes' trees.
        for (p, chunk) in chunks.iter().enumerate() {
            for &id in *chunk {
                visit_named_operands(g, id, &piece_of, &mut |op| {
                    if piece_of[op.index()] != p {
                        needs_slot[op.index()] = true;
                    }
                });
            }
        }
        let mut slots = 0;
        let mut slot_of = vec![None; g.len()];
        for &id in &plan.named {
            if needs_slot[id.index()] {
                slot_of[id.index()] = Some(slots);
                slots += 1;
            }
        }
        Split {
            chunks,
            piece_of,
            slot_of,
            slots,
        }
    }
}

/// Prints the split body of `f` into `out` (the calls) and its pieces into `pieces`;
/// `places` ends with every output's place. The pieces take the function's arguments with
/// their lengths for a model of `dims` (NQ for `q`, NV for the velocities, P for π).
pub(super) fn print_split(
    g: &Graph,
    f: &TracedFunction,
    plan: &Plan,
    places: &mut [Place],
    (type_name, dims): (&str, &Dims),
    out: &mut String,
    pieces: &mut String,
) {
    let split = Split::new(g, plan);
    let n_slots = split.slots;
    let arg = |k: &crate::sym::InputKind| k.name();
    let args: Vec<String> = f
        .inputs
        .iter()
        .map(|k| format!("{}: &{RT}::nalgebra::SVector<T, {}>", arg(k), k.len(dims)))
        .collect();
    let call_args: Vec<&str> = f.inputs.iter().map(arg).collect();
    let _ = writeln!(out, "let mut w = [<T as {RT}::Real>::zero(); {n_slots}];");
    // sin/cos once for the whole function, handed to every piece; `sc[i]` is the sine and
    // cosine of `q[i]` (the `Sin(i)`/`Cos(i)` leaves index the whole `q`).
    let nq = dims.nq;
    let _ = writeln!(out, "let mut sc = [(z, z); {nq}];");
    for (j, i) in sin_cos_array(out, &plan.sincos) {
        let _ = writeln!(out, "sc[{i}] = (s[{j}], c[{j}]);");
    }
    for (p, chunk) in split.chunks.iter().enumerate() {
        let body = piece_body(g, chunk, plan, places, &split);
        let fname = format!("{}_piece{}", f.code_name(), p);
        let _ = writeln!(
            pieces,
            "#[doc(hidden)]\n#[inline(never)]\n#[allow(clippy::all, clippy::pedantic, unused_variables)]\nfn {fname}<T: {RT}::Float>({}, sc: &[(T, T); {nq}], w: &mut [T; {n_slots}]) {{\n{body}\n}}\n",
            args.join(", ")
        );
        let _ = writeln!(
            out,
            "{type_name}::{fname}({}, &sc, &mut w);",
            call_args.join(", ")
        );
    }
    // Leaves used directly by outputs need their sin/cos here.
    for &o in &plan.is_output {
        if let Node::Sin(i) | Node::Cos(i) = g.node(o) {
            let _ = writeln!(out, "let (s{i}, c{i}) = sc[{i}];");
        }
    }
}

/// The statements of one piece; afterwards later pieces see its slotted values through `w`.
fn piece_body(
    g: &Graph,
    chunk: &[NodeId],
    plan: &Plan,
    places: &mut [Place],
    split: &Split<'_>,
) -> String {
    let mut body = String::new();
    let _ = writeln!(body, "let k = <T as {RT}::Real>::from_f64;");
    let _ = writeln!(body, "let fma = <T as {RT}::Real>::mul_add;");
    let piece_sincos: BTreeSet<u32> = chunk
        .iter()
        .flat_map(|&id| leaves_of(g, id, &split.piece_of))
        .collect();
    for &i in &piece_sincos {
        let _ = writeln!(body, "let (s{i}, c{i}) = sc[{i}];");
    }
    for &id in chunk {
        let e = expr(g, id, places, &plan.fuse, true);
        match split.slot_of[id.index()] {
            Some(slot) => {
                let _ = writeln!(body, "let x{} = {e};\nw[{slot}] = x{};", id.0, id.0);
            }
            None => {
                let _ = writeln!(body, "let x{} = {e};", id.0);
            }
        }
        places[id.index()] = Place::Local(format!("x{}", id.0));
    }
    for &id in chunk {
        if let Some(slot) = split.slot_of[id.index()] {
            places[id.index()] = Place::Slot(slot);
        }
    }
    body
}

/// Visits the named (non-inline) operands reachable from `id` through inlined nodes.
fn visit_named_operands(g: &Graph, id: NodeId, piece_of: &[usize], visit: &mut impl FnMut(NodeId)) {
    for op in g.node(id).operands() {
        if piece_of[op.index()] != usize::MAX {
            visit(op);
        } else {
            visit_named_operands(g, op, piece_of, visit);
        }
    }
}

/// The joints whose sin/cos appear in the inlined expression of `id`.
fn leaves_of(g: &Graph, id: NodeId, piece_of: &[usize]) -> Vec<u32> {
    let mut out = Vec::new();
    let mut stack = vec![id];
    while let Some(x) = stack.pop() {
        for op in g.node(x).operands() {
            match g.node(op) {
                Node::Sin(i) | Node::Cos(i) => out.push(i),
                _ if piece_of[op.index()] == usize::MAX => stack.push(op),
                _ => {}
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sym::{InputKind, Recorder};
    use dynctl_runtime::registry::Function;
    use dynctl_runtime::Real;

    /// A function of `q` (9 entries, as a floating base with two joints has) and π (30) long
    /// enough to be split: the pieces take each argument with its own length, and the sines
    /// and cosines of `q[7]`, `q[8]` (the joints) by their index in `q`.
    #[test]
    fn pieces_take_each_argument_with_its_length() {
        let dims = Dims {
            dof: 2,
            nq: 9,
            nv: 8,
            params: 30,
            base: 0,
            frames: 0,
        };
        let rec = Recorder::start();
        let q = rec.inputs(InputKind::Q, dims.nq);
        let pi = rec.inputs(InputKind::Params, dims.params);
        let mut x = q[3];
        for k in 0..PIECE_STATEMENTS + 100 {
            let (s, _) = q[7 + k % 2].sin_cos();
            // x is used twice, so every step is a named statement.
            x = x * s + x * pi[k % dims.params];
        }
        let outputs = rec.nodes(&[x]);
        let g = rec.finish();
        let f = TracedFunction {
            function: Function::MassMatrixWith,
            name: "mass_matrix_with",
            inputs: &[InputKind::Q, InputKind::Params],
            outputs,
            parts: Vec::new(),
            method: None,
            candidates: Vec::new(),
            frame: None,
        };
        let plan = Plan::new(&g, &f.outputs);
        assert!(plan.named.len() > PIECE_STATEMENTS);
        let mut places = vec![Place::Inline; g.len()];
        let (mut out, mut pieces) = (String::new(), String::new());
        print_split(
            &g,
            &f,
            &plan,
            &mut places,
            ("Robot", &dims),
            &mut out,
            &mut pieces,
        );
        let piece0 = format!(
            "fn mass_matrix_with_piece0<T: {RT}::Float>(q: &{RT}::nalgebra::SVector<T, 9>, \
             pi: &{RT}::nalgebra::SVector<T, 30>, sc: &[(T, T); 9], w: &mut [T; "
        );
        assert!(pieces.contains(&piece0), "{}", &pieces[..400]);
        assert!(pieces.contains("mass_matrix_with_piece1"));
        assert!(out.contains("let mut sc = [(z, z); 9];"), "{out}");
        assert!(out.contains("a[0] = q[7];") && out.contains("a[1] = q[8];"));
        assert!(out.contains("sc[7] = (s[0], c[0]);") && out.contains("sc[8] = (s[1], c[1]);"));
        assert!(!out.contains("sc[0] ="), "{out}");
    }
}
