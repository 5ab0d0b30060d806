//! Conformance of the generic free-flying-base model ([`GenericFloatingModel`]) with Pinocchio's
//! `JointModelFreeFlyer`: `reference.py --floating` loads each URDF with
//! `buildModelFromUrdf(path, JointModelFreeFlyer())` and evaluates, at seeded random states,
//! `M`, `C`, `g`, `n`, `τ = rnea(q, v, a)`, `q̈ = aba(q, v, τ)` (and `M⁻¹` against the
//! inverse of Pinocchio's `M`), the centre of mass, its Jacobian, `A_G` and `Ȧ_G v` (`ccrba`,
//! `computeCentroidalMomentumTimeVariation`) and every frame's pose,
//! Jacobian and `J̇v` (world frame, LOCAL_WORLD_ALIGNED); this side loads the URDF with
//! `dynctl_codegen::load_model_with` and `floating_base` and compares to [`TOL`], the base
//! inertia the parser keeps (the root link with its fixed children lumped) included, against
//! Pinocchio's `model.inertias[1]`.
//!
//! The regressor on the free flyer (the runtime's `joint_torque_regressor`, which the generic
//! and generated floating models evaluate) against `computeJointTorqueRegressor`, the base
//! body's ten columns first, and the nominal π against `toDynamicParameters` of
//! `model.inertias[1..]`; `Y π` and `Y_b π_b` (the base regressor of `BaseParameters::of`)
//! against Pinocchio's `rnea`. The derivatives `∂τ/∂(q, v)`, `∂q̈/∂(q, v, τ)`, `∂g/∂q` (the
//! tangent space of the free flyer) against `computeRNEADerivatives`, `computeABADerivatives`,
//! `computeGeneralizedGravityDerivatives`, and `Ṁ` against `C + Cᵀ` with Pinocchio's `C`.
//!
//! The generated floating model of ANYmal B (`tests/build.rs`, through `Builder`) is compared
//! the same way, with its four feet as frames.

use super::record::{
    Centroidal, Conformance, FrameValues, Recorder, RefCentroidal, RefDerivatives,
};
use super::{mat_ours, permutation, run_python, vec_ours, RefFrame, FLOOR, TOL};
use dynctl_codegen::{load_model_with, ParseOptions};
use dynctl_runtime::algorithms::{
    joint_torque_regressor, model_parameters, parameter_count, Columns, BODY_PARAMETERS,
};
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::{
    BaseParameters, Dynamic, FloatingCentroidalModel, FloatingDerivativeModel, FloatingFramesModel,
    FloatingModel, FrameId, Function, GenericFloatingModel, Model, Root,
};
use dynctl_test_dispatch::{expect_arm, Dispatch, FloatingArguments};
use dynctl_tests::{python, rel_err, WorstTable};
use serde::Deserialize;
use std::path::Path;

/// Seed and number of the random states.
const SEED: u64 = 20261215;
const COUNT: usize = 10;

/// A free-flying robot: a label and the URDF (`erd:REL` as in the fixed-base cases).
struct FloatingCase {
    label: &'static str,
    urdf: &'static str,
}

const FLOATING_CASES: &[FloatingCase] = &[
    FloatingCase {
        label: "erd/solo12",
        urdf: "erd:solo_description/robots/solo12.urdf",
    },
    FloatingCase {
        label: "erd/anymal_b",
        urdf: "erd:anymal_b_simple_description/robots/anymal.urdf",
    },
    FloatingCase {
        label: "erd/talos_reduced",
        urdf: "erd:talos_data/robots/talos_reduced.urdf",
    },
];

/// The JSON of `reference.py --floating`.
#[derive(Deserialize)]
struct FloatingReference {
    joint_names: Vec<String>,
    gravity: [f64; 3],
    base_parameters: Vec<f64>,
    parameters: Vec<f64>,
    states: Vec<FloatingState>,
}

#[derive(Deserialize)]
struct FloatingState {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
    mass_matrix: Vec<Vec<f64>>,
    coriolis_matrix: Vec<Vec<f64>>,
    gravity_torque: Vec<f64>,
    nonlinear_effects: Vec<f64>,
    rnea: Vec<f64>,
    aba: Option<Vec<f64>>,
    regressor: Vec<Vec<f64>>,
    #[serde(flatten)]
    derivatives: RefDerivatives,
    #[serde(flatten)]
    centroidal: RefCentroidal,
    frames: Vec<RefFrame>,
}

/// `perm` (Pinocchio's joint k is ours at `perm[k]`) extended by the `base` entries ahead of
/// the joints, which both order alike.
pub(super) fn with_base(base: usize, perm: &[usize]) -> Vec<usize> {
    (0..base).chain(perm.iter().map(|p| p + base)).collect()
}

