//! `bench-table --paired FILE`: the tables of one paired, interleaved run
//! (`benches/benches/paired.rs`).
//!
//! Per robot, function and column the median over rounds of the per-window medians; per round
//! the ratio of each column to the generated code measured in the same round, reported as the
//! median and the interquartile range of those per-round ratios.

use serde_json::Value;
use std::fmt::Write as _;

/// The columns, in table order, and their headings.
const COLUMNS: [(&str, &str); 4] = [
    ("generated", "generated"),
    ("generic", "generic"),
    ("pinocchio", "Pinocchio"),
    ("pinocchio_cg", "Pinocchio + CG"),
];

/// The functions both sides have (row name, symbol). The derivative rows have Pinocchio's
/// names; its `rnea_derivatives` also returns ∂τ/∂q̈ = M, dynctl's `inverse_dynamics_derivatives`
/// does not (M is its own function).
const RUST_ROWS: [(&str, &str); 7] = [
    ("inverse_dynamics", "τ"),
    ("mass_matrix", "M"),
    ("forward_dynamics", "q̈"),
    ("mass_matrix_inverse", "M⁻¹"),
    ("jacobian", "J"),
    ("rnea_derivatives", "∂τ/∂(q, q̇)"),
    ("aba_derivatives", "∂q̈/∂(q, q̇, τ)"),
];

/// The rows of the batch table (issue 26's functions; a floating base has the first four).
const BATCH_ROWS: [(&str, &str); 7] = [
    ("inverse_dynamics", "τ"),
    ("mass_matrix", "M"),
    ("forward_dynamics", "q̈"),
    ("mass_matrix_inverse", "M⁻¹"),
    ("rnea_derivatives", "∂τ"),
    ("aba_derivatives", "∂q̈"),
    ("base_regressor", "Y_b"),
];

/// The batch table's columns (ns per state), in order.
const BATCH_COLUMNS: [&str; 8] = [
    "generated",
    "one_by_one",
    "lanes_f64",
    "lanes_f32",
    "lanes_threads",
    "pinocchio",
    "pinocchio_cg",
    "pinocchio_par",
];

/// The column issue 26's lane target is read against: the one-state generated calls over the
/// batch's states, each result written into the same output slice as the lanes write (the same
/// memory traffic). The `generated` column times one call at a time whose result stays in
/// cache; at 256 states a matrix result's slice no longer fits L1, so lanes over `generated`
/// also charges the lanes for the memory traffic of the batch.
const ONE_BY_ONE: &str = "one_by_one";
/// Issue 26's targets: `f64` lanes ≥ this × one-by-one generated calls on every row.
const LANES_TARGET: f64 = 2.5;
/// … lanes on the threads ≥ this × lanes on one thread.
const THREADS_TARGET: f64 = 1.8;
/// The columns of the threads target at a batch where threads can pay (the paired bench's
/// `LARGE_BATCH` states, in the JSON's `settings.large_batch`): lanes on one thread, lanes on
/// the threads. At the 256 states of the other columns `_batch_par` runs most rows on the
/// calling thread (too little work to pay for waking the threads).
const LANES_LARGE: &str = "lanes_f64_large";
const THREADS_LARGE: &str = "lanes_threads_large";
/// … `f32` lanes (twice as many) ≥ this × `f64` lanes.
const F32_TARGET: f64 = 1.6;
/// … ∂τ per state in `f64` lanes ≥ this × Pinocchio's analytical derivatives (xArm7, Panda).
const DTAU_TARGET: f64 = 10.0;
/// The robots the ∂τ target names.
const DTAU_ROBOTS: [&str; 2] = ["xarm7", "panda"];
/// Peak arithmetic operations per cycle and lane: two FMA pipes, each FMA two operations (the
/// traced counts count a fused multiply-add as its mul and its add).
const PEAK_OPS_PER_LANE: f64 = 2.0 * 2.0;

/// The target: generated ≥ this many times faster than Pinocchio + CppADCodeGen on these rows.
const CG_TARGET: f64 = 2.0;
const CG_TARGET_ROWS: [&str; 4] = [
    "inverse_dynamics",
    "mass_matrix",
    "forward_dynamics",
    "mass_matrix_inverse",
];

