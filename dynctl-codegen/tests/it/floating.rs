//! Floating-base descriptions: `ParseOptions::floating_base` (`--floating-base`) makes the root
//! link a free-flying base whose inertia is the root link's and its fixed children's; a URDF
//! `floating` joint from a massless root to the base means the same; every other `floating`
//! joint is refused, naming it and why. Fixed-base parsing of the same files is unchanged.

use dynctl_codegen::{
    load_model_with, parse_urdf, parse_with, Builder, ErrorKind, Format, Model, ParseOptions,
};
use dynctl_runtime::model::{body_inertia, rpy_matrix};
use dynctl_runtime::spatial::{Inertia, Pose, Vec3};
use dynctl_runtime::Root;
use std::path::PathBuf;
use std::process::Command;

const FLOATING: ParseOptions = ParseOptions {
    floating_base: true,
    ..ParseOptions::DEFAULT
};

/// A trunk with its own inertia, an IMU fixed to it (with mass, rotated and offset), and one
/// leg of two revolute joints; `{ROOT}` is replaced by what comes before the trunk.
const TRUNK: &str = r#"<robot name="walker">{ROOT}
  <link name="trunk">
    <inertial>
      <origin xyz="0.01 -0.02 0.03" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.1" iyy="0.2" izz="0.25" ixy="0.01" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="imu">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="thigh">
    <inertial><mass value="1"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="shank">
    <inertial><mass value="0.5"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="imu_mount" type="fixed">
    <parent link="trunk"/><child link="imu"/>
    <origin xyz="0 0.2 0.1" rpy="0 0 1.5707963267948966"/>
  </joint>
  <joint name="hip" type="revolute">
    <parent link="trunk"/><child link="thigh"/><origin xyz="0.2 0.1 0"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="10" effort="10"/>
  </joint>
  <joint name="knee" type="revolute">
    <parent link="thigh"/><child link="shank"/><origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="10" effort="10"/>
  </joint>
</robot>
"#;

/// The `world` link and its floating joint to the trunk (`{ORIGIN}`: the joint's origin).
const WORLD: &str = r#"
  <link name="world"/>
  <joint name="root_joint" type="floating">
    <parent link="world"/><child link="trunk"/>{ORIGIN}
  </joint>"#;

fn walker(root: &str) -> String {
    TRUNK.replace("{ROOT}", root)
}

fn with_world(origin: &str) -> String {
    walker(&WORLD.replace("{ORIGIN}", origin))
}

fn parse(text: &str, options: ParseOptions) -> Model {
    match parse_with(text, "robots/walker.urdf", Format::Urdf, options) {
        Ok(p) => p.model,
        Err(e) => panic!("{e}"),
    }
}

fn base_inertia(model: &Model) -> Inertia<f64> {
    match model.root {
        Root::FreeFlyer { inertia } => inertia,
        Root::Fixed => panic!("`{}` has a fixed base", model.name),
    }
}

/// The trunk's inertia plus the IMU's, placed by the fixed joint, computed here from the
/// numbers of [`TRUNK`].
fn expected_base_inertia() -> Inertia<f64> {
    let trunk = body_inertia(
        5.0,
        [0.01, -0.02, 0.03],
        rpy_matrix([0.0; 3]),
        [0.1, 0.2, 0.25, 0.01, 0.0, 0.0],
    );
    let imu = body_inertia(
        0.5,
        [0.1, 0.0, 0.0],
        rpy_matrix([0.0; 3]),
        [0.001, 0.002, 0.002, 0.0, 0.0, 0.0],
    );
    let mount = Pose {
        rot: rpy_matrix([0.0, 0.0, std::f64::consts::FRAC_PI_2]),
        trans: Vec3([0.0, 0.2, 0.1]),
    };
    trunk + mount.act_inertia(&imu)
}

fn assert_inertia_eq(a: &Inertia<f64>, b: &Inertia<f64>) {
    const TOL: f64 = 1e-15;
    let entries = |i: &Inertia<f64>| {
        let mut v = vec![i.mass];
        v.extend(i.h.0);
        v.extend(i.ibar.0);
        v
    };
    for (x, y) in entries(a).iter().zip(entries(b)) {
        assert!((x - y).abs() <= TOL, "{a:?} != {b:?}");
    }
}

