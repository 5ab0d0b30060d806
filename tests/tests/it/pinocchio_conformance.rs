//! Conformance of dynctl's generic algorithms with Pinocchio.
//!
//! For each robot below, `tests/pinocchio/reference.py` loads the URDF with Pinocchio and
//! evaluates, at seeded random states, the tip pose, the frame Jacobian (LOCAL_WORLD_ALIGNED),
//! `J̇q̇` (classical acceleration at `q̈ = 0`), `M` (crba), `C` (computeCoriolisMatrix), `g`
//! (computeGeneralizedGravity), `τ = rnea(q, q̇, q̈)` and `q̈ = aba(q, q̇, τ)`. This test loads
//! the same file with `dynctl_codegen::load_model`, evaluates `GenericModel<N>` at the same
//! states (joints mapped by name) and requires every quantity to agree to [`TOL`] relative to
//! its norm (see [`dynctl_tests::rel_err`]). It also checks `M⁻¹` against the inverse of
//! Pinocchio's `M` and `C(q, q̇) q̇` (dynctl's RNEA-based `coriolis`) against Pinocchio's `C q̇`,
//! and the derivatives (`DerivativeModel`) against `computeRNEADerivatives`,
//! `computeABADerivatives`, `computeGeneralizedGravityDerivatives` and `Ṁ = C + Cᵀ`.
//!
//! The Python interpreter is `$DYNCTL_PYTHON` or `<workspace>/.venv/bin/python`; create the
//! latter with `bash scripts/setup-python.sh`. Without either the test fails.
//!
//! Run with `cargo test -p dynctl-tests --test it pinocchio_conformance -- --nocapture` to see the
//! table of the worst relative error per robot and quantity.

use std::path::{Path, PathBuf};
use std::process::Command;

use dynctl_runtime::algorithms::{
    joint_torque_regressor, model_parameters, Columns, BODY_PARAMETERS,
};
use dynctl_runtime::nalgebra::{DMatrix, DVector, SMatrix, SVector};
use dynctl_runtime::{
    CentroidalModel, DerivativeModel, Dynamic, FrameId, FramesModel, Function, GenericModel, Model,
    RobotModel,
};
use dynctl_test_dispatch::{expect_arm, Arguments, Dispatch};
use dynctl_tests::{python, rel_err, workspace_path, WorstTable};
use serde::Deserialize;

/// The constrained dynamics (`constraintDynamics`, `impulseDynamics`).
mod constraints;
/// The free-flying-base robots (Solo12, ANYmal, TALOS) against `JointModelFreeFlyer`.
mod floating;
/// gymnasium's MJCF models against `buildModelFromMJCF`.
mod mjcf;
/// How the tests record, report and judge the comparisons.
mod record;

use record::{Centroidal, Conformance, FrameValues, Recorder, RefCentroidal, RefDerivatives};

/// Agreement required, relative to the norm of each quantity.
const TOL: f64 = 1e-9;
/// Norm below which [`rel_err`] becomes an absolute error (only exact zeros come near it).
const FLOOR: f64 = 1e-6;
/// Seed and number of the random states.
const SEED: u64 = 20240611;
const COUNT: usize = 25;

/// One robot: a label, the URDF (a workspace-relative path, or `erd:REL` for a file under
/// example-robot-data's `robots/` folder) and the tip frame.
struct Case {
    label: &'static str,
    urdf: &'static str,
    tip: &'static str,
}

