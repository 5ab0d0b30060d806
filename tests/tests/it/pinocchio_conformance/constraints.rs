//! Conformance of the constrained dynamics (`dynctl_runtime::constraints`) with Pinocchio:
//! `tests/pinocchio/constraints.py` builds each case's `RigidConstraintModel`s (3D and 6D, both
//! reference frames, with the world or between two frames, with placements and Baumgarte
//! gains) and evaluates `constraintDynamics` (q̈ and `data.lambda_c`) and `impulseDynamics`
//! (`dq_after`, `data.impulse_c`) at seeded random states; this side loads the same URDF,
//! builds the same [`ConstraintSet`] on the generic frames model (fixed or floating base),
//! and requires every value to agree to [`TOL`](super::TOL) relative to its norm; the same
//! for `computeConstraintDynamicsDerivatives` (see [`Case::pinocchio_dq`] for where its
//! `∂/∂q` is left out).

use super::floating::with_base;
use super::record::{Conformance, Recorder};
use super::{mat_ours, permutation, run_python, vec_ours};
use dynctl_codegen::{load_model_with, ParseOptions};
use dynctl_runtime::constraints::{
    constraint_dynamics, impulse_dynamics, Baumgarte, ConstraintSet, ContactType, ProximalSettings,
    ReferenceFrame, RigidConstraintModel,
};
use dynctl_runtime::constraints::{constraint_dynamics_derivatives, ConstraintDynamicsDerivatives};
use dynctl_runtime::constraints::{FixedBase, FloatingBase, TangentModel, WithDerivatives};
use dynctl_runtime::nalgebra::{IsometryMatrix3, Rotation3, Translation3};
use dynctl_runtime::{FloatingFramesModel, FramesModel, GenericFloatingModel};
use dynctl_runtime::{FloatingModel, GenericModel, RobotModel};
use dynctl_tests::python;
use serde::Deserialize;
use serde_json::json;
use std::path::Path;

/// Seed and number of the random states.
const SEED: u64 = 20261225;
const COUNT: usize = 10;

/// One constraint of a case: its type, reference frame, frames, placements
/// (`[x, y, z, roll, pitch, yaw]`: the contact frame in frame 1 and in frame 2, or the world
/// anchor when `frame2` is `None`) and Baumgarte gains `(Kp, Kd)`.
struct Spec {
    kind: ContactType,
    reference: ReferenceFrame,
    frame1: &'static str,
    frame2: Option<&'static str>,
    placement1: [f64; 6],
    placement2: [f64; 6],
    gains: (f64, f64),
}

/// A robot: the URDF (`erd:REL` as in the other cases), whether it floats, and its frames
/// (the model's `F`).
struct Robot {
    urdf: &'static str,
    floating: bool,
    frames: &'static [&'static str],
}

const SOLO: Robot = Robot {
    urdf: "erd:solo_description/robots/solo12.urdf",
    floating: true,
    frames: &["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"],
};
const TALOS: Robot = Robot {
    urdf: "erd:talos_data/robots/talos_reduced.urdf",
    floating: true,
    frames: &["left_sole_link", "right_sole_link"],
};
const BAXTER: Robot = Robot {
    urdf: "erd:baxter_description/urdf/baxter.urdf",
    floating: false,
    frames: &["left_gripper", "right_gripper"],
};
const FOUR_BAR: Robot = Robot {
    urdf: "robots/four_bar.urdf",
    floating: false,
    frames: &["coupler_tip", "rocker_tip"],
};
const PANDA: Robot = Robot {
    urdf: "erd:panda_description/urdf/panda.urdf",
    floating: false,
    frames: &["panda_hand"],
};

/// A robot, its constraints and the solver settings (`mu`, iterations, accuracy), and the
/// restitution of the impulse (`None` skips `impulseDynamics`, whose velocity of a loop
/// closure is frame 1's alone).
struct Case {
    label: String,
    robot: &'static Robot,
    constraints: Vec<Spec>,
    settings: (f64, usize, f64),
    restitution: Option<f64>,
    /// Whether Pinocchio's `ddq_dq`, `dlambda_dq` are compared: they disagree with its own
    /// finite differences (by O(1)) for point loop closures and for world-aligned 6D
    /// constraints with a Baumgarte `Kp` (Pinocchio 4.1), where `tests/constraints.rs` checks
    /// ours against finite differences instead; `∂/∂v`, `∂/∂τ` are compared everywhere.
    pinocchio_dq: bool,
}

