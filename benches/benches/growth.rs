//! Cost growth with model size: serial chains and seeded random trees of 125 to 16,000 bodies,
//! the CPU time of loading the URDF (`parse_urdf`) and of the generic algorithms `GenericModel`
//! runs — RNEA and ABA (O(n)), CRBA (O(n·d), d the mean depth of a body), the tree-sparse
//! `LᵀDL` factorisation of M (O(Σ dᵢ²)) and the dense M⁻¹ (one sparse solve per column:
//! O(n·Σ dᵢ)) — on `Dynamic` storage (heap vectors: `GenericModel<N>`'s `Fixed<N>` puts the N×N
//! matrices on the stack, which no thread has for N in the thousands).
//!
//! Times are the thread's CPU time per call (other load on the machine counts less than in
//! wall time), the mean of as many calls as fit in [`WINDOW_NS`] after one warm-up call. The
//! dense functions run where their matrix and their work stay within [`MAX_DENSE`] and
//! [`MAX_WORK`].
//!
//! Run with `cargo bench -p dynctl-benches --bench growth [-- --plot FILE.svg]`: a markdown
//! table on stdout (`docs/benchmarks.md`, "Cost growth with model size") and, with `--plot`, the
//! log-log plot of time per call against n.

use std::fmt::Write as _;
use std::hint::black_box;

use dynctl_codegen::parse_urdf;
use dynctl_runtime::algorithms::{aba, crba, ltdl_factor, mass_matrix_inverse, rnea};
use dynctl_runtime::{Dynamic, Model, DEFAULT_GRAVITY};
use dynctl_tests::Rng;
use plotters::prelude::*;

/// The body counts: doubling from 125 to 16,000.
const SIZES: [usize; 8] = [125, 250, 500, 1000, 2000, 4000, 8000, 16000];
/// The seed of the random trees (one per size).
const SEED: u64 = 31;
/// CPU time each measurement fills (after its warm-up call): enough calls at small n to
/// average out timer resolution and cache effects, a single call at large n.
const WINDOW_NS: f64 = 2e8;
/// The largest n of the dense n×n functions (CRBA, `LᵀDL`, M⁻¹): a 4,000² matrix of f64 is
/// 128 MB, 16,000² would be 2 GB on a machine shared by several builds.
const MAX_DENSE: usize = 4000;
/// The most work measured, in body steps (Σ dᵢ = n·d̄ for CRBA, Σ dᵢ² for the factorisation,
/// n·Σ dᵢ for M⁻¹): at most about a second per call (a chain's `LᵀDL` and M⁻¹ stop at 1,000
/// bodies, its CRBA and every tree function at [`MAX_DENSE`]).
const MAX_WORK: f64 = 5e8;

/// The shapes measured.
#[derive(Clone, Copy, PartialEq)]
enum Shape {
    /// Body k's parent is body k − 1: depth n.
    Chain,
    /// Body k's parent is drawn uniformly from the bodies before it (a random recursive tree:
    /// mean depth about ln n).
    Tree,
}

impl Shape {
    fn name(self) -> &'static str {
        match self {
            Shape::Chain => "chain",
            Shape::Tree => "random tree",
        }
    }
}

/// The functions measured, in table order.
const FUNCTIONS: [&str; 6] = ["load", "RNEA", "ABA", "CRBA", "LᵀDL", "M⁻¹"];

/// The parent link of each body 1..=n (0: the base link).
fn parents(shape: Shape, n: usize, rng: &mut Rng) -> Vec<usize> {
    (1..=n)
        .map(|k| match shape {
            Shape::Chain => k - 1,
            Shape::Tree => rng.below(k),
        })
        .collect()
}