/// The constrained-dynamics rows of a floating-base robot with contacts (row, symbol, issue 27's
/// target: generated ≥ this × Pinocchio's `constraintDynamics` / its derivatives).
const CONSTRAINT_ROWS: [(&str, &str, f64); 2] = [
    ("constraint_dynamics", "q̈, λ", 3.0),
    ("constraint_dynamics_derivatives", "∂(q̈, λ)/∂(q, v, τ)", 2.0),
];

/// The q-quantile of `v` (linear interpolation between order statistics).
pub fn quantile(v: &[f64], q: f64) -> Option<f64> {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if s.is_empty() {
        return None;
    }
    s.sort_by(f64::total_cmp);
    let at = q.clamp(0.0, 1.0) * (s.len() - 1) as f64;
    let (lo, hi) = (at.floor() as usize, at.ceil() as usize);
    Some(s[lo] + (s[hi] - s[lo]) * (at - lo as f64))
}

/// Median, first and third quartile of the per-round ratios `num[r] / den[r]`.
pub fn ratio_stats(num: &[f64], den: &[f64]) -> Option<(f64, f64, f64)> {
    let r: Vec<f64> = num.iter().zip(den).map(|(n, d)| n / d).collect();
    Some((quantile(&r, 0.5)?, quantile(&r, 0.25)?, quantile(&r, 0.75)?))
}

fn values(robot: &Value, row: &str, column: &str) -> Option<Vec<f64>> {
    let v = robot["rows"][row][column].as_array()?;
    let v: Vec<f64> = v.iter().filter_map(Value::as_f64).collect();
    (!v.is_empty()).then_some(v)
}

fn ns(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| {
        if v >= 100.0 {
            format!("{v:.0}")
        } else {
            format!("{v:.1}")
        }
    })
}

fn ratio_cell(s: Option<(f64, f64, f64)>) -> String {
    s.map_or("–".into(), |(m, q1, q3)| {
        format!("{m:.2}× ({q1:.2}–{q3:.2})")
    })
}

/// Main table: medians and per-round ratios to the generated code.
fn speed_table(o: &mut String, robots: &[Value]) {
    let _ = writeln!(
        o,
        "| robot | function | generated ns | generic ns | Pinocchio ns | Pinocchio + CG ns \
         | generic / generated | Pinocchio / generated | Pinocchio + CG / generated |"
    );
    let _ = writeln!(o, "|---|---|---:|---:|---:|---:|---:|---:|---:|");
    for robot in robots {
        let name = robot["robot"].as_str().unwrap_or("?");
        for (row, symbol) in RUST_ROWS {
            let cols: Vec<Option<Vec<f64>>> =
                COLUMNS.iter().map(|(c, _)| values(robot, row, c)).collect();
            let med = |i: usize| cols[i].as_deref().and_then(|v| quantile(v, 0.5));
            let rat = |i: usize| match (&cols[i], &cols[0]) {
                (Some(n), Some(d)) => ratio_stats(n, d),
                _ => None,
            };
            let _ = writeln!(
                o,
                "| {name} | {symbol} ({row}) | {} | {} | {} | {} | {} | {} | {} |",
                ns(med(0)),
                ns(med(1)),
                ns(med(2)),
                ns(med(3)),
                ratio_cell(rat(1)),
                ratio_cell(rat(2)),
                ratio_cell(rat(3)),
            );
        }
    }
}

/// `slow / fast` per round for a row (the speed-up of column `fast` over `slow`).
fn speedup(robot: &Value, row: &str, slow: &str, fast: &str) -> Option<(f64, f64, f64)> {
    ratio_stats(&values(robot, row, slow)?, &values(robot, row, fast)?)
}

