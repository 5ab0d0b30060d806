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
//! The generated floating model of ANYmal B (`tests/build.rs`, through `Builder`) is compared
//! the same way, with its four feet as frames.

use super::{mat_ours, permutation, run_python, vec_ours, RefFrame, FLOOR, TOL};
use dynctl_codegen::{load_model_with, ParseOptions};
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::{
    FloatingCentroidalModel, FloatingFramesModel, FloatingModel, FrameId, GenericFloatingModel,
    Model, Root,
};
use dynctl_tests::{python, rel_err, WorstTable};
use serde::Deserialize;
use std::collections::BTreeMap;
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
    com: [f64; 3],
    com_jacobian: Vec<Vec<f64>>,
    centroidal_matrix: Vec<Vec<f64>>,
    centroidal_bias: [f64; 6],
    frames: Vec<RefFrame>,
}

/// `perm` (Pinocchio's joint k is ours at `perm[k]`) extended by the `base` entries ahead of
/// the joints, which both order alike.
fn with_base(base: usize, perm: &[usize]) -> Vec<usize> {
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
    let error = rel_err(&parsed, &reference.base_parameters, FLOOR);
    table.record(case.label, "base inertia", error);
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
    compare_frames::<NQ, NV>(label, &robot, &perm_q, &perm_v, reference, table)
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
    let mut rec = |quantity: &str, ours: &[f64], theirs: &[f64]| {
        table.record(label, quantity, rel_err(ours, theirs, FLOOR));
    };
    for s in &reference.states {
        let q = vec_ours::<NQ>(&s.q, &perm_q);
        let [v, a, tau] = [&s.v, &s.a, &s.tau].map(|x| vec_ours::<NV>(x, &perm_v));
        let square = |m: &[Vec<f64>]| mat_ours(m, &perm_v, true);
        let vector = |x: &[f64]| vec_ours::<NV>(x, &perm_v);
        let m_ref = square(&s.mass_matrix);
        rec("M", robot.mass_matrix(&q).as_slice(), m_ref.as_slice());
        if s.aba.is_some() {
            let m_inv = m_ref.try_inverse().ok_or("Pinocchio's M is singular")?;
            rec(
                "Minv",
                robot.mass_matrix_inverse(&q).as_slice(),
                m_inv.as_slice(),
            );
        }
        let c = robot.coriolis_matrix(&q, &v);
        rec("C", c.as_slice(), square(&s.coriolis_matrix).as_slice());
        rec(
            "g",
            robot.gravity(&q).as_slice(),
            vector(&s.gravity_torque).as_slice(),
        );
        let n = robot.nonlinear_effects(&q, &v);
        rec("n", n.as_slice(), vector(&s.nonlinear_effects).as_slice());
        let tau_id = robot.inverse_dynamics(&q, &v, &a);
        rec("tau", tau_id.as_slice(), vector(&s.rnea).as_slice());
        if let Some(aba) = &s.aba {
            let qdd = robot.forward_dynamics(&q, &v, &tau);
            rec("qdd", qdd.as_slice(), vector(aba).as_slice());
        }
        rec("com", robot.centre_of_mass(&q).as_slice(), &s.com);
        let j_c = mat_ours(&s.com_jacobian, &perm_v, false);
        rec(
            "Jcom",
            robot.centre_of_mass_jacobian(&q).as_slice(),
            j_c.as_slice(),
        );
        let a_g = mat_ours(&s.centroidal_matrix, &perm_v, false);
        rec(
            "Ag",
            robot.centroidal_momentum_matrix(&q).as_slice(),
            a_g.as_slice(),
        );
        let bias = robot.centroidal_momentum_bias(&q, &v);
        rec("dAg_v", bias.as_slice(), &s.centroidal_bias);
    }
    Ok((perm_q, perm_v))
}

