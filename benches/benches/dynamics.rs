//! Per-call timings of every `RobotModel` function, generated code (`robot_model!`) vs the
//! generic algorithms (`GenericModel`), f64, for the UR5, the xArm7, the Panda and the PUMA 560;
//! plus the fused `dynamics_terms` vs the five separate calls it replaces; the Panda's
//! `FramesModel` (one frame) and `CentroidalModel` functions; Solo12's fused
//! `frames_dynamics_terms` over its four feet vs the 14 separate calls it replaces.
//!
//! Each benchmark cycles over a fixed set of seeded random states, every input and output
//! through `black_box`. Criterion ids are `ROBOT/IMPL/FUNCTION` (IMPL = `generated` or
//! `generic`); `bench-table` reads them back from `target/criterion`.
//!
//! Run with `cargo bench -p dynctl-benches` (or `scripts/bench.sh` for the full table).

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use dynctl_codegen::load_model;
use dynctl_macros::robot_model;
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::registry::Group;
use dynctl_runtime::{
    BaseRegressorModel, CentroidalModel, DerivativeModel, FloatingFramesModel, FrameId,
    FramesModel, Function, GenericBaseModel, GenericModel, ParameterModel, RegressorModel,
    RobotModel,
};
use dynctl_test_dispatch::{group, Arguments, Dispatch, FloatingArguments};
use dynctl_tests::{workspace_path, Rng};

robot_model!(
    "../robots/ur5.urdf",
    name = Ur5,
    tip = "tool0",
    regressor = true,
    parameters = true,
    derivatives = true
);
robot_model!(
    "../robots/panda.urdf",
    name = Panda,
    regressor = true,
    parameters = true,
    derivatives = true,
    frames = ["panda_leftfinger", "panda_rightfinger"],
    centroidal = true
);
robot_model!("../robots/xarm7.urdf", name = Xarm7, tip = "link_eef");
robot_model!("../robots/puma560.yaml", name = Puma560);

#[path = "support/mod.rs"]
mod support;
use support::{bench_one, config, solo12_generic, Solo12, STATES};

/// One random state: joint positions within the limits, normal velocities, accelerations
/// and efforts.
type State<const N: usize> = Arguments<f64, N>;

fn states<const N: usize>(model: &dynctl_runtime::Model, seed: u64) -> Vec<State<N>> {
    let mut rng = Rng::new(seed);
    (0..STATES)
        .map(|_| State {
            q: SVector::from_column_slice(&rng.configuration(model)),
            qd: SVector::from_column_slice(&rng.normal_vec(N)),
            qdd: SVector::from_column_slice(&rng.normal_vec(N)),
            tau: SVector::from_column_slice(&rng.normal_vec(N)),
        })
        .collect()
}

/// The benchmark `ROBOT/IMPL/FUNCTION`.
fn named<'a>(robot: &'a str, implementation: &str, function: &str) -> (&'a str, BenchmarkId) {
    (robot, BenchmarkId::new(implementation, function))
}

/// Every registry function of `model`, plus (`fused`) the five calls `dynamics_terms`
/// replaces.
fn bench_model<const N: usize, M: RobotModel<N>>(
    c: &mut Criterion,
    robot: &str,
    implementation: &str,
    model: &M,
    states: &[State<N>],
    fused: bool,
) {
    for f in group(Group::Robot) {
        let id = named(robot, implementation, f.name());
        bench_one(c, id, model, states, |m: &M, s: &State<N>| f.invoke(m, s));
    }
    if fused {
        // What a controller pays without the fused call: each output through black_box so
        // that nothing is shared between the calls.
        let id = named(robot, implementation, "separate_terms");
        bench_one(c, id, model, states, |m: &M, s: &State<N>| {
            black_box(m.forward_kinematics(&s.q));
            black_box(m.jacobian(&s.q));
            black_box(m.jacobian_dot_qdot(&s.q, &s.qd));
            black_box(m.mass_matrix(&s.q));
            m.nonlinear_effects(&s.q, &s.qd)
        });
    }
}

/// The regressor functions of `model` (`regressor`, `regressor_reference`, `base_regressor`,
/// `base_regressor_reference`), `q̇_r = q̇`, `q̈_r = q̈`.
fn bench_regressors<const N: usize, const P: usize, const B: usize, M>(
    c: &mut Criterion,
    robot: &str,
    implementation: &str,
    model: &M,
    states: &[State<N>],
) where
    M: RegressorModel<N, P> + BaseRegressorModel<N, B>,
{
    let regressors = Function::ALL
        .into_iter()
        .filter(|f| matches!(f.spec().group, Group::Regressor | Group::BaseRegressor));
    for f in regressors {
        let id = named(robot, implementation, f.name());
        bench_one(c, id, model, states, |m: &M, s: &State<N>| {
            f.invoke_regressor::<f64, M, N, P, B>(m, &[s.q, s.qd, s.qdd, s.qd, s.qdd])
        });
    }
}

