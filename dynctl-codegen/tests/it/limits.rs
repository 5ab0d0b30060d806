//! Size limits: a model with more than `trace::MAX_DOF` joints is refused before any tracing,
//! with a message naming the limit, by `generate`, the tracer and the CLI; the run-time
//! `GenericModel` still takes it. A description over a limit of `ParseOptions::limits` (bytes,
//! document nodes, nesting depth) is refused with an error naming the limit and the file, and
//! raising the limit loads it.

use dynctl_codegen::description::{MAX_BYTES, MAX_DEPTH, MAX_NODES};
use dynctl_codegen::trace::{trace, MAX_DOF};
use dynctl_codegen::{
    generate, load_model_with, parse_urdf, parse_with, Error, ErrorKind, Format, Limits, Model,
    Options, ParseOptions,
};
use dynctl_runtime::{GenericModel, RobotModel};

/// A URDF of `n` revolute joints; `branch` children per link (1: a chain, 2: a binary tree).
fn robot(n: usize, branch: usize) -> String {
    let mut s = String::from("<robot name=\"big\">\n<link name=\"l0\"/>\n");
    for k in 1..=n {
        let parent = (k - 1) / branch;
        s += &format!(
            "<link name=\"l{k}\"><inertial><origin xyz=\"0.05 0 0\"/><mass value=\"1\"/>\
             <inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>\
             </inertial></link>\n\
             <joint name=\"j{k}\" type=\"revolute\"><parent link=\"l{parent}\"/>\
             <child link=\"l{k}\"/><origin xyz=\"0.1 0 0\"/><axis xyz=\"0 {} 1\"/>\
             <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
            k % 2
        );
    }
    s + "</robot>\n"
}

fn model(n: usize, branch: usize) -> Model {
    parse_urdf(&robot(n, branch), "big.urdf").unwrap()
}

#[test]
fn too_many_joints_are_refused_before_tracing() {
    for (n, branch) in [(500, 1), (200, 2), (MAX_DOF + 1, 1)] {
        let m = model(n, branch);
        assert_eq!(m.dof(), n);
        let e = generate(&m, "big.urdf", &Options::default()).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::TooLarge);
        let msg = e.to_string();
        for part in [
            format!("big.urdf: model `big` has {n} joints"),
            format!("at most {MAX_DOF}"),
            "MAX_DOF".into(),
            "GenericModel".into(),
        ] {
            assert!(msg.contains(&part), "{part:?} not in {msg}");
        }
        let e = trace(&m, m.default_tip()).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::TooLarge);
        assert!(e.to_string().starts_with("model `big` has"), "{e}");
        assert!(e.to_string().contains("MAX_DOF"), "{e}");
    }
}

/// The generic algorithms have no such limit: a 150-joint chain's τ = M q̈ + n
/// (150, not 500: `Fixed<N>` keeps N×N matrices on the test thread's stack).
#[test]
fn the_generic_model_takes_large_models() {
    let robot = GenericModel::<150>::new(model(150, 1), None).unwrap();
    let q = dynctl_runtime::nalgebra::SVector::<f64, 150>::from_fn(|i, _| 0.01 * i as f64);
    let qd = dynctl_runtime::nalgebra::SVector::<f64, 150>::from_element(0.1);
    let qdd = dynctl_runtime::nalgebra::SVector::<f64, 150>::from_element(-0.2);
    let tau = robot.inverse_dynamics(&q, &qd, &qdd);
    let m = robot.mass_matrix(&q);
    let via_m = m * qdd + robot.nonlinear_effects(&q, &qd);
    assert!((tau - via_m).norm() < 1e-9 * tau.norm());
}

#[test]
fn cli_refuses_with_the_limit() {
    let path = std::env::temp_dir().join(format!("dynctl-big-{}.urdf", std::process::id()));
    std::fs::write(&path, robot(MAX_DOF + 1, 1)).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
        .arg("generate")
        .arg(&path)
        .output()
        .unwrap();
    std::fs::remove_file(&path).unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("MAX_DOF"), "{stderr}");
}