#[test]
fn floating_base_option_keeps_the_root_link_and_its_fixed_children_as_the_base() {
    let text = walker("");
    let fixed = parse(&text, ParseOptions::default());
    let floating = parse(&text, FLOATING);
    assert_eq!(fixed.root, Root::Fixed);
    assert_eq!((fixed.nq(), fixed.nv()), (2, 2));
    assert_eq!((floating.nq(), floating.nv(), floating.dof()), (9, 8, 2));
    assert_eq!(floating.base, "trunk");
    assert_inertia_eq(&base_inertia(&floating), &expected_base_inertia());
    // Everything but the root is the fixed-base model.
    assert_eq!(floating.joints, fixed.joints);
    assert_eq!(floating.frames, fixed.frames);
    assert_eq!(floating.gravity, fixed.gravity);
}

#[test]
fn a_floating_joint_from_a_massless_world_makes_the_same_floating_model() {
    let by_joint = parse(&with_world(""), ParseOptions::default());
    let by_option = parse(&walker(""), FLOATING);
    assert_eq!(by_joint, by_option);
    assert!(by_joint.frame_index("world").is_none());
    // The option changes nothing when the joint already says it; an explicit identity origin
    // is accepted.
    let both = parse(
        &with_world(r#"<origin xyz="0 0 0" rpy="0 0 0"/>"#),
        FLOATING,
    );
    assert_eq!(both, by_option);
}

#[test]
fn a_world_root_fixed_to_the_trunk_floats_with_the_trunk_lumped_in() {
    // `--floating-base` on a description with a `world` root fixed to the trunk: the base is
    // `world` with the trunk lumped in, a frame of the base.
    let fixed_world = walker(
        r#"
  <link name="world"/>
  <joint name="anchor" type="fixed"><parent link="world"/><child link="trunk"/></joint>"#,
    );
    let m = parse(&fixed_world, FLOATING);
    assert_eq!(m.base, "world");
    assert_inertia_eq(&base_inertia(&m), &expected_base_inertia());
    assert_eq!(m.frames[m.frame_index("trunk").unwrap()].body, None);
}

/// Parses `text`, expecting an `UnsupportedJoint` error at `line` containing each of `parts`.
fn refused(text: &str, line: usize, parts: &[&str]) {
    let e = parse_urdf(text, "robots/walker.urdf").unwrap_err();
    assert_eq!(e.kind(), ErrorKind::UnsupportedJoint, "{e}");
    assert_eq!(e.file(), "robots/walker.urdf");
    assert_eq!(e.line(), Some(line), "{e}");
    let message = e.to_string();
    for p in parts {
        assert!(message.contains(p), "`{message}` lacks `{p}`");
    }
}

#[test]
fn a_floating_joint_below_the_root_is_refused_naming_it() {
    let text = with_world("").replace(
        r#"<joint name="knee" type="revolute">"#,
        r#"<joint name="knee" type="floating">"#,
    );
    let line = 1 + text[..text.find("name=\"knee\"").unwrap()]
        .matches('\n')
        .count();
    refused(
        &text,
        line,
        &[
            "joint `knee`",
            "a `floating` joint is supported only as the free-flying base",
            "its parent link `thigh` is not the root link `world`",
        ],
    );
}

#[test]
fn a_floating_joint_from_a_root_with_mass_or_other_joints_is_refused() {
    let heavy = with_world("").replace(
        r#"<link name="world"/>"#,
        r#"<link name="world"><inertial><mass value="1"/>
    <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>"#,
    );
    let line = 1 + heavy[..heavy.find("root_joint").unwrap()]
        .matches('\n')
        .count();
    refused(
        &heavy,
        line,
        &[
            "joint `root_joint`",
            "the root link `world` has mass or inertia",
            "move it to `trunk`",
        ],
    );
    let crowded = with_world("").replace(
        r#"<link name="world"/>"#,
        r#"<link name="world"/><link name="camera"/>
  <joint name="tripod" type="fixed"><parent link="world"/><child link="camera"/></joint>"#,
    );
    let line = 1 + crowded[..crowded.find("root_joint").unwrap()]
        .matches('\n')
        .count();
    refused(
        &crowded,
        line,
        &["joint `root_joint`", "the root link `world` has 2 joints"],
    );
}

#[test]
fn a_floating_joint_with_an_origin_is_refused() {
    let text = with_world(r#"<origin xyz="0 0 0.5"/>"#);
    let line = 1 + text[..text.find("root_joint").unwrap()]
        .matches('\n')
        .count();
    refused(
        &text,
        line,
        &["joint `root_joint`", "its origin is not the identity"],
    );
}

#[test]
fn yaml_descriptions_float_by_the_option() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../robots/puma560.yaml");
    let fixed = load_model_with(&path, ParseOptions::default())
        .unwrap()
        .model;
    // Its base link is massless, so the base's rotation about joint 1's axis can be undone by
    // joint 1: M is singular, refused unless allowed.
    let e = load_model_with(&path, FLOATING).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Massless);
    assert!(
        e.to_string().contains(
            "free-flying base `base_link`: with the joints free, its rotation moves no mass"
        ),
        "{e}"
    );
    let allowed = ParseOptions {
        allow_massless: true,
        ..FLOATING
    };
    let parsed = load_model_with(&path, allowed).unwrap();
    assert_eq!(parsed.warnings.len(), 1);
    assert!(parsed.warnings[0]
        .detail()
        .contains("accepted (allow_massless)"));
    let floating = parsed.model;
    assert_eq!(fixed.root, Root::Fixed);
    assert!(floating.is_floating());
    assert_eq!(floating.joints, fixed.joints);
    assert_eq!((floating.nq(), floating.nv()), (13, 12));
}

