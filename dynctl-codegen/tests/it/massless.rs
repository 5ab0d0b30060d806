//! Motions that move no mass (M(q) singular at every configuration) are refused with the joint
//! named, unless `allow_massless`; a massless link whose motion still moves a massive link
//! beyond it is accepted, and M is then positive definite.

use dynctl_codegen::{parse_urdf, parse_with, Builder, ErrorKind, Format, ParseOptions};
use dynctl_runtime::algorithms::crba;
use dynctl_runtime::nalgebra::DMatrix;
use dynctl_runtime::{Dynamic, Model};
use dynctl_test_rng::Rng;
use std::process::Command;

/// A link with mass 1 kg at `com` and principal moments `moments` (kg·m²).
fn massive(name: &str, com: &str, moments: [f64; 3]) -> String {
    let [x, y, z] = moments;
    format!(
        "<link name=\"{name}\"><inertial><origin xyz=\"{com}\"/><mass value=\"1\"/>\
         <inertia ixx=\"{x}\" iyy=\"{y}\" izz=\"{z}\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
    )
}

/// A joint of `kind` from `parent` to `child` at `xyz`, about `axis`.
fn joint(name: &str, kind: &str, parent: &str, child: &str, xyz: &str, axis: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
         <origin xyz=\"{xyz}\"/><axis xyz=\"{axis}\"/></joint>"
    )
}

/// A robot of `lines`, one element per line after `<robot>` (so element k is on line k + 2).
fn robot(lines: &[String]) -> String {
    format!("<robot name=\"t\">\n{}\n</robot>\n", lines.join("\n"))
}

/// M at seeded random configurations is symmetric positive definite (a Cholesky factor
/// exists), with its smallest eigenvalue clear of zero relative to the largest.
fn assert_mass_matrix_spd(model: &Model) {
    let n = model.nv();
    let mut rng = Rng::new(20261225);
    for _ in 0..20 {
        let q: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let mut m = vec![0.0; n * n];
        crba::<f64, Dynamic>(model, &q, &mut m);
        let m = DMatrix::from_column_slice(n, n, &m);
        let eig = m.clone().symmetric_eigen().eigenvalues;
        let (lo, hi) = (eig.min(), eig.max());
        assert!(lo > 1e-6 * hi, "M({q:?}) has eigenvalues {eig}");
        assert!(m.cholesky().is_some());
    }
}

const SUFFIX: &str = ", so M(q) is singular and forward dynamics (q̈, M⁻¹) undefined; give the \
                      links mass and inertia (a URDF `<inertial>`; a xacro inertial macro needs \
                      expanding first), or set the `allow_massless` option to use the model for \
                      kinematics only";

/// A massless link between two perpendicular joints (a 2-DoF gimbal), then a massive arm: each
/// joint moves the arm, so M is positive definite; and the same in a branched tree, the
/// massless hub carrying two massive links.
#[test]
fn a_massless_intermediate_link_is_accepted_and_m_is_positive_definite() {
    let gimbal = robot(&[
        "<link name=\"base\"/>".into(),
        "<link name=\"gimbal\"/>".into(),
        massive("arm", "0.3 0 0", [0.001, 0.01, 0.01]),
        joint("yaw", "continuous", "base", "gimbal", "0 0 0.1", "0 0 1"),
        joint("pitch", "continuous", "gimbal", "arm", "0 0 0", "0 1 0"),
    ]);
    let m = parse_urdf(&gimbal, "gimbal.urdf").unwrap();
    assert_eq!(m.joints[0].inertia.mass, 0.0);
    assert_mass_matrix_spd(&m);
    let hub = robot(&[
        "<link name=\"base\"/>".into(),
        "<link name=\"hub\"/>".into(),
        massive("left", "0 0.2 0", [0.01, 0.01, 0.01]),
        massive("right", "0 -0.2 0", [0.01, 0.01, 0.01]),
        joint("turn", "revolute", "base", "hub", "0 0 0", "0 0 1"),
        joint("l", "prismatic", "hub", "left", "0 0.1 0", "0 1 0"),
        joint("r", "revolute", "hub", "right", "0 -0.1 0", "1 0 0"),
    ]);
    let parsed = parse_with(&hub, "hub.urdf", Format::Urdf, ParseOptions::default()).unwrap();
    assert!(parsed.warnings.is_empty());
    assert_mass_matrix_spd(&parsed.model);
}

