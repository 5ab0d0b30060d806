//! `bench-table`: one table of the benchmark results, generated vs generic vs Pinocchio.
//!
//! ```text
//! bench-table [--criterion DIR] [--pinocchio FILE]
//! bench-table --paired FILE
//! ```
//!
//! Reads the median of every `ROBOT/IMPL/FUNCTION` benchmark of `benches/dynamics.rs` from
//! criterion's output (`DIR/**/new/{benchmark,estimates}.json`, default
//! `$CARGO_TARGET_DIR/criterion`, else `target/criterion` at the workspace root) and the
//! Pinocchio harness's results (`bench/pinocchio/build.sh`, default
//! `target/pinocchio-bench/results.json`), and prints a Markdown table: per robot and function
//! the generated and generic medians, their ratio, Pinocchio's median and its ratio to the
//! generated code where Pinocchio has the function; then fused vs separate `dynamics_terms`,
//! and which performance targets are met.
//!
//! With `--paired FILE` it prints instead the tables of one paired, interleaved run
//! (`benches/benches/paired.rs`, see the `paired` module).

use serde_json::Value;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use dynctl_runtime::Function;

mod paired;

/// The trait functions, in table order: the registry's.
const FUNCTIONS: &[Function] = &Function::ALL;

/// The robots, in table order: criterion group and description file.
const ROBOTS: [(&str, &str); 4] = [
    ("ur5", "robots/ur5.urdf"),
    ("xarm7", "robots/xarm7.urdf"),
    ("panda", "robots/panda.urdf"),
    ("puma560", "robots/puma560.yaml"),
];

/// Pinocchio harness function for a trait function.
fn pinocchio_name(function: Function) -> Option<&'static str> {
    Some(match function {
        Function::InverseDynamics => "rnea",
        Function::MassMatrix => "crba",
        Function::ForwardDynamics => "aba",
        Function::Gravity => "computeGeneralizedGravity",
        Function::CoriolisMatrix => "computeCoriolisMatrix",
        Function::MassMatrixInverse => "computeMinverse",
        Function::Jacobian => "computeFrameJacobian",
        Function::InverseDynamicsDerivatives => "computeRNEADerivatives",
        Function::ForwardDynamicsDerivatives => "computeABADerivatives",
        _ => return None,
    })
}

/// Median ns per call keyed by (robot, implementation, function).
type Medians = BTreeMap<(String, String, String), f64>;

fn read_json(path: &Path) -> Result<Value, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Every `new/` result under `dir`.
fn criterion_medians(dir: &Path) -> Result<Medians, String> {
    fn walk(dir: &Path, out: &mut Medians) -> Result<(), String> {
        let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        for entry in entries {
            let path = entry.map_err(|e| format!("{}: {e}", dir.display()))?.path();
            if !path.is_dir() {
                continue;
            }
            if path.file_name().is_some_and(|n| n == "new") {
                let (b, e) = (path.join("benchmark.json"), path.join("estimates.json"));
                if !b.is_file() || !e.is_file() {
                    continue;
                }
                let (b, e) = (read_json(&b)?, read_json(&e)?);
                let field = |k: &str| b[k].as_str().unwrap_or_default().to_string();
                let median = e["median"]["point_estimate"].as_f64().ok_or_else(|| {
                    format!(
                        "{}: no median.point_estimate",
                        path.join("estimates.json").display()
                    )
                })?;
                out.insert(
                    (field("group_id"), field("function_id"), field("value_str")),
                    median,
                );
            } else {
                walk(&path, out)?;
            }
        }
        Ok(())
    }
    let mut out = Medians::new();
    walk(dir, &mut out)?;
    Ok(out)
}

/// Pinocchio's medians: robot → function → (best median ns over the variants, variant).
type PinocchioRuns = BTreeMap<String, BTreeMap<String, (f64, String)>>;

fn pinocchio_medians(doc: &Value) -> PinocchioRuns {
    let mut out = PinocchioRuns::new();
    for run in doc["runs"].as_array().into_iter().flatten() {
        let urdf = run["urdf"].as_str().unwrap_or_default();
        let Some((robot, _)) = ROBOTS.iter().find(|(_, file)| urdf.ends_with(file)) else {
            continue;
        };
        let variant = run["variant"].as_str().unwrap_or("?").to_string();
        let functions = run["functions"].as_object().into_iter().flatten();
        for (name, t) in functions {
            let Some(ns) = t["median_ns"].as_f64() else {
                continue;
            };
            let slot = out.entry(robot.to_string()).or_default();
            let best = slot.entry(name.clone()).or_insert((ns, variant.clone()));
            if ns < best.0 {
                *best = (ns, variant.clone());
            }
        }
    }
    out
}

