//! Paired, interleaved benchmark: generated code, the generic algorithms, Pinocchio and
//! Pinocchio + CppADCodeGen take turns in short timing windows, so that a burst of load on a
//! shared machine hits every column of a round alike.
//!
//! ```text
//! cargo bench -p dynctl-benches --bench paired -- [--pinocchio HARNESS --cache DIR]
//!     [--rounds R] [--warmup W] [--window-ms MS] [--sub S] [--robots ur5,xarm7,panda]
//!     [--label TEXT] [--out FILE]
//! ```
//!
//! Per robot, per round, per function, each column runs one window of `MS` ms: `S` sub-batches
//! of `n` calls cycling over 64 seeded random states (`n` calibrated in the first window), the
//! window's value being the median ns per call of its sub-batches. Time is the thread's CPU
//! time (both here and in the harness), so that time slices given to other processes are not
//! counted. The columns' order rotates
//! from round to round. The Rust columns run in this process; the Pinocchio columns in the C++
//! harness `HARNESS` (`bench/pinocchio/paired.cpp`, one process per robot, started before the
//! rounds), which measures one window per stdin request, so that neither process start-up nor
//! the pipe is timed, and the two processes never run at the same time. The first `W` rounds
//! are warm-up and not recorded.
//!
//! Writes every window's value (`FILE`, default `target/paired.json`); `bench-table --paired
//! FILE` turns them into medians and per-round ratios. `scripts/bench-paired.sh` builds and runs
//! everything. Without `--pinocchio`, only the Rust columns.

use std::hint::black_box;
use std::io::{BufRead, BufReader, Write};
use std::path::PathBuf;
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::time::Instant;

use dynctl_codegen::load_model;
use dynctl_macros::robot_model;
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::registry::{Arguments, Group};
use dynctl_runtime::{DerivativeModel, Function, GenericModel};
use dynctl_tests::{workspace_path, Rng};
use serde_json::{json, Value};

robot_model!(
    "../robots/ur5.urdf",
    name = Ur5,
    tip = "tool0",
    derivatives = true
);
robot_model!(
    "../robots/xarm7.urdf",
    name = Xarm7,
    tip = "link_eef",
    derivatives = true
);
robot_model!("../robots/panda.urdf", name = Panda, derivatives = true);

/// Number of random states each window cycles over.
const STATES: usize = 64;

/// The rows: dynctl's function names (the Pinocchio harness uses the same), then Pinocchio's
/// names of the two derivative functions ([`function`] maps them to dynctl's).
const ROWS: [&str; 7] = [
    "inverse_dynamics",
    "mass_matrix",
    "forward_dynamics",
    "mass_matrix_inverse",
    "jacobian",
    "rnea_derivatives",
    "aba_derivatives",
];

/// Calibration: the call count grows until one run lasts this long (ns), then is scaled.
const CALIBRATION_NS: f64 = 0.5e6;

type State<const N: usize> = Arguments<f64, N>;

/// Command-line settings.
struct Settings {
    pinocchio: Option<PathBuf>,
    cache: PathBuf,
    rounds: usize,
    warmup: usize,
    window_ms: f64,
    sub: usize,
    robots: Vec<String>,
    label: String,
    out: PathBuf,
}

fn parse_args() -> Result<Settings, String> {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_path("target"));
    let mut s = Settings {
        pinocchio: None,
        cache: target.join("pinocchio-bench/cg"),
        rounds: 100,
        warmup: 3,
        window_ms: 5.0,
        sub: 5,
        robots: ["ur5", "xarm7", "panda"].map(String::from).to_vec(),
        label: String::new(),
        out: target.join("paired.json"),
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or(format!("{a} needs a value"));
        let number = |v: String| {
            v.parse::<f64>()
                .map_err(|_| format!("{a}: bad number '{v}'"))
        };
        match a.as_str() {
            "--bench" => {} // passed by `cargo bench`
            "--pinocchio" => s.pinocchio = Some(value()?.into()),
            "--cache" => s.cache = value()?.into(),
            "--rounds" => s.rounds = number(value()?)? as usize,
            "--warmup" => s.warmup = number(value()?)? as usize,
            "--window-ms" => s.window_ms = number(value()?)?,
            "--sub" => s.sub = (number(value()?)? as usize).max(1),
            "--robots" => s.robots = value()?.split(',').map(String::from).collect(),
            "--label" => s.label = value()?,
            "--out" => s.out = value()?.into(),
            _ => {
                return Err(format!(
                    "unknown argument '{a}' (see benches/benches/paired.rs)"
                ))
            }
        }
    }
    if s.window_ms.is_nan() || s.window_ms <= 0.0 || s.rounds == 0 {
        return Err("--window-ms and --rounds must be positive".into());
    }
    Ok(s)
}

