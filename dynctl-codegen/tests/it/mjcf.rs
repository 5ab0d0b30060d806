//! The MJCF reader: what it reads as MuJoCo's compiler does (angles, Euler sequences, inertia
//! from geoms, defaults, includes, sites, `ref`, `settotalmass`, gravity, equality
//! constraints), and the errors, each naming the file, line and element, for what it refuses.
//! Its agreement with Pinocchio on gymnasium's models is `tests/pinocchio_conformance/mjcf.rs`.

use dynctl_codegen::{
    load_model, parse_mjcf, parse_urdf, parse_with, ConstraintKind, Error, ErrorKind, Format,
    Model, ParseOptions,
};
use dynctl_runtime::algorithms::{crba, frame_placement};
use dynctl_runtime::model::axis_rotation;
use dynctl_runtime::spatial::Mat3;
use dynctl_runtime::{Dynamic, GenericModel, RobotModel};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

fn parse(body: &str) -> Result<Model, Error> {
    parse_mjcf(&format!("<mujoco model=\"t\">\n{body}\n</mujoco>"), "t.xml")
}

/// The model of `body`, massless bodies allowed: these tests read the description's geometry
/// and inertias, not its dynamics (the massless check has its own tests).
fn model(body: &str) -> Model {
    let options = ParseOptions {
        allow_massless: true,
        ..ParseOptions::DEFAULT
    };
    let text = format!("<mujoco model=\"t\">\n{body}\n</mujoco>");
    parse_with(&text, "t.xml", Format::Mjcf, options)
        .map(|p| p.model)
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The error of `body`, which must be of `kind` at `line` (of `t.xml`) and name every `part`.
fn refused(body: &str, kind: ErrorKind, line: usize, parts: &[&str]) -> Error {
    let e = parse(body).expect_err("refused");
    let text = e.to_string();
    assert_eq!(e.kind(), kind, "{text}");
    assert_eq!((e.file(), e.line()), ("t.xml", Some(line)), "{text}");
    for p in parts {
        assert!(text.contains(p), "`{p}` not in: {text}");
    }
    e
}

fn rotation_close(a: &Mat3<f64>, b: &Mat3<f64>) {
    for (ra, rb) in a.0.iter().zip(&b.0) {
        for (x, y) in ra.iter().zip(rb) {
            assert!((x - y).abs() < 1e-12, "{a:?} vs {b:?}");
        }
    }
}

fn about(axis: [f64; 3], angle: f64) -> Mat3<f64> {
    axis_rotation::<f64>(axis, angle.sin(), angle.cos())
}

/// The placement of frame `name` at `q`.
fn placement(m: &Model, name: &str, q: &[f64]) -> dynctl_runtime::spatial::Pose<f64> {
    let k = m
        .frame_index(name)
        .unwrap_or_else(|| panic!("no frame {name}"));
    frame_placement::<f64>(m, k, q)
}

#[test]
fn angles_are_degrees_unless_the_compiler_says_radian_and_euler_follows_eulerseq() {
    let [x, y, z] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let body = |compiler: &str, euler: &str| {
        let m = model(&format!(
            "{compiler}<worldbody><body name=\"b\" euler=\"{euler}\"><geom size=\"0.1\"/></body></worldbody>"
        ));
        placement(&m, "b", &[]).rot
    };
    let (a, b, c) = (0.3_f64, -1.1_f64, 2.0_f64);
    let deg = format!("{} {} {}", a.to_degrees(), b.to_degrees(), c.to_degrees());
    let rad = format!("{a} {b} {c}");
    // Intrinsic x-y-z (MuJoCo's default): Rx(a) Ry(b) Rz(c).
    let intrinsic = about(x, a) * about(y, b) * about(z, c);
    rotation_close(&body("", &deg), &intrinsic);
    rotation_close(&body("<compiler angle=\"radian\"/>", &rad), &intrinsic);
    // Extrinsic X-Y-Z: Rz(c) Ry(b) Rx(a); a mixed z-X-y: Ry(c) (Rz(a) Rx(b)).
    let seq = |s: &str| format!("<compiler angle=\"radian\" eulerseq=\"{s}\"/>");
    rotation_close(
        &body(&seq("XYZ"), &rad),
        &(about(z, c) * about(y, b) * about(x, a)),
    );
    rotation_close(
        &body(&seq("zXy"), &rad),
        &(about(x, b) * about(z, a) * about(y, c)),
    );
    // Hinge ranges are angles; slide ranges lengths.
    let m = model(
        "<worldbody><body name=\"b\"><joint name=\"h\" range=\"-90 45\"/>\
         <joint name=\"s\" type=\"slide\" range=\"-2 3\"/><geom size=\"0.1\"/></body></worldbody>",
    );
    let l = |k: usize| m.joints[k].limits.map(|l| (l.lower, l.upper));
    assert_eq!(l(0), Some((-PI / 2.0, PI / 4.0)));
    assert_eq!(l(1), Some((-2.0, 3.0)));
}

#[test]
fn orientations_quat_axisangle_xyaxes_zaxis() {
    let rot = |attr: &str| {
        let m = model(&format!(
            "<compiler angle=\"radian\"/><worldbody><body name=\"b\" {attr}><geom size=\"1\"/></body></worldbody>"
        ));
        placement(&m, "b", &[]).rot
    };
    let (c, s) = ((0.35_f64).cos(), (0.35_f64).sin());
    // quat = (cos θ/2, sin θ/2 · axis), unnormalised on purpose.
    rotation_close(
        &rot(&format!("quat=\"{} 0 0 {}\"", 2.0 * c, 2.0 * s)),
        &about([0.0, 0.0, 1.0], 0.7),
    );
    rotation_close(
        &rot("axisangle=\"0 2 0 0.7\""),
        &about([0.0, 1.0, 0.0], 0.7),
    );
    // xyaxes: x = (0, 1, 0), y = (−1, 0, 0) (made orthogonal from (−1, 1, 0)): Rz(π/2).
    rotation_close(
        &rot("xyaxes=\"0 1 0 -1 1 0\""),
        &about([0.0, 0.0, 1.0], PI / 2.0),
    );
    // zaxis (1, 0, 0): the smallest rotation taking z there, Ry(π/2).
    rotation_close(&rot("zaxis=\"3 0 0\""), &about([0.0, 1.0, 0.0], PI / 2.0));
}

#[test]
fn inertia_from_geoms_is_mujocos() {
    // A box of mass 2 (half-sizes a, b, c) at (0, 0, 1), a sphere of density 500: about the
    // body origin, the sum with the parallel-axis shifts.
    let m = model(
        "<worldbody><body name=\"b\"><joint name=\"j\" axis=\"1 0 0\"/>\
         <geom type=\"box\" size=\"0.1 0.2 0.3\" mass=\"2\" pos=\"0 0 1\"/>\
         <geom type=\"sphere\" size=\"0.5\" density=\"500\"/></body></worldbody>",
    );
    let sphere = 500.0 * 4.0 / 3.0 * PI * 0.125;
    let i = &m.joints[0].inertia;
    assert!((i.mass - (2.0 + sphere)).abs() < 1e-12);
    // Ixx about the origin: box (b² + c²)/3 · m + m·1², sphere ⅖ m r².
    let ixx = 2.0 * (0.04 + 0.09) / 3.0 + 2.0 + 0.4 * sphere * 0.25;
    assert!((i.ibar.0[0] - ixx).abs() < 1e-12, "{:?}", i.ibar);
    assert!((i.h.0[2] - 2.0).abs() < 1e-12);
    // fromto: a cylinder from (0,0,0) to (0.4,0,0) is one along x centred at 0.2.
    let m = model(
        "<worldbody><body name=\"b\"><joint name=\"j\"/>\
         <geom type=\"cylinder\" fromto=\"0 0 0 0.4 0 0\" size=\"0.1\" mass=\"3\"/></body></worldbody>",
    );
    let i = &m.joints[0].inertia;
    assert!((i.h.0[0] - 0.6).abs() < 1e-12);
    // About x (the cylinder's axis): m r²/2.
    assert!((i.ibar.0[0] - 3.0 * 0.01 / 2.0).abs() < 1e-12);
    // A capsule of zero length is a sphere; inertiafromgeom="false" leaves a body massless.
    let capsule = model("<worldbody><body name=\"b\"><joint/><geom type=\"capsule\" size=\"0.2 1e-300\"/></body></worldbody>");
    let ball = model("<worldbody><body name=\"b\"><joint/><geom size=\"0.2\"/></body></worldbody>");
    let p = |m: &Model| m.joints[0].inertia.to_parameters();
    assert!(p(&capsule)
        .iter()
        .zip(p(&ball))
        .all(|(a, b)| (a - b).abs() < 1e-12 * b.abs().max(1.0)));
    let off = model("<compiler inertiafromgeom=\"false\"/><worldbody><body name=\"b\"><joint/><geom size=\"1\"/></body></worldbody>");
    assert_eq!(off.joints[0].inertia.mass, 0.0);
}

#[test]
fn inertial_elements_and_settotalmass() {
    let body = |compiler: &str| {
        model(&format!(
            "{compiler}<worldbody><body name=\"a\"><joint/>\
             <inertial pos=\"0 0 0.5\" mass=\"3\" fullinertia=\"0.3 0.2 0.1 0.01 0 0\"/>\
             <geom size=\"10\"/>\
             <body name=\"b\"><joint/><inertial pos=\"0 0 0\" mass=\"1\" diaginertia=\"1 1 1\"/></body>\
             </body></worldbody>"
        ))
    };
    let m = body("");
    assert_eq!(m.joints[0].inertia.mass, 3.0);
    assert!((m.joints[0].inertia.ibar.0[3] - 0.01).abs() < 1e-15);
    let scaled = body("<compiler settotalmass=\"8\"/>");
    assert_eq!(
        scaled
            .joints
            .iter()
            .map(|j| j.inertia.mass)
            .collect::<Vec<_>>(),
        [6.0, 2.0]
    );
    assert_eq!(scaled.joints[1].inertia.ibar.0[0], 2.0);
    // inertiafromgeom="true": the geom's sphere (density 1000, r = 10) replaces <inertial>.
    let from_geom = body("<compiler inertiafromgeom=\"true\"/>");
    assert!((from_geom.joints[0].inertia.mass - 1000.0 * 4.0 / 3.0 * PI * 1000.0).abs() < 1e-6);
}

#[test]
fn defaults_classes_and_childclass() {
    let m = model(
        "<default><joint damping=\"1\" armature=\"0.5\"/>\
           <default class=\"arm\"><joint damping=\"2\"/><default class=\"wrist\"><joint frictionloss=\"3\"/></default></default>\
         </default>\
         <worldbody><body name=\"a\" childclass=\"arm\"><joint name=\"j0\"/><geom size=\"0.1\"/>\
           <body name=\"b\"><joint name=\"j1\" class=\"wrist\"/><joint name=\"j2\" damping=\"7\"/><geom size=\"0.1\"/></body>\
         </body><body name=\"c\"><joint name=\"j3\"/><geom size=\"0.1\"/></body></worldbody>",
    );
    let a = |k: usize| {
        let a = m.joints[k].actuator;
        (m.joints[k].name.as_str(), a.viscous, a.armature, a.coulomb)
    };
    assert_eq!(a(0), ("j0", 2.0, 0.5, 0.0));
    assert_eq!(a(1), ("j1", 2.0, 0.5, 3.0));
    assert_eq!(a(2), ("j2", 7.0, 0.5, 0.0));
    assert_eq!(a(3), ("j3", 1.0, 0.5, 0.0));
    refused(
        "<worldbody><body name=\"a\"><joint class=\"nope\"/></body></worldbody>",
        ErrorKind::Schema,
        2,
        &["class `nope` is not defined"],
    );
}

#[test]
fn several_joints_in_a_body_are_a_chain_of_massless_bodies_turning_about_their_anchors() {
    // Two hinges at different anchors: the body turns about (0, 0, 1) by q0 about x, then
    // about (0, 0.5, 1) by q1 about y, as MuJoCo composes them.
    let m = model(
        "<compiler angle=\"radian\"/><worldbody><body name=\"b\" pos=\"1 0 0\">\
         <joint name=\"x\" axis=\"1 0 0\" pos=\"0 0 1\"/><joint name=\"y\" axis=\"0 1 0\" pos=\"0 0.5 1\" ref=\"0.2\"/>\
         <geom size=\"0.1\" pos=\"0 0 2\"/><site name=\"s\" pos=\"0 0 2\"/></body></worldbody>",
    );
    assert_eq!(m.dof(), 2);
    assert_eq!(
        m.joints[0].inertia.mass, 0.0,
        "the chain's link is massless"
    );
    assert!(
        m.frame_index("b:x").is_none(),
        "the chain's link is no frame"
    );
    let (q0, q1) = (0.4, 1.3);
    // MuJoCo: B = T(1,0,0) · [T(a0) Rx(q0) T(−a0)] · [T(a1) Ry(q1 − ref) T(−a1)]; s = B (0,0,2).
    let rx = about([1.0, 0.0, 0.0], q0);
    let ry = about([0.0, 1.0, 0.0], q1 - 0.2);
    let turn = |r: &Mat3<f64>, anchor: [f64; 3], p: [f64; 3]| {
        let d = [0, 1, 2].map(|i| p[i] - anchor[i]);
        let rd = [0, 1, 2].map(|i| (0..3).map(|j| r.0[i][j] * d[j]).sum::<f64>());
        [0, 1, 2].map(|i| rd[i] + anchor[i])
    };
    let p = turn(
        &rx,
        [0.0, 0.0, 1.0],
        turn(&ry, [0.0, 0.5, 1.0], [0.0, 0.0, 2.0]),
    );
    let s = placement(&m, "s", &[q0, q1]);
    for i in 0..3 {
        assert!(
            (s.trans.0[i] - [p[0] + 1.0, p[1], p[2]][i]).abs() < 1e-12,
            "{s:?} vs {p:?}"
        );
    }
    rotation_close(&s.rot, &(rx * ry));
    // At q = ref the body is as written.
    let at_ref = placement(&m, "b", &[0.0, 0.2]);
    assert!((at_ref.trans.0[0] - 1.0).abs() < 1e-12 && at_ref.trans.0[2].abs() < 1e-12);
    // M is that of the body alone: positive definite.
    let mut mm = vec![0.0; 4];
    crba::<f64, Dynamic>(&m, &[q0, q1], &mut mm);
    assert!(mm[0] > 0.0 && mm[3] > 0.0 && mm[0] * mm[3] > mm[1] * mm[2]);
}

#[test]
fn a_free_joint_makes_the_free_flying_base_and_sites_are_frames_and_tips() {
    let m = model(
        "<option gravity=\"0 0 -3\"/><worldbody><geom type=\"plane\" size=\"1 1 1\"/>\
         <body name=\"torso\" pos=\"0 0 0.7\"><freejoint name=\"root\"/><geom size=\"0.2\"/>\
         <body name=\"leg\"><joint name=\"hip\"/><geom size=\"0.1\" pos=\"0 0 -0.3\"/>\
         <site name=\"foot\" pos=\"0 0 -0.5\"/></body></body></worldbody>",
    );
    assert!(m.is_floating());
    assert_eq!(
        (m.base.as_str(), m.nq(), m.gravity),
        ("torso", 8, [0.0, 0.0, -3.0])
    );
    assert!(m.frame_index("foot").is_some());
    let fixed = model(
        "<worldbody><body name=\"arm\"><joint name=\"j\"/><geom size=\"0.1\"/>\
         <site name=\"tool\" pos=\"0.5 0 0\"/></body></worldbody>",
    );
    let robot = GenericModel::<1>::new(fixed, Some("tool")).unwrap_or_else(|e| panic!("{e}"));
    let pose =
        robot.forward_kinematics(&dynctl_runtime::nalgebra::SVector::<f64, 1>::new(PI / 2.0));
    assert!((pose.translation.vector[1] - 0.5).abs() < 1e-12, "{pose:?}");
    // <flag gravity="disable"/> turns gravity off.
    let off = model("<option><flag gravity=\"disable\"/></option><worldbody><body><joint/><geom size=\"1\"/></body></worldbody>");
    assert_eq!(off.gravity, [0.0; 3]);
}

#[test]
fn unnamed_elements_are_named_as_pinocchio_names_them() {
    let m = model(
        "<worldbody><body name=\"a\"><joint/><geom size=\"0.1\"/><site/>\
         <body><joint/><joint/><geom size=\"0.1\"/></body></body></worldbody>",
    );
    let joints: Vec<&str> = m.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(joints, ["aJoint_0", "aBisJoint_0", "aBisJoint_1"]);
    for f in ["a", "aSite_0", "aBis"] {
        assert!(m.frame_index(f).is_some(), "{f}");
    }
}

#[test]
fn equality_constraints_are_read_and_returned_beside_the_model() {
    let text = "<mujoco><worldbody><body name=\"a\"><joint/><geom size=\"1\"/></body>\
        <body name=\"b\"><joint/><geom size=\"1\"/><site name=\"s\"/></body></worldbody>\
        <equality><connect name=\"loop\" body1=\"a\" body2=\"b\" anchor=\"0 0 1\"/>\
        <weld body1=\"b\" relpose=\"0 0 0 1 0 0 0\" active=\"false\"/>\
        <connect site1=\"s\" site2=\"s\"/><joint joint1=\"x\"/></equality></mujoco>";
    let parsed = parse_with(text, "eq.xml", Format::Mjcf, ParseOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let c = &parsed.constraints;
    assert_eq!(c.len(), 4);
    assert_eq!(
        c[0].kind,
        ConstraintKind::Connect {
            anchor: [0.0, 0.0, 1.0]
        }
    );
    assert_eq!(
        (
            c[0].name.as_deref(),
            c[0].first.as_str(),
            c[0].second.as_deref()
        ),
        (Some("loop"), "a", Some("b"))
    );
    assert!(
        matches!(
            c[1].kind,
            ConstraintKind::Weld {
                relpose: Some(_),
                ..
            }
        ) && !c[1].active
            && c[1].second.is_none()
    );
    assert!(c[2].sites);
    assert_eq!(
        c[3].kind,
        ConstraintKind::Other {
            element: "joint".into()
        }
    );
    assert!(
        c[0].to_string().contains("connect `loop`: body `a` to `b`"),
        "{}",
        c[0]
    );
    refused(
        "<worldbody/><equality><weld body1=\"ghost\"/></equality>",
        ErrorKind::UnknownLink,
        2,
        &["body `ghost` does not exist"],
    );
}

#[test]
fn includes_are_read_relative_to_the_main_file_and_errors_name_the_included_file() {
    let m = load_model(fixture("mjcf_included.xml")).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = m.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["shoulder", "elbow"]);
    // The class from the included defaults; the elbow has the main class's damping.
    assert_eq!(
        (m.joints[0].actuator.viscous, m.joints[0].actuator.armature),
        (0.5, 0.1)
    );
    assert_eq!(m.joints[1].actuator.viscous, 0.2);
    assert!(m.frame_index("tool").is_some());
    let e = load_model(fixture("mjcf_bad_include.xml")).expect_err("ball joint");
    assert_eq!(e.kind(), ErrorKind::UnsupportedJoint, "{e}");
    assert!(Path::new(e.file()).ends_with("mjcf_parts/ball.xml"), "{e}");
    assert_eq!(e.line(), Some(3), "{e}");
    // A missing file is an error at the include.
    let missing = parse("<include file=\"no_such_part.xml\"/>").expect_err("missing");
    assert_eq!(
        (missing.kind(), missing.line()),
        (ErrorKind::Io, Some(2)),
        "{missing}"
    );
}

#[test]
fn mjcf_is_never_read_as_urdf_nor_urdf_as_mjcf() {
    let mjcf = "<?xml version=\"1.0\"?>\n<!-- x -->\n<mujoco><worldbody/></mujoco>";
    let urdf = "<robot name=\"r\"><link name=\"base\"/></robot>";
    for ext in ["a.urdf", "a.xml", "a.mjcf", "a"] {
        assert_eq!(Format::detect(Path::new(ext), mjcf), Format::Mjcf, "{ext}");
    }
    assert_eq!(Format::detect(Path::new("a.xml"), urdf), Format::Urdf);
    let bom = format!("\u{feff}{mjcf}");
    assert_eq!(Format::detect(Path::new("a.xml"), &bom), Format::Mjcf);
    let e = parse_urdf(mjcf, "a.urdf").expect_err("MJCF as URDF");
    assert!(
        e.to_string().contains("this is an MJCF (MuJoCo) file"),
        "{e}"
    );
    let e = parse_mjcf(urdf, "a.xml").expect_err("URDF as MJCF");
    assert!(e.to_string().contains("this is a URDF file"), "{e}");
}

#[test]
fn what_is_not_supported_is_refused_at_the_element() {
    let body = |inner: &str| {
        format!("<worldbody>\n<body name=\"b\">{inner}<geom size=\"1\"/></body></worldbody>")
    };
    refused(
        &body("<joint name=\"s\" type=\"ball\"/>"),
        ErrorKind::UnsupportedJoint,
        3,
        &["joint `s`", "`ball` is not supported"],
    );
    refused(
        &body("<joint name=\"s\" type=\"hing\"/>"),
        ErrorKind::UnsupportedJoint,
        3,
        &["unknown joint type `hing`", "hinge"],
    );
    refused(
        "<asset><mesh name=\"m\" file=\"m.stl\"/></asset><worldbody>\n<body name=\"b\"><joint/>\n<geom type=\"mesh\" mesh=\"m\"/></body></worldbody>",
        ErrorKind::Schema,
        4,
        &["body `b`", "`mesh` geom's inertia", "<inertial>"],
    );
    // With an <inertial> (inertiafromgeom="auto") the mesh's inertia is not needed.
    model("<worldbody><body name=\"b\"><joint/><inertial pos=\"0 0 0\" mass=\"1\" diaginertia=\"1 1 1\"/><geom type=\"mesh\" mesh=\"m\"/></body></worldbody>");
    refused(
        &body("<frame/>"),
        ErrorKind::Schema,
        3,
        &["<frame> is not supported yet"],
    );
    refused(
        "<worldbody>\n<body name=\"b\" quat=\"1 0 0 0\" euler=\"0 0 1\"/></worldbody>",
        ErrorKind::Schema,
        3,
        &["both `quat` and `euler`"],
    );
    refused(
        "<worldbody>\n<body name=\"b\" pos=\"0 nan 0\"/></worldbody>",
        ErrorKind::InvalidNumber,
        3,
        &["pos=\"0 nan 0\"", "3 finite numbers"],
    );
    refused(
        &body("<joint limited=\"true\"/>"),
        ErrorKind::Schema,
        3,
        &["limited, without a `range`"],
    );
    refused(
        "<sensors/>",
        ErrorKind::Schema,
        2,
        &["<sensors>: not an element of <mujoco>"],
    );
    refused(
        "<compiler coordinate=\"global\"/>",
        ErrorKind::Schema,
        2,
        &["coordinate=\"global\""],
    );
    refused(
        "<worldbody>\n<body name=\"b\"/><body name=\"b\"/></worldbody>",
        ErrorKind::Duplicate,
        3,
        &["body `b`: the name is taken"],
    );
    // Free joints: at the root only, one, without a drive, alone in the world.
    let free = |bodies: &str| format!("<worldbody>\n{bodies}</worldbody>");
    refused(&free("<body name=\"a\"><geom size=\"1\"/><body name=\"b\"><freejoint/><geom size=\"1\"/></body></body>"), ErrorKind::UnsupportedJoint, 3, &["top-level body"]);
    refused(&free("<body name=\"a\"><freejoint/><geom size=\"1\"/></body><body name=\"b\"><freejoint/><geom size=\"1\"/></body>"), ErrorKind::UnsupportedJoint, 3, &["a second free joint", "`a`"]);
    refused(
        &free("<body name=\"a\"><joint type=\"free\" armature=\"1\"/><geom size=\"1\"/></body>"),
        ErrorKind::UnsupportedJoint,
        3,
        &["armature 1 on the free joint"],
    );
    refused(
        &free("<body name=\"a\"><freejoint/><geom size=\"1\"/></body><body name=\"c\"/>"),
        ErrorKind::UnsupportedJoint,
        3,
        &["the world has 2 bodies"],
    );
}

#[test]
fn floating_base_asks_for_a_free_joint() {
    let floating = ParseOptions {
        floating_base: true,
        ..ParseOptions::default()
    };
    let fixed = "<mujoco><worldbody><body name=\"a\"><joint/><geom size=\"1\"/></body></worldbody></mujoco>";
    let e = parse_with(fixed, "f.xml", Format::Mjcf, floating).expect_err("no free joint");
    assert!(e.to_string().contains("<freejoint/>"), "{e}");
    let free = "<mujoco><worldbody><body name=\"a\"><freejoint/><geom size=\"1\"/></body></worldbody></mujoco>";
    let parsed =
        parse_with(free, "f.xml", Format::Mjcf, floating).unwrap_or_else(|e| panic!("{e}"));
    assert!(parsed.model.is_floating());
}

#[test]
fn made_up_names_never_collide_with_given_ones() {
    // Two unnamed children of `a` and a later body that is named `aBis`: the made-up names
    // step aside, and each body keeps its own joint.
    let m = model(
        "<worldbody><body name=\"a\"><joint name=\"ja\"/><geom size=\"0.1\"/>\
         <body pos=\"1 0 0\"><joint name=\"j1\"/><geom size=\"0.1\"/></body>\
         <body pos=\"2 0 0\"><joint name=\"j2\"/><geom size=\"0.1\"/></body></body>\
         <body name=\"aBis\" pos=\"3 0 0\"><joint name=\"j3\"/><geom size=\"0.1\"/></body></worldbody>",
    );
    let bodies: Vec<(&str, &str)> = m
        .joints
        .iter()
        .map(|j| (j.name.as_str(), j.body.as_str()))
        .collect();
    assert_eq!(
        bodies,
        [
            ("ja", "a"),
            ("j1", "aBis_2"),
            ("j2", "aBis_3"),
            ("j3", "aBis")
        ]
    );
    // Each frame where its body was written: x = 1, 2, 3 at q = 0.
    for (name, x) in [("aBis_2", 1.0), ("aBis_3", 2.0), ("aBis", 3.0)] {
        assert_eq!(placement(&m, name, &[0.0; 4]).trans.0[0], x, "{name}");
    }
}

#[test]
fn a_nonphysical_inertia_is_refused_or_accepted_with_one_warning_naming_the_body() {
    let text = "<mujoco>\n<worldbody><body name=\"b\"><joint/>\n\
        <inertial pos=\"0 0 0\" mass=\"1\" diaginertia=\"0.1 0.1 1\"/></body></worldbody></mujoco>";
    let e = parse_with(text, "n.xml", Format::Mjcf, ParseOptions::default())
        .expect_err("izz > ixx + iyy");
    assert_eq!(
        (e.kind(), e.line()),
        (ErrorKind::InvalidInertia, Some(2)),
        "{e}"
    );
    assert!(
        e.to_string().contains("body `b`") && e.to_string().contains("allow_nonphysical_inertia"),
        "{e}"
    );
    let allow = ParseOptions {
        allow_nonphysical_inertia: true,
        ..ParseOptions::default()
    };
    let parsed = parse_with(text, "n.xml", Format::Mjcf, allow).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(parsed.warnings.len(), 1, "{:?}", parsed.warnings);
    assert!(
        parsed.warnings[0]
            .to_string()
            .starts_with("n.xml:2: body `b`: inertia"),
        "{}",
        parsed.warnings[0]
    );
}

/// Loaded as the macro and the Builder load it (a display name that is not the path, as a
/// manifest-relative name is not rustc's working directory): the includes are still read next
/// to the file, errors name them relative to the display name, and every file read is listed
/// (the macro includes each with `include_bytes!`, the Builder prints a rerun line for each).
#[test]
fn includes_resolve_next_to_the_file_whatever_it_is_called() {
    use dynctl_codegen::{load_description, XacroOptions};
    let xacro = XacroOptions::default();
    let path = fixture("mjcf_included.xml");
    let loaded = load_description(&path, "robots/arm.xml", ParseOptions::DEFAULT, &xacro)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(loaded.parsed.model.dof(), 2);
    assert_eq!(loaded.files[0], path);
    assert!(loaded.files.len() > 1, "{:?}", loaded.files);
    assert!(loaded.files[1..]
        .iter()
        .all(|f| f.starts_with(fixture("")) && f.exists()));
    let bad = fixture("mjcf_bad_include.xml");
    let e = load_description(&bad, "robots/bad.xml", ParseOptions::DEFAULT, &xacro)
        .expect_err("ball joint");
    assert_eq!(e.file(), "robots/mjcf_parts/ball.xml", "{e}");
}
