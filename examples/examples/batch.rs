//! Many states per call: the xArm7's inverse dynamics and its derivatives over a batch of
//! seeded random states, one state at a time, packed into SIMD lanes (`_batch`) and packed into
//! lanes on every core (`_batch_par`), with the states per second of each on this machine; the
//! last column runs `_batch_par` inside a rayon pool of the caller's whose threads are pinned
//! one per CPU (Linux; `sched_setaffinity`): `_batch_par` runs on the pool it is called in, and
//! on a virtual machine the scheduler's placement of unpinned threads can cost more than the
//! second core gives (docs/benchmarks.md).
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

/// The columns: one by one, lanes, lanes + threads, lanes + pinned threads.
const COLUMNS: usize = 4;

/// The times of one row's columns in `ROUNDS` interleaved rounds, in seconds:
/// `[round][column]`.
type Rounds = [[f64; COLUMNS]; ROUNDS];

/// One column: fills `out` with the results of every state.
type Column<'a, O> = &'a dyn Fn(&mut [O]);

/// Times each column once per round, the columns one after the other within a round, each
/// writing into `out`.
fn rounds<O>(out: &mut [O], columns: [Column<'_, O>; COLUMNS]) -> Rounds {
    let mut seconds = [[0.0; COLUMNS]; ROUNDS];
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

/// Pins the calling thread to CPU `cpu`; false where that is not possible (not Linux, or
/// refused).
fn pin_to_cpu(cpu: usize) -> bool {
    #[cfg(target_os = "linux")]
    {
        // SAFETY: `set` is a plain bit set that lives across the call; `sched_setaffinity` with
        // pid 0 changes only the calling thread's affinity and reads `size_of` bytes of it.
        unsafe {
            let mut set: libc::cpu_set_t = std::mem::zeroed();
            libc::CPU_SET(cpu, &mut set);
            libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set) == 0
        }
    }
    #[cfg(not(target_os = "linux"))]
    {
        let _ = cpu;
        false
    }
}

/// A rayon pool of one thread per CPU, thread i pinned to CPU i, and whether every pin held.
fn pinned_pool(threads: usize) -> (rayon::ThreadPool, bool) {
    let pinned = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let count = pinned.clone();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .start_handler(move |i| {
            if pin_to_cpu(i) {
                count.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            }
        })
        .build()
        .expect("a thread pool of one thread per CPU");
    // Every thread has run its start handler once the pool has run one task on each.
    pool.broadcast(|_| ());
    let all = pinned.load(std::sync::atomic::Ordering::SeqCst) == threads;
    (pool, all)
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
    let (pool, pinned) = pinned_pool(threads);
    let pins = if pinned { "pinned" } else { "NOT pinned" };
    println!("xArm7, {n} states, {lanes} f64 lanes, {threads} threads (states per second)");
    println!("the last column's threads: {pins}");
    println!(
        "{:<34} {:>12} {:>12} {:>12} {:>12}",
        "", "one by one", "lanes", "lanes+threads", "+pinned"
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
            &|out| {
                pool.install(|| robot.inverse_dynamics_batch_par(&q, &qd, &qdd, out))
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
            &|out| {
                pool.install(|| robot.inverse_dynamics_derivatives_batch_par(&q, &qd, &qdd, out))
                    .unwrap()
            },
        ],
    );
    print_row("inverse_dynamics_derivatives (∂τ)", n, &d_rounds);
    Ok(())
}

/// One row: the median states per second of each column over the rounds, then the median
/// per-round speed-ups of lanes over one by one, and of lanes + threads and lanes + pinned
/// threads over lanes.
fn print_row(name: &str, n: usize, seconds: &Rounds) {
    let rate = |c: usize| n as f64 / median(seconds.map(|round| round[c]));
    println!(
        "{name:<34} {:>12.3e} {:>12.3e} {:>12.3e} {:>12.3e}   (lanes {:.2}× one by one; \
         threads {:.2}×, pinned threads {:.2}× lanes)",
        rate(0),
        rate(1),
        rate(2),
        rate(3),
        speedup(seconds, 0, 1),
        speedup(seconds, 1, 2),
        speedup(seconds, 1, 3)
    );
}
