//! The return value of a generated method, built from its output nodes as the registry's
//! [`Returns`] describes it.

use super::print::{expr, Place};
use crate::sym::{Graph, NodeId};
use crate::trace::TracedFunction;
use dynctl_runtime::registry::{Returns, Value};
use std::collections::BTreeSet;
use std::fmt::Write;

/// For each part of `f` (the blocks of [`TracedFunction::parts`]), the local its matrix is built
/// in when it is a whole result or field of [`Value::Matrix`] (`out`, or `v{k}` for field k);
/// `None` for the parts of poses and per-frame values.
pub(super) fn matrix_results(f: &TracedFunction) -> Vec<Option<String>> {
    let parts = |v: Value| match v {
        Value::Matrix(..) => 1,
        Value::Pose => 2,
        Value::PerFrame(inner) if *inner == Value::Pose => 2,
        Value::PerFrame(_) => 1,
    };
    let mut out = Vec::new();
    let mut push = |var: String, v: Value| match v {
        Value::Matrix(..) => out.push(Some(var)),
        v => out.extend(std::iter::repeat_n(None, parts(v))),
    };
    match f.function.spec().returns {
        Returns::One(v) => push("out".to_string(), v),
        Returns::Struct(_, fields) => {
            for (k, &(_, v)) in fields.iter().enumerate() {
                push(format!("v{k}"), v);
            }
        }
        Returns::Tuple(fields) => {
            for (k, &(_, v)) in fields.iter().enumerate() {
                push(format!("v{k}"), v);
            }
        }
    }
    out
}

/// What the pieces of a split function already did to its result: the matrices they write
/// into (declared, zeroed, before the pieces run) and which outputs they wrote.
#[derive(Default)]
pub(super) struct Written {
    /// The locals of [`matrix_results`] the function declares before its pieces.
    pub declared: BTreeSet<String>,
    /// Per output (index into [`TracedFunction::outputs`]): written by a piece.
    pub outputs: Vec<bool>,
}

/// Prints the statements that build `f`'s result, ending with the result expression; `written`
/// says what the pieces of a split function already wrote.
pub(super) fn assemble(
    g: &Graph,
    f: &TracedFunction,
    places: &[Place],
    fuse: &[Option<NodeId>],
    written: &Written,
    rt: &str,
) -> String {
    let mut a = Assembler {
        g,
        rt,
        outputs: &f.outputs,
        places,
        fuse,
        written,
        out: String::new(),
    };
    let mut parts = f.parts.iter();
    let mut value = |a: &mut Assembler<'_>, var: &str, v: Value| {
        let (inner, per_frame) = match v {
            Value::PerFrame(inner) => (*inner, true),
            v => (v, false),
        };
        let p = parts.next().expect("one part per matrix, two per pose");
        let rotation = (inner == Value::Pose).then(|| parts.next().expect("two parts per pose"));
        // The block's value `k` as the local `var`.
        let one = |a: &mut Assembler<'_>, var: &str, k: usize| match rotation {
            Some(r) => a.pose(var, p.value_offset(k), r.value_offset(k)),
            None => a.matrix(var, p.value_offset(k), p.block.rows, p.block.cols),
        };
        if !per_frame {
            return one(a, var, 0);
        }
        // One local per frame, `{var}_{k}`, then the array of them.
        let vars: Vec<String> = (0..p.block.count).map(|k| format!("{var}_{k}")).collect();
        for (k, name) in vars.iter().enumerate() {
            one(a, name, k);
        }
        let _ = writeln!(a.out, "let {var} = [{}];", vars.join(", "));
    };
    match f.function.spec().returns {
        Returns::One(v) => {
            let var = if v == Value::Pose { "pose" } else { "out" };
            value(&mut a, var, v);
            a.out.push_str(var);
        }
        Returns::Struct(name, fields) => {
            // Short locals `v0, v1, …` keep every statement on one line.
            let mut inits = Vec::new();
            for (k, &(field, v)) in fields.iter().enumerate() {
                value(&mut a, &format!("v{k}"), v);
                inits.push(format!("{field}: v{k}"));
            }
            let _ = write!(a.out, "{}::{name} {{ {} }}", a.rt, inits.join(", "));
        }
        Returns::Tuple(fields) => {
            let vars: Vec<String> = (0..fields.len()).map(|k| format!("v{k}")).collect();
            for (var, &(_, v)) in vars.iter().zip(fields.iter()) {
                value(&mut a, var, v);
            }
            let _ = write!(a.out, "({})", vars.join(", "));
        }
    }
    a.out
}

