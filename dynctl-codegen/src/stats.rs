//! Operation counts of the traced functions (`dynctl-codegen stats`).

use crate::sym::OpCounts;
use crate::trace::{trace, trace_with, FunctionSet, TraceOptions};
use crate::Error;
use dynctl_runtime::registry::Group;
use dynctl_runtime::Model;
use std::fmt::Write;

/// One row of an [`OpTable`].
#[derive(Clone, Debug, PartialEq)]
pub struct OpRow {
    /// The function's name.
    pub function: &'static str,
    /// For a per-frame function, its frame: the index in the frames list and the frame's name
    /// (the generated function is `{function}_{index}`); `None` otherwise.
    pub frame: Option<(usize, String)>,
    /// Its operation counts.
    pub counts: OpCounts,
    /// The algorithm chosen, for functions with candidates.
    pub method: Option<&'static str>,
}

/// The operation counts of every traced function of one model and tip.
#[derive(Clone, Debug, PartialEq)]
pub struct OpTable {
    /// The model's name.
    pub robot: String,
    /// Degrees of freedom (the joints).
    pub dof: usize,
    /// `(NQ, NV)` of a model on a free-flying base; `None` for a fixed base.
    pub floating: Option<(usize, usize)>,
    /// The tip frame's name.
    pub tip: String,
    /// Nodes in the shared graph after dead-node removal.
    pub graph_nodes: usize,
    /// One row per function (per frame for the per-frame ones), in
    /// [`Function::ALL`](dynctl_runtime::Function::ALL) order.
    pub rows: Vec<OpRow>,
}

impl OpRow {
    /// The generated function's name: the function's, with `_{index}` for a frame's.
    pub fn code_name(&self) -> String {
        crate::naming::code_name(self.function, self.frame.as_ref().map(|f| f.0))
    }
}

/// Traces `model` for the tip frame `tip` (`None`: the model's default tip) and counts the
/// operations of every function.
pub fn op_table(model: &Model, tip: Option<usize>) -> Result<OpTable, Error> {
    let set = trace(model, tip.unwrap_or_else(|| model.default_tip()))?;
    Ok(table_of(&set))
}

/// [`op_table`] with the opt-in `groups` traced too (and their companions), and with
/// `frames` (indices into `model.frames`) the [`Group::Frames`] functions: each frame's, and
/// the fused `frames_dynamics_terms` over all of them.
pub fn op_table_with(
    model: &Model,
    tip: Option<usize>,
    groups: &[Group],
    frames: &[usize],
) -> Result<(OpTable, FunctionSet), Error> {
    let opts = TraceOptions::with_groups(groups, frames.to_vec());
    let set = trace_with(model, tip.unwrap_or_else(|| model.default_tip()), opts)?;
    Ok((table_of(&set), set))
}

/// The base parameters of a traced set (when a regressor group was traced): B, the rank
/// decision's gap and one line per base parameter, its combination of standard parameters
/// and nominal value.
pub fn base_parameters_text(set: &FunctionSet) -> String {
    let Some(data) = &set.parameters else {
        return String::new();
    };
    let base = &data.base;
    let nominal = base.apply(&data.pi);
    let (indep, dep) = base.rank_gap();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "base parameters: B = {} of P = {} (smallest independent residual {indep:.1e}, \
         largest dependent {dep:.1e})",
        base.count(),
        data.pi.len()
    );
    for (k, name) in base.names().iter().enumerate() {
        let _ = writeln!(s, "{k:>4}  {:>14.6e}  {name}", nominal[k]);
    }
    s
}

/// Every candidate algorithm of the functions that have several, with its operation counts
/// (the chosen one, of least cost, marked `*`).
pub fn candidates_text(set: &FunctionSet) -> String {
    let mut s = String::new();
    for f in set.functions.iter().filter(|f| !f.candidates.is_empty()) {
        let _ = write!(s, "{}:", f.name);
        for (m, c) in &f.candidates {
            let chosen = if f.method == Some(*m) { "*" } else { "" };
            let _ = write!(
                s,
                "  {}{chosen} {} add {} mul {} div",
                m.name(),
                c.adds(),
                c.mul,
                c.div
            );
        }
        s.push('\n');
    }
    s
}