fn write_walker(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("floating");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn check_cli_takes_floating_base_and_reports_the_root() {
    let path = write_walker("walker.urdf", &walker(""));
    let run = |extra: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
            .arg("check")
            .arg(&path)
            .args(extra)
            .output()
            .unwrap();
        assert!(out.status.success(), "{out:?}");
        String::from_utf8(out.stdout).unwrap()
    };
    let fixed = run(&[]);
    assert!(!fixed.contains("free-flyer"), "{fixed}");
    let floating = run(&["--floating-base"]);
    assert!(
        floating.contains("root: free-flyer (base mass 5.5 kg; nq = 9, nv = 8)"),
        "{floating}"
    );
}

#[test]
fn stats_and_generate_cli_take_floating_base() {
    let path = write_walker("cli_walker.urdf", &walker(""));
    let run = |command: &str| {
        let out = Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
            .args([command, path.to_str().unwrap(), "--floating-base"])
            .output()
            .unwrap();
        assert!(out.status.success(), "{out:?}");
        String::from_utf8(out.stdout).unwrap()
    };
    let stats = run("stats");
    assert!(
        stats.contains("walker (2 DoF on a free-flying base: nq = 9, nv = 8"),
        "{stats}"
    );
    assert!(!stats.contains("forward_kinematics"), "{stats}");
    let code = run("generate");
    assert!(code.contains("impl ::dynctl_runtime::FloatingModel<9, 8> for Walker"));
    assert!(code.contains("pub const NQ: usize = 9;") && code.contains("pub const NV: usize = 8;"));
}

#[test]
fn builder_takes_floating_base() {
    let path = write_walker("builder_walker.urdf", &walker(""));
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("floating");
    let mut b = Builder::new(&path);
    b.out_dir(&out).emit_rerun_if_changed(false);
    let fixed = std::fs::read_to_string(b.generate().unwrap()).unwrap();
    assert!(fixed.contains("impl ::dynctl_runtime::RobotModel<2> for Walker"));
    let floating = std::fs::read_to_string(b.floating_base(true).generate().unwrap()).unwrap();
    assert!(floating.contains("impl ::dynctl_runtime::FloatingModel<9, 8> for Walker"));
    assert!(!floating.contains("RobotModel<"));
    // The opt-in groups keep their flags and generate their floating forms (P = 10 (2 + 1)).
    let all = b.regressor(true).parameters(true).derivatives(true);
    let groups = std::fs::read_to_string(all.generate().unwrap()).unwrap();
    for implemented in [
        "FloatingRegressorModel<9, 8, 30> for Walker",
        "FloatingBaseRegressorModel<9, 8, ",
        "FloatingParameterModel<9, 8, 30> for Walker",
        "FloatingDerivativeModel<9, 8> for Walker",
    ] {
        assert!(groups.contains(implemented), "no `{implemented}`");
    }
    assert!(!groups.contains("RobotModel<") && !groups.contains("dynctl_runtime::RegressorModel<"));
}
