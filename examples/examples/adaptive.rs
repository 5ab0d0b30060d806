//! The Slotine–Li adaptive law against computed torque on the UR5, both starting from half
//! the description's inertial parameters, the plant carrying a payload neither knows. Prints
//! both tracking errors (RMS over the first and the last seconds) and how far the estimate
//! is from the plant's base parameters; writes a plot of the error norms (log scale), the largest base parameters' estimates
//! against the truth and each joint's torque under both laws.
//!
//! `cargo run --release -p dynctl-examples --example adaptive [plot.svg]`

use dynctl::sim::plot::{Curve, Ink, Signals};
use dynctl::Record;
use dynctl_examples::adaptive::{final_rms, run, DURATION_S, PAYLOAD_KG, WINDOW_S, WRONG};
use dynctl_examples::adaptive::{parameter_unit, Runs};
use dynctl_examples::output_path;

fn main() {
    let r = run();
    println!(
        "UR5 (generic model), two sines per joint, {PAYLOAD_KG} kg unknown payload, both laws \
         from {:.0} % of the inertial parameters.\n",
        100.0 * WRONG
    );
    println!(
        "  {:<18} {:>14} {:>22}",
        "law",
        "max [rad]",
        format!("RMS last {WINDOW_S} s [rad]")
    );
    for (name, rec) in [
        ("computed torque", &r.computed_torque),
        ("adaptive", &r.adaptive),
    ] {
        println!(
            "  {name:<18} {:>14.3e} {:>22.3e}",
            rec.max_error(0..6),
            final_rms(rec)
        );
    }
    println!(
        "\nadaptive estimate vs the plant's base parameters: {:.1} % off at the start, {:.1} % \
         after {DURATION_S} s (tracking needs s → 0, not π̂ → π)",
        100.0 * r.estimate_error.0,
        100.0 * r.estimate_error.1
    );
    let path = output_path("adaptive.svg");
    match figure(&r).write(&path) {
        Ok(()) => println!("plot written to {}", path.display()),
        Err(e) => eprintln!("error: {e}"),
    }
}

/// Parameters plotted against their truth: those of largest true magnitude.
const SHOWN_PARAMETERS: usize = 4;
/// Panels per row.
const COLUMNS: usize = 3;

/// A panel caption for base parameter `b` called `name`: its first term, `+ …` for the rest.
fn short_name(b: usize, name: &str) -> String {
    match name.split_once(' ') {
        Some((first, _)) => format!("base parameter {b}: {first} + …"),
        None => format!("base parameter {b}: {name}"),
    }
}

/// A curve of the figure.
fn curve<'a>(name: &'a str, color: Ink, dashed: bool, points: &'a [(f64, f64)]) -> Curve<'a> {
    Curve {
        name,
        color,
        dashed,
        points,
    }
}

/// `(t, f(k))` for every sample `k` of `rec`.
fn series(rec: &Record<6>, f: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
    (0..rec.len()).map(|k| (rec.t[k], f(k))).collect()
}

/// The error norms of both laws, the estimate's distance to the truth, the largest base
/// parameters' estimates against the truth, and each joint's torque under both laws.
fn figure(r: &Runs) -> Signals {
    let laws = [
        ("computed torque", &r.computed_torque),
        ("adaptive", &r.adaptive),
    ];
    let errors: Vec<Vec<(f64, f64)>> = laws
        .iter()
        .map(|(_, rec)| series(rec, |k| rec.error_norm(k, 0..6)))
        .collect();
    let distance: Vec<(f64, f64)> = r
        .estimates
        .iter()
        .map(|(t, e)| (*t, (e - r.truth).norm() / r.truth.norm()))
        .collect();
    let mut plot = Signals::new(
        "UR5: Slotine–Li adaptive vs computed torque, both from 50 % of the parameters, 2 kg unknown payload",
    )
    .with_caption(
        "Λ = 5 /s, K_D ∝ the joints' inertia, Γ_b ∝ |π_b|²; plant = description + payload, RK4 \
         at 1 kHz. Tracking needs s = ė + Λe → 0, not π̂ → π:\nthe estimates move only along \
         the directions the motion excites. Black dashed: the plant's true base parameters.",
    )
    .with_columns(COLUMNS)
    .log_panel(
        "joint error norm (log)",
        "|q_d - q| [rad]",
        &[
            curve(laws[0].0, Ink::Palette(0), false, &errors[0]),
            curve(laws[1].0, Ink::Palette(1), false, &errors[1]),
        ],
    )
    .panel(
        "estimate's distance to the truth",
        "|π̂_b - π_b| / |π_b|",
        &[curve("", Ink::Palette(1), false, &distance)],
    );
    let mut order: Vec<usize> = (0..r.truth.len()).collect();
    order.sort_by(|&a, &b| r.truth[b].abs().total_cmp(&r.truth[a].abs()));
    for &b in order.iter().take(SHOWN_PARAMETERS) {
        let (name, index) = &r.names[b];
        let estimate: Vec<(f64, f64)> = r.estimates.iter().map(|(t, e)| (*t, e[b])).collect();
        let truth: Vec<(f64, f64)> = r.estimates.iter().map(|(t, _)| (*t, r.truth[b])).collect();
        plot = plot.panel(
            &short_name(b, name),
            &format!("[{}]", parameter_unit(*index)),
            &[
                curve("estimate", Ink::Palette(1), false, &estimate),
                curve("truth", Ink::Black, true, &truth),
            ],
        );
    }
    for (i, joint) in r.adaptive.joint_names.iter().enumerate() {
        let tau: Vec<Vec<(f64, f64)>> = laws
            .iter()
            .map(|(_, rec)| series(rec, |k| rec.tau[k][i]))
            .collect();
        plot = plot.panel(
            &format!("{joint}: torque"),
            "τ [N·m]",
            &[
                curve(laws[0].0, Ink::Palette(0), false, &tau[0]),
                curve(laws[1].0, Ink::Palette(1), false, &tau[1]),
            ],
        );
    }
    plot
}
