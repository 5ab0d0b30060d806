//! Parsing and validation of robot descriptions (URDF and YAML), the errors of generating code
//! from them and the `check` CLI.

use dynctl_codegen::{
    generate, load_model, parse_urdf, parse_yaml, Builder, Error, ErrorKind, Generated, Model,
    Options,
};
use dynctl_runtime::algorithms::frame_placement;
use dynctl_runtime::model::{body_inertia, rpy_matrix};
use dynctl_runtime::spatial::{Inertia, Mat3, Pose, Vec3};
use dynctl_runtime::JointKind;
use dynctl_test_rng::Rng;
use std::path::PathBuf;
use std::process::Command;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

fn load(name: &str) -> Model {
    match load_model(fixture(name)) {
        Ok(m) => m,
        Err(e) => panic!("{name}: {e}"),
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn assert_pose(p: &Pose<f64>, q: &Pose<f64>, tol: f64) {
    for r in 0..3 {
        assert!(
            close(p.trans.0[r], q.trans.0[r], tol),
            "translation {p:?} != {q:?}"
        );
        for c in 0..3 {
            assert!(
                close(p.rot.0[r][c], q.rot.0[r][c], tol),
                "rotation {p:?} != {q:?}"
            );
        }
    }
}

fn assert_inertia(a: &Inertia<f64>, b: &Inertia<f64>, tol: f64) {
    assert!(close(a.mass, b.mass, tol), "mass {a:?} != {b:?}");
    for k in 0..3 {
        assert!(close(a.h.0[k], b.h.0[k], tol), "h {a:?} != {b:?}");
    }
    for k in 0..6 {
        assert!(close(a.ibar.0[k], b.ibar.0[k], tol), "ibar {a:?} != {b:?}");
    }
}

fn frame(m: &Model, name: &str) -> usize {
    m.frame_index(name)
        .unwrap_or_else(|| panic!("no frame `{name}`"))
}

// ---------------------------------------------------------------- URDF, positive

#[test]
fn two_link_urdf_fk_and_inertia() {
    let m = load("two_link.urdf");
    assert_eq!(m.name, "two_link");
    assert_eq!(m.base, "base_link");
    assert_eq!(m.dof(), 2);
    let names: Vec<_> = m.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["shoulder", "elbow"]);
    assert_eq!(m.parents().collect::<Vec<_>>(), [None, Some(0)]);
    // `0 0 2` normalised.
    assert_eq!(m.joints[1].axis, [0.0, 0.0, 1.0]);
    assert_eq!(m.joints[0].kind, JointKind::Revolute);
    assert_eq!(m.joints[1].kind, JointKind::Revolute);
    // Limits; continuous: unbounded position.
    let l0 = m.joints[0].limits.expect("shoulder limits");
    assert_eq!(
        (l0.lower, l0.upper, l0.velocity, l0.effort),
        (-2.5, 2.5, 3.0, 40.0)
    );
    let l1 = m.joints[1].limits.expect("elbow limits");
    assert!(l1.lower == f64::NEG_INFINITY && l1.upper == f64::INFINITY);
    // Inertias: h = m c, Ī = I_c + m (|c|² 1 − c cᵀ).
    let i0 = &m.joints[0].inertia;
    assert_eq!(i0.mass, 2.0);
    assert_eq!(i0.h.0, [1.0, 0.0, 0.0]);
    assert!(close(i0.ibar.0[0], 0.01, 1e-15));
    assert!(close(i0.ibar.0[1], 0.2 + 2.0 * 0.25, 1e-15));
    assert!(close(i0.ibar.0[2], 0.2 + 2.0 * 0.25, 1e-15));
    let i1 = &m.joints[1].inertia;
    assert_eq!(i1.mass, 1.0);
    assert_eq!(i1.h.0, [0.25, 0.0, 0.0]);
    // Frames: one per link, the tool frame being the default tip.
    let tool = frame(&m, "tool");
    assert_eq!(m.default_tip(), tool);
    assert_eq!(m.frames[tool].body, Some(1));
    assert_eq!(m.frames[frame(&m, "base_link")].body, None);
    // FK against the hand computation p = (0,0,0.1) + Rz(q1) [(1,0,0) + Rz(q2) (0.5,0,0)].
    let mut rng = Rng::new(0x9e3779b97f4a7c15);
    for _ in 0..20 {
        let q = [rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)];
        let p = frame_placement(&m, tool, &q);
        let (s1, c1) = q[0].sin_cos();
        let (s12, c12) = (q[0] + q[1]).sin_cos();
        let want = [c1 + 0.5 * c12, s1 + 0.5 * s12, 0.1];
        for k in 0..3 {
            assert!(
                close(p.trans.0[k], want[k], 1e-12),
                "{q:?}: {:?} != {want:?}",
                p.trans
            );
        }
        let rz = rpy_matrix([0.0, 0.0, q[0] + q[1]]);
        assert_pose(
            &p,
            &Pose {
                rot: rz,
                trans: Vec3(want),
            },
            1e-12,
        );
    }
}

#[test]
fn fixed_joint_lumping_is_exact() {
    let lumped = load("lumped.urdf");
    let reference = load("lumped_reference.urdf");
    assert_eq!(lumped.dof(), 1);
    let a = &lumped.joints[0].inertia;
    let b = &reference.joints[0].inertia;
    assert_eq!(a.mass, 2.0);
    let com = a.com();
    assert!(
        close(com.0[0], 0.5, 1e-15) && close(com.0[1], 0.0, 1e-15) && close(com.0[2], 0.0, 1e-15)
    );
    assert_inertia(a, b, 1e-12);
    // The merged link stays addressable at its placement on the body.
    let payload = &lumped.frames[frame(&lumped, "payload")];
    assert_eq!(payload.body, Some(0));
    assert_eq!(payload.placement.trans.0, [1.0, 0.0, 0.0]);
    assert_eq!(
        payload.placement.rot,
        rpy_matrix([0.0, 0.0, std::f64::consts::FRAC_PI_2])
    );
    // A frame fixed to the leaf body is the default tip.
    assert_eq!(lumped.default_tip(), frame(&lumped, "payload"));
}

#[test]
fn fixed_chain_from_the_root_merges_into_the_base() {
    let urdf = r#"<robot name="r">
  <link name="world"/>
  <link name="pedestal"><inertial><mass value="50"/>
    <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="arm"><inertial><mass value="2"/>
    <inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="bolt" type="fixed"><parent link="world"/><child link="pedestal"/>
    <origin xyz="0 0 0.5"/></joint>
  <joint name="j" type="prismatic"><parent link="pedestal"/><child link="arm"/>
    <axis xyz="0 0 -1"/><limit lower="0" upper="1" velocity="1" effort="1"/></joint>
</robot>"#;
    let m = parse_urdf(urdf, "r.urdf").expect("valid");
    assert_eq!(m.base, "world");
    assert_eq!(m.dof(), 1);
    assert_eq!(m.joints[0].parent, None);
    assert_eq!(m.joints[0].kind, JointKind::Prismatic);
    assert_eq!(m.joints[0].axis, [0.0, 0.0, -1.0]);
    assert_eq!(m.joints[0].placement.trans.0, [0.0, 0.0, 0.5]);
    let ped = &m.frames[frame(&m, "pedestal")];
    assert_eq!((ped.body, ped.placement.trans.0), (None, [0.0, 0.0, 0.5]));
    let p = frame_placement(&m, frame(&m, "arm"), &[0.25]);
    assert_eq!(p.trans.0, [0.0, 0.0, 0.25]);
}

