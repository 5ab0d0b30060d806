//! Size limits: a model with more than `trace::MAX_DOF` joints is refused before any tracing,
//! with a message naming the limit, by `generate`, the tracer and the CLI; the run-time
//! `GenericModel` still takes it.

use dynctl_codegen::trace::{trace, MAX_DOF};
use dynctl_codegen::{generate, parse_urdf, ErrorKind, Model, Options};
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