const ORIGIN: [f64; 6] = [0.0; 6];
/// Contact-frame offsets and anchors away from the identity, so every placement term counts.
const OFFSET: [f64; 6] = [0.02, -0.01, 0.03, 0.2, -0.1, 0.3];
const ANCHOR: [f64; 6] = [0.3, -0.2, 0.1, 0.1, 0.2, -0.3];

/// A constraint of `frame` with the world.
fn world(
    kind: ContactType,
    reference: ReferenceFrame,
    frame: &'static str,
    gains: (f64, f64),
) -> Spec {
    Spec {
        kind,
        reference,
        frame1: frame,
        frame2: None,
        placement1: OFFSET,
        placement2: ANCHOR,
        gains,
    }
}

/// A loop closure between `frame1` and `frame2`.
fn between(
    kind: ContactType,
    reference: ReferenceFrame,
    (frame1, frame2): (&'static str, &'static str),
    (placement1, placement2): ([f64; 6], [f64; 6]),
    gains: (f64, f64),
) -> Spec {
    Spec {
        kind,
        reference,
        frame1,
        frame2: Some(frame2),
        placement1,
        placement2,
        gains,
    }
}

/// The exact solve (Pinocchio's default `ProximalSettings`).
const EXACT: (f64, usize, f64) = (0.0, 1, 1e-12);
/// Proximal damping for the planar loop, whose out-of-plane row is redundant.
const PROXIMAL: (f64, usize, f64) = (1e-6, 200, 1e-13);

/// No Baumgarte term.
const NO_GAINS: (f64, f64) = (0.0, 0.0);

/// A constraint of each of `robot`'s frames with the world.
fn all(
    robot: &Robot,
    kind: ContactType,
    reference: ReferenceFrame,
    gains: (f64, f64),
) -> Vec<Spec> {
    let frames = robot.frames.iter();
    frames.map(|f| world(kind, reference, f, gains)).collect()
}

/// A case (see [`Case`]).
fn case(
    label: &str,
    robot: &'static Robot,
    constraints: Vec<Spec>,
    settings: (f64, usize, f64),
    restitution: Option<f64>,
) -> Case {
    Case {
        label: label.to_owned(),
        robot,
        constraints,
        settings,
        restitution,
        pinocchio_dq: true,
    }
}

/// The contacts with the world: Solo12's feet, TALOS's soles, the Panda's hand.
fn contact_cases() -> Vec<Case> {
    use ContactType::{Contact3D, Contact6D};
    use ReferenceFrame::{Local, LocalWorldAligned};
    let (solo_local, solo_aligned) = (
        all(&SOLO, Contact3D, Local, NO_GAINS),
        all(&SOLO, Contact3D, LocalWorldAligned, (50.0, 10.0)),
    );
    let (talos_local, talos_aligned) = (
        all(&TALOS, Contact6D, Local, (30.0, 5.0)),
        all(&TALOS, Contact6D, LocalWorldAligned, NO_GAINS),
    );
    let hand = all(&PANDA, Contact6D, Local, (10.0, 2.0));
    vec![
        case("solo12 3D local", &SOLO, solo_local, EXACT, Some(0.0)),
        case(
            "solo12 3D world-aligned",
            &SOLO,
            solo_aligned,
            EXACT,
            Some(0.5),
        ),
        case("talos 6D local", &TALOS, talos_local, EXACT, Some(0.2)),
        case(
            "talos 6D world-aligned",
            &TALOS,
            talos_aligned,
            EXACT,
            Some(1.0),
        ),
        case("panda 6D hand local", &PANDA, hand, EXACT, Some(0.3)),
    ]
}

