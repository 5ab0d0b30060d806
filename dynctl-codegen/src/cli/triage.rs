//! `check --all DIR`: every description under a directory, one line each, so a collection of
//! robots can be triaged in one command.

use super::check::{significant, MASS_DIGITS};
use super::ParseArgs;
use dynctl_codegen::{is_xacro_macro_library, Format, Model};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// What `check --all` does with a file it found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Found {
    /// A URDF, YAML, MJCF or xacro description: loaded (a xacro file expanded with its
    /// arguments' defaults and the packages `ROS_PACKAGE_PATH` / `AMENT_PREFIX_PATH` name) and
    /// reported as accepted or refused, counted under the format: xacro for a `.xacro` file,
    /// URDF for a `.urdf` or `.xml` `<robot>` even when it declares the xacro namespace.
    Check(PathBuf, Format),
    /// A file `check --all` does not read, and why: listed as skipped.
    Skip(PathBuf, Skipped),
}

/// Why a file is listed as skipped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Skipped {
    /// A xacro file whose `<robot>` holds only definitions (`xacro:macro`, `xacro:property`,
    /// `xacro:arg`, `xacro:include`), at least one macro: a library other files include and
    /// call, which expands to a robot without links.
    XacroLibrary,
    /// An SDF file (root element `<sdf>`): dynctl does not read SDF.
    Sdf,
}

impl Skipped {
    /// The reason printed on the file's line.
    pub fn why(self) -> &'static str {
        match self {
            Skipped::XacroLibrary => "xacro macro library (macros only, no robot)",
            Skipped::Sdf => "SDF, not read by dynctl",
        }
    }

    /// The name the summary counts it under.
    fn name(self) -> &'static str {
        match self {
            Skipped::XacroLibrary => "xacro macro library",
            Skipped::Sdf => "SDF",
        }
    }
}

/// The formats `check --all` reads, in the order the summary counts them.
const FORMATS: [(Format, &str); 4] = [
    (Format::Urdf, "URDF"),
    (Format::Yaml, "YAML"),
    (Format::Mjcf, "MJCF"),
    (Format::Xacro, "xacro"),
];

/// The files under `dir` (recursively, sorted) `check --all` reports on: `.urdf`, `.yaml`,
/// `.yml` and `.xacro` files, and `.xml` / `.mjcf` files whose root element is `<robot>`
/// (URDF, or xacro when it declares the xacro namespace) or `<mujoco>` (MJCF), to check; xacro
/// macro libraries and `.xml` / `.sdf` files whose root is `<sdf>` to list as skipped. Other
/// `.xml` files (ROS `package.xml`, launch files) are no robot description and are left out.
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
            Found::Check(p, _) | Found::Skip(p, _) => p,
        }
    }
}