/// The model of `case` on a free-flying base, and Pinocchio's reference values for `frames`
/// (every frame of the model when `None`); the parser's base inertia is recorded against
/// Pinocchio's in `table`.
fn load(
    python: &Path,
    case: &FloatingCase,
    frames: Option<&[&str]>,
    table: &mut WorstTable,
) -> Result<(Model, FloatingReference), String> {
    let path = run_python(python, &["--resolve", case.urdf])?;
    let floating = ParseOptions {
        floating_base: true,
        ..ParseOptions::default()
    };
    let model = load_model_with(path.trim(), floating)
        .map_err(|e| e.to_string())?
        .model;
    let all: Vec<&str> = model.frames.iter().map(|f| f.name.as_str()).collect();
    let frames = frames.unwrap_or(&all);
    let (seed, count) = (SEED.to_string(), COUNT.to_string());
    let args = ["--floating", case.urdf, &seed, &count, &frames.join(",")];
    let json = run_python(python, &args)?;
    let reference: FloatingReference =
        serde_json::from_str(&json).map_err(|e| format!("reference.py's JSON: {e}"))?;
    if rel_err(&model.gravity, &reference.gravity, FLOOR) > TOL {
        return Err(format!(
            "gravity {:?} ≠ Pinocchio's {:?}",
            model.gravity, reference.gravity
        ));
    }
    let Root::FreeFlyer { inertia } = &model.root else {
        return Err("the parser gave a fixed base for floating_base".into());
    };
    let parsed = inertia.to_parameters();
    Recorder::new(table, case.label).record("base inertia", &parsed, &reference.base_parameters);
    Ok((model, reference))
}

/// Every quantity of the generic floating model (and of each frame) against Pinocchio's.
fn compare<const NQ: usize, const NV: usize>(
    label: &str,
    model: Model,
    reference: &FloatingReference,
    table: &mut WorstTable,
) -> Result<(), String> {
    let robot = GenericFloatingModel::<NQ, NV>::new(model).map_err(|e| e.to_string())?;
    let (perm_q, perm_v) = compare_dynamics(label, &robot, reference, table)?;
    compare_regressor(label, robot.model(), (&perm_q, &perm_v), reference, table);
    compare_derivatives(label, &robot, (&perm_q, &perm_v), reference, table);
    compare_frames::<NQ, NV>(label, &robot, &perm_q, &perm_v, reference, table)
}

/// The regressor `Y` and π against Pinocchio's (its column block `b` of body `b`, the base
/// body 0 and joint `j` body `j + 1`, in dynctl's order), `Y π` and the base regressor's
/// `Y_b π_b` against Pinocchio's `τ`.
fn compare_regressor(
    label: &str,
    model: &Model,
    (perm_q, perm_v): (&[usize], &[usize]),
    reference: &FloatingReference,
    table: &mut WorstTable,
) {
    let (nv, p) = (model.nv(), parameter_count(model));
    // Pinocchio's body b is ours at 0 (the base) or 1 + perm (joint b − 1; perm_v[6 + j] − 6
    // is joint j's index among ours).
    let body = |b: usize| if b == 0 { 0 } else { perm_v[5 + b] - 5 };
    let col = |k: usize| BODY_PARAMETERS * body(k / BODY_PARAMETERS) + k % BODY_PARAMETERS;
    let mut pi = vec![0.0; p];
    model_parameters(model, &mut pi);
    let mut pi_ref = vec![0.0; p];
    for (k, x) in reference.parameters.iter().enumerate() {
        pi_ref[col(k)] = *x;
    }
    let mut rec = Recorder::new(table, label);
    rec.record("pi", &pi, &pi_ref);
    let base = BaseParameters::of(model);
    let pi_b = base.apply(&pi);
    let (mut y, mut y_b) = (vec![0.0; nv * p], vec![0.0; nv * base.count()]);
    for s in &reference.states {
        let (q, v, a) = (ours(&s.q, perm_q), ours(&s.v, perm_v), ours(&s.a, perm_v));
        let g = model.gravity;
        joint_torque_regressor::<f64, Dynamic>(model, &q, &v, &a, g, Columns::All, &mut y);
        let only = Columns::Only(base.independent());
        joint_torque_regressor::<f64, Dynamic>(model, &q, &v, &a, g, only, &mut y_b);
        let mut y_ref = vec![0.0; nv * p];
        for (r, row) in s.regressor.iter().enumerate() {
            for (k, x) in row.iter().enumerate() {
                y_ref[col(k) * nv + perm_v[r]] = *x;
            }
        }
        rec.record("Y", &y, &y_ref);
        let tau = ours(&s.rnea, perm_v);
        rec.record("Y pi", &times(&y, &pi, nv), &tau);
        rec.record("Yb pib", &times(&y_b, &pi_b, nv), &tau);
    }
}

