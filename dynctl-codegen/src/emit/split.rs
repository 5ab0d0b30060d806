//! The splitting plan: a function with more than [`PIECE_STATEMENTS`] named nodes becomes
//! `#[inline(never)]` pieces, called in order, over workspace arrays (`w`, `w1`, …, at most
//! [`WORKSPACE_CHUNK`] slots each) for the values one piece computes and a later one uses.
//! Each cut goes where the fewest values cross it, and the pieces write the entries of the
//! result matrices themselves (no slot, no copy afterwards).

use super::assemble::{matrix_results, zero_matrix, Written};
use super::plan::Plan;
use super::print::{expr, slot, workspace, Place, WORKSPACE_CHUNK};
use super::sin_cos_array;
use crate::sym::{Graph, Node, NodeId};
use crate::trace::TracedFunction;
use dynctl_runtime::registry::Dims;
use std::collections::{BTreeMap, BTreeSet};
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
    /// Per node, the entries of the result matrices it is (`(local, index)`): the piece that
    /// names it writes them.
    direct: BTreeMap<NodeId, Vec<(String, usize)>>,
}

impl<'a> Split<'a> {
    /// Named nodes in the pieces of [`cuts`]; a node used outside the piece that
    /// defines it, or an output outside the result matrices (`results`: the local of each part
    /// of `f`, [`matrix_results`]), gets a slot.
    fn new(g: &Graph, plan: &'a Plan, f: &TracedFunction, results: &[Option<String>]) -> Self {
        let mut chunks: Vec<&[NodeId]> = Vec::new();
        let mut start = 0;
        for end in cuts(g, plan) {
            chunks.push(&plan.named[start..end]);
            start = end;
        }
        let mut piece_of = vec![usize::MAX; g.len()];
        for (p, chunk) in chunks.iter().enumerate() {
            for &id in *chunk {
                piece_of[id.index()] = p;
            }
        }
        let mut needs_slot = vec![false; g.len()];
        let mut direct: BTreeMap<NodeId, Vec<(String, usize)>> = BTreeMap::new();
        for (part, var) in f.parts.iter().zip(results) {
            let entries = f.outputs[part.range()].iter();
            for (i, &id) in entries.enumerate() {
                match var {
                    _ if g.node(id).is_leaf() => {}
                    Some(var) => direct.entry(id).or_default().push((var.clone(), i)),
                    None => needs_slot[id.index()] = true,
                }
            }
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
            direct,
        }
    }
}

/// The fewest statements a piece holds (but the last), as a share of [`PIECE_STATEMENTS`]:
/// within that window each cut goes where the fewest values cross it.
const MIN_PIECE_SHARE: (usize, usize) = (2, 3);

/// Where the pieces of `plan` end (indices into `plan.named`, the last its length): each piece
/// at most [`PIECE_STATEMENTS`] statements and at least [`MIN_PIECE_SHARE`] of that, cut where
/// the fewest named values are defined before and used after the cut (each needs a workspace
/// slot, a store and a load).
fn cuts(g: &Graph, plan: &Plan) -> Vec<usize> {
    let len = plan.named.len();
    let mut position = vec![usize::MAX; g.len()];
    for (k, &id) in plan.named.iter().enumerate() {
        position[id.index()] = k;
    }
    // crossing[c]: values live across the cut before statement c (defined before, used at or
    // after), by a difference array over each value's [definition + 1, last use]
    let mut last_use = position.clone();
    for (k, &id) in plan.named.iter().enumerate() {
        visit_named_operands(g, id, &position, &mut |op| last_use[op.index()] = k);
    }
    let mut delta = vec![0i64; len + 2];
    for &id in &plan.named {
        let (def, last) = (position[id.index()], last_use[id.index()]);
        if last > def {
            delta[def + 1] += 1;
            delta[last + 1] -= 1;
        }
    }
    let crossing: Vec<i64> = delta
        .iter()
        .scan(0, |live, d| {
            *live += d;
            Some(*live)
        })
        .collect();
    let min_piece = PIECE_STATEMENTS * MIN_PIECE_SHARE.0 / MIN_PIECE_SHARE.1;
    let mut ends = Vec::new();
    let mut start = 0;
    while len - start > PIECE_STATEMENTS {
        // the first of the least crossed cuts in the window
        let window = start + min_piece..=start + PIECE_STATEMENTS;
        let end = window
            .min_by_key(|&c| crossing[c])
            .unwrap_or(start + PIECE_STATEMENTS);
        ends.push(end);
        start = end;
    }
    ends.push(len);
    ends
}