/// The loop closures: Baxter's grippers (3D and 6D, offset), the four-bar's tips.
fn loop_cases() -> Vec<Case> {
    use ContactType::{Contact3D, Contact6D};
    use ReferenceFrame::{Local, LocalWorldAligned};
    let grippers = |kind, reference| {
        let frames = ("left_gripper", "right_gripper");
        vec![between(
            kind,
            reference,
            frames,
            (OFFSET, ANCHOR),
            (20.0, 3.0),
        )]
    };
    let tips = |reference, gains| {
        let frames = ("coupler_tip", "rocker_tip");
        vec![between(
            Contact3D,
            reference,
            frames,
            (ORIGIN, ORIGIN),
            gains,
        )]
    };
    let mut cases = Vec::new();
    for (reference, name) in [(Local, "local"), (LocalWorldAligned, "world-aligned")] {
        for (kind, dim) in [(Contact6D, "6D"), (Contact3D, "3D")] {
            let label = format!("baxter {dim} loop {name}");
            let mut c = case(&label, &BAXTER, grippers(kind, reference), EXACT, None);
            c.pinocchio_dq = kind == Contact6D && reference == Local;
            cases.push(c);
        }
    }
    let gains = [(Local, (40.0, 8.0)), (LocalWorldAligned, NO_GAINS)];
    for ((reference, gains), name) in gains.into_iter().zip(["local", "world-aligned"]) {
        let label = format!("four_bar 3D loop {name}");
        let mut c = case(&label, &FOUR_BAR, tips(reference, gains), PROXIMAL, None);
        c.pinocchio_dq = false;
        cases.push(c);
    }
    cases
}

/// The JSON `constraints.py` prints.
#[derive(Deserialize)]
struct Reference {
    joint_names: Vec<String>,
    states: Vec<State>,
}

#[derive(Deserialize)]
struct State {
    q: Vec<f64>,
    v: Vec<f64>,
    tau: Vec<f64>,
    ddq: Vec<f64>,
    lambda: Vec<f64>,
    v_after: Option<Vec<f64>>,
    impulse: Option<Vec<f64>>,
    derivatives: Derivatives,
}

/// `computeConstraintDynamicsDerivatives`' matrices, each a list of rows.
#[derive(Deserialize)]
struct Derivatives {
    ddq_dq: Vec<Vec<f64>>,
    ddq_dv: Vec<Vec<f64>>,
    ddq_dtau: Vec<Vec<f64>>,
    dlambda_dq: Vec<Vec<f64>>,
    dlambda_dv: Vec<Vec<f64>>,
    dlambda_dtau: Vec<Vec<f64>>,
}

/// Records our derivatives against Pinocchio's (`perm_v` puts its columns, and its rows of
/// `ddq`, in our order).
fn record_derivatives<const NV: usize, const K: usize>(
    case: &Case,
    ours: &ConstraintDynamicsDerivatives<f64, NV, K>,
    theirs: &Derivatives,
    perm_v: &[usize],
    rec: &mut Recorder<'_>,
) {
    let mut pairs = vec![
        ("ddq_dv", ours.ddq_dv.as_slice(), &theirs.ddq_dv, true),
        ("ddq_dtau", ours.ddq_dtau.as_slice(), &theirs.ddq_dtau, true),
        (
            "dlambda_dv",
            ours.dlambda_dv.as_slice(),
            &theirs.dlambda_dv,
            false,
        ),
        (
            "dlambda_dtau",
            ours.dlambda_dtau.as_slice(),
            &theirs.dlambda_dtau,
            false,
        ),
    ];
    if case.pinocchio_dq {
        pairs.push(("ddq_dq", ours.ddq_dq.as_slice(), &theirs.ddq_dq, true));
        pairs.push((
            "dlambda_dq",
            ours.dlambda_dq.as_slice(),
            &theirs.dlambda_dq,
            false,
        ));
    }
    for (name, ours, theirs, square) in pairs {
        rec.record(name, ours, mat_ours(theirs, perm_v, square).as_slice());
    }
}

/// The pose of `[x, y, z, roll, pitch, yaw]`.
fn pose(p: [f64; 6]) -> IsometryMatrix3<f64> {
    IsometryMatrix3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        Rotation3::from_euler_angles(p[3], p[4], p[5]),
    )
}

/// The spec `constraints.py` reads, with the URDF at `path`.
fn spec_json(case: &Case, path: &str) -> String {
    let kind = |k| match k {
        ContactType::Contact3D => "3D",
        ContactType::Contact6D => "6D",
    };
    let reference = |r| match r {
        ReferenceFrame::Local => "LOCAL",
        ReferenceFrame::LocalWorldAligned => "LOCAL_WORLD_ALIGNED",
    };
    let constraints: Vec<_> = case
        .constraints
        .iter()
        .map(|s| {
            json!({"type": kind(s.kind), "reference": reference(s.reference), "frame1": s.frame1,
                   "frame2": s.frame2, "placement1": s.placement1, "placement2": s.placement2,
                   "kp": s.gains.0, "kd": s.gains.1})
        })
        .collect();
    let (mu, max_iter, accuracy) = case.settings;
    json!({"urdf": path, "floating": case.robot.floating, "seed": SEED, "count": COUNT,
           "constraints": constraints, "mu": mu, "max_iter": max_iter, "accuracy": accuracy,
           "restitution": case.restitution})
    .to_string()
}