/// The derivatives (the generic model's `FloatingDerivativeModel`, in the tangent space)
/// against Pinocchio's `computeRNEADerivatives`, `computeABADerivatives` and
/// `computeGeneralizedGravityDerivatives` on the free flyer, and `Ṁ` against `C + Cᵀ` with
/// Pinocchio's `C`.
fn compare_derivatives<const NQ: usize, const NV: usize, R: FloatingDerivativeModel<NQ, NV>>(
    label: &str,
    robot: &R,
    (perm_q, perm_v): (&[usize], &[usize]),
    reference: &FloatingReference,
    table: &mut WorstTable,
) {
    let mut rec = Recorder::new(table, label);
    for s in &reference.states {
        let q = vec_ours::<NQ>(&s.q, perm_q);
        let [v, a, tau] = [&s.v, &s.a, &s.tau].map(|x| vec_ours::<NV>(x, perm_v));
        let x = FloatingArguments { q, v, a, tau };
        let ours = |f: Function| expect_arm(f, f.invoke_floating_derivatives(robot, &x));
        let theirs = (&s.derivatives, s.coriolis_matrix.as_slice());
        rec.derivatives(ours, theirs, perm_v, "v");
    }
}

/// A Pinocchio-ordered vector in dynctl's order (`perm`'s length).
fn ours(x: &[f64], perm: &[usize]) -> Vec<f64> {
    let mut out = vec![0.0; perm.len()];
    for (k, &p) in perm.iter().enumerate() {
        out[p] = x[k];
    }
    out
}

/// `Y x` for the column-major `rows × x.len()` matrix `y`.
fn times(y: &[f64], x: &[f64], rows: usize) -> Vec<f64> {
    (0..rows)
        .map(|r| {
            x.iter()
                .enumerate()
                .map(|(k, xk)| y[k * rows + r] * xk)
                .sum()
        })
        .collect()
}

/// `M`, `M⁻¹`, `C`, `g`, `n`, `τ`, `q̈` and the centroidal quantities of `robot` against
/// Pinocchio's; the permutations of `q`
/// and `v` (Pinocchio's entry k is ours at `perm[k]`).
fn compare_dynamics<const NQ: usize, const NV: usize, R>(
    label: &str,
    robot: &R,
    reference: &FloatingReference,
    table: &mut WorstTable,
) -> Result<(Vec<usize>, Vec<usize>), String>
where
    R: FloatingModel<NQ, NV> + FloatingCentroidalModel<NQ, NV>,
{
    let names: Vec<&str> = robot.joint_names().collect();
    let perm = permutation(&names, &reference.joint_names)?;
    let (perm_q, perm_v) = (with_base(7, &perm), with_base(6, &perm));
    let mut rec = Recorder::new(table, label);
    for s in &reference.states {
        let q = vec_ours::<NQ>(&s.q, &perm_q);
        let [v, a, tau] = [&s.v, &s.a, &s.tau].map(|x| vec_ours::<NV>(x, &perm_v));
        let square = |m: &[Vec<f64>]| mat_ours(m, &perm_v, true);
        let vector = |x: &[f64]| vec_ours::<NV>(x, &perm_v);
        let m_ref = square(&s.mass_matrix);
        rec.record("M", robot.mass_matrix(&q).as_slice(), m_ref.as_slice());
        if s.aba.is_some() {
            let m_inv = m_ref.try_inverse().ok_or("Pinocchio's M is singular")?;
            rec.record(
                "Minv",
                robot.mass_matrix_inverse(&q).as_slice(),
                m_inv.as_slice(),
            );
        }
        let c = robot.coriolis_matrix(&q, &v);
        rec.record("C", c.as_slice(), square(&s.coriolis_matrix).as_slice());
        rec.record(
            "g",
            robot.gravity(&q).as_slice(),
            vector(&s.gravity_torque).as_slice(),
        );
        let n = robot.nonlinear_effects(&q, &v);
        rec.record("n", n.as_slice(), vector(&s.nonlinear_effects).as_slice());
        let tau_id = robot.inverse_dynamics(&q, &v, &a);
        rec.record("tau", tau_id.as_slice(), vector(&s.rnea).as_slice());
        if let Some(aba) = &s.aba {
            let qdd = robot.forward_dynamics(&q, &v, &tau);
            rec.record("qdd", qdd.as_slice(), vector(aba).as_slice());
        }
        let (com, com_jacobian) = (robot.centre_of_mass(&q), robot.centre_of_mass_jacobian(&q));
        let matrix = robot.centroidal_momentum_matrix(&q);
        let bias = robot.centroidal_momentum_bias(&q, &v);
        let ours = Centroidal {
            com: com.as_slice(),
            com_jacobian: com_jacobian.as_slice(),
            matrix: matrix.as_slice(),
            bias: bias.as_slice(),
        };
        rec.centroidal(ours, &s.centroidal, &perm_v);
    }
    Ok((perm_q, perm_v))
}