/// A generated floating model with frames (`tests/build.rs`) against Pinocchio: the dynamics,
/// and each of its `F` frames' pose, Jacobian and `J̇v` in the world.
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
    for id in FrameId::<F>::all() {
        let mut rec = |quantity: &str, ours: &[f64], theirs: &[f64]| {
            table.record(
                &format!("{label}:frames"),
                quantity,
                rel_err(ours, theirs, FLOOR),
            );
        };
        for s in &reference.states {
            let theirs = &s.frames[id.index()];
            let q = vec_ours::<NQ>(&s.q, &perm_q);
            let v = vec_ours::<NV>(&s.v, &perm_v);
            let pose = robot.frame_pose(id, &q);
            let rot: Vec<f64> = theirs.rotation.iter().flatten().copied().collect();
            rec("R", pose.rotation.matrix().transpose().as_slice(), &rot);
            rec("p", pose.translation.vector.as_slice(), &theirs.translation);
            let j_ref = mat_ours(&theirs.jacobian, &perm_v, false);
            rec(
                "J",
                robot.frame_jacobian(id, &q).as_slice(),
                j_ref.as_slice(),
            );
            let jdv = robot.frame_jacobian_dot_qdot(id, &q, &v);
            rec("Jdv", jdv.as_slice(), &theirs.jdot_qdot);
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
    for (k, frame) in model.frames.iter().enumerate() {
        let one = robot
            .clone()
            .with_frames([frame.name.as_str()])
            .map_err(|e| e.to_string())?;
        let id = FrameId::<1>::new(0).expect("one frame");
        let mut rec = |quantity: &str, ours: &[f64], theirs: &[f64]| {
            table.record(
                &format!("{label}:frames"),
                quantity,
                rel_err(ours, theirs, FLOOR),
            );
        };
        for s in &reference.states {
            let theirs = s.frames.get(k).ok_or("reference.py gave too few frames")?;
            let q = vec_ours::<NQ>(&s.q, perm_q);
            let v = vec_ours::<NV>(&s.v, perm_v);
            let pose = one.frame_pose(id, &q);
            let rot: Vec<f64> = theirs.rotation.iter().flatten().copied().collect();
            rec("R", pose.rotation.matrix().transpose().as_slice(), &rot);
            rec("p", pose.translation.vector.as_slice(), &theirs.translation);
            let j_ref = mat_ours(&theirs.jacobian, perm_v, false);
            rec("J", one.frame_jacobian(id, &q).as_slice(), j_ref.as_slice());
            let jdv: SVector<f64, 6> = one.frame_jacobian_dot_qdot(id, &q, &v);
            rec("Jdv", jdv.as_slice(), &theirs.jdot_qdot);
        }
    }
    Ok(())
}

#[test]
fn generic_floating_model_agrees_with_pinocchio() {
    let python = python().unwrap_or_else(|e| panic!("{e}"));
    let mut table = WorstTable::new();
    let mut failed = BTreeMap::new();
    for case in FLOATING_CASES {
        let loaded = load(&python, case, None, &mut table);
        let result = loaded.and_then(|(model, reference)| match model.dof() {
            12 => compare::<19, 18>(case.label, model, &reference, &mut table),
            32 => compare::<39, 38>(case.label, model, &reference, &mut table),
            d => Err(format!("no instantiation for {d} joints")),
        });
        if let Err(e) = result {
            failed.insert(case.label, e);
        }
    }
    println!("floating base vs Pinocchio, worst relative error (tolerance {TOL:.0e}):\n{table}");
    let above = table.above(TOL);
    assert!(
        failed.is_empty() && above.is_empty() && table.worst("erd/talos_reduced", "qdd").is_some(),
        "the floating base disagrees with Pinocchio: {failed:?}, above {TOL:.0e}: {above:?}"
    );
}

#[test]
fn generated_floating_model_agrees_with_pinocchio() {
    if let Some(why) = super::ERD_UNAVAILABLE {
        panic!("the example-robot-data models were not generated at build time: {why}");
    }
    let python = python().unwrap_or_else(|e| panic!("{e}"));
    let mut table = WorstTable::new();
    let result = super::check_floating_generated(&python, &mut table);
    println!("generated floating model vs Pinocchio, worst relative error:\n{table}");
    let above = table.above(TOL);
    assert!(
        result.is_ok() && above.is_empty() && table.worst("erd/anymal_b:frames", "J").is_some(),
        "the generated floating model disagrees with Pinocchio: {result:?}, above {TOL:.0e}: \
         {above:?}"
    );
}