/// The case's constraints on a model whose frames are `names`.
fn constraint_set<const F: usize, const K: usize>(
    case: &Case,
    names: [&str; F],
) -> Result<ConstraintSet<F, K>, String> {
    let id = |name: &str| {
        dynctl_runtime::constraints::constraint_frame(names, name).map_err(|e| e.to_string())
    };
    let mut set = Vec::new();
    for s in &case.constraints {
        let frame1 = id(s.frame1)?;
        let c = match s.frame2 {
            None => RigidConstraintModel::to_world(s.kind, frame1, s.reference)
                .with_placements(pose(s.placement1), IsometryMatrix3::identity())
                .anchored_at(pose(s.placement2)),
            Some(f2) => RigidConstraintModel::between(s.kind, frame1, id(f2)?, s.reference)
                .with_placements(pose(s.placement1), pose(s.placement2)),
        };
        let gains = Baumgarte::new(s.gains.0, s.gains.1).map_err(|e| e.to_string())?;
        set.push(c.with_baumgarte(gains));
    }
    ConstraintSet::new(set).map_err(|e| e.to_string())
}

/// Compares one case on `model` at Pinocchio's states put in dynctl's order by `perm_q`,
/// `perm_v`.
fn compare<M, const NQ: usize, const NV: usize, const F: usize, const K: usize>(
    case: &Case,
    names: [&str; F],
    model: &M,
    (perm_q, perm_v): (&[usize], &[usize]),
    reference: &Reference,
    rec: &mut Recorder<'_>,
) -> Result<(), String>
where
    M: TangentModel<NQ, NV, F>,
{
    let set = constraint_set::<F, K>(case, names)?;
    let (mu, iterations, accuracy) = case.settings;
    let settings = ProximalSettings::new(mu, iterations, accuracy).map_err(|e| e.to_string())?;
    for s in &reference.states {
        let q = vec_ours::<NQ>(&s.q, perm_q);
        let [v, tau, ddq] = [&s.v, &s.tau, &s.ddq].map(|x| vec_ours::<NV>(x, perm_v));
        let t = model.terms(&q, &v);
        let d = constraint_dynamics_derivatives(model, &q, &v, &tau, &set, &settings)
            .map_err(|e| e.to_string())?;
        record_derivatives(case, &d, &s.derivatives, perm_v, rec);
        let out = constraint_dynamics(&t, &v, &tau, &set, &settings).map_err(|e| e.to_string())?;
        rec.record("qdd", out.qdd.as_slice(), ddq.as_slice());
        rec.record("lambda", out.lambda.as_slice(), &s.lambda);
        if let (Some(e), Some(v_after), Some(impulse)) = (case.restitution, &s.v_after, &s.impulse)
        {
            let single = ProximalSettings::new(mu, 1, accuracy).map_err(|e| e.to_string())?;
            let jump = impulse_dynamics(&t, &v, &set, e, &single).map_err(|e| e.to_string())?;
            let v_after = vec_ours::<NV>(v_after, perm_v);
            rec.record("v_after", jump.v_after.as_slice(), v_after.as_slice());
            rec.record("impulse", jump.impulse.as_slice(), impulse);
        }
    }
    Ok(())
}