/// Generated vs generic regressors for one robot description.
fn bench_robot_regressors<const N: usize, const P: usize, const B: usize, G>(
    c: &mut Criterion,
    (robot, file, tip): (&str, &str, &str),
    generated: &G,
    seed: u64,
) where
    G: RegressorModel<N, P> + BaseRegressorModel<N, B>,
{
    let model = load_model(workspace_path(file)).expect("robot description loads");
    let generic: GenericBaseModel<N, B> = GenericModel::<N>::new(model.clone(), Some(tip))
        .and_then(GenericModel::with_base_parameters)
        .expect("generic model");
    let states = states::<N>(&model, seed);
    bench_regressors::<N, P, B, _>(c, robot, "generated", generated, &states);
    bench_regressors::<N, P, B, _>(c, robot, "generic", &generic, &states);
}

/// Inverse dynamics with π as an input (`ParameterModel`), generated and generic, at the
/// nominal π (the constant-parameter `inverse_dynamics` is in the main table).
fn bench_parameters<const N: usize, const P: usize, G: ParameterModel<N, P>>(
    c: &mut Criterion,
    (robot, file, tip): (&str, &str, &str),
    generated: &G,
    pi: SVector<f64, P>,
    seed: u64,
) {
    let model = load_model(workspace_path(file)).expect("robot description loads");
    let generic = GenericModel::<N>::new(model.clone(), Some(tip)).expect("generic model");
    let states = states::<N>(&model, seed);
    let id = named(robot, "generated", "inverse_dynamics_with");
    bench_one(c, id, generated, &states, |m: &G, s: &State<N>| {
        m.inverse_dynamics_with(&s.q, &s.qd, &s.qdd, black_box(&pi))
    });
    let id = named(robot, "generic", "inverse_dynamics_with");
    bench_one(
        c,
        id,
        &generic,
        &states,
        |m: &GenericModel<N>, s: &State<N>| {
            m.inverse_dynamics_with(&s.q, &s.qd, &s.qdd, black_box(&pi))
        },
    );
}

/// The derivative functions (`DerivativeModel`: ∂τ, ∂q̈, Ṁ, ∂g/∂q), generated and generic.
fn bench_derivatives<const N: usize, G: DerivativeModel<N>>(
    c: &mut Criterion,
    (robot, file, tip): (&str, &str, &str),
    generated: &G,
    seed: u64,
) {
    let model = load_model(workspace_path(file)).expect("robot description loads");
    let generic = GenericModel::<N>::new(model.clone(), Some(tip)).expect("generic model");
    let states = states::<N>(&model, seed);
    for f in group(Group::Derivatives) {
        let id = named(robot, "generated", f.name());
        bench_one(c, id, generated, &states, |m: &G, s| {
            f.invoke_derivatives(m, s)
        });
        let id = named(robot, "generic", f.name());
        bench_one(c, id, &generic, &states, |m: &GenericModel<N>, s| {
            f.invoke_derivatives(m, s)
        });
    }
}

/// The `FramesModel` functions of one frame and the `CentroidalModel` functions of `model`.
fn bench_frames_centroidal<const N: usize, const F: usize, M>(
    c: &mut Criterion,
    robot: &str,
    implementation: &str,
    model: &M,
    states: &[State<N>],
) where
    M: FramesModel<N, F> + CentroidalModel<N>,
{
    let frame = FrameId::<F>::all()[0];
    for f in Function::ALL {
        let id = named(robot, implementation, f.name());
        match f.spec().group {
            Group::Frames => bench_one(c, id, model, states, |m: &M, s: &State<N>| {
                f.invoke_frames(m, black_box(frame), s)
            }),
            Group::Centroidal => bench_one(c, id, model, states, |m: &M, s: &State<N>| {
                f.invoke_centroidal(m, s)
            }),
            _ => {}
        }
    }
}

/// Generated vs generic frames and centroidal functions of the Panda (frame: the left finger).
fn bench_panda_frames(c: &mut Criterion, seed: u64) {
    let model = load_model(workspace_path("robots/panda.urdf")).expect("robot description loads");
    let generic = GenericModel::<9>::new(model.clone(), None)
        .and_then(|g| g.with_frames(Panda::FRAME_NAMES))
        .expect("generic model");
    let states = states::<9>(&model, seed);
    bench_frames_centroidal::<9, 2, _>(c, "panda", "generated", &Panda, &states);
    bench_frames_centroidal::<9, 2, _>(c, "panda", "generic", &generic, &states);
}