/// What to do with `path`, by its extension and, for XML, its root element. A file that
/// cannot be read is checked, so that its line says why.
fn classify(path: PathBuf) -> Option<Found> {
    let ext = path.extension().and_then(|e| e.to_str());
    let ext = ext.map(str::to_ascii_lowercase);
    if matches!(ext.as_deref(), Some("yaml" | "yml")) {
        return Some(Found::Check(path, Format::Yaml));
    }
    if !matches!(
        ext.as_deref(),
        Some("urdf" | "xacro" | "xml" | "mjcf" | "sdf")
    ) {
        return None;
    }
    let Ok(text) = std::fs::read_to_string(&path) else {
        let format = Format::detect(&path, "");
        return Some(Found::Check(path, format));
    };
    let root = root_element(&text);
    if root == Some("sdf") {
        return Some(Found::Skip(path, Skipped::Sdf));
    }
    // `.xml` and `.mjcf` hold many things; only a robot or a MuJoCo model is a description.
    if matches!(ext.as_deref(), Some("xml" | "mjcf" | "sdf"))
        && !matches!(root, Some("robot" | "mujoco"))
    {
        return None;
    }
    let format = Format::detect(&path, &text);
    if format == Format::Xacro && is_xacro_macro_library(&text) {
        return Some(Found::Skip(path, Skipped::XacroLibrary));
    }
    // A `.urdf` or `.xml` robot that declares the xacro namespace is expanded when loaded (as
    // `check` does), but counted as the URDF its name says it is: vendors declare the
    // namespace in many a plain URDF.
    let counted = match (format, ext.as_deref()) {
        (Format::Xacro, Some("urdf" | "xml")) => Format::Urdf,
        _ => format,
    };
    Some(Found::Check(path, counted))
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
/// M kg` (with the count of warnings when `options` let something through), `refused   WHY`
/// (for a xacro file, expanded with the `--xacro-arg` and `--package` values, also an argument
/// without a default or a package that cannot be found: the error names it) or `skipped   WHY` (a xacro macro library, SDF), then a summary line:
/// how many were accepted and refused, per format, and how many skipped, per reason.
pub fn report(dir: &Path, parse: &ParseArgs) -> Result<String, Box<dyn std::error::Error>> {
    let files = descriptions(dir).map_err(|e| format!("{}: cannot list: {e}", dir.display()))?;
    if files.is_empty() {
        return Err(format!(
            "{}: no .urdf, .yaml, .yml, .xacro, .mjcf, .sdf or XML robot files",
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
    // Per file read: its format and whether it was accepted.
    let (mut checked, mut skipped) = (Vec::new(), Vec::new());
    for found in &files {
        let _ = write!(out, "{:<width$}  ", relative(dir, found.path()));
        match found {
            Found::Skip(_, why) => {
                skipped.push(*why);
                let _ = writeln!(out, "skipped   {}", why.why());
            }
            Found::Check(file, format) => {
                let (line, ok) = checked_line(file, parse);
                checked.push((*format, ok));
                let _ = writeln!(out, "{line}");
            }
        }
    }
    out.push_str(&summary(&checked, &skipped));
    Ok(out)
}

/// The line of a file checked (after its name), and whether it was accepted.
fn checked_line(file: &Path, parse: &ParseArgs) -> (String, bool) {
    match parse.load(file) {
        Ok(parsed) => {
            let mut line = accepted_line(&parsed.model);
            if !parsed.warnings.is_empty() {
                let _ = write!(line, "  {} warning(s):", parsed.warnings.len());
                for w in &parsed.warnings {
                    let _ = write!(line, " [{}]", one_line(w.detail()));
                }
            }
            (line, true)
        }
        Err(e) => (format!("refused   {}", one_line(e.detail())), false),
    }
}

/// The summary line: `A of N descriptions accepted, R refused (URDF a of n, …, xacro a of n
/// accepted); S skipped (k why, …)`, each format and reason listed when it has files.
fn summary(checked: &[(Format, bool)], skipped: &[Skipped]) -> String {
    let accepted = checked.iter().filter(|&&(_, ok)| ok).count();
    let mut out = format!(
        "{accepted} of {} descriptions accepted, {} refused",
        checked.len(),
        checked.len() - accepted
    );
    let per_format: Vec<String> = FORMATS
        .iter()
        .filter_map(|&(format, name)| {
            let of = checked.iter().filter(|&&(f, _)| f == format);
            let n = of.clone().count();
            let ok = of.filter(|&&(_, ok)| ok).count();
            (n > 0).then(|| format!("{name} {ok} of {n}"))
        })
        .collect();
    if !per_format.is_empty() {
        let _ = write!(out, " ({} accepted)", per_format.join(", "));
    }
    if !skipped.is_empty() {
        let kinds: Vec<String> = [Skipped::XacroLibrary, Skipped::Sdf]
            .iter()
            .map(|&why| (skipped.iter().filter(|&&s| s == why).count(), why.name()))
            .filter(|&(n, _)| n > 0)
            .map(|(n, name)| format!("{n} {name}"))
            .collect();
        let _ = write!(out, "; {} skipped ({})", skipped.len(), kinds.join(", "));
    }
    out.push('\n');
    out
}

/// A message on one line: its lines (a xacro error's chain of macro calls) joined by `; `, so
/// that each file keeps one line.
fn one_line(message: &str) -> String {
    let lines: Vec<&str> = message.lines().map(str::trim).collect();
    lines.join("; ")
}

/// `file` relative to `dir`, with `/` separators.
fn relative(dir: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(dir).unwrap_or(file);
    rel.components()
        .map(|c| c.as_os_str().to_string_lossy())
        .collect::<Vec<_>>()
        .join("/")
}