fn ns(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| {
        if v < 100.0 {
            format!("{v:.1}")
        } else {
            format!("{v:.0}")
        }
    })
}

fn ratio(num: Option<f64>, den: Option<f64>) -> String {
    match (num, den) {
        (Some(a), Some(b)) if b > 0.0 => format!("{:.2}×", a / b),
        _ => "–".into(),
    }
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

/// The measurements the tables are made of: criterion's medians and Pinocchio's best variant.
struct Results {
    rust: Medians,
    pin: PinocchioRuns,
    pin_note: String,
}

impl Results {
    /// Median ns of `function` on `robot` for `implementation` (generated, generic, std).
    fn get(&self, robot: &str, implementation: &str, function: &str) -> Option<f64> {
        let key = (robot.into(), implementation.into(), function.into());
        self.rust.get(&key).copied()
    }

    /// Pinocchio's median ns and variant for its counterpart of `function`, if measured.
    fn pinocchio(&self, robot: &str, function: Function) -> Option<&(f64, String)> {
        self.pin.get(robot)?.get(pinocchio_name(function)?)
    }
}

/// What to print: the criterion table, or the tables of a paired run.
enum Mode {
    Criterion(PathBuf, PathBuf),
    Paired(PathBuf),
}

/// `--criterion DIR` and `--pinocchio FILE` (defaults under the target directory), or
/// `--paired FILE`; `None` for `--help`.
fn parse_args() -> Result<Option<Mode>, String> {
    let root = workspace_root();
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or(root.join("target"), PathBuf::from);
    let mut criterion_dir = target.join("criterion");
    let mut pinocchio_file = target.join("pinocchio-bench/results.json");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--criterion" => criterion_dir = args.next().ok_or("--criterion needs DIR")?.into(),
            "--pinocchio" => pinocchio_file = args.next().ok_or("--pinocchio needs FILE")?.into(),
            "--paired" => {
                let file = args.next().ok_or("--paired needs FILE")?;
                return Ok(Some(Mode::Paired(file.into())));
            }
            "-h" | "--help" => return Ok(None),
            other => return Err(format!("unknown argument `{other}` (see --help)")),
        }
    }
    Ok(Some(Mode::Criterion(criterion_dir, pinocchio_file)))
}

/// Reads both result sets; missing Pinocchio results leave its columns empty, with a note.
fn load(criterion_dir: &Path, pinocchio_file: &Path) -> Result<Results, String> {
    let rust = criterion_medians(criterion_dir)?;
    if rust.is_empty() {
        return Err(format!(
            "no criterion results under {}: run `cargo bench -p dynctl-benches` first",
            criterion_dir.display()
        ));
    }
    let (pin, pin_note) = match read_json(pinocchio_file) {
        Ok(doc) => {
            let cpu = doc["machine"]["cpu"].as_str().unwrap_or("?").to_string();
            let ver = doc["runs"][0]["pinocchio_version"]
                .as_str()
                .unwrap_or("?")
                .to_string();
            let note = format!(
                "Pinocchio {ver} (harness variants: native = header-only -O3 -march=native, lib = \
                 the wheel's compiled library; the faster of the two is shown, marked n or l), {cpu}."
            );
            (pinocchio_medians(&doc), note)
        }
        Err(e) => (
            PinocchioRuns::new(),
            format!("Pinocchio harness results not available ({e}): Pinocchio columns empty."),
        ),
    };
    Ok(Results {
        rust,
        pin,
        pin_note,
    })
}

/// The main table: every registry function, generated vs generic vs Pinocchio.
fn speed_table(o: &mut String, r: &Results) {
    let _ = writeln!(
        o,
        "Median ns per call, f64, over {} cycled seeded random states.",
        64
    );
    let _ = writeln!(o, "{}\n", r.pin_note);
    let _ = writeln!(
        o,
        "| robot | function | generated ns | generic ns | generic/generated | Pinocchio ns | Pinocchio/generated |"
    );
    let _ = writeln!(o, "|---|---|---:|---:|---:|---:|---:|");
    for (robot, _) in ROBOTS {
        for function in FUNCTIONS {
            let f = function.name();
            let g = r.get(robot, "generated", f);
            let b = r.get(robot, "generic", f);
            if g.is_none() && b.is_none() {
                continue;
            }
            let p = r.pinocchio(robot, *function);
            let p_ns = p.map(|(v, _)| *v);
            let p_txt = p.map_or("–".into(), |(v, var)| {
                format!("{} {}", ns(Some(*v)), &var[..1.min(var.len())])
            });
            let name = match pinocchio_name(*function) {
                Some(n) if p.is_some() => format!("{f} ({n})"),
                _ => f.to_string(),
            };
            let _ = writeln!(
                o,
                "| {robot} | {name} | {} | {} | {} | {p_txt} | {} |",
                ns(g),
                ns(b),
                ratio(b, g),
                ratio(p_ns, g)
            );
        }
    }
}