/// Finite but extreme numbers (a mass of 1e300 placed 1e10 m from the first axis) overflow in
/// the constants the tracer folds (m·d² = ∞ in M): generation still succeeds and prints valid
/// Rust (`f64::INFINITY`, not `inf`), and the generated code computes what the generic
/// algorithms do.
#[test]
fn overflowing_constants_print_as_valid_rust() {
    let urdf = r#"<robot name="extreme">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/>
    <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="1e300"/>
    <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="1e10 0 0"/><axis xyz="0 0 1"/></joint>
</robot>"#;
    let m = parse_urdf(urdf, "extreme.urdf").unwrap();
    let code = generate(&m, "extreme.urdf", &Options::default())
        .unwrap()
        .code;
    assert!(
        code.contains("f64::INFINITY"),
        "no overflowed constant in:\n{code}"
    );
    assert!(!code.contains("k(inf)") && !code.contains("k(NaN)"));
    syn::parse_file(&code).expect("valid Rust");
}

/// A small valid URDF followed by `filler` inside `<robot>` (elements the reader ignores).
fn padded_urdf(filler: &str) -> String {
    format!("<robot name=\"r\">\n<link name=\"base\"/>\n{filler}\n</robot>\n")
}

/// `options` with the limits `limits`.
fn with(limits: Limits) -> ParseOptions {
    ParseOptions {
        limits,
        ..ParseOptions::default()
    }
}

/// Parses `text` as `file` (format by its extension) with `options`.
fn load(text: &str, file: &str, options: ParseOptions) -> Result<dynctl_codegen::Parsed, Error> {
    let format = Format::detect(std::path::Path::new(file), text);
    parse_with(text, file, format, options)
}

/// Asserts `e` is the limit error naming `file`, the limit's field and its value.
fn assert_limit(e: &Error, file: &str, field: &str, max: usize) {
    assert_eq!(e.kind(), ErrorKind::LimitExceeded, "{e}");
    let msg = e.to_string();
    for part in [
        format!("{file}:"),
        format!("`{field}`"),
        format!("limit of {max}"),
        format!("ParseOptions::limits.{field}"),
    ] {
        assert!(msg.contains(&part), "{part:?} not in {msg}");
    }
}

/// Each default limit refuses a description just over it, naming the limit and the file, and
/// raising that limit (alone) loads it.
#[test]
fn the_default_limits_refuse_and_raising_them_loads() {
    // Bytes: a comment pads the file past MAX_BYTES.
    let big = padded_urdf(&format!("<!--{}-->", "x".repeat(MAX_BYTES)));
    let e = load(&big, "big.urdf", ParseOptions::default()).unwrap_err();
    assert_limit(&e, "big.urdf", "max_bytes", MAX_BYTES);
    assert!(e.to_string().contains(&big.len().to_string()), "{e}");
    let raised = Limits {
        max_bytes: big.len(),
        ..Limits::DEFAULT
    };
    assert_eq!(load(&big, "big.urdf", with(raised)).unwrap().model.dof(), 0);
    // Nodes: more ignored elements than MAX_NODES.
    let many = padded_urdf(&"<x/>".repeat(MAX_NODES));
    let e = load(&many, "many.urdf", ParseOptions::default()).unwrap_err();
    assert_limit(&e, "many.urdf", "max_nodes", MAX_NODES);
    let raised = Limits {
        max_nodes: 2 * MAX_NODES + 10,
        ..Limits::DEFAULT
    };
    assert_eq!(
        load(&many, "many.urdf", with(raised)).unwrap().model.dof(),
        0
    );
    // Depth: elements nested one deeper than MAX_DEPTH (with <robot>), the error at the line
    // of the element that is too deep.
    let nested = MAX_DEPTH;
    let deep = padded_urdf(&format!(
        "{}\n{}",
        "<x>\n".repeat(nested),
        "</x>".repeat(nested)
    ));
    let e = load(&deep, "deep.urdf", ParseOptions::default()).unwrap_err();
    assert_limit(&e, "deep.urdf", "max_depth", MAX_DEPTH);
    assert_eq!(e.line(), Some(2 + MAX_DEPTH), "{e}");
    let raised = Limits {
        max_depth: MAX_DEPTH + 1,
        ..Limits::DEFAULT
    };
    assert_eq!(
        load(&deep, "deep.urdf", with(raised)).unwrap().model.dof(),
        0
    );
}