/// Prints the split body of `f` into `out` (the calls) and its pieces into `pieces`;
/// `places` ends with every output's place. The pieces take the function's arguments with
/// their lengths for a model of `dims` (NQ for `q`, NV for the velocities, P for π), the
/// workspace, and the result matrices, into which they write the outputs they compute (no
/// workspace slot, no copy afterwards). Returns what they wrote.
pub(super) fn print_split(
    g: &Graph,
    f: &TracedFunction,
    plan: &Plan,
    places: &mut [Place],
    (type_name, rt, dims): (&str, &str, &Dims),
    out: &mut String,
    pieces: &mut String,
) -> Written {
    let results = matrix_results(f);
    let split = Split::new(g, plan, f, &results);
    let n_slots = split.slots;
    let arg = |k: &crate::sym::InputKind| k.name();
    let mut args: Vec<String> = f
        .inputs
        .iter()
        .map(|k| format!("{}: &{rt}::nalgebra::SVector<T, {}>", arg(k), k.len(dims)))
        .collect();
    let mut call_args: Vec<String> = f.inputs.iter().map(|k| arg(k).to_string()).collect();
    call_args.push("&sc".to_string());
    args.push(format!("sc: &[(T, T); {}]", dims.nq));
    // the workspace: arrays of at most WORKSPACE_CHUNK slots (at least one)
    let arrays = n_slots.div_ceil(WORKSPACE_CHUNK).max(1);
    let mut workspace_lets = String::new();
    for k in 0..arrays {
        let (name, len) = (
            workspace(k),
            (n_slots - k * WORKSPACE_CHUNK).min(WORKSPACE_CHUNK),
        );
        let _ = writeln!(
            workspace_lets,
            "let mut {name} = [<T as {rt}::Real>::zero(); {len}];"
        );
        call_args.push(format!("&mut {name}"));
        args.push(format!("{name}: &mut [T; {len}]"));
    }
    let mut written = Written {
        declared: BTreeSet::new(),
        outputs: vec![false; f.outputs.len()],
    };
    for (part, var) in f.parts.iter().zip(&results) {
        let Some(var) = var else { continue };
        let (rows, cols) = (part.block.rows, part.block.cols);
        let ty = format!("{rt}::nalgebra::SMatrix<T, {rows}, {cols}>");
        out.push_str(&zero_matrix(rt, var, rows, cols));
        args.push(format!("{var}: &mut {ty}"));
        call_args.push(format!("&mut {var}"));
        written.declared.insert(var.clone());
        for (i, &id) in f.outputs[part.range()].iter().enumerate() {
            written.outputs[part.offset + i] = split.direct.contains_key(&id);
        }
    }
    out.push_str(&workspace_lets);
    // sin/cos once for the whole function, handed to every piece; `sc[i]` is the sine and
    // cosine of `q[i]` (the `Sin(i)`/`Cos(i)` leaves index the whole `q`).
    let nq = dims.nq;
    let _ = writeln!(out, "let mut sc = [(z, z); {nq}];");
    for (j, i) in sin_cos_array(out, &plan.sincos, rt) {
        let _ = writeln!(out, "sc[{i}] = (s[{j}], c[{j}]);");
    }
    for (p, chunk) in split.chunks.iter().enumerate() {
        let body = piece_body(g, chunk, plan, places, &split, rt);
        let fname = format!("{}_piece{}", f.code_name(), p);
        let _ = writeln!(
            pieces,
            "#[doc(hidden)]\n#[inline(never)]\n#[allow(clippy::all, clippy::pedantic, unused_variables)]\nfn {fname}<T: {rt}::Real>({}) {{\n{body}\n}}\n",
            args.join(", ")
        );
        let _ = writeln!(out, "{type_name}::{fname}({});", call_args.join(", "));
    }
    // Leaves used directly by outputs need their sin/cos here.
    for &o in &plan.is_output {
        if let Node::Sin(i) | Node::Cos(i) = g.node(o) {
            let _ = writeln!(out, "let (s{i}, c{i}) = sc[{i}];");
        }
    }
    written
}

