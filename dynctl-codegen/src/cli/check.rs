//! `dynctl-codegen check ROBOT`: validates a description and prints what the model holds;
//! `check --all DIR`: one line per description found under a directory.

use super::triage;
use dynctl_codegen::{Constraint, Model};
use dynctl_runtime::{JointKind, Root};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `check`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The robot description: URDF, xacro or MJCF (`.urdf`, `.xml`, `.mjcf`: MJCF when the
    /// root element is `<mujoco>`, xacro when it declares the xacro namespace; `.xacro`) or
    /// `.yaml`/`.yml` (otherwise by content).
    #[arg(required_unless_present = "all", conflicts_with = "all")]
    pub robot: Option<PathBuf>,
    /// Check every description under this directory (recursively: `.urdf`, `.yaml`, `.yml`
    /// and `.xacro` files, `.xml` and `.mjcf` files whose root is `<robot>` or `<mujoco>`;
    /// xacro expanded with `--xacro-arg`, `--package` and its arguments' defaults) and print one line each: DOF, default tip
    /// (fixed base) or nq, nv (free-flying base), frame count, total mass, accepted or refused
    /// and why (for xacro, the argument or package missing); xacro macro libraries and SDF
    /// files are listed as skipped, with why. The summary counts each format.
    #[arg(long, value_name = "DIR")]
    pub all: Option<PathBuf>,
    /// How the description is read.
    #[command(flatten)]
    pub parse: super::ParseArgs,
}

/// Loads the description (or every one under `--all`) and prints the report on stdout;
/// warnings go to stderr.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    if let Some(dir) = &args.all {
        super::print_out(&triage::report(dir, &args.parse)?)?;
        return Ok(());
    }
    let Some(robot) = &args.robot else {
        return Err("give a description or --all DIR".into());
    };
    let parsed = args.parse.load(robot)?;
    super::print_warnings(&parsed.warnings);
    let mut out = report(&parsed.model);
    out.push_str(&constraints(&parsed.constraints));
    super::print_out(&out)?;
    Ok(())
}

/// The equality constraints of an MJCF description, which the model (a tree) does not hold:
/// listed for the constrained dynamics to come; nothing when there are none.
fn constraints(list: &[Constraint]) -> String {
    let mut out = String::new();
    if !list.is_empty() {
        let _ = writeln!(
            out,
            "equality constraints (read, not part of the model's dynamics):"
        );
        for c in list {
            let _ = writeln!(out, "  {c}");
        }
    }
    out
}

/// Formats a number without a negative zero.
fn num(x: f64) -> String {
    format!("{}", x + 0.0)
}

/// Significant digits of the masses `check` prints: what descriptions' masses carry (10 g on
/// a 10 kg link, 0.1 g on a 100 g one), without the round-off a lumped sum adds
/// (`2.4000000000000004`).
pub const MASS_DIGITS: usize = 4;

/// `x` rounded to `digits` significant digits, trailing zeros dropped (`2.4`, `0.01235`,
/// `43.82`, `12350`).
pub fn significant(x: f64, digits: usize) -> String {
    // Rounded in scientific notation, then printed as the shortest decimal that reads back.
    let rounded = format!("{x:.*e}", digits.saturating_sub(1));
    num(rounded.parse().unwrap_or(x))
}

/// Left-aligned columns, two spaces apart, each line indented by two spaces.
fn table(rows: &[Vec<String>]) -> String {
    let cols = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..cols)
        .map(|c| {
            rows.iter()
                .filter_map(|r| r.get(c))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = String::new();
    for r in rows {
        let mut line = String::from(" ");
        for (c, cell) in r.iter().enumerate() {
            let pad = widths[c].saturating_sub(cell.chars().count());
            line.push(' ');
            line.push_str(cell);
            if c + 1 < r.len() {
                line.push_str(&" ".repeat(pad + 1));
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// The text `check` prints for a model.
pub fn report(model: &Model) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "robot: {}", model.name);
    let _ = writeln!(out, "base: {}", model.base);
    if let Root::FreeFlyer { inertia } = &model.root {
        let _ = writeln!(
            out,
            "root: free-flyer (base mass {} kg; nq = {}, nv = {})",
            significant(inertia.mass, MASS_DIGITS),
            model.nq(),
            model.nv()
        );
    }
    let _ = writeln!(out, "dof: {}", model.dof());
    let g = model.gravity.map(num);
    let _ = writeln!(out, "gravity: [{}]", g.join(", "));

    let _ = writeln!(out, "joints (depth-first order):");
    let mut rows = vec![["#", "name", "kind", "parent", "axis"]
        .map(String::from)
        .to_vec()];
    for (i, j) in model.joints.iter().enumerate() {
        let parent = match j.parent {
            Some(p) => model.joints[p].name.clone(),
            None => format!("({})", model.base),
        };
        let kind = match j.kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        };
        let mut row = vec![i.to_string(), j.name.clone(), kind.into(), parent];
        row.push(format!("[{}]", j.axis.map(num).join(", ")));
        if let Some(m) = &j.mimic {
            row.push(format!(
                "mimics {} ×{} {:+}",
                m.joint,
                num(m.multiplier),
                m.offset + 0.0
            ));
        }
        rows.push(row);
    }
    out.push_str(&table(&rows));

    let _ = writeln!(out, "links (moving bodies, fixed children lumped in):");
    let mut rows = vec![["#", "name", "mass [kg]"].map(String::from).to_vec()];
    for (i, j) in model.joints.iter().enumerate() {
        rows.push(vec![
            i.to_string(),
            j.body.clone(),
            significant(j.inertia.mass, MASS_DIGITS),
        ]);
    }
    out.push_str(&table(&rows));

    // A floating model has frames, not a tip: no default is marked.
    let tip = (!model.is_floating()).then(|| model.default_tip());
    let _ = match tip {
        Some(_) => writeln!(out, "tip candidates (frames):"),
        None => writeln!(
            out,
            "frames (a free-flying base has no default tip: name frames with --frame):"
        ),
    };
    let mut rows = vec![["name", "on body"].map(String::from).to_vec()];
    for (k, f) in model.frames.iter().enumerate() {
        let body = match f.body {
            Some(b) => model.joints[b].body.clone(),
            None => format!("({})", model.base),
        };
        let mut row = vec![f.name.clone(), body];
        if Some(k) == tip {
            row.push("<- default tip".into());
        }
        rows.push(row);
    }
    out.push_str(&table(&rows));
    out
}