/// A generated floating model with frames (`tests/build.rs`) against Pinocchio: the dynamics,
/// and each of its `F` frames' pose, Jacobian and `J̇v` in the world. Called by the models
/// `tests/build.rs` generates, which exist only where the venv has example-robot-data.
#[allow(dead_code)]
pub(super) fn check_generated<const NQ: usize, const NV: usize, const F: usize, R>(
    (label, urdf): (&'static str, &'static str),
    robot: &R,
    python: &Path,
    table: &mut WorstTable,
) -> Result<(), String>
where
    R: FloatingFramesModel<NQ, NV, F> + FloatingCentroidalModel<NQ, NV>,
{
    let case = FloatingCase { label, urdf };
    let frames = robot.frame_names();
    let (_, reference) = load(python, &case, Some(&frames[..]), table)?;
    let (perm_q, perm_v) = compare_dynamics(label, robot, &reference, table)?;
    let mut rec = Recorder::new(table, format!("{label}:frames"));
    for id in FrameId::<F>::all() {
        for s in &reference.states {
            let q = vec_ours::<NQ>(&s.q, &perm_q);
            let v = vec_ours::<NV>(&s.v, &perm_v);
            let j = robot.frame_jacobian(id, &q);
            let jdv = robot.frame_jacobian_dot_qdot(id, &q, &v);
            let ours = FrameValues {
                pose: robot.frame_pose(id, &q),
                jacobian: j.as_slice(),
                jdot: jdv.as_slice(),
            };
            rec.frame(ours, "Jdv", &s.frames[id.index()], &perm_v);
        }
    }
    Ok(())
}

/// Every frame's pose, Jacobian and `J̇v` in the world against Pinocchio's.
fn compare_frames<const NQ: usize, const NV: usize>(
    label: &str,
    robot: &GenericFloatingModel<NQ, NV>,
    perm_q: &[usize],
    perm_v: &[usize],
    reference: &FloatingReference,
    table: &mut WorstTable,
) -> Result<(), String> {
    let model = robot.model();
    let mut rec = Recorder::new(table, format!("{label}:frames"));
    for (k, frame) in model.frames.iter().enumerate() {
        let one = robot
            .clone()
            .with_frames([frame.name.as_str()])
            .map_err(|e| e.to_string())?;
        let id = FrameId::<1>::new(0).expect("one frame");
        for s in &reference.states {
            let theirs = s.frames.get(k).ok_or("reference.py gave too few frames")?;
            let q = vec_ours::<NQ>(&s.q, perm_q);
            let v = vec_ours::<NV>(&s.v, perm_v);
            let j = one.frame_jacobian(id, &q);
            let jdv: SVector<f64, 6> = one.frame_jacobian_dot_qdot(id, &q, &v);
            let ours = FrameValues {
                pose: one.frame_pose(id, &q),
                jacobian: j.as_slice(),
                jdot: jdv.as_slice(),
            };
            rec.frame(ours, "Jdv", theirs, perm_v);
        }
    }
    Ok(())
}

#[test]
fn generic_floating_model_agrees_with_pinocchio() {
    let python = python().unwrap_or_else(|e| panic!("{e}"));
    let mut run = Conformance::new("the floating base");
    for case in FLOATING_CASES {
        let table = run.table();
        let loaded = load(&python, case, None, table);
        let result = loaded.and_then(|(model, reference)| match model.dof() {
            12 => compare::<19, 18>(case.label, model, &reference, table),
            32 => compare::<39, 38>(case.label, model, &reference, table),
            d => Err(format!("no instantiation for {d} joints")),
        });
        run.outcome(case.label, result);
    }
    run.verdict(|table| {
        let regressor = table.worst("erd/solo12", "Yb pib").is_some();
        let derivatives = table.worst("erd/anymal_b", "dqdd_dq").is_some();
        regressor && derivatives && table.worst("erd/talos_reduced", "qdd").is_some()
    });
}

#[test]
fn generated_floating_model_agrees_with_pinocchio() {
    if let Some(why) = super::ERD_UNAVAILABLE {
        panic!("the example-robot-data models were not generated at build time: {why}");
    }
    let python = python().unwrap_or_else(|e| panic!("{e}"));
    let mut run = Conformance::new("the generated floating model");
    let result = super::check_floating_generated(&python, run.table());
    run.outcome("erd/anymal_b", result);
    run.verdict(|table| table.worst("erd/anymal_b:frames", "J").is_some());
}