/// `let mut VAR: SMatrix<T, ROWS, COLS> = [[z; ROWS]; COLS].into();`: the zero matrix every
/// result is built in, its storage an array written at once. Not nalgebra's `from_element`,
/// which fills through an iterator of `Option<T>`: on a lane scalar (`F64x4`) that loop moves
/// each entry through the stack in overlapping unaligned halves (a store-forwarding stall per
/// entry), slower than the function it ends.
pub(super) fn zero_matrix(rt: &str, var: &str, rows: usize, cols: usize) -> String {
    format!("let mut {var}: {rt}::nalgebra::SMatrix<T, {rows}, {cols}> = [[z; {rows}]; {cols}].into();\n")
}

/// Prints `let` statements for the blocks of a result.
struct Assembler<'a> {
    g: &'a Graph,
    /// The runtime's path ([`EmitOptions::runtime`](super::EmitOptions::runtime)).
    rt: &'a str,
    outputs: &'a [NodeId],
    places: &'a [Place],
    fuse: &'a [Option<NodeId>],
    written: &'a Written,
    out: String,
}

impl Assembler<'_> {
    /// The value of output node `id` (`z` for a structural zero).
    fn val(&self, id: NodeId) -> String {
        if self.g.is_zero(id) {
            "z".to_string()
        } else {
            expr(self.g, id, self.places, self.fuse, false)
        }
    }

    /// A zero `rows`×`cols` matrix `VAR` ([`zero_matrix`]) and one assignment per nonzero entry
    /// of the block at `off` (indexed as `VAR[i]`, or `VAR[(row, col)]` when `rows_of` is
    /// given). A local the pieces already wrote into is not declared again, and what they wrote
    /// is not assigned again.
    fn fill(
        &mut self,
        var: &str,
        (rows, cols): (usize, usize),
        off: usize,
        rows_of: Option<usize>,
    ) {
        let len = rows * cols;
        if !self.written.declared.contains(var) {
            self.out.push_str(&zero_matrix(self.rt, var, rows, cols));
        }
        let written = self.written;
        let done = |i: usize| written.outputs.get(off + i).copied().unwrap_or(false);
        for (i, &id) in self.outputs[off..off + len].iter().enumerate() {
            if !self.g.is_zero(id) && !done(i) {
                let index = match rows_of {
                    Some(c) => format!("({}, {})", i / c, i % c),
                    None => i.to_string(),
                };
                let v = self.val(id);
                let _ = writeln!(self.out, "{var}[{index}] = {v};");
            }
        }
    }

    /// An `SMatrix` from the column-major block at `off`.
    fn matrix(&mut self, var: &str, off: usize, rows: usize, cols: usize) {
        self.fill(var, (rows, cols), off, None);
    }

    /// An `IsometryMatrix3` from the translation at `translation` and the row-major rotation
    /// at `rotation`.
    fn pose(&mut self, var: &str, translation: usize, rotation: usize) {
        self.fill("t", (3, 1), translation, None);
        self.fill("r", (3, 3), rotation, Some(3));
        let rt = self.rt;
        let _ = writeln!(
            self.out,
            "let {var} = {rt}::nalgebra::IsometryMatrix3 {{ rotation: \
             {rt}::nalgebra::Rotation3::from_matrix_unchecked(r), translation: t.into() }};"
        );
    }
}
