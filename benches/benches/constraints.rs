//! Per-call timings of the constrained dynamics (`dynctl_runtime::constraints`) on Solo12's
//! four 3D feet: `constraint_dynamics` from a state (the fused `frames_dynamics_terms` plus
//! the solve), generated and generic model, and the solve alone given the terms; the same for
//! `impulse_dynamics` and `contact_inverse_dynamics`; and `constraint_dynamics_derivatives`
//! from a state, generated and generic, by the analytical route (`WithDerivatives`, the
//! model's inverse-dynamics derivatives) and by the dual one (`_dual`).
//!
//! `cargo bench -p dynctl-benches --bench constraints`

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use dynctl_codegen::{load_model_with, ParseOptions};
use dynctl_macros::robot_model;
use dynctl_runtime::constraints::{
    constraint_dynamics, contact_inverse_dynamics, impulse_dynamics, Actuation, ConstraintSet,
    ContactType, ProximalSettings, ReferenceFrame, RigidConstraintModel,
};
use dynctl_runtime::constraints::{constraint_dynamics_derivatives, FloatingBase, WithDerivatives};
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::GenericFloatingModel;
use dynctl_runtime::{Dual, FloatingDerivativeModel, FloatingFramesModel, FrameId};
use dynctl_test_dispatch::FloatingArguments;
use dynctl_tests::{workspace_path, Rng};

robot_model!(
    "../robots/solo12.urdf",
    name = Solo12,
    floating_base = true,
    frames = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"],
    derivatives = true
);

/// Random states cycled through by each benchmark.
const STATES: usize = 64;

/// Each foot a 3D point contact in its local frame.
fn feet() -> ConstraintSet<4, 12> {
    let feet = FrameId::<4>::all()
        .map(|f| RigidConstraintModel::to_world(ContactType::Contact3D, f, ReferenceFrame::Local));
    ConstraintSet::new(feet).expect("12 rows")
}

/// `constraint_dynamics` from `(q, v, τ)` on `robot` (terms and solve), and its derivatives
/// by both routes (the analytical one with `derivatives`' inverse-dynamics derivatives).
fn bench_model<R: FloatingFramesModel<19, 18, 4>, D: FloatingDerivativeModel<19, 18>>(
    c: &mut Criterion,
    (label, robot, derivatives): (&str, &R, &D),
    states: &[FloatingArguments<f64, 19, 18>],
) {
    let (set, exact) = (feet(), ProximalSettings::default());
    let mut k = 0;
    let mut group = c.benchmark_group("solo12_feet");
    group.bench_function(BenchmarkId::new("constraint_dynamics", label), |b| {
        b.iter(|| {
            let s = &states[k];
            k = (k + 1) % STATES;
            let terms = robot.frames_dynamics_terms(black_box(&s.q), black_box(&s.v));
            black_box(constraint_dynamics(&terms, &s.v, &s.tau, &set, &exact))
        })
    });
    let analytical = WithDerivatives(FloatingBase(robot), derivatives);
    group.bench_function(
        BenchmarkId::new("constraint_dynamics_derivatives", label),
        |b| {
            b.iter(|| {
                let s = &states[k];
                k = (k + 1) % STATES;
                let (q, v) = (black_box(&s.q), black_box(&s.v));
                black_box(constraint_dynamics_derivatives(
                    &analytical,
                    q,
                    v,
                    &s.tau,
                    &set,
                    &exact,
                ))
            })
        },
    );
    let model = FloatingBase(robot);
    group.bench_function(
        BenchmarkId::new("constraint_dynamics_derivatives_dual", label),
        |b| {
            b.iter(|| {
                let s = &states[k];
                k = (k + 1) % STATES;
                let (q, v) = (black_box(&s.q), black_box(&s.v));
                black_box(constraint_dynamics_derivatives(
                    &model, q, v, &s.tau, &set, &exact,
                ))
            })
        },
    );
    group.finish();
}

