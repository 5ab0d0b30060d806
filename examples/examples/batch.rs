//! Many states per call: the xArm7's inverse dynamics and its derivatives over a batch of
//! seeded random states, one state at a time, packed into SIMD lanes (`_batch`) and packed into
//! lanes on every core (`_batch_par`), with the states per second of each on this machine.
//!
//! Every batch result equals the one-state call's bit for bit (checked here before timing).
//! The lane width follows the build: 4 `f64` per AVX register, 8 with AVX-512; build with
//! `RUSTFLAGS="-C target-cpu=native"` to let the compiler use the wider registers.
//!
//! `cargo run --release -p dynctl-examples --example batch [STATES]`

use std::hint::black_box;
use std::time::Instant;

use dynctl::nalgebra::{SMatrix, SVector};
use dynctl::{BatchScalar, DerivativeModel, Lanes, RobotModel};

dynctl::robot_model!(
    "../robots/xarm7.urdf",
    name = Xarm7,
    tip = "link_eef",
    derivatives = true
);

/// States per batch when none is given: enough for a few milliseconds per call.
const DEFAULT_STATES: usize = 20_000;
/// Timed repetitions; the fastest is reported (the least disturbed by other processes).
const REPEATS: usize = 5;

type V = SVector<f64, 7>;

/// A seeded, reproducible state: a cheap linear congruential sequence in [−2, 2).
fn states(n: usize) -> (Vec<V>, Vec<V>, Vec<V>) {
    let mut s = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        (s >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
    };
    let mut v = || {
        (0..n)
            .map(|_| V::from_fn(|_, _| next()))
            .collect::<Vec<_>>()
    };
    (v(), v(), v())
}

/// The best of `REPEATS` runs of `f`, as states per second.
fn rate(n: usize, mut f: impl FnMut()) -> f64 {
    let best = (0..REPEATS)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min);
    n as f64 / best
}

fn main() -> Result<(), dynctl::Error> {
    let n = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(DEFAULT_STATES);
    let (q, qd, qdd) = states(n);
    let robot = Xarm7;
    let mut tau = vec![V::zeros(); n];
    let mut d = vec![(SMatrix::zeros(), SMatrix::zeros()); n];

    // The batch API gives the one-state results, bit for bit.
    robot.inverse_dynamics_batch(&q, &qd, &qdd, &mut tau)?;
    robot.inverse_dynamics_derivatives_batch(&q, &qd, &qdd, &mut d)?;
    for i in 0..n {
        assert_eq!(tau[i], robot.inverse_dynamics(&q[i], &qd[i], &qdd[i]));
        assert_eq!(
            d[i],
            robot.inverse_dynamics_derivatives(&q[i], &qd[i], &qdd[i])
        );
    }

    let lanes = <<f64 as BatchScalar>::Lanes as Lanes<f64>>::LANES;
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get());
    println!("xArm7, {n} states, {lanes} f64 lanes, {threads} threads (states per second)");
    println!(
        "{:<34} {:>12} {:>12} {:>12}",
        "", "one by one", "lanes", "lanes+threads"
    );
    let tau_one = rate(n, || {
        for i in 0..n {
            tau[i] = robot.inverse_dynamics(&q[i], &qd[i], &qdd[i]);
        }
        black_box(&tau);
    });
    let tau_lanes = rate(n, || {
        robot
            .inverse_dynamics_batch(&q, &qd, &qdd, &mut tau)
            .unwrap()
    });
    let tau_par = rate(n, || {
        robot
            .inverse_dynamics_batch_par(&q, &qd, &qdd, &mut tau)
            .unwrap()
    });
    print_row("inverse_dynamics (τ)", [tau_one, tau_lanes, tau_par]);
    let d_one = rate(n, || {
        for i in 0..n {
            d[i] = robot.inverse_dynamics_derivatives(&q[i], &qd[i], &qdd[i]);
        }
        black_box(&d);
    });
    let d_lanes = rate(n, || {
        robot
            .inverse_dynamics_derivatives_batch(&q, &qd, &qdd, &mut d)
            .unwrap()
    });
    let d_par = rate(n, || {
        robot
            .inverse_dynamics_derivatives_batch_par(&q, &qd, &qdd, &mut d)
            .unwrap()
    });
    print_row("inverse_dynamics_derivatives (∂τ)", [d_one, d_lanes, d_par]);
    Ok(())
}

fn print_row(name: &str, rates: [f64; 3]) {
    let [one, lanes, par] = rates;
    println!(
        "{name:<34} {one:>12.3e} {lanes:>12.3e} {par:>12.3e}   ({:.2}× and {:.2}× one by one)",
        lanes / one,
        par / one
    );
}