const CASES: &[Case] = &[
    // The descriptions dynctl ships.
    Case {
        label: "robots/planar_2r",
        urdf: "robots/planar_2r.urdf",
        tip: "tool",
    },
    Case {
        label: "robots/scara",
        urdf: "robots/scara.urdf",
        tip: "tool",
    },
    Case {
        label: "robots/ur5",
        urdf: "robots/ur5.urdf",
        tip: "tool0",
    },
    Case {
        label: "robots/panda",
        urdf: "robots/panda.urdf",
        tip: "panda_hand_tcp",
    },
    // example-robot-data (PyPI), fixed-base manipulators.
    Case {
        label: "erd/ur3",
        urdf: "erd:ur_description/urdf/ur3_robot.urdf",
        tip: "tool0",
    },
    Case {
        label: "erd/ur5",
        urdf: "erd:ur_description/urdf/ur5_robot.urdf",
        tip: "tool0",
    },
    Case {
        label: "erd/ur10",
        urdf: "erd:ur_description/urdf/ur10_robot.urdf",
        tip: "tool0",
    },
    Case {
        label: "erd/panda",
        urdf: "erd:panda_description/urdf/panda.urdf",
        tip: "panda_hand",
    },
    Case {
        label: "erd/panda_finger",
        urdf: "erd:panda_description/urdf/panda.urdf",
        tip: "panda_leftfinger",
    },
    Case {
        label: "erd/kinova_j2s6s200",
        urdf: "erd:kinova_description/robots/kinova.urdf",
        tip: "j2s6s200_end_effector",
    },
    Case {
        label: "erd/z1",
        urdf: "erd:z1_description/urdf/z1.urdf",
        tip: "gripperMover",
    },
    Case {
        label: "erd/xarm7",
        urdf: "erd:xarm_description/urdf/xarm7.urdf",
        tip: "link_eef",
    },
    Case {
        label: "erd/so101",
        urdf: "erd:so_arm_description/urdf/so101.urdf",
        tip: "gripper_link",
    },
    Case {
        label: "erd/talos_left_arm",
        urdf: "erd:talos_data/robots/talos_left_arm.urdf",
        tip: "arm_left_7_link",
    },
    Case {
        label: "erd/double_pendulum",
        urdf: "erd:double_pendulum_description/urdf/double_pendulum.urdf",
        tip: "link2",
    },
    Case {
        label: "erd/double_pendulum_cont",
        urdf: "erd:double_pendulum_description/urdf/double_pendulum_continuous.urdf",
        tip: "link2",
    },
    Case {
        label: "erd/finger_edu",
        urdf: "erd:finger_edu_description/robots/finger_edu.urdf",
        tip: "finger_tip_link",
    },
    Case {
        label: "erd/baxter_left",
        urdf: "erd:baxter_description/urdf/baxter.urdf",
        tip: "left_gripper",
    },
];

/// The JSON `reference.py` prints (see its docstring).
#[derive(Deserialize)]
struct Reference {
    urdf: String,
    joint_names: Vec<String>,
    gravity: [f64; 3],
    parameters: Vec<f64>,
    states: Vec<RefState>,
}

#[derive(Deserialize)]
struct RefState {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    tip_translation: [f64; 3],
    tip_rotation: [[f64; 3]; 3],
    jacobian: Vec<Vec<f64>>,
    jdot_qdot: [f64; 6],
    mass_matrix: Vec<Vec<f64>>,
    coriolis_matrix: Vec<Vec<f64>>,
    gravity_torque: Vec<f64>,
    rnea: Vec<f64>,
    aba: Option<Vec<f64>>,
    regressor: Vec<Vec<f64>>,
    #[serde(flatten)]
    derivatives: RefDerivatives,
    #[serde(flatten)]
    centroidal: RefCentroidal,
    /// The values of the frames asked for ([`FrameCase::frames`]).
    #[serde(default)]
    frames: Vec<RefFrame>,
}

impl RefState {
    /// The state's `q`, `q̇`, `q̈` and `τ` in dynctl's order (`perm`, see [`permutation`]).
    fn inputs<const N: usize>(&self, perm: &[usize]) -> [SVector<f64, N>; 4] {
        [&self.q, &self.qd, &self.qdd, &self.tau].map(|v| vec_ours::<N>(v, perm))
    }
}

/// One frame's values in a [`RefState`].
#[derive(Deserialize)]
struct RefFrame {
    translation: [f64; 3],
    rotation: [[f64; 3]; 3],
    jacobian: Vec<Vec<f64>>,
    jdot_qdot: [f64; 6],
}