#[test]
fn inertial_rpy_rotates_the_inertia() {
    let urdf = r#"<robot name="r">
  <link name="base"/>
  <link name="l"><inertial><origin xyz="0 0 0" rpy="0 0 1.5707963267948966"/><mass value="1"/>
    <inertia ixx="1" iyy="2" izz="3" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j" type="continuous"><parent link="base"/><child link="l"/></joint>
</robot>"#;
    let m = parse_urdf(urdf, "r.urdf").expect("valid");
    // Rz(90°) diag(1, 2, 3) Rz(90°)ᵀ = diag(2, 1, 3).
    assert_eq!(m.joints[0].inertia.ibar.0, [2.0, 1.0, 3.0, 0.0, 0.0, 0.0]);
    // The default axis is (1, 0, 0).
    assert_eq!(m.joints[0].axis, [1.0, 0.0, 0.0]);
    // A general rotation: the same as R I Rᵀ computed by hand.
    let rpy = [0.3, -0.4, 1.1];
    let urdf = urdf.replace("0 0 1.5707963267948966", "0.3 -0.4 1.1");
    let m = parse_urdf(&urdf, "r.urdf").expect("valid");
    let r = rpy_matrix(rpy).0;
    let d = [1.0, 2.0, 3.0];
    let e = |i: usize, j: usize| (0..3).map(|k| r[i][k] * d[k] * r[j][k]).sum::<f64>();
    let want = [e(0, 0), e(1, 1), e(2, 2), e(0, 1), e(0, 2), e(1, 2)];
    for (got, want) in m.joints[0].inertia.ibar.0.iter().zip(want) {
        assert!(close(*got, want, 1e-14), "{got} != {want}");
    }
}

#[test]
fn tree_joints_are_depth_first_in_document_order() {
    let m = load("tree.urdf");
    let names: Vec<_> = m.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(
        names,
        ["j_torso", "j_left", "j_left_hand", "j_right", "j_camera"]
    );
    assert_eq!(
        m.parents().collect::<Vec<_>>(),
        [None, Some(0), Some(1), Some(0), Some(0)]
    );
    // The fixed head is folded into the camera joint's placement.
    assert_eq!(m.joints[4].placement.trans.0, [0.0, 0.0, 0.5]);
    let head = &m.frames[frame(&m, "head")];
    assert_eq!(head.body, Some(0));
    let frames: Vec<_> = m.frames.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(
        frames,
        [
            "base_link",
            "torso",
            "left",
            "left_hand",
            "right",
            "head",
            "camera"
        ]
    );
    // Continuous without <limit>: unbounded; prismatic with limits.
    assert_eq!(m.joints[4].limits.map(|l| l.upper), Some(f64::INFINITY));
    assert_eq!(m.joints[3].limits.map(|l| l.upper), Some(0.1));
    assert!(m.joints[0].limits.is_some());
}

/// `JointOrder::Pinocchio` orders each link's child joints by name, fixed ones included (as
/// urdfdom does): the torso's children are `j_head` (fixed, carrying `j_camera`), `j_left`,
/// `j_right`; parents still come before children. The CLI takes it as `--joint-order`.
#[test]
fn pinocchio_joint_order_sorts_siblings_by_joint_name() {
    use dynctl_codegen::{load_model_with, JointOrder, ParseOptions};
    let options = ParseOptions {
        joint_order: JointOrder::Pinocchio,
        ..ParseOptions::DEFAULT
    };
    let m = load_model_with(fixture("tree.urdf"), options)
        .unwrap()
        .model;
    let names: Vec<_> = m.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(
        names,
        ["j_torso", "j_camera", "j_left", "j_left_hand", "j_right"]
    );
    assert_eq!(
        m.parents().collect::<Vec<_>>(),
        [None, Some(0), Some(0), Some(2), Some(0)]
    );
    // The same bodies, inertias and placements, in the new order.
    let file = load("tree.urdf");
    for j in &m.joints {
        let f = file.joints.iter().find(|f| f.name == j.name).unwrap();
        assert_eq!(
            (j.inertia, j.placement, j.axis),
            (f.inertia, f.placement, f.axis)
        );
    }
    assert_eq!(JointOrder::default(), JointOrder::File);

    let run = |order: &str| {
        Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
            .arg("check")
            .arg(fixture("tree.urdf"))
            .args(["--joint-order", order])
            .output()
            .expect("run dynctl-codegen")
    };
    let out = run("pinocchio");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let order: Vec<&str> = stdout
        .lines()
        .filter_map(|l| l.split_whitespace().nth(1).filter(|n| n.starts_with("j_")))
        .collect();
    assert_eq!(order, names, "{stdout}");
    let out = run("pinochio");
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("unknown joint order `pinochio` (expected file or pinocchio)"),
        "{stderr}"
    );
}

#[test]
fn mimic_is_parsed_and_the_joint_stays_independent() {
    let m = load("tree.urdf");
    let right = &m.joints[3];
    let mimic = right.mimic.as_ref().expect("mimic");
    assert_eq!(
        (mimic.joint.as_str(), mimic.multiplier, mimic.offset),
        ("j_left", -1.0, 0.5)
    );
    assert_eq!(right.kind, JointKind::Prismatic);
    assert_eq!(m.dof(), 5);
}

// ---------------------------------------------------------------- YAML, positive