/// The statements of one piece; afterwards later pieces see its slotted values through `w`.
fn piece_body(
    g: &Graph,
    chunk: &[NodeId],
    plan: &Plan,
    places: &mut [Place],
    split: &Split<'_>,
    rt: &str,
) -> String {
    let mut body = String::new();
    let _ = writeln!(body, "let k = <T as {rt}::Real>::from_f64;");
    let _ = writeln!(body, "let fma = <T as {rt}::Real>::mul_add;");
    let piece_sincos: BTreeSet<u32> = chunk
        .iter()
        .flat_map(|&id| leaves_of(g, id, &split.piece_of))
        .collect();
    for &i in &piece_sincos {
        let _ = writeln!(body, "let (s{i}, c{i}) = sc[{i}];");
    }
    for &id in chunk {
        let e = expr(g, id, places, &plan.fuse, true);
        let _ = writeln!(body, "let x{} = {e};", id.0);
        if let Some(k) = split.slot_of[id.index()] {
            let _ = writeln!(body, "{} = x{};", slot(k), id.0);
        }
        for (var, i) in split.direct.get(&id).into_iter().flatten() {
            let _ = writeln!(body, "{var}[{i}] = x{};", id.0);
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
    use crate::emit::RUNTIME as RT;
    use crate::sym::{InputKind, Recorder, Sym};
    use dynctl_runtime::registry::Function;
    use dynctl_runtime::Real;

    /// The sizes of a model of two joints with `nq` positions, `nv` velocities and `params`
    /// inertial parameters.
    fn two_joints(nq: usize, nv: usize, params: usize) -> Dims {
        Dims {
            dof: 2,
            nq,
            nv,
            params,
            base: 0,
            frames: 0,
        }
    }

    /// `mass_matrix_with` traced to these `outputs` in these `parts`.
    fn mass_matrix_with(outputs: Vec<NodeId>, parts: Vec<crate::trace::Part>) -> TracedFunction {
        TracedFunction {
            function: Function::MassMatrixWith,
            name: "mass_matrix_with",
            inputs: &[InputKind::Q, InputKind::Params],
            outputs,
            parts,
            method: None,
            candidates: Vec::new(),
            frame: None,
        }
    }

    /// A function of `q` (9 entries, as a floating base with two joints has) and π (30) long
    /// enough to be split: the pieces take each argument with its own length, and the sines
    /// and cosines of `q[7]`, `q[8]` (the joints) by their index in `q`.
    #[test]
    fn pieces_take_each_argument_with_its_length() {
        let dims = two_joints(9, 8, 30);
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
        let f = mass_matrix_with(outputs, Vec::new());
        let plan = Plan::new(&g, &f.outputs);
        assert!(plan.named.len() > PIECE_STATEMENTS);
        let mut places = vec![Place::Inline; g.len()];
        let (mut out, mut pieces) = (String::new(), String::new());
        print_split(
            &g,
            &f,
            &plan,
            &mut places,
            ("Robot", RT, &dims),
            &mut out,
            &mut pieces,
        );
        let piece0 = format!(
            "fn mass_matrix_with_piece0<T: {RT}::Real>(q: &{RT}::nalgebra::SVector<T, 9>, \
             pi: &{RT}::nalgebra::SVector<T, 30>, sc: &[(T, T); 9], w: &mut [T; "
        );
        assert!(pieces.contains(&piece0), "{}", &pieces[..400]);
        assert!(pieces.contains("mass_matrix_with_piece1"));
        assert!(out.contains("let mut sc = [(z, z); 9];"), "{out}");
        assert!(out.contains("a[0] = q[7];") && out.contains("a[1] = q[8];"));
        assert!(out.contains("sc[7] = (s[0], c[0]);") && out.contains("sc[8] = (s[1], c[1]);"));
        assert!(!out.contains("sc[0] ="), "{out}");
    }

    /// A split function's result matrix is written by the pieces that compute its entries: an
    /// entry computed in a piece has no workspace slot and is not assigned again afterwards;
    /// a leaf entry (an input) is assigned by the function itself, a zero not at all.
    #[test]
    fn pieces_write_the_result_matrix() {
        let dims = two_joints(2, 2, 20);
        let rec = Recorder::start();
        let q = rec.inputs(InputKind::Q, dims.nq);
        let pi = rec.inputs(InputKind::Params, dims.params);
        let mut x = q[0];
        for k in 0..PIECE_STATEMENTS + 100 {
            x = x * pi[k % dims.params] + x * q[1];
        }
        let outputs = rec.nodes(&[x, Sym::zero(), x, q[1]]);
        let g = rec.finish();
        let block = dynctl_runtime::registry::Block {
            name: "mass_matrix_with",
            rows: 2,
            cols: 2,
            layout: dynctl_runtime::registry::Layout::ColMajor,
            count: 1,
        };
        let part = crate::trace::Part { block, offset: 0 };
        let f = mass_matrix_with(outputs, vec![part]);
        let plan = Plan::new(&g, &f.outputs);
        let mut places = vec![Place::Inline; g.len()];
        let (mut out, mut pieces) = (String::new(), String::new());
        let ctx = ("Robot", RT, &dims);
        let written = print_split(&g, &f, &plan, &mut places, ctx, &mut out, &mut pieces);
        assert_eq!(written.outputs, [true, false, true, false]);
        let id = f.outputs[0].0;
        assert!(
            pieces.contains(&format!("out[0] = x{id};\nout[2] = x{id};")),
            "{pieces}"
        );
        assert!(pieces.contains(&format!("out: &mut {RT}::nalgebra::SMatrix<T, 2, 2>")));
        let declared =
            format!("let mut out: {RT}::nalgebra::SMatrix<T, 2, 2> = [[z; 2]; 2].into();");
        assert!(out.starts_with(&declared), "{out}");
        assert!(out.contains("&mut w, &mut out);"), "{out}");
        let result = super::super::assemble::assemble(&g, &f, &places, &plan.fuse, &written, RT);
        assert_eq!(result, "out[3] = q[1];\nout", "{result}");
    }
}