/// This thread's CPU time in ns. On a shared machine a sub-batch is often descheduled for
/// whole time slices; the thread's CPU clock does not advance meanwhile (wall time would).
fn thread_cpu_ns() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; CLOCK_THREAD_CPUTIME_ID exists on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 * 1e9 + ts.tv_nsec as f64
}

/// One timing window: `sub` sub-batches of `n` calls of `body(k)` (k cycling over the states),
/// `n` calibrated on the first call; the median CPU ns per call of the sub-batches.
fn window(n: &mut u64, s: &Settings, mut body: impl FnMut(usize)) -> f64 {
    let mut run = |calls: u64| {
        let t0 = thread_cpu_ns();
        let mut k = 0;
        for _ in 0..calls {
            body(k);
            k = if k + 1 == STATES { 0 } else { k + 1 };
        }
        thread_cpu_ns() - t0
    };
    if *n == 0 {
        let mut calls = 16;
        let mut t = run(calls);
        while t < CALIBRATION_NS {
            calls *= 4;
            t = run(calls);
        }
        let target_ns = s.window_ms * 1e6 / s.sub as f64;
        *n = ((calls as f64 * target_ns / t) as u64).max(1);
    }
    let mut per_call: Vec<f64> = (0..s.sub).map(|_| run(*n) / *n as f64).collect();
    median(&mut per_call)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let m = v.len();
    if m % 2 == 1 {
        v[m / 2]
    } else {
        0.5 * (v[m / 2 - 1] + v[m / 2])
    }
}

/// The C++ harness of one robot, serving one window per request.
struct Harness {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
    ready: Value,
}

impl Harness {
    fn spawn(bin: &PathBuf, urdf: &str, tip: &str, cache: &PathBuf) -> Result<Harness, String> {
        let mut child = Command::new(bin)
            .arg(workspace_path(urdf))
            .arg(tip)
            .arg("--cache")
            .arg(cache)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start {}: {e}", bin.display()))?;
        let stdin = child.stdin.take().expect("piped stdin");
        let mut stdout = BufReader::new(child.stdout.take().expect("piped stdout"));
        let mut line = String::new();
        stdout.read_line(&mut line).map_err(|e| e.to_string())?;
        let Some(json) = line.strip_prefix("ready ") else {
            let status = child.wait().map_err(|e| e.to_string())?;
            return Err(format!("{}: no 'ready' line ({status})", bin.display()));
        };
        let ready = serde_json::from_str(json).map_err(|e| format!("harness ready line: {e}"))?;
        Ok(Harness {
            child,
            stdin,
            stdout,
            ready,
        })
    }

    fn window(&mut self, column: &str, function: &str, s: &Settings) -> Result<f64, String> {
        writeln!(
            self.stdin,
            "window {column} {function} {} {}",
            s.window_ms, s.sub
        )
        .map_err(|e| format!("harness: {e}"))?;
        let mut line = String::new();
        self.stdout
            .read_line(&mut line)
            .map_err(|e| format!("harness: {e}"))?;
        line.trim()
            .parse()
            .map_err(|_| format!("harness answered '{}' to {column} {function}", line.trim()))
    }
}

impl Drop for Harness {
    fn drop(&mut self) {
        let _ = writeln!(self.stdin, "quit");
        let _ = self.child.wait();
    }
}

/// A column of one robot's table: how to run one window of a function (a Rust closure taking
/// the calibrated call count, or the harness's column name).
enum Column<'a> {
    Rust(&'a dyn Fn(Function, &mut u64, &Settings) -> f64),
    Pinocchio(&'static str),
}

/// One round of one row: a window per column, in the rotated order; `None` where the column
/// lacks the function.
fn round(
    row: &str,
    columns: &[(&str, Column)],
    calls: &mut [Vec<u64>],
    (r, ri): (usize, usize),
    harness: &mut Option<Harness>,
    s: &Settings,
) -> Result<Vec<Option<f64>>, String> {
    let function = function(row);
    let mut out = vec![None; columns.len()];
    for i in 0..columns.len() {
        let c = (i + r) % columns.len();
        out[c] = match (&columns[c].1, function, harness.as_mut()) {
            (Column::Rust(time), Some(f), _) => Some(time(f, &mut calls[c][ri], s)),
            (Column::Pinocchio(name), _, Some(h)) => Some(h.window(name, row, s)?),
            _ => None,
        };
    }
    Ok(out)
}

/// dynctl's function of a row: by name, Pinocchio's `rnea_derivatives` (∂τ/∂q, ∂τ/∂q̇ and M)
/// and `aba_derivatives` (∂q̈/∂q, ∂q̈/∂q̇, M⁻¹) as the derivative functions.
fn function(row: &str) -> Option<Function> {
    match row {
        "rnea_derivatives" => Some(Function::InverseDynamicsDerivatives),
        "aba_derivatives" => Some(Function::ForwardDynamicsDerivatives),
        _ => Function::ALL.into_iter().find(|f| f.name() == row),
    }
}

/// Times a `RobotModel` or `DerivativeModel` function in one window, cycling over `states`.
fn rust_window<'a, const N: usize, M: DerivativeModel<N>>(
    model: &'a M,
    states: &'a [State<N>],
) -> impl Fn(Function, &mut u64, &Settings) -> f64 + 'a {
    move |f, n, s| {
        window(n, s, |k| {
            let (m, x) = (black_box(model), black_box(&states[k]));
            if f.spec().group == Group::Derivatives {
                black_box(&f.invoke_derivatives(m, x));
            } else {
                black_box(&f.invoke(m, x));
            }
        })
    }
}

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