/// The solves alone, given the terms.
fn bench_solves(c: &mut Criterion, states: &[FloatingArguments<f64, 19, 18>]) {
    let (set, exact) = (feet(), ProximalSettings::default());
    let proximal = ProximalSettings::new(1e-8, 10, 1e-10).expect("valid");
    let terms: Vec<_> = states
        .iter()
        .map(|s| Solo12.frames_dynamics_terms(&s.q, &s.v))
        .collect();
    let qdd: Vec<SVector<f64, 18>> = states
        .iter()
        .zip(&terms)
        .map(|(s, t)| {
            constraint_dynamics(t, &s.v, &s.tau, &set, &exact)
                .expect("solvable")
                .qdd
        })
        .collect();
    let mut group = c.benchmark_group("solo12_feet_solve");
    let mut k = 0;
    let mut next = || {
        let i = k;
        k = (k + 1) % STATES;
        i
    };
    group.bench_function("constraint_dynamics", |b| {
        b.iter(|| {
            let i = next();
            black_box(constraint_dynamics(
                &terms[i],
                &states[i].v,
                &states[i].tau,
                &set,
                &exact,
            ))
        })
    });
    group.bench_function("kinematics", |b| {
        b.iter(|| {
            let i = next();
            black_box(set.kinematics(&terms[i], &states[i].v))
        })
    });
    // One tangent direction of the derivatives: the generated terms and the kinematics on
    // duals (constraint_dynamics_derivatives runs 2 NV of each).
    let seed = |x: &SVector<f64, 19>| x.map(Dual::constant);
    let dual_states: Vec<_> = states
        .iter()
        .map(|s| {
            let mut q = seed(&s.q);
            q[8].eps = 1.0;
            (q, s.v.map(Dual::constant))
        })
        .collect();
    group.bench_function("dual_frames_dynamics_terms", |b| {
        b.iter(|| {
            let (q, v) = &dual_states[next()];
            black_box(Solo12.frames_dynamics_terms(black_box(q), black_box(v)))
        })
    });
    let dual_terms: Vec<_> = dual_states
        .iter()
        .map(|(q, v)| Solo12.frames_dynamics_terms(q, v))
        .collect();
    group.bench_function("dual_kinematics", |b| {
        b.iter(|| {
            let i = next();
            black_box(set.kinematics(&dual_terms[i], &dual_states[i].1))
        })
    });
    group.bench_function("constraint_dynamics_proximal", |b| {
        b.iter(|| {
            let i = next();
            let s = &states[i];
            black_box(constraint_dynamics(
                &terms[i], &s.v, &s.tau, &set, &proximal,
            ))
        })
    });
    group.bench_function("impulse_dynamics", |b| {
        b.iter(|| {
            let i = next();
            black_box(impulse_dynamics(&terms[i], &states[i].v, &set, 0.0, &exact))
        })
    });
    group.bench_function("contact_inverse_dynamics", |b| {
        b.iter(|| {
            let i = next();
            let base = Actuation::UnactuatedBase;
            black_box(contact_inverse_dynamics(
                &terms[i],
                &states[i].v,
                &qdd[i],
                &set,
                base,
            ))
        })
    });
    group.finish();
}

/// TALOS's two 6D soles (LOCAL), generic model, both routes of the derivatives: when the
/// environment names its URDF in `DYNCTL_TALOS_URDF` (example-robot-data's
/// `talos_reduced.urdf`), else a note.
fn bench_talos(c: &mut Criterion) {
    let Ok(path) = std::env::var("DYNCTL_TALOS_URDF") else {
        eprintln!("talos_soles: skipped (set DYNCTL_TALOS_URDF to example-robot-data's talos_reduced.urdf)");
        return;
    };
    let floating = ParseOptions {
        floating_base: true,
        ..ParseOptions::default()
    };
    let model = load_model_with(path, floating).expect("TALOS loads").model;
    let talos = GenericFloatingModel::<39, 38>::new(model)
        .and_then(|g| g.with_frames(["left_sole_link", "right_sole_link"]))
        .expect("TALOS with its soles");
    let soles = FrameId::<2>::all()
        .map(|f| RigidConstraintModel::to_world(ContactType::Contact6D, f, ReferenceFrame::Local));
    let (set, exact) = (
        ConstraintSet::<2, 12>::new(soles).expect("12 rows"),
        ProximalSettings::default(),
    );
    let mut rng = Rng::new(28);
    let states: Vec<_> = (0..STATES)
        .map(|_| {
            let mut s = rng.floating_arguments(&talos);
            s.tau.fixed_rows_mut::<6>(0).fill(0.0);
            s
        })
        .collect();
    let mut group = c.benchmark_group("talos_soles");
    let analytical = WithDerivatives(FloatingBase(&talos), talos.generic());
    let dual = FloatingBase(&talos);
    let mut k = 0;
    group.bench_function("constraint_dynamics_derivatives/generic", |b| {
        b.iter(|| {
            let s = &states[k];
            k = (k + 1) % STATES;
            let (q, v) = (black_box(&s.q), black_box(&s.v));
            black_box(constraint_dynamics_derivatives(
                &analytical,
                q,
                v,
                &s.tau,
                &set,
                &exact,
            ))
        })
    });
    group.bench_function("constraint_dynamics_derivatives_dual/generic", |b| {
        b.iter(|| {
            let s = &states[k];
            k = (k + 1) % STATES;
            let (q, v) = (black_box(&s.q), black_box(&s.v));
            black_box(constraint_dynamics_derivatives(
                &dual, q, v, &s.tau, &set, &exact,
            ))
        })
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    let floating = ParseOptions {
        floating_base: true,
        ..ParseOptions::default()
    };
    let model = load_model_with(workspace_path("robots/solo12.urdf"), floating)
        .expect("robot description loads")
        .model;
    let generic = GenericFloatingModel::<19, 18>::new(model)
        .and_then(|g| g.with_frames(Solo12::FRAME_NAMES))
        .expect("generic model");
    let mut rng = Rng::new(27);
    let states: Vec<_> = (0..STATES)
        .map(|_| {
            let mut s = rng.floating_arguments(&generic);
            s.tau.fixed_rows_mut::<6>(0).fill(0.0);
            s
        })
        .collect();
    bench_model(c, ("generated", &Solo12, &Solo12), &states);
    bench_model(c, ("generic", &generic, generic.generic()), &states);
    bench_solves(c, &states);
    bench_talos(c);
}

fn config() -> Criterion {
    Criterion::default()
        .measurement_time(Duration::from_millis(1000))
        .warm_up_time(Duration::from_millis(300))
        .sample_size(30)
        .without_plots()
}

criterion_group! {
    name = constraints;
    config = config();
    targets = benches
}
criterion_main!(constraints);
