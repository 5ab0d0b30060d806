//! What the criterion benches share (each includes this file by `#[path]`): Solo12 on its
//! free-flying base with its four feet as frames, generated and generic; the state-cycling
//! loop every per-call timing runs; criterion's settings.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion};
use dynctl_macros::robot_model;
use dynctl_runtime::GenericFloatingFramesModel;

robot_model!(
    "../robots/solo12.urdf",
    name = Solo12,
    floating_base = true,
    frames = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"],
    derivatives = true
);

/// Number of random states each per-call benchmark cycles over.
pub const STATES: usize = 64;

/// Solo12's generic model (the same description and feet as [`Solo12`]).
pub fn solo12_generic() -> GenericFloatingFramesModel<19, 18, 4> {
    dynctl_tests::floating_model::<19, 18>("robots/solo12.urdf")
        .with_frames(Solo12::FRAME_NAMES)
        .expect("Solo12's feet")
}

/// Benchmarks `f(model, state)` under `GROUP/ID`, cycling over `states`, the state and the
/// model through `black_box` before the call and the result after it.
pub fn bench_one<S, M, R>(
    c: &mut Criterion,
    (group, id): (&str, BenchmarkId),
    model: &M,
    states: &[S],
    f: impl Fn(&M, &S) -> R,
) {
    let mut group = c.benchmark_group(group);
    group.bench_function(id, |b| {
        let mut k = 0;
        b.iter(|| {
            let s = black_box(&states[k]);
            k = if k + 1 == states.len() { 0 } else { k + 1 };
            // The result stays where the call wrote it: black_box on a reference costs no
            // copy of a returned matrix.
            let r = f(black_box(model), s);
            black_box(&r);
        })
    });
    group.finish();
}

/// Criterion's settings: `measurement` per benchmark after 300 ms of warm-up, 30 samples, no
/// plots.
pub fn config(measurement: Duration) -> Criterion {
    Criterion::default()
        .measurement_time(measurement)
        .warm_up_time(Duration::from_millis(300))
        .sample_size(30)
        .without_plots()
}