/// The URDF of bodies with these parents (alternating x and y axes, 1 kg links), one element
/// per line, as `scripts/chain-urdf.sh` writes a chain.
fn urdf(parents: &[usize]) -> String {
    let mut s = String::from("<robot name=\"growth\">\n  <link name=\"l0\"/>\n");
    for (i, &p) in parents.iter().enumerate() {
        let k = i + 1;
        let (ax, ay) = (k % 2, 1 - k % 2);
        let _ = write!(
            s,
            "  <joint name=\"j{k}\" type=\"revolute\">\n    <parent link=\"l{p}\"/>\n    \
             <child link=\"l{k}\"/>\n    <origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/>\n    \
             <axis xyz=\"{ax} {ay} 0\"/>\n    \
             <limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"2\"/>\n  </joint>\n  \
             <link name=\"l{k}\">\n    <inertial>\n      <origin xyz=\"0 0 0.05\" rpy=\"0 0 0\"/>\n      \
             <mass value=\"1\"/>\n      \
             <inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.005\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>\n    \
             </inertial>\n  </link>\n"
        );
    }
    s + "</robot>\n"
}

/// Each body's depth (1 for a child of the base).
fn depths(model: &Model) -> Vec<usize> {
    let mut d = vec![0; model.dof()];
    for (i, j) in model.joints.iter().enumerate() {
        d[i] = j.parent.map_or(1, |p| d[p] + 1);
    }
    d
}

/// This thread's CPU time in ns.
fn thread_cpu_ns() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; CLOCK_THREAD_CPUTIME_ID exists on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 * 1e9 + ts.tv_nsec as f64
}

/// CPU seconds per call of `f`: one warm-up call, then as many as fill [`WINDOW_NS`] (the
/// warm-up call alone when it took longer).
fn per_call(mut f: impl FnMut()) -> f64 {
    let t0 = thread_cpu_ns();
    f();
    let first = thread_cpu_ns() - t0;
    if first >= WINDOW_NS {
        return first * 1e-9;
    }
    let (mut calls, t0) = (0_u32, thread_cpu_ns());
    while thread_cpu_ns() - t0 < WINDOW_NS {
        f();
        calls += 1;
    }
    (thread_cpu_ns() - t0) * 1e-9 / f64::from(calls)
}

/// One row: the shape, n, the mean depth, seconds per call of each function (`None`: not run).
struct Row {
    shape: Shape,
    n: usize,
    depth: f64,
    secs: [Option<f64>; 6],
}

/// Measures every function on one model of `shape` with `n` bodies.
fn measure(shape: Shape, n: usize, rng: &mut Rng) -> Row {
    let text = urdf(&parents(shape, n, rng));
    let load = per_call(|| {
        black_box(parse_urdf(black_box(&text), "growth.urdf").expect("valid URDF"));
    });
    let model = parse_urdf(&text, "growth.urdf").expect("valid URDF");
    let d = depths(&model);
    let sum_d: f64 = d.iter().map(|&x| x as f64).sum();
    let sum_d2: f64 = d.iter().map(|&x| (x * x) as f64).sum();
    let nf = n as f64;
    let q = rng.vec(n, -1.0, 1.0);
    let qd = rng.vec(n, -1.0, 1.0);
    let qdd = rng.vec(n, -1.0, 1.0);
    let mut out = vec![0.0; n];
    let g = DEFAULT_GRAVITY;
    let rnea_s = per_call(|| rnea::<f64, Dynamic>(&model, &q, &qd, &qdd, g, black_box(&mut out)));
    let aba_s = per_call(|| aba::<f64, Dynamic>(&model, &q, &qd, &qdd, g, black_box(&mut out)));
    let dense = n <= MAX_DENSE;
    let mut m = if dense { vec![0.0; n * n] } else { Vec::new() };
    let crba_s = (dense && sum_d <= MAX_WORK)
        .then(|| per_call(|| crba::<f64, Dynamic>(&model, &q, black_box(&mut m))));
    let ltdl_s = (dense && sum_d2 <= MAX_WORK).then(|| {
        crba::<f64, Dynamic>(&model, &q, &mut m);
        let mut h = m.clone();
        // The factorisation overwrites M: each call restores it first, a dense n² copy timed
        // alone and taken off (the tree-sparse factorisation itself touches Σ dᵢ entries).
        let with_copy = per_call(|| {
            h.copy_from_slice(&m);
            ltdl_factor(&model, black_box(&mut h));
        });
        let copy = per_call(|| h.copy_from_slice(black_box(&m)));
        (with_copy - copy).max(0.0)
    });
    let minv_s = (dense && nf * sum_d <= MAX_WORK).then(|| {
        let mut inv = vec![0.0; n * n];
        per_call(|| mass_matrix_inverse::<f64, Dynamic>(&model, &q, black_box(&mut inv)))
    });
    Row {
        shape,
        n,
        depth: sum_d / nf,
        secs: [
            Some(load),
            Some(rnea_s),
            Some(aba_s),
            crba_s,
            ltdl_s,
            minv_s,
        ],
    }
}

