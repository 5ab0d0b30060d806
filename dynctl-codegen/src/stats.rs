//! Operation counts of the traced functions (`dynctl-codegen stats`).

use crate::sym::OpCounts;
use crate::trace::{trace, FunctionSet};
use dynctl_runtime::Error;
use dynctl_runtime::Model;
use std::fmt::Write;

/// One row of an [`OpTable`].
#[derive(Clone, Debug, PartialEq)]
pub struct OpRow {
    /// The function's name.
    pub function: &'static str,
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
    /// Degrees of freedom.
    pub dof: usize,
    /// The tip frame's name.
    pub tip: String,
    /// Nodes in the shared graph after dead-node removal.
    pub graph_nodes: usize,
    /// One row per function, in [`Function::ALL`](dynctl_runtime::Function::ALL) order.
    pub rows: Vec<OpRow>,
}

/// Traces `model` for the tip frame `tip` (`None`: the model's default tip) and counts the
/// operations of every function.
pub fn op_table(model: &Model, tip: Option<usize>) -> Result<OpTable, Error> {
    let set = trace(model, tip.unwrap_or_else(|| model.default_tip()))?;
    Ok(table_of(&set))
}

/// The operation counts of an already traced [`FunctionSet`].
pub fn table_of(set: &FunctionSet) -> OpTable {
    OpTable {
        robot: set.robot.clone(),
        dof: set.dof,
        tip: set.tip_name.clone(),
        graph_nodes: set.graph.len(),
        rows: set
            .functions
            .iter()
            .map(|f| OpRow {
                function: f.name,
                counts: set.op_counts(f),
                method: f.method.map(|m| m.name()),
            })
            .collect(),
    }
}

impl OpTable {
    /// A plain-text table, one line per function. `add` counts additions, subtractions and
    /// negations (as the `@generated` stamp does); `neg` is how many of them are negations.
    pub fn render_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "{} ({} DoF, tip `{}`)", self.robot, self.dof, self.tip);
        let _ = writeln!(
            s,
            "{:<20} {:>8} {:>8} {:>6} {:>6} {:>7}  method",
            "function", "add", "mul", "div", "neg", "sin_cos"
        );
        for r in &self.rows {
            let c = r.counts;
            let _ = writeln!(
                s,
                "{:<20} {:>8} {:>8} {:>6} {:>6} {:>7}  {}",
                r.function,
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
    /// also carry `"method"`).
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
                r.function,
                c.adds(),
                c.mul,
                c.div,
                c.neg,
                c.sin_cos
            );
            if let Some(m) = r.method {
                let _ = write!(s, ", \"method\": \"{m}\"");
            }
            s.push('}');
        }
        s.push_str("\n}\n");
        s
    }
}