/// The standard DH transform `Rz(θ+q) Tz(d) Tx(a) Rx(α)` as a 4×4 matrix.
fn dh_matrix(a: f64, alpha: f64, d: f64, theta: f64) -> [[f64; 4]; 4] {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    [
        [ct, -st * ca, st * sa, a * ct],
        [st, ct * ca, -ct * sa, a * st],
        [0.0, sa, ca, d],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

fn mul4(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut o = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            o[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    o
}

fn to_pose(t: &[[f64; 4]; 4]) -> Pose<f64> {
    let rot = Mat3([0, 1, 2].map(|i| [t[i][0], t[i][1], t[i][2]]));
    Pose {
        rot,
        trans: Vec3([t[0][3], t[1][3], t[2][3]]),
    }
}

/// Arm of `arm_dh.yaml`: per row (a, α, d, θ).
const ROWS: [[f64; 4]; 2] = [
    [0.3, std::f64::consts::FRAC_PI_2, 0.2, 0.1],
    [0.4, 0.0, 0.05, -0.2],
];

/// World placement of each DH frame and of the tip, from the DH matrix product.
fn dh_chain(q: &[f64; 2]) -> ([Pose<f64>; 2], Pose<f64>) {
    let t1 = dh_matrix(ROWS[0][0], ROWS[0][1], ROWS[0][2], ROWS[0][3] + q[0]);
    let t2 = mul4(
        &t1,
        &dh_matrix(ROWS[1][0], ROWS[1][1], ROWS[1][2], ROWS[1][3] + q[1]),
    );
    let mut tip = [[0.0; 4]; 4];
    for (k, row) in tip.iter_mut().enumerate() {
        row[k] = 1.0;
    }
    tip[2][3] = 0.05;
    let t_tip = mul4(&t2, &tip);
    ([to_pose(&t1), to_pose(&t2)], to_pose(&t_tip))
}

/// World-frame spatial inertia of body `i` of a model at `q`.
fn world_inertia(m: &Model, i: usize, q: &[f64]) -> Inertia<f64> {
    let f = frame(m, &m.joints[i].body);
    let body_pose = frame_placement(m, f, q).compose(&m.frames[f].placement.inverse());
    body_pose.act_inertia(&m.joints[i].inertia)
}

#[test]
fn dh_and_modified_dh_match_the_dh_product() {
    let dh = load("arm_dh.yaml");
    let mdh = load("arm_mdh.yaml");
    assert_eq!(dh.base, "base_link");
    assert_eq!(dh.dof(), 2);
    assert_eq!(
        dh.joints[0].limits.map(|l| (l.lower, l.upper, l.velocity)),
        Some((-2.0, 2.0, f64::INFINITY))
    );
    assert_eq!(dh.joints[1].limits, None);
    // Link data given in standard DH frames i, expressed in the world via the DH product.
    let links = [
        body_inertia(
            2.0,
            [-0.15, 0.0, 0.05],
            Mat3::identity(),
            [0.02, 0.03, 0.04, 0.0, 0.0, 0.0],
        ),
        body_inertia(
            1.5,
            [-0.2, 0.01, 0.02],
            Mat3::identity(),
            [0.01, 0.02, 0.025, 0.001, 0.0, 0.0],
        ),
    ];
    let mut rng = Rng::new(42);
    for _ in 0..20 {
        let q = [rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)];
        let (frames, tip) = dh_chain(&q);
        for m in [&dh, &mdh] {
            assert_eq!(m.default_tip(), frame(m, "tool"));
            assert_pose(&frame_placement(m, frame(m, "tool"), &q), &tip, 1e-12);
            for (i, link) in links.iter().enumerate() {
                assert_inertia(
                    &world_inertia(m, i, &q),
                    &frames[i].act_inertia(link),
                    1e-12,
                );
            }
        }
        // Standard DH frame i is addressable under the link's name.
        assert_pose(
            &frame_placement(&dh, frame(&dh, "upper"), &q),
            &frames[0],
            1e-12,
        );
        assert_pose(
            &frame_placement(&dh, frame(&dh, "fore"), &q),
            &frames[1],
            1e-12,
        );
    }
}

#[test]
fn joints_convention_allows_trees() {
    let m = load("tree_joints.yaml");
    assert_eq!(m.name, "forked");
    assert_eq!(m.base, "base");
    let names: Vec<_> = m.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["j1", "j2", "j3"]);
    assert_eq!(m.parents().collect::<Vec<_>>(), [None, Some(0), Some(0)]);
    assert_eq!(m.joints[1].kind, JointKind::Prismatic);
    assert_eq!(m.joints[2].axis, [0.0, 0.0, 1.0]);
    assert_eq!(m.joints[0].inertia.h.0, [0.0, 0.0, 0.05]);
    assert_eq!(m.joints[1].body, "link2");
    // Tip `tool` on the last joint's body; link3 at Rz(q1)(0, 0.3, 0) + (0, 0, 0.1).
    let tool = frame(&m, "tool");
    assert_eq!(m.frames[tool].body, Some(2));
    let q = [0.7, 0.1, -0.3];
    let p = frame_placement(&m, tool, &q);
    let (s, c) = 0.7_f64.sin_cos();
    assert!(close(p.trans.0[0], -0.3 * s, 1e-12) && close(p.trans.0[1], 0.3 * c, 1e-12));
    assert!(close(p.trans.0[2], 0.1, 1e-12));
    let p2 = frame_placement(&m, frame(&m, "link2"), &q);
    assert!(close(p2.trans.0[0], 0.3 * c, 1e-12) && close(p2.trans.0[1], 0.3 * s, 1e-12));
}

// ---------------------------------------------------------------- errors

/// Asserts the error of parsing `text` as `file`: its kind, line and that the message contains
/// each of `parts` (after `file:line:`).
fn expect_err(
    result: Result<Model, dynctl_codegen::Error>,
    kind: ErrorKind,
    file: &str,
    line: Option<usize>,
    parts: &[&str],
) {
    let e = match result {
        Ok(m) => panic!("expected an error, got a model of {} joints", m.dof()),
        Err(e) => e,
    };
    let msg = e.to_string();
    assert_eq!(e.kind(), kind, "{msg}");
    assert_eq!(e.line(), line, "{msg}");
    assert_eq!(e.file(), file);
    let prefix = match line {
        Some(l) => format!("{file}:{l}: "),
        None => format!("{file}: "),
    };
    assert!(
        msg.starts_with(&prefix),
        "{msg:?} does not start with {prefix:?}"
    );
    assert_eq!(e.message(), msg);
    for p in parts {
        assert!(msg.contains(p), "{msg:?} lacks {p:?}");
    }
}

/// Link `b` of [`urdf_with`]: a body with mass, so the joint moving it moves mass.
const LINK_B: &str = r#"<link name="b"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>"#;

/// A URDF with two links `a` and `b` (with mass), and `joint` (a `<joint>` element) starting
/// on line 4.
fn urdf_with(joint: &str) -> String {
    format!("<robot name=\"t\">\n  <link name=\"a\"/>\n  {LINK_B}\n  {joint}\n</robot>\n")
}

const J_OK: &str = r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>"#;

fn urdf_err(text: &str, kind: ErrorKind, line: Option<usize>, parts: &[&str]) {
    expect_err(
        parse_urdf(text, "robots/t.urdf"),
        kind,
        "robots/t.urdf",
        line,
        parts,
    );
}

fn yaml_err(text: &str, kind: ErrorKind, line: Option<usize>, parts: &[&str]) {
    expect_err(
        parse_yaml(text, "robots/t.yaml"),
        kind,
        "robots/t.yaml",
        line,
        parts,
    );
}

#[test]
fn error_missing_file() {
    let path = fixture("does_not_exist.urdf");
    let file = path.display().to_string();
    expect_err(
        load_model(&path),
        ErrorKind::Io,
        &file,
        None,
        &["cannot read the file"],
    );
}

#[test]
fn error_malformed_xml() {
    urdf_err(
        "<robot name=\"t\">\n  <link name=\"a\">\n</robot>\n",
        ErrorKind::Syntax,
        Some(3),
        &["malformed XML"],
    );
}

#[test]
fn error_not_a_robot() {
    urdf_err(
        "<model name=\"t\"/>",
        ErrorKind::Schema,
        Some(1),
        &["<model>", "expected <robot>"],
    );
}

#[test]
fn error_zero_axis() {
    let path = fixture("bad_axis.urdf");
    let file = path.display().to_string();
    expect_err(
        load_model(&path),
        ErrorKind::ZeroAxis,
        &file,
        Some(5),
        &["joint `j1`: axis is zero"],
    );
}

#[test]
fn error_unknown_parent_link() {
    let j = J_OK.replace("parent link=\"a\"", "parent link=\"nope\"");
    urdf_err(
        &urdf_with(&j),
        ErrorKind::UnknownLink,
        Some(4),
        &["joint `j`", "parent link `nope` does not exist"],
    );
}

#[test]
fn error_unknown_child_link() {
    let j = J_OK.replace("child link=\"b\"", "child link=\"nope\"");
    urdf_err(
        &urdf_with(&j),
        ErrorKind::UnknownLink,
        Some(4),
        &["joint `j`", "child link `nope` does not exist"],
    );
}

#[test]
fn error_two_roots() {
    let text = "<robot name=\"t\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n</robot>\n";
    urdf_err(
        text,
        ErrorKind::MultipleRoots,
        Some(3),
        &["link `b`", "second root", "`a`"],
    );
}

#[test]
fn error_cycle() {
    let text = r#"<robot name="t">
  <link name="root"/>
  <link name="a"/>
  <link name="b"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint>
</robot>"#;
    urdf_err(
        text,
        ErrorKind::Cycle,
        Some(6),
        &["joint `ba`", "cycle through links", "`a`", "`b`"],
    );
}

#[test]
fn error_link_with_two_parents() {
    let text = r#"<robot name="t">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="ac" type="fixed"><parent link="a"/><child link="c"/></joint>
  <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint>
</robot>"#;
    urdf_err(
        text,
        ErrorKind::MultipleParents,
        Some(6),
        &["joint `bc`", "link `c` already has parent joint `ac`"],
    );
}

fn urdf_link_b(inertial: &str) -> String {
    format!(
        "<robot name=\"t\">\n  <link name=\"a\"/>\n  <link name=\"b\"><inertial>{inertial}</inertial></link>\n  {J_OK}\n</robot>\n"
    )
}

#[test]
fn error_negative_mass() {
    let text = urdf_link_b(
        r#"<mass value="-1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/>"#,
    );
    urdf_err(
        &text,
        ErrorKind::InvalidMass,
        Some(3),
        &["link `b`", "mass -1 is negative"],
    );
}

#[test]
fn error_non_finite_number() {
    let text = urdf_link_b(
        r#"<mass value="NaN"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/>"#,
    );
    urdf_err(
        &text,
        ErrorKind::InvalidNumber,
        Some(3),
        &["link `b`", "<mass value=\"NaN\">", "finite number"],
    );
    let j = J_OK.replace("0 0 1", "0 x 1");
    urdf_err(
        &urdf_with(&j),
        ErrorKind::InvalidNumber,
        Some(4),
        &["joint `j`", "<axis xyz=\"0 x 1\">", "3 finite numbers"],
    );
}

#[test]
fn error_inertia_not_positive_semidefinite() {
    let text = urdf_link_b(
        r#"<mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="2" ixz="0" iyz="0"/>"#,
    );
    urdf_err(
        &text,
        ErrorKind::InvalidInertia,
        Some(3),
        &["link `b`", "not positive semi-definite"],
    );
}

#[test]
fn error_inertia_triangle_inequality() {
    let text = urdf_link_b(
        r#"<mass value="1"/><inertia ixx="1" iyy="1" izz="3" ixy="0" ixz="0" iyz="0"/>"#,
    );
    urdf_err(
        &text,
        ErrorKind::InvalidInertia,
        Some(3),
        &["link `b`", "triangle inequality", "ixx + iyy < izz"],
    );
    // Rounding at the 1e-10 relative level is tolerated.
    let text = urdf_link_b(
        r#"<mass value="1"/><inertia ixx="1" iyy="1" izz="2.0000000001" ixy="0" ixz="0" iyz="0"/>"#,
    );
    assert!(parse_urdf(&text, "t.urdf").is_ok());
}

#[test]
fn error_unsupported_joint_types() {
    // A `floating` joint is accepted at the root (tests/floating.rs).
    for ty in ["planar", "spherical"] {
        let j = J_OK.replace("revolute", ty);
        urdf_err(
            &urdf_with(&j),
            ErrorKind::UnsupportedJoint,
            Some(4),
            &["joint `j`", &format!("`{ty}` is not supported")],
        );
    }
    let j = J_OK.replace("revolute", "hinge");
    urdf_err(
        &urdf_with(&j),
        ErrorKind::UnsupportedJoint,
        Some(4),
        &["joint `j`", "unknown joint type `hinge`"],
    );
}

/// A misspelt joint type names the nearest type and every valid one; a word near none gets
/// the list alone.
#[test]
fn error_misspelt_joint_type_names_the_nearest() {
    let valid = "expected one of revolute, continuous, prismatic, fixed, floating";
    for (typo, meant) in [
        ("revolut", "revolute"),
        ("Revolute", "revolute"),
        ("contineous", "continuous"),
        ("prismatc", "prismatic"),
        ("fixd", "fixed"),
    ] {
        let e =
            parse_urdf(&urdf_with(&J_OK.replace("revolute", typo)), "robots/t.urdf").unwrap_err();
        assert_eq!(e.kind(), ErrorKind::UnsupportedJoint);
        assert_eq!(
            e.to_string(),
            format!(
                "robots/t.urdf:4: joint `j`: unknown joint type `{typo}` (did you mean \
                 `{meant}`?); {valid}"
            )
        );
    }
    let e = parse_urdf(
        &urdf_with(&J_OK.replace("revolute", "hinge")),
        "robots/t.urdf",
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        format!("robots/t.urdf:4: joint `j`: unknown joint type `hinge`; {valid}")
    );
    let e = parse_yaml(
        &YAML_OK.replace("type: revolute", "type: revolut"),
        "t.yaml",
    )
    .unwrap_err();
    assert_eq!(e.kind(), ErrorKind::UnsupportedJoint);
    assert_eq!(
        e.to_string(),
        "t.yaml:5: joint `j1`: field `type`: unknown joint type `revolut` (did you mean \
         `revolute`?); expected one of revolute, prismatic"
    );
}

#[test]
fn error_duplicate_names() {
    let text = "<robot name=\"t\">\n  <link name=\"a\"/>\n  <link name=\"a\"/>\n</robot>\n";
    urdf_err(
        text,
        ErrorKind::Duplicate,
        Some(3),
        &["link `a`", "duplicate link name", "line 2"],
    );
    let text = format!(
        "<robot name=\"t\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n  <link name=\"c\"/>\n  {J_OK}\n  {}\n</robot>\n",
        J_OK.replace("\"b\"", "\"c\"")
    );
    urdf_err(
        &text,
        ErrorKind::Duplicate,
        Some(6),
        &["joint `j`", "duplicate joint name"],
    );
}

#[test]
fn error_missing_required_attribute() {
    let j = r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <limit lower="0" upper="1"/></joint>"#;
    urdf_err(
        &urdf_with(j),
        ErrorKind::Schema,
        Some(5),
        &["joint `j`", "<limit>", "`velocity`"],
    );
    let j = r#"<joint name="j" type="revolute"><parent link="a"/></joint>"#;
    urdf_err(
        &urdf_with(j),
        ErrorKind::Schema,
        Some(4),
        &["joint `j`", "missing <child"],
    );
    // On a fixed joint too, though its limits are not read.
    let j = r#"<joint name="j" type="fixed"><parent link="a"/><child link="b"/>
    <limit effort="1"/></joint>"#;
    urdf_err(
        &urdf_with(j),
        ErrorKind::Schema,
        Some(5),
        &["joint `j`", "<limit>", "`velocity`"],
    );
}

#[test]
fn error_mimic_of_unknown_joint() {
    let j = J_OK.replace("</joint>", "<mimic joint=\"ghost\"/></joint>");
    urdf_err(
        &urdf_with(&j),
        ErrorKind::UnknownJoint,
        Some(4),
        &["joint `j`", "mimicked joint `ghost` does not exist"],
    );
}

#[test]
fn error_element_given_twice() {
    // A joint's single elements: the second is reported at its line, naming the first's.
    for (tag, element) in [
        ("origin", r#"<origin xyz="0 0 1"/>"#),
        ("limit", r#"<limit lower="0" upper="1" velocity="1"/>"#),
        ("dynamics", r#"<dynamics damping="1"/>"#),
        ("mimic", r#"<mimic joint="j"/>"#),
    ] {
        let j = J_OK.replace(
            "</joint>",
            &format!("\n    {element}\n    {element}</joint>"),
        );
        urdf_err(
            &urdf_with(&j),
            ErrorKind::Schema,
            Some(6),
            &[
                "joint `j`",
                &format!("<{tag}> given twice, first on line 5"),
            ],
        );
    }
    // J_OK (line 4) has an axis and a parent already.
    for (tag, element) in [
        ("axis", r#"<axis xyz="0 1 0"/>"#),
        ("parent", r#"<parent link="a"/>"#),
    ] {
        let j = J_OK.replace("</joint>", &format!("\n    {element}</joint>"));
        urdf_err(
            &urdf_with(&j),
            ErrorKind::Schema,
            Some(5),
            &[
                "joint `j`",
                &format!("<{tag}> given twice, first on line 4"),
            ],
        );
    }
    // A link's `<inertial>`, and the single elements inside one.
    let inertial = r#"<inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>"#;
    let text = format!(
        "<robot name=\"t\">\n  <link name=\"a\"/>\n  <link name=\"b\">{inertial}\n  {inertial}</link>\n  {J_OK}\n</robot>\n"
    );
    urdf_err(
        &text,
        ErrorKind::Schema,
        Some(4),
        &["link `b`", "<inertial> given twice, first on line 3"],
    );
    for tag in ["origin", "mass"] {
        let element = format!(
            "<{tag} {}/>",
            if tag == "mass" { "value=\"2\"" } else { "" }
        );
        let text = urdf_link_b(&format!(
            "{element}\n{element}<mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>"
        ));
        urdf_err(
            &text,
            ErrorKind::Schema,
            Some(4),
            &["link `b`", &format!("<{tag}> given twice, first on line 3")],
        );
    }
}

#[test]
fn error_safety_controller_and_calibration() {
    let j = J_OK.replace(
        "</joint>",
        "\n<safety_controller k_position=\"1\"/></joint>",
    );
    urdf_err(
        &urdf_with(&j),
        ErrorKind::Schema,
        Some(5),
        &[
            "joint `j`",
            "<safety_controller> lacks the `k_velocity` attribute",
        ],
    );
    let j = J_OK.replace("</joint>", "\n<calibration rising=\"up\"/></joint>");
    urdf_err(
        &urdf_with(&j),
        ErrorKind::InvalidNumber,
        Some(5),
        &[
            "joint `j`",
            "<calibration rising=\"up\">",
            "a finite number",
        ],
    );
    let j = J_OK.replace(
        "</joint>",
        "<safety_controller k_velocity=\"2\"/><calibration falling=\"0.5\"/></joint>",
    );
    assert!(parse_urdf(&urdf_with(&j), "t.urdf").is_ok());
}

/// The quaternion `[x, y, z, w]` of `rpy_matrix(rpy)` (Rz(y) Ry(p) Rx(r)).
fn rpy_quaternion([r, p, y]: [f64; 3]) -> [f64; 4] {
    let (sr, cr) = (r / 2.0).sin_cos();
    let (sp, cp) = (p / 2.0).sin_cos();
    let (sy, cy) = (y / 2.0).sin_cos();
    [
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    ]
}

#[test]
fn urdf_1_1_quaternion_origins() {
    let file = |version: &str, origin: &str| {
        format!(
            "<robot name=\"t\" version=\"{version}\">\n  <link name=\"a\"/>\n  \
             <link name=\"b\"><inertial>{origin}<mass value=\"1\"/>\
             <inertia ixx=\"1\" iyy=\"2\" izz=\"2.5\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n  \
             <joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>\n    \
             {origin}</joint>\n</robot>\n"
        )
    };
    let mut rng = Rng::new(11);
    for _ in 0..20 {
        let rpy = [
            rng.uniform(-3.0, 3.0),
            rng.uniform(-1.5, 1.5),
            rng.uniform(-3.0, 3.0),
        ];
        // Any positive scale: the quaternion is normalised.
        let scale = rng.uniform(0.5, 2.0);
        let q = rpy_quaternion(rpy).map(|c| c * scale);
        let quat = format!(
            "<origin xyz=\"1 2 3\" quat_xyzw=\"{} {} {} {}\"/>",
            q[0], q[1], q[2], q[3]
        );
        let euler = format!(
            "<origin xyz=\"1 2 3\" rpy=\"{} {} {}\"/>",
            rpy[0], rpy[1], rpy[2]
        );
        let a = parse_urdf(&file("1.1", &quat), "t.urdf").expect("valid");
        let b = parse_urdf(&file("1.1", &euler), "t.urdf").expect("valid");
        assert_pose(&a.joints[0].placement, &b.joints[0].placement, 1e-12);
        assert_inertia(&a.joints[0].inertia, &b.joints[0].inertia, 1e-12);
        assert_ne!(a.joints[0].placement.rot, rpy_matrix([0.0; 3]));
    }
    // Before 1.1 the attribute is not URDF (a 1.0 reader takes the identity): refused.
    let old = file("1.0", "<origin quat_xyzw=\"0 0 0.6 0.8\"/>");
    urdf_err(
        &old,
        ErrorKind::Schema,
        Some(3),
        &["link `b`", "quat_xyzw", "URDF 1.1", "version=\"1.1\""],
    );
    let unversioned = old.replace(" version=\"1.0\"", "");
    urdf_err(&unversioned, ErrorKind::Schema, Some(3), &["URDF 1.1"]);
    let unreadable = file("one", "<origin rpy=\"0 0 1\"/>");
    urdf_err(
        &unreadable,
        ErrorKind::Schema,
        Some(1),
        &["<robot version=\"one\">", "MAJOR.MINOR"],
    );
    let both = file("1.1", "<origin rpy=\"0 0 1\" quat_xyzw=\"0 0 0 1\"/>");
    urdf_err(
        &both,
        ErrorKind::Schema,
        Some(3),
        &["link `b`", "both `rpy` and `quat_xyzw`"],
    );
    let zero = file("1.2", "<origin quat_xyzw=\"0 0 0 0\"/>");
    urdf_err(
        &zero,
        ErrorKind::InvalidNumber,
        Some(3),
        &["link `b`", "quat_xyzw=\"0 0 0 0\"", "not all zero"],
    );
}

#[test]
fn urdf_1_2_limits_are_checked() {
    let with = |version: &str, limit: &str| {
        urdf_with(&J_OK.replace("</joint>", &format!("\n    {limit}</joint>"))).replace(
            "<robot name=\"t\">",
            &format!("<robot name=\"t\" version=\"{version}\">"),
        )
    };
    let reversed = r#"<limit lower="1" upper="-1" velocity="1"/>"#;
    let negative = r#"<limit lower="-1" upper="1" velocity="1" acceleration="-2"/>"#;
    urdf_err(
        &with("1.2", reversed),
        ErrorKind::Schema,
        Some(5),
        &["joint `j`", "upper -1 is below lower 1"],
    );
    urdf_err(
        &with("1.2", negative),
        ErrorKind::InvalidNumber,
        Some(5),
        &["joint `j`", "acceleration=\"-2\"", "non-negative"],
    );
    // URDF 1.0 has neither rule (nor `acceleration`): read as written.
    let m = parse_urdf(&with("1.0", reversed), "t.urdf").expect("valid");
    let l = m.joints[0].limits.expect("limits");
    assert_eq!((l.lower, l.upper), (1.0, -1.0));
    assert!(parse_urdf(&with("1.0", negative), "t.urdf").is_ok());
    let unlimited = r#"<limit lower="-1" upper="1" velocity="1" jerk="inf"/>"#;
    assert!(parse_urdf(&with("1.2", unlimited), "t.urdf").is_ok());
}

const YAML_OK: &str = "name: t
convention: dh
joints:
  - name: j1
    type: revolute
    a: 0.1
    alpha: 0.0
    d: 0.0
    theta: 0.0
";

/// [`YAML_OK`] with mass on its link (without, the joint would move no mass: refused).
fn yaml_with_mass(text: &str) -> String {
    format!("{text}    link: {{mass: 1, com: [-0.05, 0, 0], inertia: {{ixx: 0.01, iyy: 0.01, izz: 0.01}}}}\n")
}

#[test]
fn yaml_ok_baseline() {
    let m = parse_yaml(&yaml_with_mass(YAML_OK), "t.yaml").expect("valid");
    assert_eq!(
        (m.dof(), m.base.as_str(), m.joints[0].body.as_str()),
        (1, "base", "link1")
    );
}

#[test]
fn error_yaml_unknown_field() {
    let text = YAML_OK.replace("    d: 0.0\n", "    d: 0.0\n    offset: 1\n");
    yaml_err(
        &text,
        ErrorKind::Schema,
        Some(9),
        &["joint `j1`", "unknown field `offset`"],
    );
    let text = format!("{YAML_OK}    link: {{name: l, masss: 1}}\n");
    yaml_err(
        &text,
        ErrorKind::Schema,
        Some(10),
        &["joint `j1`", "unknown field `link.masss`"],
    );
}

#[test]
fn error_yaml_missing_field() {
    let text = YAML_OK.replace("    alpha: 0.0\n", "");
    yaml_err(
        &text,
        ErrorKind::Schema,
        Some(4),
        &["joint `j1`", "missing field `alpha`"],
    );
}

#[test]
fn error_yaml_wrong_type() {
    let text = YAML_OK.replace("a: 0.1", "a: long");
    yaml_err(
        &text,
        ErrorKind::Schema,
        Some(6),
        &[
            "joint `j1`",
            "field `a`",
            "expected a number, found a string",
        ],
    );
    let text = format!("{YAML_OK}    link: {{com: [1, 2]}}\n");
    yaml_err(
        &text,
        ErrorKind::InvalidNumber,
        Some(10),
        &["joint `j1`", "field `link.com`", "expected 3 numbers"],
    );
}

#[test]
fn error_yaml_bad_convention() {
    let text = YAML_OK.replace("convention: dh", "convention: craig");
    yaml_err(
        &text,
        ErrorKind::Schema,
        Some(2),
        &["field `convention`", "unknown convention `craig`"],
    );
}

#[test]
fn error_yaml_unknown_parent() {
    let text = "name: t\nconvention: joints\njoints:\n  - name: j1\n    type: revolute\n    axis: [0, 0, 1]\n    parent: j0\n";
    yaml_err(
        text,
        ErrorKind::UnknownJoint,
        Some(7),
        &["joint `j1`", "field `parent`", "no joint is named `j0`"],
    );
}

#[test]
fn error_yaml_zero_axis_and_bad_inertia() {
    let text = "name: t\nconvention: joints\njoints:\n  - name: j1\n    type: prismatic\n    axis: [0, 0, 0]\n";
    yaml_err(
        text,
        ErrorKind::ZeroAxis,
        Some(6),
        &["joint `j1`: axis is zero"],
    );
    let text =
        format!("{YAML_OK}    link:\n      mass: 1\n      inertia: {{ixx: 1, iyy: 1, izz: 5}}\n");
    yaml_err(
        &text,
        ErrorKind::InvalidInertia,
        Some(11),
        &["link `link1`", "triangle inequality"],
    );
}

#[test]
fn error_yaml_syntax_and_duplicate_key() {
    yaml_err(
        "name: t\nconvention: [dh\n",
        ErrorKind::Syntax,
        Some(2),
        &["malformed YAML"],
    );
    let text = YAML_OK.replace("    d: 0.0\n", "    d: 0.0\n    a: 0.2\n");
    let e = parse_yaml(&text, "robots/t.yaml").expect_err("duplicate key");
    assert!(
        matches!(e.kind(), ErrorKind::Syntax | ErrorKind::Schema),
        "{e}"
    );
    assert_eq!(e.line(), Some(9), "{e}");
    assert!(e.to_string().starts_with("robots/t.yaml:9: "), "{e}");
    assert!(
        e.to_string().contains("duplicate") && !e.to_string().contains("DuplicateKeyPolicy"),
        "{e}"
    );
}

#[test]
fn error_yaml_duplicate_link_names() {
    let text = format!("{YAML_OK}    link: {{name: tool}}\n");
    yaml_err(
        &text,
        ErrorKind::Duplicate,
        Some(10),
        &["link `tool`", "clashes with the tip frame"],
    );
    // The base link is on the document's first line.
    for conv in ["dh", "modified_dh"] {
        let text = YAML_OK.replace("convention: dh", &format!("convention: {conv}"));
        yaml_err(
            &format!("{text}    link: {{name: base}}\n"),
            ErrorKind::Duplicate,
            Some(10),
            &["link `base`", "duplicate link name (first at line 1)"],
        );
        yaml_err(
            &format!("{text}tip: {{name: base}}\n"),
            ErrorKind::Duplicate,
            Some(10),
            &["link `base`", "clashes with the tip frame"],
        );
    }
    let text = YAML_OK.replace(
        "joints:",
        "joints:\n  - {name: j0, type: revolute, a: 0, alpha: 0, d: 0, theta: 0, link: {name: l}}",
    );
    yaml_err(
        &format!("{text}    link: {{name: l}}\n"),
        ErrorKind::Duplicate,
        Some(11),
        &["link `l`", "duplicate link name (first at line 4)"],
    );
}

#[test]
fn yaml_joint_may_be_named_like_the_tip_joint() {
    // The tip's fixed joint is merged away: its name must not clash with a row's.
    for conv in ["dh", "modified_dh"] {
        let text = YAML_OK
            .replace("convention: dh", &format!("convention: {conv}"))
            .replace("name: j1", "name: tool_fixed");
        let m = parse_yaml(&yaml_with_mass(&text), "t.yaml").expect("valid");
        assert_eq!(m.joints[0].name, "tool_fixed");
        assert_eq!(m.frames.last().map(|f| f.name.as_str()), Some("tool"));
    }
}

// ---------------------------------------------------------------- generation errors

/// Asserts a generation error: its kind, that it has no line and names `file`, and that the
/// message contains each of `parts`.
fn expect_gen_err(
    result: Result<impl std::fmt::Debug, Error>,
    kind: ErrorKind,
    file: &str,
    parts: &[&str],
) {
    let e = result.expect_err("expected a generation error");
    let msg = e.to_string();
    assert_eq!((e.kind(), e.line(), e.file()), (kind, None, file), "{msg}");
    for p in parts {
        assert!(msg.contains(p), "{msg:?} lacks {p:?}");
    }
}

fn generate_2r(opts: Options) -> Result<Generated, Error> {
    generate(&load("two_link.urdf"), "two_link.urdf", &opts)
}

#[test]
fn generate_ok_baseline() {
    let g = generate_2r(Options {
        tip: Some("link2".into()),
        name: Some("TwoLink".into()),
        gravity: Some([0.0, -9.81, 0.0]),
        ..Options::default()
    })
    .expect("valid options");
    assert_eq!(
        (g.type_name.as_str(), g.tip.as_str(), g.dof),
        ("TwoLink", "link2", 2)
    );
}

#[test]
fn error_unknown_tip() {
    let opts = Options {
        tip: Some("nowhere".into()),
        ..Options::default()
    };
    expect_gen_err(
        generate_2r(opts),
        ErrorKind::UnknownTip,
        "two_link.urdf",
        &["unknown tip `nowhere`", "link2"],
    );
}

#[test]
fn error_invalid_type_name() {
    for bad in ["2link", "two-link", "r#match", "fn", ""] {
        let opts = Options {
            name: Some(bad.into()),
            ..Options::default()
        };
        expect_gen_err(
            generate_2r(opts),
            ErrorKind::InvalidName,
            "two_link.urdf",
            &[&format!("`{bad}` is not a valid Rust type name")],
        );
    }
}

#[test]
fn error_non_finite_gravity() {
    for g in [[0.0, 0.0, f64::NAN], [f64::INFINITY, 0.0, -9.81]] {
        let opts = Options {
            gravity: Some(g),
            ..Options::default()
        };
        expect_gen_err(
            generate_2r(opts),
            ErrorKind::InvalidGravity,
            "two_link.urdf",
            &["gravity", "is not finite"],
        );
    }
}

#[test]
fn error_model_that_does_not_validate() {
    // Hand-assembled: joint 0 names itself as parent (parents must come first).
    let mut model = load("two_link.urdf");
    model.joints[0].parent = Some(0);
    expect_gen_err(
        generate(&model, "hand-made", &Options::default()),
        ErrorKind::InvalidModel,
        "hand-made",
        &["parent index 0 is not before its own index 0"],
    );
}

#[test]
fn error_builder_without_out_dir() {
    // Test binaries of this crate get no OUT_DIR (it has no build script).
    assert!(std::env::var_os("OUT_DIR").is_none());
    let mut builder = Builder::new(fixture("two_link.urdf"));
    builder.emit_rerun_if_changed(false);
    let path = fixture("two_link.urdf").display().to_string();
    expect_gen_err(
        builder.generate(),
        ErrorKind::OutDirNotSet,
        &path,
        &["OUT_DIR is not set", "Builder::out_dir"],
    );
}

#[test]
fn error_builder_cannot_write() {
    let missing = std::env::temp_dir()
        .join("dynctl-no-such-dir")
        .join("deeper");
    let mut builder = Builder::new(fixture("two_link.urdf"));
    builder.emit_rerun_if_changed(false).out_dir(&missing);
    let out = missing.join("two_link.rs").display().to_string();
    expect_gen_err(
        builder.generate(),
        ErrorKind::Write,
        &out,
        &["cannot write"],
    );
}

// ---------------------------------------------------------------- CLI

#[test]
fn cli_check_prints_the_joint_order() {
    let out = Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
        .arg("check")
        .arg(fixture("tree.urdf"))
        .output()
        .expect("run dynctl-codegen");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("robot: tree\n"), "{stdout}");
    assert!(stdout.contains("dof: 5\n"), "{stdout}");
    let order: Vec<&str> = stdout
        .lines()
        .filter_map(|l| l.split_whitespace().nth(1).filter(|n| n.starts_with("j_")))
        .collect();
    assert_eq!(
        order,
        ["j_torso", "j_left", "j_left_hand", "j_right", "j_camera"],
        "{stdout}"
    );
    let row: Vec<&str> = stdout
        .lines()
        .find(|l| l.contains(" j_left "))
        .unwrap_or("")
        .split_whitespace()
        .collect();
    assert_eq!(
        row,
        ["1", "j_left", "revolute", "j_torso", "[1,", "0,", "0]"],
        "{stdout}"
    );
    assert!(
        stdout
            .lines()
            // The chain from the base branches at the torso: the default tip is the frame
            // fixed farthest out on it.
            .any(|l| l.contains("head") && l.contains("<- default tip")),
        "{stdout}"
    );
    // Deterministic.
    let again = Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
        .arg("check")
        .arg(fixture("tree.urdf"))
        .output()
        .expect("run dynctl-codegen");
    assert_eq!(out.stdout, again.stdout);
}

/// `dynctl-codegen stats ARGS…` on the UR5: its stdout, or its stderr on failure.
fn stats(args: &[&str]) -> Result<String, String> {
    let ur5 = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../robots/ur5.urdf");
    let out = Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
        .arg("stats")
        .arg(ur5)
        .args(args)
        .output()
        .expect("run dynctl-codegen");
    match out.status.success() {
        true => Ok(String::from_utf8_lossy(&out.stdout).into_owned()),
        false => Err(String::from_utf8_lossy(&out.stderr).into_owned()),
    }
}

/// The `add` and `mul` counts of the text row of `function` for `frame` (`None`: a row
/// without a frame).
fn stats_row(text: &str, function: &str, frame: Option<&str>) -> Option<(u64, u64)> {
    text.lines().find_map(|l| {
        let cells: Vec<&str> = l.split_whitespace().collect();
        // A row without a frame has a blank frame cell: its counts follow the name.
        let counts = match (cells.first(), frame) {
            (Some(&f), Some(frame)) if f == function && cells.get(1) == Some(&frame) => &cells[2..],
            (Some(&f), None) if f == function => &cells[1..],
            _ => return None,
        };
        Some((counts.first()?.parse().ok()?, counts.get(1)?.parse().ok()?))
    })
}

#[test]
fn cli_stats_frame_lists_each_frames_functions_and_the_fused_terms() {
    let text = stats(&["--frame", "forearm_link", "--frame", "tool0"]).unwrap();
    assert!(text.lines().nth(1).unwrap().contains(" frame "), "{text}");
    for frame in ["forearm_link", "tool0"] {
        for f in ["frame_pose", "frame_jacobian", "frame_jacobian_dot_qdot"] {
            let (add, mul) = stats_row(&text, f, Some(frame)).unwrap_or_else(|| {
                panic!("no row for {f} of {frame}:\n{text}");
            });
            assert!(add > 0 && mul > 0, "{f} of {frame}: {add} add {mul} mul");
        }
    }
    // The fused terms cover both frames, M and n: more than M alone, fewer than the sum of
    // what they fuse (the shared chain and sines are counted once).
    let row = |f| stats_row(&text, f, None).unwrap_or_else(|| panic!("no {f} row:\n{text}"));
    let (fused, m, n) = (
        row("frames_dynamics_terms"),
        row("mass_matrix"),
        row("nonlinear_effects"),
    );
    let frames: u64 = ["forearm_link", "tool0"]
        .iter()
        .flat_map(|frame| {
            ["frame_pose", "frame_jacobian", "frame_jacobian_dot_qdot"]
                .map(|f| stats_row(&text, f, Some(frame)).unwrap().1)
        })
        .sum();
    assert!(fused.1 > m.1, "{text}");
    assert!(fused.1 < m.1 + n.1 + frames, "{text}");
    // JSON: a frame's function under its generated name, with the frame.
    let json = stats(&["--frame", "forearm_link", "--frame", "tool0", "--json"]).unwrap();
    assert!(json.contains("\"frame_jacobian_1\": {\"add\": "), "{json}");
    assert!(json.contains(", \"frame\": \"tool0\"}"), "{json}");
    assert!(json.contains("\"frames_dynamics_terms\": {"), "{json}");
    // Without frames, no frame column and no frame rows.
    let plain = stats(&[]).unwrap();
    assert!(!plain.contains("frame"), "{plain}");
    // An unknown frame is an error naming it and the model's frames.
    let err = stats(&["--frame", "nose"]).unwrap_err();
    assert!(
        err.contains("unknown frame `nose`") && err.contains("wrist_3_link"),
        "{err}"
    );
}

#[test]
fn cli_check_fails_with_the_message_on_a_bad_file() {
    let path = fixture("bad_axis.urdf");
    let out = Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
        .arg("check")
        .arg(&path)
        .output()
        .expect("run dynctl-codegen");
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    let stderr = String::from_utf8_lossy(&out.stderr);
    let want = format!("{}:5: joint `j1`: axis is zero", path.display());
    assert!(stderr.contains(&want), "{stderr}");
}

#[test]
fn truncated_and_mangled_files_give_errors_not_panics() {
    for name in [
        "two_link.urdf",
        "tree.urdf",
        "lumped.urdf",
        "arm_dh.yaml",
        "tree_joints.yaml",
    ] {
        let text = std::fs::read_to_string(fixture(name)).expect("fixture");
        let cuts = (0..text.len())
            .step_by(5)
            .filter(|&c| text.is_char_boundary(c));
        for cut in cuts {
            let _ = dynctl_codegen::parse(&text[..cut], name, dynctl_codegen::Format::Urdf);
            let _ = dynctl_codegen::parse(&text[..cut], name, dynctl_codegen::Format::Yaml);
        }
        // Every digit replaced by a minus sign or a letter, one at a time.
        for (k, _) in text.match_indices(|c: char| c.is_ascii_digit()).step_by(3) {
            for sub in ["-", "x"] {
                let mangled = format!("{}{sub}{}", &text[..k], &text[k + 1..]);
                let _ = dynctl_codegen::parse(&mangled, name, dynctl_codegen::Format::Urdf);
                let _ = dynctl_codegen::parse(&mangled, name, dynctl_codegen::Format::Yaml);
            }
        }
    }
}

#[test]
fn urdf_dynamics_and_yaml_keys_give_the_actuators() {
    let urdf = std::fs::read_to_string(fixture("two_link.urdf")).unwrap();
    let with = urdf.replace(
        "<axis xyz=\"0 0 2\"/>",
        "<axis xyz=\"0 0 2\"/>\n    <dynamics damping=\"0.5\" friction=\"1.25\"/>",
    );
    let m = parse_urdf(&with, "two_link.urdf").unwrap();
    let a = m.joints[1].actuator;
    assert_eq!(
        (a.viscous, a.coulomb, a.armature, a.offset),
        (0.5, 1.25, 0.0, 0.0)
    );
    assert!(m.joints[0].actuator.is_zero());
    let bad = urdf.replace(
        "<axis xyz=\"0 0 2\"/>",
        "<axis xyz=\"0 0 2\"/>\n    <dynamics damping=\"-0.5\"/>",
    );
    let e = parse_urdf(&bad, "two_link.urdf").unwrap_err().to_string();
    assert!(
        e.contains("two_link.urdf") && e.contains("`elbow`") && e.contains("damping"),
        "{e}"
    );

    let yaml = std::fs::read_to_string(fixture("tree_joints.yaml")).unwrap();
    let with = yaml.replace(
        "    axis: [1, 0, 0]",
        "    axis: [1, 0, 0]\n    dynamics: {armature: 0.1, damping: 0.3, friction: 0.2, offset: -0.05}",
    );
    let m = parse_yaml(&with, "tree.yaml").unwrap();
    let a = m.joints.iter().find(|j| j.name == "j2").unwrap().actuator;
    assert_eq!(
        (a.armature, a.viscous, a.coulomb, a.offset),
        (0.1, 0.3, 0.2, -0.05)
    );
    let bad = yaml.replace(
        "    axis: [1, 0, 0]",
        "    axis: [1, 0, 0]\n    dynamics: {armature: -0.1}",
    );
    let e = parse_yaml(&bad, "tree.yaml").unwrap_err().to_string();
    assert!(
        e.contains("tree.yaml") && e.contains("dynamics.armature"),
        "{e}"
    );
    let unknown = yaml.replace(
        "    axis: [1, 0, 0]",
        "    axis: [1, 0, 0]\n    dynamics: {stiction: 1}",
    );
    let e = parse_yaml(&unknown, "tree.yaml").unwrap_err().to_string();
    assert!(e.contains("stiction"), "{e}");
}

/// iCub's and Romeo's exporters write `<texture/>` without a `filename`; textures play no part
/// in the dynamics, so such a file loads, with the same model and line numbers as without the
/// element.
#[test]
fn texture_without_a_filename_is_ignored() {
    let plain = urdf_link_b(
        r#"<mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/>"#,
    );
    let textured = plain.replace(
        "<link name=\"a\"/>",
        "<link name=\"a\"><visual><geometry><box size=\"1 1 1\"/></geometry>\
         <material name=\"m\"><texture /></material></visual></link>",
    );
    assert_ne!(plain, textured);
    let a = parse_urdf(&plain, "t.urdf").unwrap();
    let b = parse_urdf(&textured, "t.urdf").unwrap();
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
    let bad = textured.replace("izz=\"1\"", "izz=\"3\"");
    let e = parse_urdf(&bad, "t.urdf").unwrap_err();
    assert_eq!(e.line(), Some(3), "{e}");
}

#[test]
fn cli_output_into_a_closed_pipe_ends_quietly() {
    use std::io::Read as _;
    use std::process::Stdio;
    // A reader that stops after a few bytes (`| head -c 16`): the generated code is far longer
    // than the pipe buffer, so the writer meets the closed pipe.
    for args in [&["generate"][..], &["generate", "--derivatives"][..]] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
            .args(args)
            .arg(fixture("../../../robots/panda.urdf"))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("run dynctl-codegen");
        let mut head = [0u8; 16];
        child.stdout.take().unwrap().read_exact(&mut head).unwrap();
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

#[test]
fn cli_check_stats_and_generate_read_mjcf() {
    let run = |args: &[&str], file: &str| {
        let out = Command::new(env!("CARGO_BIN_EXE_dynctl-codegen"))
            .arg(args[0])
            .arg(fixture(file))
            .args(&args[1..])
            .output()
            .expect("run dynctl-codegen");
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        assert!(
            out.status.success(),
            "{args:?} {file}: {stdout}{}",
            String::from_utf8_lossy(&out.stderr)
        );
        stdout
    };
    let check = run(&["check"], "mjcf_closed_chain.xml");
    assert!(
        check.contains("robot: closed_chain\n") && check.contains("dof: 2\n"),
        "{check}"
    );
    assert!(
        check.contains("equality constraints (read, not part of the model's dynamics):\n")
            && check.contains("connect `loop`: body `left` to `right`, anchor [0.0, 0.0, -1.0]"),
        "{check}"
    );
    assert!(check.contains("left_tip"), "the site is a frame: {check}");
    let stats = run(&["stats", "--frame", "tool"], "mjcf_included.xml");
    assert!(
        stats_row(&stats, "frame_pose", Some("tool")).is_some(),
        "{stats}"
    );
    let code = run(&["generate", "--tip", "tool"], "mjcf_included.xml");
    assert!(code.contains("impl") && code.contains("shoulder"), "{code}");
}
