//! dynctl's xacro expansion against PyPI's `xacro` (the oracle, pinned in
//! `scripts/setup-python.sh`): for each file of the corpus under `tests/data/xacro/` (macros
//! with default and block parameters, nested includes through a package, conditionals, math,
//! arguments, `load_yaml`, and a UR-style description chosen by its `ur_type` argument), the
//! model dynctl reads through its own expansion equals the model it reads from xacro's output:
//! the same joints, links and frames in the same order, every number (origins, axes, masses,
//! inertias, limits) to [`TOL`].
//!
//! The Python interpreter is `$DYNCTL_PYTHON` or `<workspace>/.venv/bin/python`
//! (`bash scripts/setup-python.sh`); without either the test fails.

use dynctl_codegen::{load_description, parse_urdf, Model, ParseOptions, XacroOptions};
use dynctl_tests::{python, workspace_path, workspace_root};
use std::path::PathBuf;
use std::process::Command;

/// Agreement required of every number (xacro prints Python's shortest float text, as dynctl's
/// expansion does: they are expected to agree exactly).
const TOL: f64 = 1e-12;

/// The packages of the corpus: (name, workspace-relative directory).
const PACKAGES: &[(&str, &str)] = &[
    ("dynctl_parts", "tests/data/xacro/packages/dynctl_parts"),
    ("dynctl_ur_description", "tests/data/xacro/ur"),
];

/// A corpus file and the arguments it is expanded with.
struct Case {
    file: &'static str,
    args: &'static [(&'static str, &'static str)],
}

const CASES: &[Case] = &[
    Case {
        file: "tests/data/xacro/macros.urdf.xacro",
        args: &[],
    },
    Case {
        file: "tests/data/xacro/args.urdf.xacro",
        args: &[],
    },
    Case {
        file: "tests/data/xacro/args.urdf.xacro",
        args: &[("double", "true"), ("length", "0.75"), ("mass", "2")],
    },
    Case {
        file: "tests/data/xacro/nested/main.urdf.xacro",
        args: &[],
    },
    Case {
        file: "tests/data/xacro/find.urdf.xacro",
        args: &[],
    },
    Case {
        file: "tests/data/xacro/ur/urdf/ur.urdf.xacro",
        args: &[],
    },
    Case {
        file: "tests/data/xacro/ur/urdf/ur.urdf.xacro",
        args: &[("ur_type", "ur10e"), ("safety_limits", "true")],
    },
    Case {
        file: "tests/data/xacro/ur/urdf/ur.urdf.xacro",
        args: &[("ur_type", "ur5e"), ("tf_prefix", "left_")],
    },
];

/// The options dynctl expands a case with.
fn options(case: &Case) -> XacroOptions {
    let mut o = XacroOptions::default();
    for (name, value) in case.args {
        o = o.arg(*name, *value);
    }
    for (name, dir) in PACKAGES {
        o = o.package(*name, workspace_path(dir));
    }
    o
}

