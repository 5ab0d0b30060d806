//! `allow_nonphysical_inertia`: a description whose inertia breaks the triangle inequality (as
//! PR2's `sensor_mount_link` does) is refused by default with a message naming the option, and
//! accepted as written with it, with a warning naming the link and the violated condition; and
//! `check --all DIR`, the one-line-per-description triage report.

use dynctl_codegen::{load_model, load_model_with, Builder, ErrorKind, ParseOptions};
use dynctl_runtime::{GenericModel, RobotModel};
use dynctl_test_rng::Rng;
use std::path::PathBuf;
use std::process::Command;

const ALLOW: ParseOptions = ParseOptions {
    allow_nonphysical_inertia: true,
    ..ParseOptions::DEFAULT
};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

fn cli(args: &[&str]) -> (Option<i32>, String, String) {
    // No package search path from the environment: a xacro file's unknown package is refused.
    let out = Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
        .args(args)
        .env_remove("ROS_PACKAGE_PATH")
        .env_remove("AMENT_PREFIX_PATH")
        .output()
        .expect("run dynctl-codegen");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn refused_by_default_with_the_option_named() {
    let e = load_model(fixture("nonphysical.urdf")).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidInertia);
    let msg = e.to_string();
    for part in [
        "nonphysical.urdf:27:",
        "link `link2`",
        "triangle inequality (ixx + iyy < izz)",
        "allow_nonphysical_inertia",
    ] {
        assert!(msg.contains(part), "{part:?} not in {msg:?}");
    }
}

#[test]
fn accepted_with_a_warning_and_the_inertia_as_written() {
    let parsed = load_model_with(fixture("nonphysical.urdf"), ALLOW).unwrap();
    assert_eq!(parsed.warnings.len(), 1, "{:?}", parsed.warnings);
    let w = &parsed.warnings[0];
    assert_eq!(w.line(), Some(27));
    assert!(w.detail().starts_with("link `link2`: inertia"), "{w}");
    assert!(w.detail().contains("ixx + iyy < izz"), "{w}");
    // The inertia is kept as written: izz about the com, plus m·0.5² about the joint axis.
    let m = &parsed.model;
    let i = m.joints[1].inertia;
    assert!((i.ibar.0[2] - (0.08 + 0.25)).abs() < 1e-12, "{i:?}");
    // A physical description gives no warnings under the option.
    let fine = load_model_with(fixture("two_link.urdf"), ALLOW).unwrap();
    assert!(fine.warnings.is_empty());
    // The option relaxes the inertia conditions only: a negative mass is still refused.
    let text = std::fs::read_to_string(fixture("nonphysical.urdf")).unwrap();
    let negative = text.replacen("<mass value=\"1\"/>", "<mass value=\"-1\"/>", 1);
    let e = dynctl_codegen::parse_with(&negative, "n.urdf", dynctl_codegen::Format::Urdf, ALLOW)
        .unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidMass);
}

/// With the non-physical body, M stays symmetric and τ = M q̈ + n still holds (RNEA and CRBA
/// agree), forward dynamics inverts it where M is regular; here, a planar arm turning about z,
/// M is still positive definite because only izz enters it.
#[test]
fn the_dynamics_stay_consistent() {
    let model = load_model_with(fixture("nonphysical.urdf"), ALLOW)
        .unwrap()
        .model;
    let robot = GenericModel::<2>::new(model, None).unwrap();
    let mut rng = Rng::new(16);
    for _ in 0..20 {
        let q = dynctl_runtime::nalgebra::SVector::<f64, 2>::from_vec(rng.vec(2, -3.0, 3.0));
        let qd = dynctl_runtime::nalgebra::SVector::<f64, 2>::from_vec(rng.normal_vec(2));
        let qdd = dynctl_runtime::nalgebra::SVector::<f64, 2>::from_vec(rng.normal_vec(2));
        let m = robot.mass_matrix(&q);
        assert!((m - m.transpose()).norm() < 1e-12);
        let tau = robot.inverse_dynamics(&q, &qd, &qdd);
        let via_m = m * qdd + robot.nonlinear_effects(&q, &qd);
        assert!((tau - via_m).norm() < 1e-9 * (1.0 + tau.norm()));
        let back = robot.forward_dynamics(&q, &qd, &tau);
        assert!(
            (back - qdd).norm() < 1e-8 * (1.0 + qdd.norm()),
            "{back} vs {qdd}"
        );
    }
}

