//! Simulated steps per second: Solo12 standing on flat ground (its joints held by a PD), one
//! `FloatingSimulator::step_with_contacts` (1 ms) per iteration, under the compliant and the
//! rigid contact model, on the generated and the generic model. Steps per second = 1 / the
//! time per iteration.
//!
//! `cargo bench -p dynctl-benches --bench simulation`

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::sim::{CompliantContact, ContactModel, ContactReport, Contacts};
use dynctl_runtime::sim::{FloatingSimulator, Plane, RigidContact};
use dynctl_runtime::{FloatingCentroidalModel, FloatingFramesModel};

// The simulation steps one evolving state: it takes the robots and the settings, not the
// state-cycling loop.
#[allow(dead_code)]
#[path = "support/mod.rs"]
mod support;
use support::{config, solo12_generic, Solo12};

type Q = SVector<f64, 19>;
type V = SVector<f64, 18>;

/// The step (s), the joints' PD gains (N·m/rad, N·m·s/rad), the settling time before timing
/// (s) and the friction coefficient.
const DT: f64 = 1e-3;
const KP: f64 = 5.0;
const KD: f64 = 0.1;
const SETTLE: f64 = 1.0;
const MU: f64 = 0.8;

/// Standing joint angles, the feet on the ground.
fn standing<R: FloatingFramesModel<19, 18, 4>>(robot: &R) -> Q {
    let mut q = robot.neutral();
    for k in 0..12 {
        let sign = if k < 6 { 1.0 } else { -1.0 };
        q[7 + k] = sign * [0.0, 0.8, -1.6][k % 3];
    }
    let terms = robot.frames_dynamics_terms(&q, &V::zeros());
    let lowest = terms
        .poses
        .iter()
        .map(|p| p.translation.z)
        .fold(f64::INFINITY, f64::min);
    q[2] -= lowest;
    q
}

fn bench_model<R: FloatingFramesModel<19, 18, 4> + Clone>(
    c: &mut Criterion,
    label: &str,
    robot: &R,
    mass: f64,
) {
    let q_ref = standing(robot);
    let hold = move |_: f64, q: &Q, v: &V| {
        V::from_fn(|k, _| {
            if k < 6 {
                0.0
            } else {
                KP * (q_ref[k + 1] - q[k + 1]) - KD * v[k]
            }
        })
    };
    let ground = Plane::ground();
    let models = [
        (
            "compliant",
            ContactModel::Compliant(CompliantContact::for_mass(ground, mass).expect("defaults")),
        ),
        (
            "rigid",
            ContactModel::Rigid(RigidContact::new(ground, MU).expect("valid")),
        ),
    ];
    let mut group = c.benchmark_group("solo12_flat_ground_step");
    for (name, model) in models {
        let contacts =
            Contacts::<4, 12>::new(robot.frame_names(), &Solo12::FRAME_NAMES, model).expect("feet");
        let sim = FloatingSimulator::new(robot.clone(), DT);
        let settled = sim
            .run_with_contacts(&contacts, (&q_ref, &V::zeros()), SETTLE, hold)
            .expect("Solo12 stands");
        let last = settled.samples.last().expect("samples");
        let (mut q, mut v, mut t) = (last.q, last.v, last.t);
        let mut reports = [ContactReport::default(); 4];
        group.bench_function(BenchmarkId::new(name, label), |b| {
            b.iter(|| {
                let next = sim
                    .step_with_contacts(&contacts, t, (black_box(&q), &v), hold, &mut reports)
                    .expect("a step");
                (q, v, t) = (next.0, next.1, t + DT);
            })
        });
    }
    group.finish();
}

fn benches(c: &mut Criterion) {
    let generic = solo12_generic();
    let mass = generic.total_mass();
    bench_model(c, "generated", &Solo12, mass);
    bench_model(c, "generic", &generic, mass);
}

criterion_group! {
    name = simulation;
    config = config(Duration::from_millis(2000));
    targets = benches
}
criterion_main!(simulation);
