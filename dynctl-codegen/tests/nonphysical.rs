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
    let out = Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
        .args(args)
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
    let files = std::fs::read_dir(dir)
        .unwrap()
        .filter(|e| {
            let p = e.as_ref().unwrap().path();
            matches!(
                p.extension().and_then(|e| e.to_str()),
                Some("urdf" | "yaml")
            )
        })
        .count();
    let (code, stdout, stderr) = cli(&["check", "--all", dir]);
    assert_eq!(code, Some(0), "{stderr}");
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
    let summary = format!("{} of {files} descriptions accepted, 2 refused", files - 2);
    assert_eq!(lines[files], summary);

    let (code, stdout, _) = cli(&["check", "--all", dir, "--allow-nonphysical-inertia"]);
    assert_eq!(code, Some(0));
    let np = stdout.lines().find(|l| l.starts_with("nonphysical.urdf"));
    let np = np.expect("a line for nonphysical.urdf");
    assert!(
        np.contains("accepted  dof 2") && np.contains("1 warning(s)"),
        "{np}"
    );
    assert!(stdout.ends_with("1 refused\n"), "{stdout}");
}

/// `check --all` lists what it skipped and why (a xacro file, an MJCF and an SDF `.xml`),
/// checks an `.xml` whose root is `<robot>` as URDF, leaves other XML (`package.xml`) out,
/// prints the moving mass rounded, and on a free-flying base names no tip.
#[test]
fn check_all_says_what_it_skipped_and_names_no_tip_on_a_floating_base() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("check_all_skips");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("urdf")).unwrap();
    let two_link = std::fs::read_to_string(fixture("two_link.urdf")).unwrap();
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
        "<robot name=\"f\"><link name=\"world\"/><link name=\"trunk\">{tenth}</link>\
         <link name=\"leg\">{tenth}</link>\
         <joint name=\"root\" type=\"floating\"><parent link=\"world\"/><child link=\"trunk\"/></joint>\
         <joint name=\"hip\" type=\"revolute\"><parent link=\"trunk\"/><child link=\"leg\"/>\
         <origin xyz=\"0 0 -0.1\"/><axis xyz=\"0 1 0\"/>\
         <limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint></robot>"
    );
    let files = [
        ("urdf/arm.urdf", two_link.as_str()),
        (
            "urdf/arm.urdf.xacro",
            "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\"/>",
        ),
        ("lumped.xml", lumped.as_str()),
        ("floating.urdf", floating.as_str()),
        (
            "scene.xml",
            "<?xml version=\"1.0\"?>\n<!-- a scene -->\n<mujoco model=\"m\"/>",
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
            "floating.urdf        accepted  dof 1  free-flying base, nq 8 nv 7 (2 frames)  moving \
             mass 0.2 kg",
            "lumped.xml           accepted  dof 1  tip c (4 frames)  moving mass 0.3 kg",
            "scene.xml            skipped   MJCF",
            "urdf/arm.urdf        accepted  dof 2  tip tool (4 frames)  moving mass 3 kg",
            "urdf/arm.urdf.xacro  skipped   xacro, not expanded by check --all yet",
            "world.xml            skipped   SDF, not read by dynctl",
            "3 of 3 descriptions accepted, 0 refused; 3 skipped (1 xacro, 1 MJCF, 1 SDF)",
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