/// The model of `case` (on a free flyer if it floats) and Pinocchio's reference values.
fn load(python: &Path, case: &Case) -> Result<(dynctl_runtime::Model, Reference), String> {
    let path = if case.robot.urdf.starts_with("erd:") {
        run_python(python, &["--resolve", case.robot.urdf])?
            .trim()
            .to_owned()
    } else {
        dynctl_tests::workspace_path(case.robot.urdf)
            .to_string_lossy()
            .into_owned()
    };
    let options = ParseOptions {
        floating_base: case.robot.floating,
        ..ParseOptions::default()
    };
    let model = load_model_with(&path, options)
        .map_err(|e| e.to_string())?
        .model;
    let script = dynctl_tests::workspace_path("tests/pinocchio/constraints.py");
    let out = std::process::Command::new(python)
        .arg(&script)
        .arg(spec_json(case, &path))
        .output()
        .map_err(|e| format!("cannot run {}: {e}", script.display()))?;
    if !out.status.success() {
        return Err(format!(
            "constraints.py failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let reference =
        serde_json::from_slice(&out.stdout).map_err(|e| format!("constraints.py's JSON: {e}"))?;
    Ok((model, reference))
}

/// A fixed-base case with `N` joints.
fn fixed<const N: usize, const F: usize, const K: usize>(
    case: &Case,
    model: dynctl_runtime::Model,
    reference: &Reference,
    rec: &mut Recorder<'_>,
) -> Result<(), String> {
    let names: [&str; F] = case.robot.frames.try_into().map_err(|_| "frame count")?;
    let robot = GenericModel::<N>::new(model, None)
        .and_then(|g| g.with_frames(names))
        .map_err(|e| e.to_string())?;
    let perm = permutation(&robot.joint_names(), &reference.joint_names)?;
    compare::<_, N, N, F, K>(
        case,
        robot.frame_names(),
        &WithDerivatives(FixedBase(&robot), robot.generic()),
        (&perm, &perm),
        reference,
        rec,
    )
}

/// A floating-base case with `NQ`, `NV` entries.
fn floating<const NQ: usize, const NV: usize, const F: usize, const K: usize>(
    case: &Case,
    model: dynctl_runtime::Model,
    reference: &Reference,
    rec: &mut Recorder<'_>,
) -> Result<(), String> {
    let names: [&str; F] = case.robot.frames.try_into().map_err(|_| "frame count")?;
    let robot = GenericFloatingModel::<NQ, NV>::new(model)
        .and_then(|g| g.with_frames(names))
        .map_err(|e| e.to_string())?;
    let ours: Vec<&str> = robot.joint_names().collect();
    let perm = permutation(&ours, &reference.joint_names)?;
    let (perm_q, perm_v) = (with_base(7, &perm), with_base(6, &perm));
    compare::<_, NQ, NV, F, K>(
        case,
        robot.frame_names(),
        &WithDerivatives(FloatingBase(&robot), robot.generic()),
        (&perm_q, &perm_v),
        reference,
        rec,
    )
}

fn run(python: &Path, case: &Case, rec: &mut Recorder<'_>) -> Result<(), String> {
    let (model, reference) = load(python, case)?;
    let rows: usize = case.constraints.iter().map(|s| s.kind.dimension()).sum();
    match (
        case.robot.floating,
        model.dof(),
        case.robot.frames.len(),
        rows,
    ) {
        (true, 12, 4, 12) => floating::<19, 18, 4, 12>(case, model, &reference, rec),
        (true, 32, 2, 12) => floating::<39, 38, 2, 12>(case, model, &reference, rec),
        (false, 19, 2, 6) => fixed::<19, 2, 6>(case, model, &reference, rec),
        (false, 19, 2, 3) => fixed::<19, 2, 3>(case, model, &reference, rec),
        (false, 3, 2, 3) => fixed::<3, 2, 3>(case, model, &reference, rec),
        (false, 9, 1, 6) => fixed::<9, 1, 6>(case, model, &reference, rec),
        shape => Err(format!(
            "no instantiation for (floating, joints, frames, rows) = {shape:?}"
        )),
    }
}

#[test]
fn constrained_dynamics_agrees_with_pinocchio() {
    let python = python().unwrap_or_else(|e| panic!("{e}"));
    let mut run_all = Conformance::new(format!(
        "constraintDynamics, its derivatives and impulseDynamics over {COUNT} random states (seed {SEED})"
    ));
    for case in contact_cases().into_iter().chain(loop_cases()) {
        let result = run(
            &python,
            &case,
            &mut Recorder::new(run_all.table(), &case.label),
        );
        run_all.outcome(&case.label, result);
    }
    run_all.verdict(|table| {
        table.worst("solo12 3D local", "impulse").is_some()
            && table
                .worst("solo12 3D world-aligned", "dlambda_dq")
                .is_some()
            && table.worst("talos 6D local", "ddq_dq").is_some()
            && table
                .worst("four_bar 3D loop local", "dlambda_dv")
                .is_some()
            && table.worst("four_bar 3D loop local", "lambda").is_some()
            && table.worst("baxter 6D loop local", "qdd").is_some()
    });
}