/// Fused `dynamics_terms` vs its five parts called in sequence; returns sequence/fused.
fn fused_table(o: &mut String, r: &Results) -> BTreeMap<&'static str, f64> {
    let _ = writeln!(
        o,
        "\nFused `dynamics_terms` vs the separate calls (generated code):\n"
    );
    let _ = writeln!(
        o,
        "| robot | fused ns | 5 calls in sequence ns | sum of the 5 medians ns | sequence/fused |"
    );
    let _ = writeln!(o, "|---|---:|---:|---:|---:|");
    let parts = [
        Function::ForwardKinematics,
        Function::Jacobian,
        Function::JacobianDotQdot,
        Function::MassMatrix,
        Function::NonlinearEffects,
    ];
    let mut fused_ok = BTreeMap::new();
    for (robot, _) in ROBOTS {
        let fused = r.get(robot, "generated", Function::DynamicsTerms.name());
        let seq = r.get(robot, "generated", "separate_terms");
        let sum: Option<f64> = parts
            .iter()
            .map(|f| r.get(robot, "generated", f.name()))
            .sum();
        let _ = writeln!(
            o,
            "| {robot} | {} | {} | {} | {} |",
            ns(fused),
            ns(seq),
            ns(sum),
            ratio(seq, fused)
        );
        if let (Some(a), Some(b)) = (seq, fused) {
            fused_ok.insert(robot, a / b);
        }
    }
    fused_ok
}

/// One glibc `sin_cos` for scale, when the reference benchmark ran.
fn reference_line(o: &mut String, r: &Results) {
    let pi = r.get("reference", "std", "sin_cos_pi");
    let two_pi = r.get("reference", "std", "sin_cos_2pi");
    if pi.is_some() || two_pi.is_some() {
        let _ = writeln!(
            o,
            "\nReference: one `f64::sin_cos` (glibc) takes {} ns for |x| < π, {} ns for |x| < 2π.",
            ns(pi),
            ns(two_pi)
        );
    }
}

/// The project's speed targets, met or missed, per robot.
fn targets(o: &mut String, r: &Results, fused_ok: &BTreeMap<&'static str, f64>) {
    let _ = writeln!(o, "\nTargets:\n");
    let mark = |ok: bool| if ok { "met" } else { "MISSED" };
    for (robot, _) in ROBOTS {
        let worst = FUNCTIONS
            .iter()
            .filter_map(|f| {
                let f = f.name();
                Some((
                    r.get(robot, "generic", f)? / r.get(robot, "generated", f)?,
                    f,
                ))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((x, f)) = worst {
            let _ = writeln!(
                o,
                "- {robot}: generated ≥ 5× generic for every function: {} (lowest {x:.2}×, {f})",
                mark(x >= 5.0)
            );
        }
        if let Some(x) = fused_ok.get(robot) {
            let _ = writeln!(
                o,
                "- {robot}: fused dynamics_terms ≥ 1.5× the separate calls: {} ({x:.2}×)",
                mark(*x >= 1.5)
            );
        }
        for (f, want) in [
            (Function::InverseDynamics, 3.0),
            (Function::MassMatrix, 3.0),
            (Function::ForwardDynamics, 2.0),
        ] {
            let (Some((pv, _)), Some(g)) =
                (r.pinocchio(robot, f), r.get(robot, "generated", f.name()))
            else {
                continue;
            };
            let (p, x) = (pinocchio_name(f).unwrap_or_default(), pv / g);
            let _ = writeln!(
                o,
                "- {robot}: {} ≥ {want}× Pinocchio {p}: {} ({x:.2}×)",
                f.name(),
                mark(x >= want)
            );
        }
    }
}

fn run() -> Result<String, String> {
    let (criterion_dir, pinocchio_file) = match parse_args()? {
        None => {
            return Ok(
                "usage: bench-table [--criterion DIR] [--pinocchio FILE]\n       \
                       bench-table --paired FILE\n"
                    .into(),
            )
        }
        Some(Mode::Paired(file)) => return Ok(paired::report(&read_json(&file)?)),
        Some(Mode::Criterion(c, p)) => (c, p),
    };
    let results = load(&criterion_dir, &pinocchio_file)?;
    let mut o = String::new();
    speed_table(&mut o, &results);
    let fused_ok = fused_table(&mut o, &results);
    reference_line(&mut o, &results);
    targets(&mut o, &results, &fused_ok);
    Ok(o)
}

fn main() -> ExitCode {
    match run() {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("bench-table: error: {e}");
            ExitCode::FAILURE
        }
    }
}