/// A revolute joint whose links (a moving one and one fixed to it) have no `<inertial>`.
#[test]
fn a_massless_revolute_subtree_is_refused_naming_the_joint() {
    let text = robot(&[
        "<link name=\"base\"/>".into(),
        massive("upper", "0.2 0 0", [0.01, 0.01, 0.01]),
        "<link name=\"lower\"/>".into(),
        "<link name=\"tool\"/>".into(),
        joint("shoulder", "revolute", "base", "upper", "0 0 0", "0 0 1"),
        joint("elbow", "revolute", "upper", "lower", "0.4 0 0", "0 0 1"),
        joint("flange", "fixed", "lower", "tool", "0.3 0 0", "0 0 1"),
    ]);
    let e = parse_urdf(&text, "arm.urdf").unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Massless);
    assert_eq!(
        e.to_string(),
        format!(
            "arm.urdf:7: joint `elbow`: the links it moves (`lower`) have zero mass and zero \
             inertia{SUFFIX}"
        )
    );
    // A link whose mass is on the axis, with no moment about it, is as immovable.
    let on_axis = text.replace(
        "<link name=\"lower\"/>",
        &massive("lower", "0 0 0.1", [0.01, 0.01, 0.0]),
    );
    let e = parse_urdf(&on_axis, "arm.urdf").unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "arm.urdf:7: joint `elbow`: the links it moves (`lower`) have their mass on its axis \
             and no rotational inertia about it{SUFFIX}"
        )
    );
}

/// A prismatic joint moves mass only: a subtree with rotational inertia but no mass is refused;
/// and every such joint of a massless subtree is counted.
#[test]
fn a_massless_prismatic_subtree_is_refused_naming_the_joint() {
    let rotor_only = "<link name=\"slider\"><inertial><mass value=\"0\"/>\
                      <inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>\
                      </inertial></link>";
    let text = robot(&[
        "<link name=\"base\"/>".into(),
        rotor_only.into(),
        joint("rail", "prismatic", "base", "slider", "0 0 0", "1 0 0"),
    ]);
    let e = parse_urdf(&text, "rail.urdf").unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Massless);
    assert_eq!(
        e.to_string(),
        format!("rail.urdf:4: joint `rail`: the links it moves (`slider`) have zero mass{SUFFIX}")
    );
    let chain = robot(&[
        "<link name=\"base\"/>".into(),
        "<link name=\"carriage\"/>".into(),
        "<link name=\"wrist\"/>".into(),
        joint("lift", "prismatic", "base", "carriage", "0 0 0", "0 0 1"),
        joint("twist", "revolute", "carriage", "wrist", "0 0 0.2", "1 0 0"),
    ]);
    let e = parse_urdf(&chain, "lift.urdf").unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "lift.urdf:5: joint `lift`: the links it moves (`carriage`, `wrist`) have zero mass \
             and zero inertia (so do the motions of `twist`){SUFFIX}"
        )
    );
}