/// The operation counts of an already traced [`FunctionSet`].
pub fn table_of(set: &FunctionSet) -> OpTable {
    OpTable {
        robot: set.robot.clone(),
        dof: set.dof,
        floating: set.dims.is_floating().then_some((set.dims.nq, set.dims.nv)),
        tip: set.tip_name.clone(),
        graph_nodes: set.graph.len(),
        rows: set
            .functions
            .iter()
            .map(|f| OpRow {
                function: f.name,
                frame: f.frame.map(|k| (k, set.frames[k].1.clone())),
                counts: set.op_counts(f),
                method: f.method.map(|m| m.name()),
            })
            .collect(),
    }
}

impl OpTable {
    /// A plain-text table, one line per function (and frame). `add` counts additions,
    /// subtractions and negations (as the `@generated` stamp does); `neg` is how many of them
    /// are negations. With frames, a `frame` column after the function names each row's.
    pub fn render_text(&self) -> String {
        let mut s = String::new();
        let base = match self.floating {
            Some((nq, nv)) => format!(" on a free-flying base: nq = {nq}, nv = {nv}"),
            None => String::new(),
        };
        let _ = writeln!(
            s,
            "{} ({} DoF{base}, tip `{}`)",
            self.robot, self.dof, self.tip
        );
        // The name column fits the longest name, at least the 24 of `base_regressor_reference`.
        let w = self
            .rows
            .iter()
            .map(|r| r.function.len())
            .fold(24, usize::max);
        let frame = |r: Option<&OpRow>| frame_cell(&self.rows, r);
        let _ = writeln!(
            s,
            "{:<w$} {}{:>8} {:>8} {:>6} {:>6} {:>7}  method",
            "function",
            frame(None),
            "add",
            "mul",
            "div",
            "neg",
            "sin_cos"
        );
        for r in &self.rows {
            let c = r.counts;
            let _ = writeln!(
                s,
                "{:<w$} {}{:>8} {:>8} {:>6} {:>6} {:>7}  {}",
                r.function,
                frame(Some(r)),
                c.adds(),
                c.mul,
                c.div,
                c.neg,
                c.sin_cos,
                r.method.unwrap_or("")
            );
        }
        s
    }

    /// A JSON object keyed by function name:
    /// `{NAME: {"add": …, "mul": …, "div": …, "neg": …, "sin_cos": …}, …}`
    /// (`add` as in [`render_text`](Self::render_text); functions with candidate algorithms
    /// also carry `"method"`; a frame's function is keyed by its generated name,
    /// [`OpRow::code_name`], and carries `"frame"`).
    pub fn render_json(&self) -> String {
        let mut s = String::from("{");
        for (k, r) in self.rows.iter().enumerate() {
            let c = r.counts;
            if k > 0 {
                s.push(',');
            }
            let _ = write!(
                s,
                "\n  \"{}\": {{\"add\": {}, \"mul\": {}, \"div\": {}, \"neg\": {}, \
                 \"sin_cos\": {}",
                r.code_name(),
                c.adds(),
                c.mul,
                c.div,
                c.neg,
                c.sin_cos
            );
            if let Some(m) = r.method {
                let _ = write!(s, ", \"method\": \"{m}\"");
            }
            if let Some((_, frame)) = &r.frame {
                let _ = write!(s, ", \"frame\": {frame:?}");
            }
            s.push('}');
        }
        s.push_str("\n}\n");
        s
    }
}

/// The `frame` cell of `row` (the header for `None`), padded to the longest frame name and
/// followed by a space; empty when no row has a frame, so a table without frames is unchanged.
fn frame_cell(rows: &[OpRow], row: Option<&OpRow>) -> String {
    let names = rows
        .iter()
        .filter_map(|r| r.frame.as_ref().map(|f| f.1.len()));
    let Some(w) = names.max().map(|w| w.max("frame".len())) else {
        return String::new();
    };
    let cell = match row {
        None => "frame",
        Some(r) => r.frame.as_ref().map_or("", |f| f.1.as_str()),
    };
    format!("{cell:<w$} ")
}
