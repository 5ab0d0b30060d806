//! Per-call timings of the constrained dynamics (`dynctl_runtime::constraints`) on Solo12's
//! four 3D feet: `constraint_dynamics` from a state (the fused `frames_dynamics_terms` plus
//! the solve), generated and generic model, and the solve alone given the terms; the same for
//! `impulse_dynamics` and `contact_inverse_dynamics`; and `constraint_dynamics_derivatives`
//! from a state, generated and generic, by the analytical route (`WithDerivatives`, the
//! model's inverse-dynamics derivatives) and by the dual one (`_dual`); TALOS's two 6D soles
//! (generic) when `DYNCTL_TALOS_URDF` names its URDF.
//!
//! `cargo bench -p dynctl-benches --bench constraints`

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use dynctl_codegen::{load_model_with, ParseOptions};
use dynctl_runtime::constraints::{
    constraint_dynamics, contact_inverse_dynamics, impulse_dynamics, Actuation, ConstraintSet,
    ContactType, ProximalSettings, ReferenceFrame, RigidConstraintModel,
};
use dynctl_runtime::constraints::{constraint_dynamics_derivatives, FloatingBase, WithDerivatives};
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::GenericFloatingModel;
use dynctl_runtime::{Dual, FloatingDerivativeModel, FloatingFramesModel, FrameId};
use dynctl_test_dispatch::FloatingArguments;
use dynctl_tests::Rng;

#[path = "support/mod.rs"]
mod support;
use support::{bench_one, config, solo12_generic, Solo12, STATES};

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
    let id = |function| ("solo12_feet", BenchmarkId::new(function, label));
    bench_one(c, id("constraint_dynamics"), robot, states, |r: &R, s| {
        let terms = r.frames_dynamics_terms(&s.q, &s.v);
        constraint_dynamics(&terms, &s.v, &s.tau, &set, &exact)
    });
    let analytical = WithDerivatives(FloatingBase(robot), derivatives);
    let id_analytical = id("constraint_dynamics_derivatives");
    bench_one(c, id_analytical, &analytical, states, |m, s| {
        constraint_dynamics_derivatives(m, &s.q, &s.v, &s.tau, &set, &exact)
    });
    let model = FloatingBase(robot);
    let id_dual = id("constraint_dynamics_derivatives_dual");
    bench_one(c, id_dual, &model, states, |m: &FloatingBase<R>, s| {
        constraint_dynamics_derivatives(m, &s.q, &s.v, &s.tau, &set, &exact)
    });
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
    let analytical = WithDerivatives(FloatingBase(&talos), talos.generic());
    let id = |function| ("talos_soles", BenchmarkId::new(function, "generic"));
    bench_one(
        c,
        id("constraint_dynamics_derivatives"),
        &analytical,
        &states,
        |m, s| constraint_dynamics_derivatives(m, &s.q, &s.v, &s.tau, &set, &exact),
    );
    let dual = FloatingBase(&talos);
    bench_one(
        c,
        id("constraint_dynamics_derivatives_dual"),
        &dual,
        &states,
        |m, s| constraint_dynamics_derivatives(m, &s.q, &s.v, &s.tau, &set, &exact),
    );
}

/// The solves alone, given the terms.
fn bench_solves(c: &mut Criterion, states: &[FloatingArguments<f64, 19, 18>]) {
    let (set, exact) = (feet(), ProximalSettings::default());
    let proximal = ProximalSettings::new(1e-8, 10, 1e-10).expect("valid");
    // Each state with its terms and its constrained q̈.
    let solved: Vec<_> = states
        .iter()
        .map(|s| {
            let terms = Solo12.frames_dynamics_terms(&s.q, &s.v);
            let qdd = constraint_dynamics(&terms, &s.v, &s.tau, &set, &exact)
                .expect("solvable")
                .qdd;
            (s, terms, qdd)
        })
        .collect();
    let id = |function| ("solo12_feet_solve", BenchmarkId::from_parameter(function));
    bench_one(
        c,
        id("constraint_dynamics"),
        &(),
        &solved,
        |_, (s, t, _)| constraint_dynamics(t, &s.v, &s.tau, &set, &exact),
    );
    bench_one(c, id("kinematics"), &(), &solved, |_, (s, t, _)| {
        set.kinematics(t, &s.v)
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
    let id_terms = id("dual_frames_dynamics_terms");
    bench_one(c, id_terms, &Solo12, &dual_states, |m: &Solo12, (q, v)| {
        m.frames_dynamics_terms(q, v)
    });
    let dual_terms: Vec<_> = dual_states
        .iter()
        .map(|(q, v)| (Solo12.frames_dynamics_terms(q, v), *v))
        .collect();
    bench_one(c, id("dual_kinematics"), &(), &dual_terms, |_, (t, v)| {
        set.kinematics(t, v)
    });
    let id_proximal = id("constraint_dynamics_proximal");
    bench_one(c, id_proximal, &(), &solved, |_, (s, t, _)| {
        constraint_dynamics(t, &s.v, &s.tau, &set, &proximal)
    });
    bench_one(c, id("impulse_dynamics"), &(), &solved, |_, (s, t, _)| {
        impulse_dynamics(t, &s.v, &set, 0.0, &exact)
    });
    let id_inverse = id("contact_inverse_dynamics");
    bench_one(c, id_inverse, &(), &solved, |_, (s, t, qdd)| {
        contact_inverse_dynamics(t, &s.v, qdd, &set, Actuation::UnactuatedBase)
    });
}

fn benches(c: &mut Criterion) {
    let generic = solo12_generic();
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

criterion_group! {
    name = constraints;
    config = config(Duration::from_millis(1000));
    targets = benches
}
criterion_main!(constraints);