/// xacro's expansion of a case (its URDF text).
fn oracle(python: &PathBuf, case: &Case) -> String {
    let packages: Vec<String> = PACKAGES
        .iter()
        .map(|(n, d)| format!("{n}={}", workspace_path(d).display()))
        .collect();
    let sep = if cfg!(windows) { ";" } else { ":" };
    let out = Command::new(python)
        .current_dir(workspace_root())
        .arg(workspace_path("tests/xacro/oracle.py"))
        .arg(case.file)
        .args(case.args.iter().map(|(n, v)| format!("{n}:={v}")))
        .env("DYNCTL_XACRO_PACKAGES", packages.join(sep))
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", python.display()));
    assert!(
        out.status.success(),
        "xacro failed on {} {:?}: {}",
        case.file,
        case.args,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("xacro prints UTF-8")
}

/// The tokens of a model's debug text: numbers (compared to [`TOL`]) and the rest (compared
/// exactly).
fn tokens(model: &Model) -> Vec<String> {
    let text = format!("{model:?}");
    let mut out = Vec::new();
    let mut cur = String::new();
    for c in text.chars() {
        let numeric = c.is_ascii_digit() || matches!(c, '.' | '-' | 'e' | '+');
        if numeric
            == cur
                .chars()
                .all(|d| d.is_ascii_digit() || matches!(d, '.' | '-' | 'e' | '+'))
            && !cur.is_empty()
            || cur.is_empty()
        {
            cur.push(c);
        } else {
            out.push(std::mem::take(&mut cur));
            cur.push(c);
        }
    }
    out.push(cur);
    out
}

/// Asserts `ours` equals `theirs` (see the module docs).
fn assert_same(ours: &Model, theirs: &Model, what: &str) {
    let (a, b) = (tokens(ours), tokens(theirs));
    let diff = || format!("{what}:\n ours: {ours:#?}\n xacro's: {theirs:#?}");
    assert_eq!(a.len(), b.len(), "{}", diff());
    for (x, y) in a.iter().zip(&b) {
        match (x.parse::<f64>(), y.parse::<f64>()) {
            (Ok(p), Ok(q)) => assert!(
                (p - q).abs() <= TOL * (1.0 + p.abs().max(q.abs())) || p == q,
                "{what}: {p} vs xacro's {q}\n{}",
                diff()
            ),
            _ => assert_eq!(x, y, "{}", diff()),
        }
    }
}

#[test]
fn expansion_equals_xacros_on_the_corpus() {
    let python = python().unwrap_or_else(|e| panic!("{e}"));
    for case in CASES {
        let what = format!("{} {:?}", case.file, case.args);
        let theirs = parse_urdf(&oracle(&python, case), "xacro-output.urdf")
            .unwrap_or_else(|e| panic!("{what}: xacro's output does not parse: {e}"));
        let loaded = load_description(
            workspace_path(case.file),
            case.file,
            ParseOptions::default(),
            &options(case),
        )
        .unwrap_or_else(|e| panic!("{what}: {e}"));
        assert!(theirs.dof() > 0, "{what}: an empty robot");
        assert_same(&loaded.parsed.model, &theirs, &what);
    }
}

/// The `.urdf` files under `dir`, recursively.
fn urdf_files(dir: &std::path::Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            urdf_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "urdf") {
            out.push(path);
        }
    }
}

/// example-robot-data's URDF files (many declare the xacro namespace, so loading them goes
/// through the expansion): each reads the same through the expansion as without it, model or
/// error.
#[test]
fn example_robot_data_reads_the_same_through_the_expansion() {
    use dynctl_codegen::{parse_with, Format};
    let python = python().unwrap_or_else(|e| panic!("{e}"));
    let out = Command::new(&python)
        .arg(workspace_path("tests/pinocchio/reference.py"))
        .args(["--resolve", "erd:ur_description/urdf/ur5_robot.urdf"])
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", python.display()));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let ur5 = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    let robots = ur5
        .ancestors()
        .nth(3)
        .expect("robots/ur_description/urdf/ur5_robot.urdf");
    let mut files = Vec::new();
    urdf_files(robots, &mut files);
    let mut declaring = 0;
    for file in &files {
        let text = std::fs::read_to_string(file).expect("a readable URDF");
        let name = file.display().to_string();
        declaring += usize::from(Format::detect(file, &text) == Format::Xacro);
        let plain = parse_with(&text, &name, Format::Urdf, ParseOptions::default());
        let expanded = parse_with(&text, &name, Format::Xacro, ParseOptions::default());
        match (plain, expanded) {
            (Ok(a), Ok(b)) => assert_same(&b.model, &a.model, &name),
            (Err(a), Err(b)) => assert_eq!(a, b, "{name}"),
            (a, b) => panic!("{name}: plain {a:?}, expanded {b:?}"),
        }
    }
    assert!(
        files.len() > 40 && declaring > 10,
        "{} files, {declaring}",
        files.len()
    );
}