/// The batch table: ns per state of each column (median over rounds) and the speed-ups the
/// targets name (median and interquartile range of the per-round ratios).
fn batch_table(o: &mut String, robots: &[Value]) {
    let _ = writeln!(
        o,
        "| robot | function | generated | one by one | f64 lanes | f32 lanes \
         | f64 lanes + threads | Pinocchio | Pinocchio + CG | Pinocchio parallel \
         | lanes / generated | lanes / one by one | f32 / f64 lanes | threads / lanes \
         | threads / lanes, large batch | Pinocchio / f64 lanes |"
    );
    let _ = writeln!(
        o,
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for robot in robots {
        let name = robot["robot"].as_str().unwrap_or("?");
        for (row, symbol) in BATCH_ROWS {
            let med: Vec<Option<f64>> = BATCH_COLUMNS
                .iter()
                .map(|c| values(robot, row, c).and_then(|v| quantile(&v, 0.5)))
                .collect();
            if med.iter().all(Option::is_none) {
                continue;
            }
            let cells: Vec<String> = med.into_iter().map(ns).collect();
            let _ = writeln!(
                o,
                "| {name} | {symbol} | {} | {} | {} | {} | {} | {} | {} |",
                cells.join(" | "),
                ratio_cell(speedup(robot, row, "generated", "lanes_f64")),
                ratio_cell(speedup(robot, row, ONE_BY_ONE, "lanes_f64")),
                ratio_cell(speedup(robot, row, "lanes_f64", "lanes_f32")),
                ratio_cell(speedup(robot, row, "lanes_f64", "lanes_threads")),
                ratio_cell(speedup(robot, row, LANES_LARGE, THREADS_LARGE)),
                ratio_cell(speedup(robot, row, "pinocchio", "lanes_f64")),
            );
        }
    }
}

/// Arithmetic operations per cycle of the one-thread columns: the traced operations of a row
/// (`machine.ops`) over its ns per state times the measured clock (`machine.clock_ghz`), and
/// the share of the peak ([`PEAK_OPS_PER_LANE`] × lanes).
fn ops_table(o: &mut String, robots: &[Value]) {
    let _ = writeln!(
        o,
        "| robot | function | operations | clock GHz | generated ops/cycle | f64 lanes ops/cycle \
         | f32 lanes ops/cycle |"
    );
    let _ = writeln!(o, "|---|---|---:|---:|---:|---:|---:|");
    for robot in robots {
        let name = robot["robot"].as_str().unwrap_or("?");
        let m = &robot["machine"];
        let Some(ghz) = m["clock_ghz"].as_f64() else {
            continue;
        };
        let lanes = |k: &str| m["lanes"][k].as_f64().unwrap_or(1.0);
        let columns = [
            ("generated", 1.0),
            ("lanes_f64", lanes("f64")),
            ("lanes_f32", lanes("f32")),
        ];
        for (row, symbol) in BATCH_ROWS {
            let Some(ops) = m["ops"][row].as_f64() else {
                continue;
            };
            let cells: Vec<String> = columns
                .iter()
                .map(|&(c, lanes)| {
                    values(robot, row, c)
                        .and_then(|v| quantile(&v, 0.5))
                        .map_or("–".into(), |ns| {
                            let per_cycle = ops / (ns * ghz);
                            let peak = PEAK_OPS_PER_LANE * lanes;
                            format!(
                                "{per_cycle:.2} ({:.0} % of {peak:.0})",
                                100.0 * per_cycle / peak
                            )
                        })
                })
                .collect();
            let _ = writeln!(
                o,
                "| {name} | {symbol} | {ops:.0} | {ghz:.2} | {} |",
                cells.join(" | ")
            );
        }
    }
}

/// The lowest per-round-median ratio `slow / fast` over `rows` of a robot, and its row.
fn lowest(robot: &Value, rows: &[&str], slow: &str, fast: &str) -> Option<(f64, String)> {
    rows.iter()
        .filter_map(|row| Some((speedup(robot, row, slow, fast)?.0, row.to_string())))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

/// Issue 26's four targets, per robot: met or not, at the lowest ratio.
fn batch_targets(o: &mut String, robots: &[Value]) {
    let _ = writeln!(
        o,
        "| robot | target | result | lowest ratio (median of rounds) |"
    );
    let _ = writeln!(o, "|---|---|---|---:|");
    let rows: Vec<&str> = BATCH_ROWS.iter().map(|r| r.0).collect();
    let targets: [(&str, f64, &[&str], &str, &str); 4] = [
        (
            "f64 lanes ≥ 2.5× one by one, every function",
            LANES_TARGET,
            &rows,
            ONE_BY_ONE,
            "lanes_f64",
        ),
        (
            "lanes + threads ≥ 1.8× lanes (256 states)",
            THREADS_TARGET,
            &rows,
            "lanes_f64",
            "lanes_threads",
        ),
        (
            "lanes + threads ≥ 1.8× lanes (large batch)",
            THREADS_TARGET,
            &rows,
            LANES_LARGE,
            THREADS_LARGE,
        ),
        (
            "f32 lanes ≥ 1.6× f64 lanes",
            F32_TARGET,
            &rows,
            "lanes_f64",
            "lanes_f32",
        ),
    ];
    for robot in robots {
        let name = robot["robot"].as_str().unwrap_or("?");
        let dtau = DTAU_ROBOTS.contains(&name).then_some((
            "∂τ per state ≥ 10× Pinocchio analytical",
            DTAU_TARGET,
            &["rnea_derivatives"][..],
            "pinocchio",
            "lanes_f64",
        ));
        for (what, target, rows, slow, fast) in targets.iter().copied().chain(dtau) {
            let Some((worst, row)) = lowest(robot, rows, slow, fast) else {
                continue;
            };
            let verdict = if worst >= target {
                "**met**"
            } else {
                "**not met**"
            };
            let _ = writeln!(o, "| {name} | {what} | {verdict} | {worst:.2}× ({row}) |");
        }
    }
}

/// Code-generation (taping) and gcc time of every CppADCodeGen library, and the CG-vs-plain
/// check.
fn generation_table(o: &mut String, robots: &[Value]) {
    let _ = writeln!(
        o,
        "| robot | function | taping s | C + gcc s | CG vs plain (max rel. error) |"
    );
    let _ = writeln!(o, "|---|---|---:|---:|---:|");
    for robot in robots {
        let name = robot["robot"].as_str().unwrap_or("?");
        let pin = &robot["pinocchio"];
        let Some(libs) = pin["libraries"].as_object() else {
            continue;
        };
        let (mut tape, mut build) = (0.0, 0.0);
        for (f, t) in libs {
            let (ta, bu) = (t["tape_s"].as_f64(), t["build_s"].as_f64());
            tape += ta.unwrap_or(0.0);
            build += bu.unwrap_or(0.0);
            let err = pin["cg_vs_plain"][f.as_str()].as_f64();
            let _ = writeln!(
                o,
                "| {name} | {f} | {:.2} | {:.1} | {} |",
                ta.unwrap_or(f64::NAN),
                bu.unwrap_or(f64::NAN),
                err.map_or("–".into(), |e| format!("{e:.1e}"))
            );
        }
        let _ = writeln!(o, "| {name} | **total** | {tape:.2} | {build:.1} | |");
    }
}

/// The ≥ 2× Pinocchio + CG target on τ, M, q̈, M⁻¹, per robot.
fn targets(o: &mut String, robots: &[Value]) {
    let _ = writeln!(
        o,
        "| robot | target: generated ≥ {CG_TARGET}× Pinocchio + CG on τ, M, q̈, M⁻¹ | lowest ratio (median of rounds) |"
    );
    let _ = writeln!(o, "|---|---|---:|");
    for robot in robots {
        let name = robot["robot"].as_str().unwrap_or("?");
        let ratios: Vec<(&str, f64)> = CG_TARGET_ROWS
            .iter()
            .filter_map(|row| {
                let n = values(robot, row, "pinocchio_cg")?;
                let d = values(robot, row, "generated")?;
                Some((*row, ratio_stats(&n, &d)?.0))
            })
            .collect();
        let Some(&(worst_row, worst)) = ratios.iter().min_by(|a, b| a.1.total_cmp(&b.1)) else {
            let _ = writeln!(o, "| {name} | no Pinocchio + CG column | – |");
            continue;
        };
        let verdict = if ratios.len() < CG_TARGET_ROWS.len() {
            "incomplete"
        } else if worst >= CG_TARGET {
            "**met**"
        } else {
            "**not met**"
        };
        let _ = writeln!(o, "| {name} | {verdict} | {worst:.2}× ({worst_row}) |");
    }
}

/// The constrained dynamics of the robots that have the rows: medians, per-round ratios, the
/// target and the check against Pinocchio at the same states (`constraint_check`).
fn constraint_table(o: &mut String, robots: &[Value]) {
    let _ = writeln!(
        o,
        "| robot | contacts | function | generated ns | generic ns | Pinocchio ns \
         | generic / generated | Pinocchio / generated | target | vs Pinocchio (max rel. error) |"
    );
    let _ = writeln!(o, "|---|---|---|---:|---:|---:|---:|---:|---|---:|");
    for robot in robots {
        let name = robot["robot"].as_str().unwrap_or("?");
        let contacts = robot["contacts"].as_str().unwrap_or("?");
        for (row, symbol, target) in CONSTRAINT_ROWS {
            let Some(generated) = values(robot, row, "generated") else {
                continue;
            };
            let med = |c: &str| values(robot, row, c).and_then(|v| quantile(&v, 0.5));
            let pin = speedup(robot, row, "pinocchio", "generated");
            let verdict = match pin {
                Some((m, _, _)) if m >= target => format!("≥ {target}×: **met**"),
                Some(_) => format!("≥ {target}×: **not met**"),
                None => "–".into(),
            };
            let check = robot["constraint_check"][row].as_f64();
            let _ = writeln!(
                o,
                "| {name} | {contacts} | {symbol} ({row}) | {} | {} | {} | {} | {} | {verdict} | {} |",
                ns(quantile(&generated, 0.5)),
                ns(med("generic")),
                ns(med("pinocchio")),
                ratio_cell(speedup(robot, row, "generic", "generated")),
                ratio_cell(pin),
                check.map_or("–".into(), |e| format!("{e:.1e}")),
            );
        }
    }
}

/// The whole report of one paired run.
pub fn report(doc: &Value) -> String {
    let robots = doc["robots"].as_array().cloned().unwrap_or_default();
    let s = &doc["settings"];
    let mut o = String::new();
    let _ = writeln!(
        o,
        "Paired, interleaved run: {} rounds (after {} warm-up) of {} ms windows ({} sub-batches \
         each), {} states; median ns per call over the rounds of the per-window medians; \
         ratios: median (interquartile range) of the per-round ratios. {}\n",
        s["rounds"],
        s["warmup"],
        s["window_ms"],
        s["sub"],
        s["states"],
        s["label"].as_str().unwrap_or_default()
    );
    speed_table(&mut o, &robots);
    o.push('\n');
    targets(&mut o, &robots);
    let _ = writeln!(
        o,
        "\nConstrained dynamics (a contact per listed frame with the world, LOCAL_WORLD_ALIGNED, \
         no Baumgarte term, the exact solve mu = 0); dynctl from a state (the fused \
         frames_dynamics_terms, then the solve); Pinocchio: constraintDynamics after \
         initConstraintDynamics at start-up, the derivatives row with \
         computeConstraintDynamicsDerivatives after it:\n"
    );
    constraint_table(&mut o, &robots);
    let _ = writeln!(
        o,
        "\nMany states per call: ns per state, {} states per batch call; the thread columns in \
         wall-clock time; ratios: median (interquartile range) of the per-round speed-ups.\n",
        s["batch"]
    );
    batch_table(&mut o, &robots);
    o.push('\n');
    batch_targets(&mut o, &robots);
    let _ = writeln!(
        o,
        "\nArithmetic operations per cycle (traced add, mul, div, neg per state; an FMA is two; \
         peak {PEAK_OPS_PER_LANE} per lane and cycle: two FMA pipes):\n"
    );
    ops_table(&mut o, &robots);
    o.push('\n');
    generation_table(&mut o, &robots);
    let load = &doc["load_average"];
    let _ = writeln!(
        o,
        "\nLoad average before/after: {} / {}; {:.0} s.",
        load["before"].as_str().unwrap_or("?"),
        load["after"].as_str().unwrap_or("?"),
        doc["seconds"].as_f64().unwrap_or(f64::NAN)
    );
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v = [4.0, 1.0, 3.0, 2.0, 5.0];
        assert_eq!(quantile(&v, 0.5), Some(3.0));
        assert_eq!(quantile(&v, 0.25), Some(2.0));
        assert_eq!(quantile(&[1.0, 2.0], 0.5), Some(1.5));
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(quantile(&[f64::NAN, 7.0], 0.5), Some(7.0));
    }

    #[test]
    fn ratios_are_taken_per_round() {
        // A burst in round 2 slows both columns: per-round ratios stay at 2.
        let generated = [10.0, 10.0, 30.0, 10.0];
        let other = [20.0, 20.0, 60.0, 20.0];
        assert_eq!(ratio_stats(&other, &generated), Some((2.0, 2.0, 2.0)));
    }

    #[test]
    fn batch_targets_use_the_lowest_per_round_speed_up() {
        let doc = serde_json::json!({
            "settings": {"rounds": 2, "warmup": 0, "window_ms": 10.0, "sub": 5, "states": 64,
                         "batch": 256},
            "robots": [{"robot": "panda", "rows": {
                "inverse_dynamics": {"generated": [30.0, 60.0], "one_by_one": [30.0, 60.0],
                                     "lanes_f64": [10.0, 20.0],
                                     "lanes_f32": [5.0, 10.0], "lanes_threads": [5.0, 10.0],
                                     "lanes_f64_large": [10.0, 20.0],
                                     "lanes_threads_large": [6.0, 10.0]},
                "rnea_derivatives": {"generated": [40.0, 40.0], "one_by_one": [40.0, 40.0],
                                     "lanes_f64": [20.0, 20.0],
                                     "lanes_f32": [10.0, 10.0], "lanes_threads": [10.0, 10.0],
                                     "lanes_f64_large": [20.0, 20.0],
                                     "lanes_threads_large": [10.0, 10.0],
                                     "pinocchio": [100.0, 100.0]}
            }, "machine": {"ops": {"inverse_dynamics": 800}, "clock_ghz": 2.0,
                           "lanes": {"f64": 4, "f32": 8}}}]
        });
        let r = report(&doc);
        // τ 3× (met), ∂τ 2× (not met): the lowest decides.
        assert!(
            r.contains("| panda | f64 lanes ≥ 2.5× one by one, every function | **not met** | 2.00× (rnea_derivatives) |"),
            "{r}"
        );
        assert!(
            r.contains(
                "| panda | lanes + threads ≥ 1.8× lanes (256 states) | **met** | 2.00× (inverse_dynamics) |"
            ),
            "{r}"
        );
        // Large batch: τ's rounds 10/6 and 20/10, median 1.83× (met), ∂τ 2×.
        assert!(
            r.contains(
                "| panda | lanes + threads ≥ 1.8× lanes (large batch) | **met** | 1.83× (inverse_dynamics) |"
            ),
            "{r}"
        );
        assert!(
            r.contains("| panda | ∂τ per state ≥ 10× Pinocchio analytical | **not met** | 5.00× (rnea_derivatives) |"),
            "{r}"
        );
        // f64 lanes: 800 operations per state in 15 ns (the median) at 2 GHz, 26.67 per cycle
        // against 4 lanes × 4.
        assert!(r.contains("| 26.67 (167 % of 16) |"), "{r}");
    }

    #[test]
    fn constraint_rows_show_their_target_and_check() {
        let doc = serde_json::json!({
            "settings": {"rounds": 2, "warmup": 0, "window_ms": 10.0, "sub": 5, "states": 64},
            "robots": [{"robot": "solo12", "contacts": "3D:LOCAL_WORLD_ALIGNED:FL_FOOT",
                        "constraint_check": {"constraint_dynamics": 3e-14},
                        "rows": {
                "constraint_dynamics": {"generated": [10.0, 20.0], "pinocchio": [40.0, 40.0]},
                "constraint_dynamics_derivatives": {"generated": [10.0, 10.0],
                                                    "pinocchio": [15.0, 15.0]}
            }}, {"robot": "ur5", "rows": {}}]
        });
        let r = report(&doc);
        // Per-round ratios 4× and 2×: the median 3× meets the ≥ 3× target.
        assert!(
            r.contains("| solo12 | 3D:LOCAL_WORLD_ALIGNED:FL_FOOT | q̈, λ (constraint_dynamics) | 15.0 | – | 40.0 | – | 3.00× (2.50–3.50) | ≥ 3×: **met** | 3.0e-14 |"),
            "{r}"
        );
        assert!(
            r.contains("| 1.50× (1.50–1.50) | ≥ 2×: **not met** | – |"),
            "{r}"
        );
        assert!(!r.contains("| ur5 | ? |"), "{r}");
    }

    #[test]
    fn report_marks_the_target() {
        let doc = serde_json::json!({
            "settings": {"rounds": 2, "warmup": 0, "window_ms": 10.0, "sub": 5, "states": 64},
            "robots": [{"robot": "ur5", "rows": {
                "inverse_dynamics": {"generated": [10.0, 10.0], "pinocchio_cg": [30.0, 30.0]},
                "mass_matrix": {"generated": [10.0, 10.0], "pinocchio_cg": [15.0, 15.0]},
                "forward_dynamics": {"generated": [10.0, 10.0], "pinocchio_cg": [30.0, 30.0]},
                "mass_matrix_inverse": {"generated": [10.0, 10.0], "pinocchio_cg": [30.0, 30.0]}
            }}]
        });
        let r = report(&doc);
        assert!(
            r.contains("| ur5 | **not met** | 1.50× (mass_matrix) |"),
            "{r}"
        );
        assert!(
            r.contains("| ur5 | τ (inverse_dynamics) | 10.0 | – | – | 30.0 |"),
            "{r}"
        );
    }
}
