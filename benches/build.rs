//! Generates TALOS (reduced, 32 joints on a free-flying base, with its two soles as frames for
//! the constrained-dynamics rows) from example-robot-data, found
//! through the Python venv of the Pinocchio tests, for the paired benchmark, when
//! `DYNCTL_BENCH_TALOS` is set (`scripts/bench-paired.sh` sets it): its 45k generated lines
//! would otherwise be compiled and linted by every workspace build. Without it, or without
//! the venv, the `talos` robot is left out (cfg `talos` unset).
use std::path::{Path, PathBuf};
use std::process::Command;

/// The example-robot-data file of TALOS (reduced: the arms' and legs' joints, no fingers).
const TALOS: &str = "erd:talos_data/robots/talos_reduced.urdf";

/// TALOS's soles: the frames of its `FloatingFramesModel`, each held by a 6D contact in the
/// paired benchmark's constrained-dynamics rows.
const TALOS_SOLES: [&str; 2] = ["left_sole_link", "right_sole_link"];

/// The environment variable that opts TALOS in.
const OPT_IN: &str = "DYNCTL_BENCH_TALOS";

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-env-changed=DYNCTL_PYTHON");
    println!("cargo::rerun-if-env-changed={OPT_IN}");
    println!("cargo::rustc-check-cfg=cfg(talos)");
    if std::env::var_os(OPT_IN).is_none() {
        return;
    }
    match talos() {
        Ok(urdf) => {
            println!("cargo::rustc-cfg=talos");
            println!("cargo::rustc-env=DYNCTL_TALOS_URDF={}", urdf.display());
        }
        Err(why) => println!("cargo::warning=TALOS left out of the paired benchmark: {why}"),
    }
}

/// Resolves TALOS's URDF and generates its floating model into `OUT_DIR/talos.rs`.
fn talos() -> Result<PathBuf, String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let python = match std::env::var_os("DYNCTL_PYTHON") {
        Some(p) => PathBuf::from(p),
        None => root.join(".venv/bin/python"),
    };
    if !python.exists() {
        return Err(format!("no Python at {}", python.display()));
    }
    let out = Command::new(&python)
        .arg(root.join("tests/pinocchio/reference.py"))
        .args(["--resolve", TALOS])
        .output()
        .map_err(|e| format!("cannot run {}: {e}", python.display()))?;
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).into_owned());
    }
    let urdf = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    let out_dir = std::env::var("OUT_DIR").map_err(|e| e.to_string())?;
    dynctl_codegen::Builder::new(&urdf)
        .name("Talos")
        .floating_base(true)
        .frames(TALOS_SOLES)
        .derivatives(true)
        .out_dir(out_dir)
        .file_name("talos.rs")
        .generate()
        .map_err(|e| e.to_string())?;
    Ok(urdf)
}