/// The fused `frames_dynamics_terms` of a floating model with `F` frames vs the separate calls
/// it replaces (each frame's pose, J and J̇v, then M and n), each output through black_box so
/// that nothing is shared between the calls.
fn bench_frames_terms<const NQ: usize, const NV: usize, const F: usize, M>(
    c: &mut Criterion,
    (robot, implementation): (&str, &str),
    model: &M,
    states: &[FloatingArguments<f64, NQ, NV>],
) where
    M: FloatingFramesModel<NQ, NV, F>,
{
    type X<const NQ: usize, const NV: usize> = FloatingArguments<f64, NQ, NV>;
    let id = named(robot, implementation, "frames_dynamics_terms");
    bench_one(c, id, model, states, |m: &M, s: &X<NQ, NV>| {
        m.frames_dynamics_terms(&s.q, &s.v)
    });
    let id = named(robot, implementation, "separate_frames_terms");
    bench_one(c, id, model, states, |m: &M, s: &X<NQ, NV>| {
        for frame in FrameId::<F>::all() {
            black_box(m.frame_pose(frame, &s.q));
            black_box(m.frame_jacobian(frame, &s.q));
            black_box(m.frame_jacobian_dot_qdot(frame, &s.q, &s.v));
        }
        black_box(m.mass_matrix(&s.q));
        m.nonlinear_effects(&s.q, &s.v)
    });
}

/// Solo12's four feet on its free-flying base: fused vs separate, generated and generic.
fn bench_solo12_feet(c: &mut Criterion, seed: u64) {
    let generic = solo12_generic();
    let mut rng = Rng::new(seed);
    let states: Vec<FloatingArguments<f64, 19, 18>> = (0..STATES)
        .map(|_| rng.floating_arguments(&generic))
        .collect();
    bench_frames_terms::<19, 18, 4, _>(c, ("solo12_feet", "generated"), &Solo12, &states);
    bench_frames_terms::<19, 18, 4, _>(c, ("solo12_feet", "generic"), &generic, &states);
}

/// Generated vs generic for one robot description.
fn bench_robot<const N: usize, G: RobotModel<N>>(
    c: &mut Criterion,
    robot: &str,
    file: &str,
    tip: &str,
    generated: &G,
    seed: u64,
) {
    let model = load_model(workspace_path(file)).expect("robot description loads");
    let generic = GenericModel::<N>::new(model.clone(), Some(tip)).expect("generic model");
    assert_eq!(
        generated.joint_names(),
        generic.joint_names(),
        "{file}: joint order"
    );
    let states = states::<N>(&model, seed);
    bench_model(c, robot, "generated", generated, &states, true);
    bench_model(c, robot, "generic", &generic, &states, false);
}

/// The floor every function pays per joint angle: one `f64::sin_cos` (the generated code
/// calls it once per revolute joint it needs).
fn bench_reference(c: &mut Criterion) {
    // glibc's sincos takes a cheaper path for |x| < 2.43 than beyond (range reduction): the
    // UR5's joints range over ±2π, the Panda's over about ±2.9.
    for (name, range) in [("sin_cos_pi", 3.2), ("sin_cos_2pi", 6.3)] {
        let mut rng = Rng::new(11);
        let angles: Vec<f64> = (0..STATES).map(|_| rng.uniform(-range, range)).collect();
        let id = ("reference", BenchmarkId::new("std", name));
        bench_one(c, id, &(), &angles, |_, x: &f64| x.sin_cos());
    }
}

fn benches(c: &mut Criterion) {
    bench_reference(c);
    bench_robot(c, "ur5", "robots/ur5.urdf", "tool0", &Ur5, 5);
    bench_robot(c, "xarm7", "robots/xarm7.urdf", "link_eef", &Xarm7, 7);
    bench_robot(c, "panda", "robots/panda.urdf", Panda::TIP, &Panda, 6);
    bench_robot_regressors::<6, 60, 36, _>(c, ("ur5", "robots/ur5.urdf", "tool0"), &Ur5, 5);
    let panda = ("panda", "robots/panda.urdf", Panda::TIP);
    bench_robot_regressors::<9, 90, { Panda::BASE_PARAMETERS.len() }, _>(c, panda, &Panda, 6);
    let ur5 = ("ur5", "robots/ur5.urdf", "tool0");
    bench_parameters(
        c,
        ur5,
        &Ur5,
        SVector::from_column_slice(&Ur5::PARAMETERS),
        5,
    );
    bench_parameters(
        c,
        panda,
        &Panda,
        SVector::from_column_slice(&Panda::PARAMETERS),
        6,
    );
    bench_derivatives(c, ur5, &Ur5, 5);
    bench_derivatives(c, panda, &Panda, 6);
    bench_panda_frames(c, 6);
    bench_solo12_feet(c, 12);
    bench_robot(
        c,
        "puma560",
        "robots/puma560.yaml",
        Puma560::TIP,
        &Puma560,
        3,
    );
}

criterion_group! {
    name = dynamics;
    config = config(Duration::from_millis(1000));
    targets = benches
}
criterion_main!(dynamics);