/// Every round of one robot; its JSON (`rows`: function → column → window values).
fn bench_robot<const N: usize, G: DerivativeModel<N>>(
    (robot, file, tip): (&str, &str, &str),
    generated: &G,
    seed: u64,
    s: &Settings,
) -> Result<Value, String> {
    let model = load_model(workspace_path(file)).map_err(|e| e.to_string())?;
    let generic = GenericModel::<N>::new(model.clone(), Some(tip)).map_err(|e| e.to_string())?;
    let states = states::<N>(&model, seed);
    let (gen_w, gen_c) = (
        rust_window(generated, &states),
        rust_window(&generic, &states),
    );
    let mut columns = vec![
        ("generated", Column::Rust(&gen_w)),
        ("generic", Column::Rust(&gen_c)),
    ];
    let mut harness = match &s.pinocchio {
        Some(bin) => {
            columns.push(("pinocchio", Column::Pinocchio("pinocchio")));
            columns.push(("pinocchio_cg", Column::Pinocchio("pinocchio_cg")));
            Some(Harness::spawn(bin, file, tip, &s.cache.join(robot))?)
        }
        None => None,
    };
    let mut calls = vec![vec![0u64; ROWS.len()]; columns.len()];
    let mut values = vec![vec![Vec::new(); columns.len()]; ROWS.len()];
    for r in 0..s.warmup + s.rounds {
        for (ri, row) in ROWS.iter().enumerate() {
            let got = round(row, &columns, &mut calls, (r, ri), &mut harness, s)?;
            if r >= s.warmup {
                for (c, v) in got.into_iter().enumerate() {
                    values[ri][c].extend(v);
                }
            }
        }
    }
    let rows: serde_json::Map<String, Value> = ROWS
        .iter()
        .zip(&values)
        .map(|(row, cols)| {
            let cols = columns.iter().zip(cols).filter(|(_, v)| !v.is_empty());
            let obj = cols.map(|((name, _), v)| (name.to_string(), json!(v)));
            (row.to_string(), Value::Object(obj.collect()))
        })
        .collect();
    let pinocchio = harness.as_ref().map_or(Value::Null, |h| h.ready.clone());
    Ok(
        json!({"robot": robot, "file": file, "tip": tip, "dof": N, "pinocchio": pinocchio,
              "rows": rows}),
    )
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|l| l.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}

fn run() -> Result<(), String> {
    let s = parse_args()?;
    let (load_before, started) = (load_average(), Instant::now());
    let mut robots = Vec::new();
    for robot in &s.robots {
        eprintln!("paired: {robot}");
        robots.push(match robot.as_str() {
            "ur5" => bench_robot(("ur5", "robots/ur5.urdf", "tool0"), &Ur5, 5, &s)?,
            "xarm7" => bench_robot(("xarm7", "robots/xarm7.urdf", "link_eef"), &Xarm7, 7, &s)?,
            "panda" => bench_robot(("panda", "robots/panda.urdf", Panda::TIP), &Panda, 6, &s)?,
            other => {
                return Err(format!(
                    "--robots: unknown robot '{other}' (ur5, xarm7, panda)"
                ))
            }
        });
    }
    let doc = json!({
        "settings": {"rounds": s.rounds, "warmup": s.warmup, "window_ms": s.window_ms,
                     "sub": s.sub, "states": STATES, "label": s.label},
        "load_average": {"before": load_before, "after": load_average()},
        "seconds": started.elapsed().as_secs_f64(),
        "robots": robots,
    });
    if let Some(dir) = s.out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let text = serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())?;
    std::fs::write(&s.out, text).map_err(|e| format!("{}: {e}", s.out.display()))?;
    eprintln!("paired: wrote {}", s.out.display());
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("paired: error: {e}");
        std::process::exit(1);
    }
}
