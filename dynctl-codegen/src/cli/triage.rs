//! `check --all DIR`: every description under a directory, one line each, so a collection of
//! robots can be triaged in one command.

use dynctl_codegen::{load_model_with, ParseOptions};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The description files under `dir` (recursively, sorted): `.urdf`, `.yaml` and `.yml`.
/// (`.xml` is left out: directories of robots hold MJCF, SDF and launch files under it.)
pub fn descriptions(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut found = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(d) = pending.pop() {
        for entry in std::fs::read_dir(&d)? {
            let path = entry?.path();
            if path.is_dir() {
                pending.push(path);
            } else if is_description(&path) {
                found.push(path);
            }
        }
    }
    found.sort();
    Ok(found)
}

fn is_description(path: &Path) -> bool {
    let ext = path.extension().and_then(|e| e.to_str());
    matches!(
        ext.map(str::to_ascii_lowercase).as_deref(),
        Some("urdf" | "yaml" | "yml")
    )
}

/// One line per description (path relative to `dir`): `accepted  dof N  tip T (F frames)`
/// (with the count of warnings when `options` let something through) or `refused  WHY`, then
/// a summary line.
pub fn report(dir: &Path, options: ParseOptions) -> Result<String, Box<dyn std::error::Error>> {
    let files = descriptions(dir).map_err(|e| format!("{}: cannot list: {e}", dir.display()))?;
    if files.is_empty() {
        return Err(format!("{}: no .urdf, .yaml or .yml files", dir.display()).into());
    }
    let width = files
        .iter()
        .map(|f| relative(dir, f).chars().count())
        .max()
        .unwrap_or(0);
    let mut out = String::new();
    let mut accepted = 0;
    for file in &files {
        let name = relative(dir, file);
        let _ = write!(out, "{name:<width$}  ");
        match load_model_with(file, options) {
            Ok(parsed) => {
                accepted += 1;
                let m = &parsed.model;
                let tip = &m.frames[m.default_tip()].name;
                let _ = write!(
                    out,
                    "accepted  dof {}  tip {tip} ({} frames)",
                    m.dof(),
                    m.frames.len()
                );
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
    let _ = writeln!(
        out,
        "{accepted} of {} descriptions accepted, {} refused",
        files.len(),
        files.len() - accepted
    );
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
