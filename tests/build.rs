//! Exercises the build-script API: generates the SCARA's dynamics and a xacro arm's into OUT_DIR, and three
//! example-robot-data manipulators (found through the Python venv of the Pinocchio tests) for
//! the generated-code conformance test.
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// (label in the conformance test, example-robot-data file, tip, type name)
const ERD: &[(&str, &str, &str, &str)] = &[
    (
        "erd/ur10",
        "erd:ur_description/urdf/ur10_robot.urdf",
        "tool0",
        "Ur10Erd",
    ),
    (
        "erd/z1",
        "erd:z1_description/urdf/z1.urdf",
        "gripperMover",
        "Z1Erd",
    ),
    (
        "erd/xarm7",
        "erd:xarm_description/urdf/xarm7.urdf",
        "link_eef",
        "Xarm7Erd",
    ),
];

/// The floating-base robot generated for the conformance test: (label, example-robot-data
/// file, type name, its frames: the feet).
const ERD_FLOATING: (&str, &str, &str, [&str; 4]) = (
    "erd/anymal_b",
    "erd:anymal_b_simple_description/robots/anymal.urdf",
    "AnymalErd",
    ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"],
);

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Only the `it` binary (the `full` feature) includes these files; the x86-64-v3 step's
    // `v3` binary, built without it, skips the generation (the example-robot-data models').
    println!("cargo::rerun-if-changed=build.rs");
    if std::env::var_os("CARGO_FEATURE_FULL").is_none() {
        return Ok(());
    }
    dynctl_codegen::Builder::new("../robots/scara.urdf")
        .name("ScaraBuilt")
        .file_name("scara_built.rs")
        .generate()?;
    // A xacro description with an argument and a package (a rerun line for each file read).
    dynctl_codegen::Builder::new("data/xacro/ur/urdf/ur.urdf.xacro")
        .xacro_arg("ur_type", "ur10e")
        .package("dynctl_ur_description", "data/xacro/ur")
        .name("Ur10eXacro")
        .tip("tool0")
        .file_name("ur10e_xacro.rs")
        .generate()?;
    println!("cargo::rerun-if-changed=pinocchio/reference.py");
    println!("cargo::rerun-if-env-changed=DYNCTL_PYTHON");
    let out_dir = PathBuf::from(std::env::var("OUT_DIR")?);
    let code = match erd_models(&out_dir) {
        Ok(code) => code,
        Err(why) => format!(
            "/// Why the example-robot-data models are missing.\n\
             const ERD_UNAVAILABLE: Option<&str> = Some({why:?});\n\
             const ERD_GENERATED: [&str; 0] = [];\n\
             fn check_generated(_: &str, _: &Reference, _: &mut WorstTable) -> Result<(), String> {{ unreachable!() }}\n\
             fn check_floating_generated(_: &std::path::Path, _: &mut WorstTable) -> Result<(), String> {{ unreachable!() }}\n"
        ),
    };
    std::fs::write(out_dir.join("erd_generated.rs"), code)?;
    Ok(())
}

/// Generates the ERD models and the dispatch code; `Err` says why it could not.
fn erd_models(out_dir: &Path) -> Result<String, String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let python = match std::env::var_os("DYNCTL_PYTHON") {
        Some(p) => PathBuf::from(p),
        None => root.join(".venv/bin/python"),
    };
    if !python.exists() {
        return Err(format!(
            "no Python at {} (run `bash scripts/setup-python.sh`)",
            python.display()
        ));
    }
    let mut code = String::from("const ERD_UNAVAILABLE: Option<&str> = None;\n");
    let mut arms = String::new();
    let labels: Vec<String> = ERD.iter().map(|e| format!("{:?}", e.0)).collect();
    let _ = writeln!(
        code,
        "const ERD_GENERATED: [&str; {}] = [{}];",
        ERD.len(),
        labels.join(", ")
    );
    for (label, erd, tip, name) in ERD {
        let out = Command::new(&python)
            .arg(root.join("tests/pinocchio/reference.py"))
            .args(["--resolve", erd])
            .output()
            .map_err(|e| format!("cannot run {}: {e}", python.display()))?;
        if !out.status.success() {
            return Err(format!(
                "reference.py --resolve {erd}: {}",
                String::from_utf8_lossy(&out.stderr)
            ));
        }
        let urdf = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
        let file = format!("{}.rs", name.to_lowercase());
        dynctl_codegen::Builder::new(&urdf)
            .tip(*tip)
            .name(*name)
            .derivatives(true)
            .out_dir(out_dir)
            .file_name(&file)
            .generate()
            .map_err(|e| e.to_string())?;
        code.push_str(&included_model(&file));
        let _ = writeln!(
            arms,
            "        {label:?} => compare_robot::<{{ {name}::DOF }}, _>(label, &{name}, reference, table)\n            .and_then(|()| compare_derivatives::<{{ {name}::DOF }}, _>(label, &{name}, reference, table)),"
        );
    }
    let _ = write!(
        code,
        "fn check_generated(label: &str, reference: &Reference, table: &mut WorstTable) -> Result<(), String> {{\n    match label {{\n{arms}        other => Err(format!(\"no generated model for {{other}}\")),\n    }}\n}}\n"
    );
    code.push_str(&erd_floating(&python, &root, out_dir)?);
    Ok(code)
}

/// Generates [`ERD_FLOATING`] on its free-flying base with its frames; the code that includes
/// it and `check_floating_generated`, its comparison with Pinocchio.
fn erd_floating(python: &Path, root: &Path, out_dir: &Path) -> Result<String, String> {
    let (label, erd, name, frames) = ERD_FLOATING;
    let out = Command::new(python)
        .arg(root.join("tests/pinocchio/reference.py"))
        .args(["--resolve", erd])
        .output()
        .map_err(|e| format!("cannot run {}: {e}", python.display()))?;
    if !out.status.success() {
        let why = String::from_utf8_lossy(&out.stderr);
        return Err(format!("reference.py --resolve {erd}: {why}"));
    }
    let urdf = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    let file = format!("{}.rs", name.to_lowercase());
    dynctl_codegen::Builder::new(&urdf)
        .name(name)
        .floating_base(true)
        .frames(frames)
        .centroidal(true)
        .out_dir(out_dir)
        .file_name(&file)
        .generate()
        .map_err(|e| e.to_string())?;
    Ok(format!(
        "{}fn check_floating_generated(python: &std::path::Path, table: &mut WorstTable) -> Result<(), String> {{\n    \
         floating::check_generated::<{{ {name}::NQ }}, {{ {name}::NV }}, 4, _>(({label:?}, {erd:?}), &{name}, python, table)\n}}\n",
        included_model(&file)
    ))
}

/// The code that includes the generated model `file` as a user's crate would, in a module of
/// its own whose unread public constants are allowed (the test reads some of them), as are
/// the frame enum's variant names taken from the URDF (`LF_FOOT` → `LFFOOT`), which clippy
/// flags outside a crate's exported API.
fn included_model(file: &str) -> String {
    let module = file.trim_end_matches(".rs");
    format!(
        "#[allow(dead_code, clippy::upper_case_acronyms)]\nmod {module} {{\n    include!(concat!(env!(\"OUT_DIR\"), \"/{file}\"));\n}}\nuse {module}::*;\n"
    )
}