/// Two coaxial joints with a massless link between them: each moves the arm, but turning them
/// in opposite senses moves nothing; the first is named.
#[test]
fn coaxial_joints_around_a_massless_link_are_refused() {
    let text = robot(&[
        "<link name=\"base\"/>".into(),
        "<link name=\"mid\"/>".into(),
        massive("arm", "0.3 0 0", [0.01, 0.01, 0.01]),
        joint("outer", "revolute", "base", "mid", "0 0 0", "0 0 1"),
        joint("inner", "revolute", "mid", "arm", "0 0 0.05", "0 0 1"),
    ]);
    let e = parse_urdf(&text, "coaxial.urdf").unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Massless);
    assert_eq!(
        e.to_string(),
        format!(
            "coaxial.urdf:5: joint `outer`: with the joints below it (`inner`) free, its motion \
             moves nothing: they can turn the links it moves (`mid`, `arm`) back (as a massless \
             link between coaxial joints does){SUFFIX}"
        )
    );
}

/// `allow_massless` (option, CLI flag, Builder) accepts the model with one warning; an
/// armature makes a massless joint's M positive, so it needs no option.
#[test]
fn allow_massless_accepts_with_a_warning_and_armature_is_mass() {
    let text = robot(&[
        "<link name=\"base\"/>".into(),
        "<link name=\"flag\"/>".into(),
        joint("mast", "revolute", "base", "flag", "0 0 0", "0 0 1"),
    ]);
    let allow = ParseOptions {
        allow_massless: true,
        ..ParseOptions::DEFAULT
    };
    let parsed = parse_with(&text, "flag.urdf", Format::Urdf, allow).unwrap();
    assert_eq!(parsed.model.dof(), 1);
    let warned: Vec<String> = parsed.warnings.iter().map(ToString::to_string).collect();
    assert_eq!(
        warned,
        ["flag.urdf:4: joint `mast`: the links it moves (`flag`) have zero mass and zero inertia: \
          accepted (allow_massless) for kinematics only; M(q) is singular, q̈ and M⁻¹ are not \
          finite"]
    );

    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("massless");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("flag.urdf");
    std::fs::write(&path, &text).unwrap();
    let run = |extra: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
            .arg("check")
            .arg(&path)
            .args(extra)
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (code, stderr) = run(&[]);
    assert_eq!(code, Some(1));
    assert!(
        stderr.contains("joint `mast`") && stderr.contains("`allow_massless`"),
        "{stderr}"
    );
    let (code, stderr) = run(&["--allow-massless"]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        stderr.contains("warning:") && stderr.contains("accepted (allow_massless)"),
        "{stderr}"
    );

    let mut builder = Builder::new(&path);
    builder.out_dir(&dir).emit_rerun_if_changed(false);
    let e = builder.generate().unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Massless);
    assert!(builder.allow_massless(true).generate().is_ok());

    let yaml = "name: t\nconvention: joints\njoints:\n  - name: mast\n    type: revolute\n    \
                axis: [0, 0, 1]\n    dynamics: {armature: 0.01}\n";
    let m = parse_with(yaml, "t.yaml", Format::Yaml, ParseOptions::default()).unwrap();
    assert!(m.warnings.is_empty());
    assert_mass_matrix_spd(&m.model);
}

/// A long chain of massive links is not singular, although its first joint's pivot (the chain
/// free beyond it) is far smaller than the whole chain's inertia about that joint: the pivots
/// are judged against the articulated inertia, not the composite one.
#[test]
fn a_long_massive_chain_is_accepted() {
    const LINKS: usize = 2000;
    let mut lines = vec!["<link name=\"l0\"/>".to_string()];
    for k in 1..=LINKS {
        lines.push(massive(&format!("l{k}"), "0 0 0.05", [0.01, 0.01, 0.005]));
        let axis = if k % 2 == 0 { "1 0 0" } else { "0 1 0" };
        let (parent, child) = (format!("l{}", k - 1), format!("l{k}"));
        lines.push(joint(
            &format!("j{k}"),
            "revolute",
            &parent,
            &child,
            "0 0 0.1",
            axis,
        ));
    }
    let parsed = parse_with(
        &robot(&lines),
        "chain.urdf",
        Format::Urdf,
        ParseOptions::default(),
    );
    assert_eq!(parsed.unwrap().model.dof(), LINKS);
}
