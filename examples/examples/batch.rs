//! Many states per call: the xArm7's inverse dynamics and its derivatives over a batch of
//! seeded random states, one state at a time, packed into SIMD lanes (`_batch`) and packed into
//! lanes on every core (`_batch_par`), with the states per second of each on this machine.
//!
//! Every batch result equals the one-state call's bit for bit (checked here before timing).
//! The lane width follows the build: 4 `f64` per AVX register, 8 with AVX-512; build with
//! `RUSTFLAGS="-C target-cpu=native"` to let the compiler use the wider registers.
//!
//! The columns are timed in interleaved rounds and reported as medians, the speed-ups as the
//! median of each round's ratio, so that a slow spell of the machine falls on a whole round.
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
/// Interleaved rounds: each round times every column once, so that a slow spell of the machine
/// (another process, a frequency change) falls on all columns of a round alike.
const ROUNDS: usize = 15;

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

/// The times of one row's columns (one by one, lanes, lanes + threads) in `ROUNDS` interleaved
/// rounds, in seconds: `[round][column]`.
type Rounds = [[f64; 3]; ROUNDS];

/// One column: fills `out` with the results of every state.
type Column<'a, O> = &'a dyn Fn(&mut [O]);

/// Times each column once per round, the columns one after the other within a round, each
/// writing into `out`.
fn rounds<O>(out: &mut [O], columns: [Column<'_, O>; 3]) -> Rounds {
    let mut seconds = [[0.0; 3]; ROUNDS];
    for round in &mut seconds {
        for (f, time) in columns.iter().zip(round) {
            let t = Instant::now();
            f(out);
            black_box(&mut *out);
            *time = t.elapsed().as_secs_f64();
        }
    }
    seconds
}

/// The median over the rounds of column `a`'s time over column `b`'s: how many times faster column `b`
/// ran than column `a` in the same round.
fn speedup(seconds: &Rounds, a: usize, b: usize) -> f64 {
    median(seconds.map(|round| round[a] / round[b]))
}

/// The median of the rounds' values.
fn median(mut x: [f64; ROUNDS]) -> f64 {
    x.sort_by(f64::total_cmp);
    x[ROUNDS / 2]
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
    let tau_rounds = rounds(
        &mut tau,
        [
            &|out| {
                for i in 0..n {
                    out[i] = robot.inverse_dynamics(&q[i], &qd[i], &qdd[i]);
                }
            },
            &|out| robot.inverse_dynamics_batch(&q, &qd, &qdd, out).unwrap(),
            &|out| {
                robot
                    .inverse_dynamics_batch_par(&q, &qd, &qdd, out)
                    .unwrap()
            },
        ],
    );
    print_row("inverse_dynamics (τ)", n, &tau_rounds);
    let d_rounds = rounds(
        &mut d,
        [
            &|out| {
                for i in 0..n {
                    out[i] = robot.inverse_dynamics_derivatives(&q[i], &qd[i], &qdd[i]);
                }
            },
            &|out| {
                robot
                    .inverse_dynamics_derivatives_batch(&q, &qd, &qdd, out)
                    .unwrap()
            },
            &|out| {
                robot
                    .inverse_dynamics_derivatives_batch_par(&q, &qd, &qdd, out)
                    .unwrap()
            },
        ],
    );
    print_row("inverse_dynamics_derivatives (∂τ)", n, &d_rounds);
    Ok(())
}

/// One row: the median states per second of each column over the rounds, then the median
/// per-round speed-ups of lanes and of lanes + threads over one by one, and of lanes + threads
/// over lanes.
fn print_row(name: &str, n: usize, seconds: &Rounds) {
    let rate = |c: usize| n as f64 / median(seconds.map(|round| round[c]));
    println!(
        "{name:<34} {:>12.3e} {:>12.3e} {:>12.3e}   ({:.2}× and {:.2}× one by one; threads {:.2}× lanes)",
        rate(0),
        rate(1),
        rate(2),
        speedup(seconds, 0, 1),
        speedup(seconds, 0, 2),
        speedup(seconds, 1, 2)
    );
}