/// The markdown table: per body, in µs (ns for the O(n) functions would hide their flatness
/// less, but one unit keeps the columns comparable).
fn table(rows: &[Row]) -> String {
    let mut s = String::from("| shape | bodies | mean depth |");
    for f in FUNCTIONS {
        let _ = write!(s, " {f} (µs/body) |");
    }
    s.push_str("\n|---|---|---|");
    s.push_str(&"---|".repeat(FUNCTIONS.len()));
    s.push('\n');
    for r in rows {
        let _ = write!(s, "| {} | {} | {:.1} |", r.shape.name(), r.n, r.depth);
        for t in r.secs {
            match t {
                Some(t) => {
                    let _ = write!(s, " {:.3} |", t * 1e6 / r.n as f64);
                }
                None => s.push_str(" – |"),
            }
        }
        s.push('\n');
    }
    s
}

/// The log-log plot of seconds per call against n: one colour per function, chains solid,
/// random trees dashed.
fn plot(rows: &[Row], path: &str) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (900, 620)).into_drawing_area();
    root.fill(&WHITE)?;
    let (lo, hi) = rows
        .iter()
        .flat_map(|r| r.secs.iter().flatten())
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), &t| {
            (lo.min(t), hi.max(t))
        });
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Cost growth with model size (CPU time per call; solid: chains, dashed: random trees)",
            ("sans-serif", 18),
        )
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(72)
        .build_cartesian_2d(
            (100.0_f64..20000.0).log_scale(),
            (lo / 2.0..hi * 2.0).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc("bodies n")
        .y_desc("seconds per call")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .draw()?;
    let colours = [BLACK, BLUE, RED, GREEN, MAGENTA, CYAN];
    for (k, f) in FUNCTIONS.iter().enumerate() {
        let colour = colours[k].stroke_width(2);
        for shape in [Shape::Chain, Shape::Tree] {
            let points: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.shape == shape)
                .filter_map(|r| r.secs[k].map(|t| (r.n as f64, t)))
                .collect();
            if shape == Shape::Chain {
                chart
                    .draw_series(LineSeries::new(points.clone(), colour))?
                    .label(*f)
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour));
            } else {
                chart.draw_series(DashedLineSeries::new(points.clone(), 6, 4, colour))?;
            }
            chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, colour.filled())))?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()?;
    root.present()?;
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let plot_path = args
        .iter()
        .position(|a| a == "--plot")
        .and_then(|k| args.get(k + 1).cloned());
    let mut rows = Vec::new();
    for shape in [Shape::Chain, Shape::Tree] {
        for n in SIZES {
            let mut rng = Rng::new(SEED + n as u64);
            let row = measure(shape, n, &mut rng);
            eprintln!("growth: {} of {n} measured", shape.name());
            rows.push(row);
        }
    }
    print!("{}", table(&rows));
    if let Some(path) = plot_path {
        plot(&rows, &path)?;
        eprintln!("growth: plot written to {path}");
    }
    Ok(())
}