#[test]
fn builder_accepts_with_the_option_and_refuses_without() {
    let out = std::env::temp_dir().join(format!("dynctl-nonphysical-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let mut b = Builder::new(fixture("nonphysical.urdf"));
    b.out_dir(&out).emit_rerun_if_changed(false);
    let e = b.generate().unwrap_err();
    assert!(e.to_string().contains("allow_nonphysical_inertia"), "{e}");
    let file = b.allow_nonphysical_inertia(true).generate().unwrap();
    let code = std::fs::read_to_string(&file).unwrap();
    assert!(code.contains("impl"), "no code generated");
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn cli_flag_prints_the_warning_and_generates() {
    let path = fixture("nonphysical.urdf");
    let path = path.to_str().unwrap();
    let (code, stdout, stderr) = cli(&["generate", path]);
    assert_eq!(code, Some(1));
    assert!(stdout.is_empty());
    assert!(stderr.contains("allow_nonphysical_inertia"), "{stderr}");
    let (code, stdout, stderr) = cli(&["generate", path, "--allow-nonphysical-inertia"]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stdout.contains("@generated"));
    assert!(
        stderr.starts_with("warning: ") && stderr.contains("link `link2`"),
        "{stderr}"
    );
    let (code, stdout, stderr) = cli(&["check", path, "--allow-nonphysical-inertia"]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stdout.contains("dof: 2"), "{stdout}");
    assert!(stderr.contains("ixx + iyy < izz"), "{stderr}");
}

/// `check --all` over the fixtures: one line each, the bad axis and the non-physical inertia
/// refused with their reasons, then accepted (the inertia only) with the flag.
#[test]
fn check_all_triages_a_directory() {
    let dir = fixture("");
    let dir = dir.to_str().unwrap();
    let (code, stdout, stderr) = cli(&["check", "--all", dir]);
    assert_eq!(code, Some(0), "{stderr}");
    // One line per .urdf, .yaml and MJCF .xml (every .xml fixture is MJCF), subdirectories
    // included, then the summary.
    let mut files = 0;
    let mut pending = vec![fixture("")];
    while let Some(d) = pending.pop() {
        for entry in std::fs::read_dir(d).unwrap() {
            let p = entry.unwrap().path();
            match p.extension().and_then(|e| e.to_str()) {
                _ if p.is_dir() => pending.push(p),
                Some("urdf" | "yaml" | "xml") => files += 1,
                _ => {}
            }
        }
    }
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), files + 1, "{stdout}");
    let line = |name: &str| {
        *lines
            .iter()
            .find(|l| l.starts_with(name))
            .unwrap_or_else(|| panic!("no line for {name} in {stdout}"))
    };
    assert!(
        line("bad_axis.urdf").contains("refused   joint"),
        "{stdout}"
    );
    assert!(line("bad_axis.urdf").contains("axis is zero"), "{stdout}");
    let np = line("nonphysical.urdf");
    assert!(
        np.contains("refused") && np.contains("triangle inequality"),
        "{np}"
    );
    assert!(
        line("two_link.urdf").contains("accepted  dof 2  tip "),
        "{stdout}"
    );
    // MJCF: a model with includes is read whole; an include fragment alone is refused.
    assert!(
        line("mjcf_included.xml ").contains("accepted  dof 2  tip tool (4 frames)"),
        "{stdout}"
    );
    assert!(
        line("mjcf_parts/forearm.xml").contains("refused   <body>: not an element of <mujoco>"),
        "{stdout}"
    );
    assert!(
        line("mjcf_bad_include.xml").contains("refused   joint `socket`: type `ball`"),
        "{stdout}"
    );
    assert_eq!(
        lines[files],
        "10 of 15 descriptions accepted, 5 refused (URDF 4 of 6, YAML 3 of 3, MJCF 3 of 6 \
         accepted)"
    );

    let (code, stdout, _) = cli(&["check", "--all", dir, "--allow-nonphysical-inertia"]);
    assert_eq!(code, Some(0));
    let np = stdout.lines().find(|l| l.starts_with("nonphysical.urdf"));
    let np = np.expect("a line for nonphysical.urdf");
    assert!(
        np.contains("accepted  dof 2") && np.contains("1 warning(s)"),
        "{np}"
    );
    assert!(
        stdout.ends_with(
            "11 of 15 descriptions accepted, 4 refused (URDF 5 of 6, YAML 3 of 3, MJCF 3 of 6 \
             accepted)\n"
        ),
        "{stdout}"
    );
}

/// `check --all` over xacro files: each expanded with its arguments' defaults; one that needs
/// a package it cannot find, or an argument without a default, is refused naming it (with
/// the chain of macro calls on the same line); a macro library (`ur_macro.xacro`, even though
/// its include names a package not found) is skipped as no robot.
#[test]
fn check_all_expands_xacro_and_skips_macro_libraries() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/data/xacro");
    let (code, stdout, stderr) = cli(&["check", "--all", dir.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{stderr}");
    let line = |name: &str| {
        let l = stdout.lines().find(|l| l.starts_with(&format!("{name} ")));
        let l = l.unwrap_or_else(|| panic!("no line for {name} in {stdout}"));
        l[name.len()..].trim_start().to_string()
    };
    assert_eq!(
        line("macros.urdf.xacro"),
        "accepted  dof 3  tip arm_tool (5 frames)  moving mass 1.259 kg"
    );
    assert_eq!(
        line("args.urdf.xacro"),
        "accepted  dof 1  tip first (2 frames)  moving mass 3 kg"
    );
    let library = "skipped   xacro macro library (macros only, no robot)";
    for lib in [
        "errors/lib.xacro",
        "ur/urdf/ur_macro.xacro",
        "ur/urdf/inc/ur_common.xacro",
    ] {
        assert_eq!(line(lib), library);
    }
    let arg = line("errors/undefined_arg.urdf.xacro");
    assert!(
        arg.starts_with("refused   xacro: undefined argument `$(arg base_name)`"),
        "{arg}"
    );
    let package = line("ur/urdf/ur.urdf.xacro");
    assert!(
        package.starts_with("refused   xacro: unknown package `dynctl_ur_description`"),
        "{package}"
    );
    let in_macro = line("dirname.urdf.xacro");
    assert!(
        in_macro.starts_with("refused   xacro: unknown package `dynctl_parts`")
            && in_macro.contains("; in macro `wrist` called at "),
        "{in_macro}"
    );
    let summary = stdout.lines().last().unwrap();
    assert_eq!(
        summary,
        "2 of 22 descriptions accepted, 20 refused (YAML 0 of 7, xacro 2 of 15 accepted); \
         5 skipped (5 xacro macro library)"
    );
    // Each file on one line: no message spills onto the next.
    let files = stdout.lines().count() - 1;
    assert_eq!(files, 22 + 5, "{stdout}");
    // `--package` reaches every file: the three robots that use `dynctl_parts` now load.
    let parts = dir.join("packages/dynctl_parts");
    let package = format!("dynctl_parts={}", parts.display());
    let (code, stdout, stderr) = cli(&[
        "check",
        "--all",
        dir.to_str().unwrap(),
        "--package",
        &package,
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    for robot in [
        "find.urdf.xacro ",
        "package_url.urdf.xacro ",
        "nested/main.urdf.xacro ",
    ] {
        let l = stdout.lines().find(|l| l.starts_with(robot));
        assert!(
            l.is_some_and(|l| l.contains("accepted  dof")),
            "{robot}: {stdout}"
        );
    }
}

/// `check --all` checks MJCF `.xml` and xacro files, lists what it skipped and why (a xacro
/// macro library, an SDF `.xml`),
/// checks an `.xml` whose root is `<robot>` as URDF, leaves other XML (`package.xml`) out,
/// prints the moving mass rounded, and on a free-flying base names no tip.
#[test]
fn check_all_says_what_it_skipped_and_names_no_tip_on_a_floating_base() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("check_all_skips");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("urdf")).unwrap();
    let two_link = std::fs::read_to_string(fixture("two_link.urdf")).unwrap();
    // The xacro namespace: declared by the floating URDF too (expanded, counted as URDF).
    let ns = "xmlns:xacro=\"http://www.ros.org/wiki/xacro\"";
    // Three links of 0.1 kg: a sum with round-off (0.30000000000000004).
    let tenth = r#"<inertial><mass value="0.1"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>"#;
    let lumped = format!(
        "<robot name=\"r\"><link name=\"base\"/><link name=\"a\">{tenth}</link>\
         <link name=\"b\">{tenth}</link><link name=\"c\">{tenth}</link>\
         <joint name=\"j\" type=\"continuous\"><parent link=\"base\"/><child link=\"a\"/>\
         <origin xyz=\"0 0 0.1\"/><axis xyz=\"0 1 0\"/></joint>\
         <joint name=\"f1\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/>\
         <origin xyz=\"0.2 0 0\"/></joint>\
         <joint name=\"f2\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/>\
         <origin xyz=\"0.2 0 0\"/></joint></robot>"
    );
    let floating = format!(
        "<robot name=\"f\" {ns}><link name=\"world\"/><link name=\"trunk\">{tenth}</link>\
         <link name=\"leg\">{tenth}</link>\
         <joint name=\"root\" type=\"floating\"><parent link=\"world\"/><child link=\"trunk\"/></joint>\
         <joint name=\"hip\" type=\"revolute\"><parent link=\"trunk\"/><child link=\"leg\"/>\
         <origin xyz=\"0 0 -0.1\"/><axis xyz=\"0 1 0\"/>\
         <limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint></robot>"
    );
    // A xacro macro library, a robot that includes it and calls its macro, and one that needs
    // an argument nobody gives.
    let library = format!(
        "<robot {ns}><xacro:property name=\"m\" value=\"0.1\"/>\
         <xacro:macro name=\"body\" params=\"name\"><link name=\"${{name}}\">\
         <inertial><mass value=\"${{m}}\"/><inertia ixx=\"0.001\" iyy=\"0.001\" izz=\"0.001\" \
         ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link></xacro:macro></robot>"
    );
    let robot = format!(
        "<robot name=\"x\" {ns}><xacro:include filename=\"arm_macro.xacro\"/>\
         <link name=\"base\"/><xacro:body name=\"a\"/>\
         <joint name=\"j\" type=\"continuous\"><parent link=\"base\"/><child link=\"a\"/>\
         <axis xyz=\"0 1 0\"/></joint></robot>"
    );
    let needs_arg = format!("<robot name=\"n\" {ns}><link name=\"$(arg base)\"/></robot>");
    let files = [
        ("urdf/arm.urdf", two_link.as_str()),
        ("urdf/arm_macro.xacro", library.as_str()),
        ("urdf/arm.urdf.xacro", robot.as_str()),
        ("urdf/needs_arg.xacro", needs_arg.as_str()),
        ("lumped.xml", lumped.as_str()),
        ("floating.urdf", floating.as_str()),
        (
            "scene.xml",
            "<?xml version=\"1.0\"?>\n<!-- a scene -->\n<mujoco model=\"m\"><worldbody>\
             <body name=\"b\"><joint name=\"h\" type=\"hinge\" axis=\"0 1 0\"/>\
             <inertial pos=\"0 0 0\" mass=\"0.5\" diaginertia=\"0.01 0.01 0.01\"/></body>\
             </worldbody></mujoco>",
        ),
        ("world.xml", "<sdf version=\"1.6\"/>"),
        (
            "package.xml",
            "<package format=\"3\"><name>p</name></package>",
        ),
    ];
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    let (code, stdout, stderr) = cli(&["check", "--all", dir.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{stderr}");
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(
        lines,
        [
            "floating.urdf         accepted  dof 1  free-flying base, nq 8 nv 7 (2 frames)  moving \
             mass 0.2 kg",
            "lumped.xml            accepted  dof 1  tip c (4 frames)  moving mass 0.3 kg",
            "scene.xml             accepted  dof 1  tip b (2 frames)  moving mass 0.5 kg",
            "urdf/arm.urdf         accepted  dof 2  tip tool (4 frames)  moving mass 3 kg",
            "urdf/arm.urdf.xacro   accepted  dof 1  tip a (2 frames)  moving mass 0.1 kg",
            "urdf/arm_macro.xacro  skipped   xacro macro library (macros only, no robot)",
            "urdf/needs_arg.xacro  refused   xacro: undefined argument `$(arg base)`: declare it \
             with <xacro:arg name=\"base\" default=\"…\"/> or pass it (`--xacro-arg base=VALUE`, \
             `Builder::xacro_arg`, `xacro_args = { base = \"…\" }`)",
            "world.xml             skipped   SDF, not read by dynctl",
            "5 of 6 descriptions accepted, 1 refused (URDF 3 of 3, MJCF 1 of 1, xacro 1 of 2 \
             accepted); 2 skipped (1 xacro macro library, 1 SDF)",
        ],
        "{stdout}"
    );
    // `check` alone: the lumped mass rounded, and no default tip marked on a floating base.
    let (code, stdout, _) = cli(&["check", dir.join("lumped.xml").to_str().unwrap()]);
    assert_eq!(code, Some(0));
    assert!(stdout.contains("  0  a     0.3\n"), "{stdout}");
    assert!(stdout.contains("<- default tip"), "{stdout}");
    let (code, stdout, _) = cli(&["check", dir.join("floating.urdf").to_str().unwrap()]);
    assert_eq!(code, Some(0));
    assert!(stdout.contains("base mass 0.1 kg"), "{stdout}");
    assert!(
        !stdout.contains("<- default tip")
            && stdout.contains("frames (a free-flying base has no default tip"),
        "{stdout}"
    );
}