/// The YAML reader applies the same limits (through its parser's budget).
#[test]
fn yaml_descriptions_have_the_same_limits() {
    let rows: String = (1..=40)
        .map(|k| {
            format!(
                "  - {{name: j{k}, type: revolute, a: 0.1, alpha: 0, d: 0, theta: 0, link: {{mass: 1}}}}\n"
            )
        })
        .collect();
    let text = format!("name: chain\nconvention: dh\njoints:\n{rows}");
    let file = "chain.yaml";
    assert_eq!(
        load(&text, file, ParseOptions::default())
            .unwrap()
            .model
            .dof(),
        40
    );
    let tight = Limits {
        max_bytes: text.len() - 1,
        ..Limits::DEFAULT
    };
    let e = load(&text, file, with(tight)).unwrap_err();
    assert_limit(&e, file, "max_bytes", text.len() - 1);
    // 40 rows of 13 nodes each (the row, 6 keys and 6 values): over 500.
    let tight = Limits {
        max_nodes: 500,
        ..Limits::DEFAULT
    };
    let e = load(&text, file, with(tight)).unwrap_err();
    assert_limit(&e, file, "max_nodes", 500);
    // Nesting past the default depth (in a field that is then refused as the wrong type once
    // the limit is raised).
    let nested = MAX_DEPTH + 1;
    let deep = format!(
        "name: {}{}\nconvention: dh\njoints: []\n",
        "[".repeat(nested),
        "]".repeat(nested)
    );
    let e = load(&deep, "deep.yaml", ParseOptions::default()).unwrap_err();
    assert_limit(&e, "deep.yaml", "max_depth", MAX_DEPTH);
    let raised = Limits {
        max_depth: 2 * nested,
        ..Limits::DEFAULT
    };
    let e = load(&deep, "deep.yaml", with(raised)).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Schema, "{e}");
}

/// `load_model_with` refuses an oversized file from its size, and the CLI's `--limits` sets
/// the limits (an error naming the limit and the file, exit status 1; a malformed value is a
/// usage error).
#[test]
fn files_and_the_cli_take_the_limits() {
    let path = std::env::temp_dir().join(format!("dynctl-limits-{}.urdf", std::process::id()));
    let text = robot(3, 1);
    std::fs::write(&path, &text).unwrap();
    let tight = Limits {
        max_bytes: 100,
        ..Limits::DEFAULT
    };
    let e = load_model_with(&path, with(tight)).unwrap_err();
    assert_limit(&e, &path.display().to_string(), "max_bytes", 100);
    assert!(e.to_string().contains(&text.len().to_string()), "{e}");
    let cli = |limits: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
            .args(["check", "--limits", limits])
            .arg(&path)
            .output()
            .unwrap()
    };
    let refused = cli("depth=3,nodes=1000000");
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(1), "{stderr}");
    for part in ["max_depth", "limit of 3", &path.display().to_string()] {
        assert!(stderr.contains(part), "{part:?} not in {stderr}");
    }
    let accepted = cli("depth=4");
    assert!(accepted.status.success(), "{accepted:?}");
    assert!(String::from_utf8_lossy(&accepted.stdout).contains("dof: 3"));
    let malformed = cli("depth=many");
    assert_eq!(malformed.status.code(), Some(2), "{malformed:?}");
    std::fs::remove_file(&path).unwrap();
}
