//! `check --all DIR`: every description under a directory, one line each, so a collection of
//! robots can be triaged in one command.

use super::check::{significant, MASS_DIGITS};
use dynctl_codegen::{load_model_with, Model, ParseOptions};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// What `check --all` does with a file it found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Found {
    /// A URDF or YAML description: loaded and reported.
    Check(PathBuf),
    /// A robot description `check --all` does not read (yet), and why: listed as skipped.
    Skip(PathBuf, &'static str),
}

/// Why a `.xacro` file is skipped.
pub const XACRO: &str = "xacro, not expanded by check --all yet";
/// Why an `.xml` file whose root element is `<mujoco>` is skipped.
pub const MJCF: &str = "MJCF";
/// Why an `.xml` or `.sdf` file whose root element is `<sdf>` is skipped.
pub const SDF: &str = "SDF, not read by dynctl";

/// The files under `dir` (recursively, sorted) `check --all` reports on: `.urdf`, `.yaml` and
/// `.yml` to check, an `.xml` whose root element is `<robot>` (URDF) too; `.xacro` files and
/// `.xml` / `.sdf` files whose root is `<mujoco>` or `<sdf>` to list as skipped. Other `.xml`
/// files (ROS `package.xml`, launch files) are no robot description and are left out.
pub fn descriptions(dir: &Path) -> std::io::Result<Vec<Found>> {
    let mut found = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(d) = pending.pop() {
        for entry in std::fs::read_dir(&d)? {
            let path = entry?.path();
            if path.is_dir() {
                pending.push(path);
            } else if let Some(f) = classify(path) {
                found.push(f);
            }
        }
    }
    found.sort_by(|a, b| a.path().cmp(b.path()));
    Ok(found)
}

impl Found {
    /// The file.
    pub fn path(&self) -> &Path {
        match self {
            Found::Check(p) | Found::Skip(p, _) => p,
        }
    }
}

/// What to do with `path`, by its extension and, for XML, its root element.
fn classify(path: PathBuf) -> Option<Found> {
    let ext = path.extension().and_then(|e| e.to_str());
    match ext.map(str::to_ascii_lowercase).as_deref() {
        Some("urdf" | "yaml" | "yml") => Some(Found::Check(path)),
        Some("xacro") => Some(Found::Skip(path, XACRO)),
        Some("xml" | "sdf") => {
            let text = std::fs::read_to_string(&path).ok()?;
            match root_element(&text)? {
                "robot" => Some(Found::Check(path)),
                "mujoco" => Some(Found::Skip(path, MJCF)),
                "sdf" => Some(Found::Skip(path, SDF)),
                _ => None,
            }
        }
        _ => None,
    }
}

/// The name of the first element of an XML text, after the declaration, comments, processing
/// instructions and a doctype; `None` when the text does not start with one.
fn root_element(text: &str) -> Option<&str> {
    let mut rest = text.trim_start_matches('\u{feff}').trim_start();
    loop {
        rest = if let Some(r) = rest.strip_prefix("<!--") {
            &r[r.find("-->")? + 3..]
        } else if rest.starts_with("<?") || rest.starts_with("<!") {
            &rest[rest.find('>')? + 1..]
        } else {
            let r = rest.strip_prefix('<')?;
            let end = r
                .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
                .unwrap_or(r.len());
            // A namespace prefix (`<x:robot>`) names the same element.
            let name = &r[..end];
            return Some(name.rsplit(':').next().unwrap_or(name));
        }
        .trim_start();
    }
}

/// The model's moving mass: the bodies' and, on a free-flying base, the base's (a fixed base
/// and what is fixed to it do not move and are not part of the model).
fn total_mass(m: &Model) -> f64 {
    let base = match &m.root {
        dynctl_runtime::Root::FreeFlyer { inertia } => inertia.mass,
        dynctl_runtime::Root::Fixed => 0.0,
    };
    m.joints.iter().map(|j| j.inertia.mass).sum::<f64>() + base
}

/// The report of an accepted model: DOF, the default tip (on a fixed base; a free-flying
/// model has frames, not a tip), frame count and moving mass.
fn accepted_line(m: &Model) -> String {
    let shape = match m.is_floating() {
        true => format!("free-flying base, nq {} nv {}", m.nq(), m.nv()),
        false => format!("tip {}", m.frames[m.default_tip()].name),
    };
    format!(
        "accepted  dof {}  {shape} ({} frames)  moving mass {} kg",
        m.dof(),
        m.frames.len(),
        significant(total_mass(m), MASS_DIGITS)
    )
}

/// One line per file (path relative to `dir`): `accepted  dof N  tip T (F frames)  moving mass
/// M kg`
/// (with the count of warnings when `options` let something through), `refused   WHY` or
/// `skipped   WHY` (xacro, MJCF, SDF), then a summary line.
pub fn report(dir: &Path, options: ParseOptions) -> Result<String, Box<dyn std::error::Error>> {
    let files = descriptions(dir).map_err(|e| format!("{}: cannot list: {e}", dir.display()))?;
    if files.is_empty() {
        return Err(format!(
            "{}: no .urdf, .yaml, .yml, .xacro or XML robot files",
            dir.display()
        )
        .into());
    }
    let width = files
        .iter()
        .map(|f| relative(dir, f.path()).chars().count())
        .max()
        .unwrap_or(0);
    let mut out = String::new();
    let (mut accepted, mut skipped) = (0, Vec::new());
    for found in &files {
        let _ = write!(out, "{:<width$}  ", relative(dir, found.path()));
        let file = match found {
            Found::Skip(_, why) => {
                skipped.push(*why);
                let _ = writeln!(out, "skipped   {why}");
                continue;
            }
            Found::Check(file) => file,
        };
        match load_model_with(file, options) {
            Ok(parsed) => {
                accepted += 1;
                out.push_str(&accepted_line(&parsed.model));
                if !parsed.warnings.is_empty() {
                    let _ = write!(out, "  {} warning(s):", parsed.warnings.len());
                    for w in &parsed.warnings {
                        let _ = write!(out, " [{}]", w.detail());
                    }
                }
                out.push('\n');
            }
            Err(e) => {
                let _ = writeln!(out, "refused   {}", e.detail());
            }
        }
    }
    let checked = files.len() - skipped.len();
    let _ = write!(
        out,
        "{accepted} of {checked} descriptions accepted, {} refused",
        checked - accepted
    );
    if !skipped.is_empty() {
        let kinds: Vec<String> = [(XACRO, "xacro"), (MJCF, "MJCF"), (SDF, "SDF")]
            .iter()
            .map(|&(why, name)| (skipped.iter().filter(|&&s| s == why).count(), name))
            .filter(|&(n, _)| n > 0)
            .map(|(n, name)| format!("{n} {name}"))
            .collect();
        let _ = write!(out, "; {} skipped ({})", skipped.len(), kinds.join(", "));
    }
    out.push('\n');
    Ok(out)
}

/// `file` relative to `dir`, with `/` separators.
fn relative(dir: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(dir).unwrap_or(file);
    rel.components()
        .map(|c| c.as_os_str().to_string_lossy())
        .collect::<Vec<_>>()
        .join("/")
}