fn run_python(python: &Path, args: &[&str]) -> Result<String, String> {
    let script = workspace_path("tests/pinocchio/reference.py");
    let out = Command::new(python)
        .arg(&script)
        .args(args)
        .output()
        .map_err(|e| format!("cannot run {} {}: {e}", python.display(), script.display()))?;
    if !out.status.success() {
        return Err(format!(
            "reference.py {} failed ({}): {}",
            args.join(" "),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    String::from_utf8(out.stdout).map_err(|e| format!("reference.py printed non-UTF-8: {e}"))
}

/// The file a case names, resolved as the Python side resolves it.
fn urdf_path(python: &Path, case: &Case) -> Result<PathBuf, String> {
    if case.urdf.starts_with("erd:") {
        Ok(PathBuf::from(
            run_python(python, &["--resolve", case.urdf])?.trim(),
        ))
    } else {
        let path = workspace_path(case.urdf);
        if path.exists() {
            Ok(path)
        } else {
            Err(format!("{} does not exist", path.display()))
        }
    }
}

/// `perm[k]` = dynctl's index of Pinocchio's joint `k`.
fn permutation(ours: &[&str], theirs: &[String]) -> Result<Vec<usize>, String> {
    if ours.len() != theirs.len() {
        return Err(format!(
            "dynctl has {} joints {ours:?}, Pinocchio {} {theirs:?}",
            ours.len(),
            theirs.len()
        ));
    }
    theirs
        .iter()
        .map(|name| {
            ours.iter()
                .position(|o| o == name)
                .ok_or_else(|| format!("Pinocchio's joint `{name}` is not among dynctl's {ours:?}"))
        })
        .collect()
}

/// A Pinocchio-ordered vector in dynctl's order.
fn vec_ours<const N: usize>(v: &[f64], perm: &[usize]) -> SVector<f64, N> {
    let mut out = SVector::<f64, N>::zeros();
    for (k, &p) in perm.iter().enumerate() {
        out[p] = v[k];
    }
    out
}

/// A row-major Pinocchio matrix, columns (and rows when `square`) put in dynctl's order.
fn mat_ours(rows: &[Vec<f64>], perm: &[usize], square: bool) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(rows.len(), perm.len());
    for (r, row) in rows.iter().enumerate() {
        let r_ours = if square { perm[r] } else { r };
        for (k, &p) in perm.iter().enumerate() {
            out[(r_ours, p)] = row[k];
        }
    }
    out
}

fn compare<const N: usize>(
    label: &str,
    model: Model,
    tip: &str,
    reference: &Reference,
    table: &mut WorstTable,
) -> Result<(), String> {
    let g = model.gravity;
    if rel_err(&g, &reference.gravity, FLOOR) > TOL {
        return Err(format!(
            "gravity {g:?} differs from Pinocchio's {:?}",
            reference.gravity
        ));
    }
    let robot = GenericModel::<N>::new(model, Some(tip)).map_err(|e| e.to_string())?;
    compare_regressor(label, &robot, reference, table)?;
    compare_derivatives(label, &robot, reference, table)?;
    compare_centroidal(label, &robot, reference, table)?;
    compare_robot(label, &robot, reference, table)
}

/// The centre of mass, its Jacobian, A_G and Ȧ_G q̇ against Pinocchio's `centerOfMass`,
/// `jacobianCenterOfMass`, `ccrba` and `computeCentroidalMomentumTimeVariation` (at q̈ = 0).
fn compare_centroidal<const N: usize, R: CentroidalModel<N>>(
    label: &str,
    robot: &R,
    reference: &Reference,
    table: &mut WorstTable,
) -> Result<(), String> {
    let perm = permutation(&robot.joint_names(), &reference.joint_names)?;
    let mut rec = Recorder::new(table, label);
    for s in &reference.states {
        let [q, qd, ..] = s.inputs::<N>(&perm);
        let (com, com_jacobian) = (robot.centre_of_mass(&q), robot.centre_of_mass_jacobian(&q));
        let matrix = robot.centroidal_momentum_matrix(&q);
        let bias = robot.centroidal_momentum_bias(&q, &qd);
        let ours = Centroidal {
            com: com.as_slice(),
            com_jacobian: com_jacobian.as_slice(),
            matrix: matrix.as_slice(),
            bias: bias.as_slice(),
        };
        rec.centroidal(ours, &s.centroidal, &perm);
    }
    Ok(())
}

/// A robot with several frames: a label, the URDF and three frames (the test's `F`).
struct FrameCase {
    label: &'static str,
    urdf: &'static str,
    frames: [&'static str; FRAMES],
}

/// Frames per [`FrameCase`].
const FRAMES: usize = 3;

const FRAME_CASES: &[FrameCase] = &[
    FrameCase {
        label: "erd/baxter",
        urdf: "erd:baxter_description/urdf/baxter.urdf",
        frames: ["left_gripper", "right_gripper", "head_camera_link"],
    },
    FrameCase {
        label: "erd/panda",
        urdf: "erd:panda_description/urdf/panda.urdf",
        frames: ["panda_leftfinger", "panda_rightfinger", "panda_link4"],
    },
    FrameCase {
        label: "robots/quad_panda",
        urdf: "robots/quad_panda.urdf",
        frames: [
            "arm0_panda_hand_tcp",
            "arm3_panda_hand_tcp",
            "arm2_panda_link4",
        ],
    },
];

/// Every frame's pose, J and J̇q̇ of a [`GenericFramesModel`] against Pinocchio's.
fn compare_frames<const N: usize>(
    case: &FrameCase,
    model: Model,
    reference: &Reference,
    table: &mut WorstTable,
) -> Result<(), String> {
    let robot = GenericModel::<N>::new(model, None)
        .and_then(|g| g.with_frames(case.frames))
        .map_err(|e| e.to_string())?;
    let perm = permutation(&robot.joint_names(), &reference.joint_names)?;
    for s in &reference.states {
        let [q, qd, ..] = s.inputs::<N>(&perm);
        if s.frames.len() != FRAMES {
            return Err(format!("reference.py gave {} frames", s.frames.len()));
        }
        for (frame, theirs) in FrameId::<FRAMES>::all().into_iter().zip(&s.frames) {
            let row = format!("{}:{}", case.label, case.frames[frame.index()]);
            let j = robot.frame_jacobian(frame, &q);
            let jdqd = robot.frame_jacobian_dot_qdot(frame, &q, &qd);
            let ours = FrameValues {
                pose: robot.frame_pose(frame, &q),
                jacobian: j.as_slice(),
                jdot: jdqd.as_slice(),
            };
            Recorder::new(table, row).frame(ours, "Jdqd", theirs, &perm);
        }
    }
    Ok(())
}

#[test]
fn generic_frames_agree_with_pinocchio() {
    let python = python().unwrap_or_else(|e| panic!("{e}"));
    let mut run = Conformance::new("frames");
    for case in FRAME_CASES {
        let table = run.table();
        let result = (|| {
            let tip = Case {
                label: case.label,
                urdf: case.urdf,
                tip: case.frames[0],
            };
            let frames = case.frames.join(",");
            let (path, reference) = reference_with(&python, &tip, Some(&frames))?;
            let model = dynctl_codegen::load_model(&path).map_err(|e| e.to_string())?;
            match model.dof() {
                9 => compare_frames::<9>(case, model, &reference, table),
                19 => compare_frames::<19>(case, model, &reference, table),
                32 => compare_frames::<32>(case, model, &reference, table),
                d => Err(format!("no instantiation for {d} joints")),
            }
        })();
        run.outcome(case.label, result);
    }
    run.verdict(|table| table.worst("erd/baxter:left_gripper", "J").is_some());
}

/// The regressor (the runtime's `joint_torque_regressor`, which `GenericModel` and the
/// generated code evaluate) and the nominal π against Pinocchio's
/// `computeJointTorqueRegressor` and `toDynamicParameters`: joint blocks of 10 columns put in
/// dynctl's order.
fn compare_regressor<const N: usize>(
    label: &str,
    robot: &GenericModel<N>,
    reference: &Reference,
    table: &mut WorstTable,
) -> Result<(), String> {
    let perm = permutation(&robot.joint_names(), &reference.joint_names)?;
    let model = robot.model();
    let p = BODY_PARAMETERS * N;
    // Column k of Pinocchio (joint k / 10, parameter k % 10) is ours at this index.
    let col = |k: usize| BODY_PARAMETERS * perm[k / BODY_PARAMETERS] + k % BODY_PARAMETERS;
    let mut pi = vec![0.0; p];
    model_parameters(model, &mut pi);
    let mut pi_ref = vec![0.0; p];
    for (k, x) in reference.parameters.iter().enumerate() {
        pi_ref[col(k)] = *x;
    }
    let mut rec = Recorder::new(table, label);
    rec.record("pi", &pi, &pi_ref);
    let mut y = vec![0.0; N * p];
    for s in &reference.states {
        let [q, qd, qdd, _] = s.inputs::<N>(&perm);
        let (q, qd, qdd) = (q.as_slice(), qd.as_slice(), qdd.as_slice());
        joint_torque_regressor::<f64, Dynamic>(
            model,
            q,
            qd,
            qdd,
            model.gravity,
            Columns::All,
            &mut y,
        );
        let mut y_ref = vec![0.0; N * p];
        for (r, row) in s.regressor.iter().enumerate() {
            for (k, x) in row.iter().enumerate() {
                y_ref[col(k) * N + perm[r]] = *x;
            }
        }
        rec.record("Y", &y, &y_ref);
    }
    Ok(())
}

/// The derivatives of any `DerivativeModel` against Pinocchio's `computeRNEADerivatives`,
/// `computeABADerivatives` and `computeGeneralizedGravityDerivatives`, and `Ṁ` against
/// `C + Cᵀ` with Pinocchio's `C`.
fn compare_derivatives<const N: usize, R: DerivativeModel<N>>(
    label: &str,
    robot: &R,
    reference: &Reference,
    table: &mut WorstTable,
) -> Result<(), String> {
    let perm = permutation(&robot.joint_names(), &reference.joint_names)?;
    let mut rec = Recorder::new(table, label);
    for s in &reference.states {
        let [q, qd, qdd, tau] = s.inputs::<N>(&perm);
        let x = Arguments { q, qd, qdd, tau };
        let ours = |f: Function| expect_arm(f, f.invoke_derivatives(robot, &x));
        let theirs = (&s.derivatives, s.coriolis_matrix.as_slice());
        rec.derivatives(ours, theirs, &perm, "qd");
    }
    Ok(())
}

/// Compares any `RobotModel` (generic or generated) with Pinocchio's reference values.
fn compare_robot<const N: usize, R: RobotModel<N>>(
    label: &str,
    robot: &R,
    reference: &Reference,
    table: &mut WorstTable,
) -> Result<(), String> {
    let perm = permutation(&robot.joint_names(), &reference.joint_names)?;
    let mut rec = Recorder::new(table, label);
    for s in &reference.states {
        let [q, qd, qdd, tau] = s.inputs::<N>(&perm);

        // Tip pose as [R | p], 3×4.
        let pose = robot.forward_kinematics(&q);
        let r = pose.rotation;
        let ours: Vec<f64> = (0..3)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .map(|(i, j)| r[(i, j)])
            .chain(pose.translation.vector.iter().copied())
            .collect();
        let theirs: Vec<f64> = s
            .tip_rotation
            .iter()
            .flatten()
            .chain(&s.tip_translation)
            .copied()
            .collect();
        rec.record("pose", &ours, &theirs);

        let j: SMatrix<f64, 6, N> = robot.jacobian(&q);
        rec.record(
            "J",
            j.as_slice(),
            mat_ours(&s.jacobian, &perm, false).as_slice(),
        );

        rec.record(
            "Jdqd",
            robot.jacobian_dot_qdot(&q, &qd).as_slice(),
            &s.jdot_qdot,
        );

        let m_ref = mat_ours(&s.mass_matrix, &perm, true);
        rec.record("M", robot.mass_matrix(&q).as_slice(), m_ref.as_slice());
        match m_ref.clone().try_inverse() {
            Some(m_inv) => rec.record(
                "Minv",
                robot.mass_matrix_inverse(&q).as_slice(),
                m_inv.as_slice(),
            ),
            None => rec.record("Minv", &[f64::NAN], &[0.0]),
        }

        let c_ref = mat_ours(&s.coriolis_matrix, &perm, true);
        rec.record(
            "C",
            robot.coriolis_matrix(&q, &qd).as_slice(),
            c_ref.as_slice(),
        );
        let c_qd = &c_ref * DVector::from_column_slice(qd.as_slice());
        rec.record("Cqd", robot.coriolis(&q, &qd).as_slice(), c_qd.as_slice());

        let g_ref = vec_ours::<N>(&s.gravity_torque, &perm);
        rec.record("g", robot.gravity(&q).as_slice(), g_ref.as_slice());

        let tau_ref = vec_ours::<N>(&s.rnea, &perm);
        rec.record(
            "tau",
            robot.inverse_dynamics(&q, &qd, &qdd).as_slice(),
            tau_ref.as_slice(),
        );

        if let Some(aba) = &s.aba {
            let qdd_ref = vec_ours::<N>(aba, &perm);
            rec.record(
                "qdd",
                robot.forward_dynamics(&q, &qd, &tau).as_slice(),
                qdd_ref.as_slice(),
            );
        }
    }
    Ok(())
}

/// Instantiates `compare::<N>` for the joint counts of the robots above.
macro_rules! dispatch {
    ($dof:expr, $args:tt ; $($n:literal)*) => {
        match $dof {
            $($n => compare::<$n> $args,)*
            d => Err(format!("the test has no GenericModel instantiation for {d} joints")),
        }
    };
}

/// Pinocchio's reference values for a case.
fn reference_for(python: &Path, case: &Case) -> Result<(PathBuf, Reference), String> {
    reference_with(python, case, None)
}

/// Pinocchio's reference values for a case, with those of `frames` (comma-separated).
fn reference_with(
    python: &Path,
    case: &Case,
    frames: Option<&str>,
) -> Result<(PathBuf, Reference), String> {
    let path = urdf_path(python, case)?;
    let (path_text, seed, count) = (path.to_string_lossy(), SEED.to_string(), COUNT.to_string());
    let mut args = vec![&path_text[..], case.tip, &seed, &count];
    args.extend(frames);
    let json = run_python(python, &args)?;
    let reference: Reference =
        serde_json::from_str(&json).map_err(|e| format!("reference.py's JSON: {e}"))?;
    assert_eq!(Path::new(&reference.urdf), path);
    Ok((path, reference))
}

fn run_case(python: &Path, case: &Case, table: &mut WorstTable) -> Result<(), String> {
    let (path, reference) = reference_for(python, case)?;
    let model = dynctl_codegen::load_model(&path).map_err(|e| format!("load_model: {e}"))?;
    let dof = model.dof();
    dispatch!(dof, (case.label, model, case.tip, &reference, table); 2 3 4 6 7 9 19)
}

#[test]
fn generic_model_agrees_with_pinocchio() {
    let python = python().unwrap_or_else(|e| panic!("{e}"));
    let mut run = Conformance::new(format!(
        "the generic model over {COUNT} random states (seed {SEED})"
    ));
    for case in CASES {
        let result = run_case(&python, case, run.table());
        run.outcome(case.label, result);
    }
    // Every case ran without error: its rows are in the table.
    run.verdict(|_| true);
}

/// The DH descriptions cannot be loaded by Pinocchio; check them against their URDF twin and
/// against published values instead.
///
/// `robots/planar_2r.yaml` is `robots/planar_2r.urdf` seen from its DH base frame, which is the
/// URDF base turned by `Rx(π/2)`: same joint-space dynamics, tip positions related by that
/// rotation. `robots/puma560.yaml` reproduces the gravity torques and the zero-pose tip
/// position that Corke's Robotics Toolbox prints for `mdl_puma560` (`p560.gravload(qz)`,
/// `p560.gravload(qn)`, `p560.fkine(qz)`, given there to 4 decimals).
#[test]
fn dh_descriptions_match_their_urdf_and_published_values() {
    use dynctl_tests::Rng;

    let load = |rel: &str| {
        dynctl_codegen::load_model(workspace_path(rel))
            .unwrap_or_else(|e| panic!("load_model({rel}): {e}"))
    };
    let yaml = GenericModel::<2>::new(load("robots/planar_2r.yaml"), Some("tool")).unwrap();
    let urdf = GenericModel::<2>::new(load("robots/planar_2r.urdf"), Some("tool")).unwrap();
    assert_eq!(yaml.joint_names(), urdf.joint_names());
    let mut rng = Rng::new(SEED);
    for _ in 0..COUNT {
        let q = SVector::<f64, 2>::from_vec(rng.configuration(yaml.model()));
        let qd = SVector::<f64, 2>::from_vec(rng.normal_vec(2));
        let qdd = SVector::<f64, 2>::from_vec(rng.normal_vec(2));
        let pairs = [
            (
                "M",
                yaml.mass_matrix(&q).as_slice().to_vec(),
                urdf.mass_matrix(&q).as_slice().to_vec(),
            ),
            (
                "C",
                yaml.coriolis_matrix(&q, &qd).as_slice().to_vec(),
                urdf.coriolis_matrix(&q, &qd).as_slice().to_vec(),
            ),
            (
                "g",
                yaml.gravity(&q).as_slice().to_vec(),
                urdf.gravity(&q).as_slice().to_vec(),
            ),
            (
                "tau",
                yaml.inverse_dynamics(&q, &qd, &qdd).as_slice().to_vec(),
                urdf.inverse_dynamics(&q, &qd, &qdd).as_slice().to_vec(),
            ),
        ];
        for (what, a, b) in pairs {
            assert!(
                rel_err(&a, &b, FLOOR) < TOL,
                "planar_2r {what}: yaml {a:?} urdf {b:?} at q = {q:?}"
            );
        }
        // p_urdf = Rx(π/2) p_yaml: (x, y, z) ↦ (x, −z, y).
        let p = yaml.forward_kinematics(&q).translation.vector;
        let p_urdf = urdf.forward_kinematics(&q).translation.vector;
        let expected = [p[0], -p[2], p[1]];
        assert!(
            rel_err(p_urdf.as_slice(), &expected, FLOOR) < TOL,
            "planar_2r tip {p_urdf:?} vs {expected:?}"
        );
    }

    let puma = GenericModel::<6>::new(load("robots/puma560.yaml"), None).unwrap();
    let pi = std::f64::consts::PI;
    let qz = SVector::<f64, 6>::zeros();
    let qn = SVector::<f64, 6>::from([0.0, pi / 4.0, pi, 0.0, pi / 4.0, 0.0]);
    for (name, q, published) in [
        ("qz", qz, [0.0, 37.4837, 0.2489, 0.0, 0.0, 0.0]),
        ("qn", qn, [0.0, 31.6399, 6.0351, 0.0, 0.0283, 0.0]),
    ] {
        let g = puma.gravity(&q);
        for (k, (ours, theirs)) in g.iter().zip(published).enumerate() {
            assert!(
                (ours - theirs).abs() < 1e-4,
                "puma560 g({name})[{k}] = {ours}, Corke gives {theirs}"
            );
        }
    }
    let tip = puma.forward_kinematics(&qz).translation.vector;
    let published = [0.4521, -0.15005, 0.4318];
    assert!(
        rel_err(tip.as_slice(), &published, FLOOR) < 1e-4,
        "puma560 fkine(qz) = {tip:?}"
    );
}

// Three example-robot-data manipulators generated by `tests/build.rs` (dynctl-codegen's
// `Builder`, the same code `dynctl-codegen generate` prints) from the venv's URDFs.
include!(concat!(env!("OUT_DIR"), "/erd_generated.rs"));

#[test]
fn generated_code_agrees_with_pinocchio() {
    if let Some(why) = ERD_UNAVAILABLE {
        panic!("the example-robot-data models were not generated at build time: {why}");
    }
    let python = python().unwrap_or_else(|e| panic!("{e}"));
    let mut run = Conformance::new("generated code");
    for case in CASES.iter().filter(|c| ERD_GENERATED.contains(&c.label)) {
        let result = reference_for(&python, case)
            .and_then(|(_, reference)| check_generated(case.label, &reference, run.table()));
        run.outcome(case.label, result);
    }
    // `first`, not `[0]`: without the venv the array is empty and `[0]` does not compile.
    run.verdict(|table| {
        ERD_GENERATED
            .first()
            .is_some_and(|label| table.worst(label, "M").is_some())
    });
}

/// One case of `tests/pinocchio/free_flyer.py`.
#[derive(Deserialize)]
struct FreeFlyerCase {
    q0: [f64; 7],
    q2: [f64; 7],
    v: [f64; 6],
    q1: [f64; 7],
    d: [f64; 6],
}

/// `free_flyer::integrate` and `difference` against `pin.integrate` and `pin.difference` of a
/// `JointModelFreeFlyer`, entry by entry (quaternion sign included).
#[test]
fn free_flyer_agrees_with_pinocchio() {
    use dynctl_runtime::free_flyer::{difference, integrate};
    let python = python().unwrap_or_else(|e| panic!("{e}"));
    let script = workspace_path("tests/pinocchio/free_flyer.py");
    let out = Command::new(&python)
        .arg(&script)
        .args([SEED.to_string(), "200".to_string()])
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", script.display()));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cases: Vec<FreeFlyerCase> = serde_json::from_slice(&out.stdout).unwrap();
    let mut worst = [0.0f64; 2];
    for c in &cases {
        let q0 = SVector::from(c.q0);
        let q1 = integrate(&q0, &SVector::from(c.v), 1.0);
        worst[0] = worst[0].max(rel_err(q1.as_slice(), &c.q1, FLOOR));
        let d = difference(&q0, &SVector::from(c.q2));
        worst[1] = worst[1].max(rel_err(d.as_slice(), &c.d, FLOOR));
    }
    println!(
        "free flyer vs Pinocchio: integrate {:.1e}, difference {:.1e}",
        worst[0], worst[1]
    );
    assert!(
        cases.len() == 200 && worst.iter().all(|e| *e < TOL),
        "{worst:?}"
    );
}

/// PR2's `sensor_mount_link` and `double_stereo_link` have moments (0.001, 0.001, 0.01), which
/// break the triangle inequality: the description is refused by default, with a message naming
/// the option, and accepted as written with `allow_nonphysical_inertia`, with one warning per
/// link. Pinocchio loads the file unchanged, and every quantity then agrees with it.
#[test]
fn pr2_with_allow_nonphysical_inertia_agrees_with_pinocchio() {
    use dynctl_codegen::{load_model_with, ParseOptions};
    let python = python().unwrap_or_else(|e| panic!("{e}"));
    let case = Case {
        label: "erd/pr2",
        urdf: "erd:pr2_description/urdf/pr2.urdf",
        tip: "r_gripper_tool_frame",
    };
    let (path, reference) = reference_for(&python, &case).unwrap_or_else(|e| panic!("{e}"));
    let refused = dynctl_codegen::load_model(&path).unwrap_err().to_string();
    assert!(
        refused.contains("link `sensor_mount_link`")
            && refused.contains("triangle inequality")
            && refused.contains("allow_nonphysical_inertia"),
        "{refused}"
    );
    let allow = ParseOptions {
        allow_nonphysical_inertia: true,
        ..ParseOptions::default()
    };
    let parsed = load_model_with(&path, allow).unwrap_or_else(|e| panic!("{e}"));
    let warned: Vec<&str> = parsed.warnings.iter().map(|w| w.detail()).collect();
    assert_eq!(warned.len(), 2, "{warned:?}");
    for (w, link) in warned
        .iter()
        .zip(["sensor_mount_link", "double_stereo_link"])
    {
        assert!(w.starts_with(&format!("link `{link}`: inertia")), "{w}");
        assert!(w.contains("ixx + iyy < izz"), "{w}");
    }
    let mut run = Conformance::new("PR2 (allow_nonphysical_inertia)");
    let result = compare::<30>(case.label, parsed.model, case.tip, &reference, run.table());
    run.outcome(case.label, result);
    run.verdict(|_| true);
}

/// The example-robot-data robots whose sibling joints the `joint_order` test compares: the
/// quadrupeds (Go1 and A1 list their legs FR, FL, RR, RL; Pinocchio orders them FL, FR, RL,
/// RR), humanoids, dual arms and hands, most of them with a file order that is not
/// Pinocchio's. PR2 and the ALEX and Romeo variants need the relaxing options.
const SIBLING_CASES: &[&str] = &[
    "erd:go1_description/urdf/go1.urdf",
    "erd:a1_description/urdf/a1.urdf",
    "erd:solo_description/robots/solo12.urdf",
    "erd:anymal_b_simple_description/robots/anymal.urdf",
    "erd:anymal_b_simple_description/robots/anymal-kinova.urdf",
    "erd:hyq_description/robots/hyq_no_sensors.urdf",
    "erd:b1_description/urdf/b1-z1.urdf",
    "erd:talos_data/robots/talos_full_v2.urdf",
    "erd:g1_description/urdf/g1_29dof_with_hand_rev_1_0.urdf",
    "erd:centauro_description/urdf/centauro.urdf",
    "erd:baxter_description/urdf/baxter.urdf",
    "erd:tiago_description/robots/tiago_dual.urdf",
    "erd:pr2_description/urdf/pr2.urdf",
    "erd:romeo_description/urdf/romeo.urdf",
    "erd:alex_description/urdf/alex_nub_hands.urdf",
    "erd:allegro_hand_description/urdf/allegro_right_hand.urdf",
    "erd:human_description/robots/human.urdf",
];

/// `JointOrder::Pinocchio` gives exactly Pinocchio's joint order (`model.names[1:]`, its URDF
/// parser's: urdfdom lists each link's children by joint name) on every robot of
/// [`SIBLING_CASES`], while the default file order differs on most of them (Go1 among them),
/// so the option is what makes them agree.
#[test]
fn pinocchio_joint_order_matches_pinocchio() {
    use dynctl_codegen::{load_model_with, JointOrder, ParseOptions};
    #[derive(Deserialize)]
    struct Names {
        urdf: String,
        joint_names: Vec<String>,
    }
    let python = python().unwrap_or_else(|e| panic!("{e}"));
    let mut args = vec!["--joint-names"];
    args.extend(SIBLING_CASES);
    let json = run_python(&python, &args).unwrap_or_else(|e| panic!("{e}"));
    let all: Vec<Names> = serde_json::from_str(&json).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(all.len(), SIBLING_CASES.len());
    let options = |joint_order| ParseOptions {
        allow_nonphysical_inertia: true,
        allow_massless: true,
        joint_order,
        ..ParseOptions::DEFAULT
    };
    let names = |urdf: &str, order| -> Vec<String> {
        let model = load_model_with(urdf, options(order))
            .unwrap_or_else(|e| panic!("{e}"))
            .model;
        model.joints.into_iter().map(|j| j.name).collect()
    };
    let mut file_order_differs = Vec::new();
    for (case, theirs) in SIBLING_CASES.iter().zip(&all) {
        assert_eq!(
            names(&theirs.urdf, JointOrder::Pinocchio),
            theirs.joint_names,
            "{case}"
        );
        if names(&theirs.urdf, JointOrder::File) != theirs.joint_names {
            file_order_differs.push(*case);
        }
    }
    println!(
        "joint_order = pinocchio matches Pinocchio on {} robots; the file order differs on {}",
        all.len(),
        file_order_differs.len()
    );
    assert!(
        file_order_differs.contains(&"erd:go1_description/urdf/go1.urdf")
            && file_order_differs.len() >= SIBLING_CASES.len() - 2,
        "{file_order_differs:?}"
    );
}
