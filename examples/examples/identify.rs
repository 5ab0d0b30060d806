//! Identification of the UR5's base parameters and joint friction from a simulated run with
//! measurement noise: an optimised Fourier excitation, weighted least squares, validation on
//! another trajectory, and the closest physically consistent parameters. Prints estimated
//! against true base parameters with their standard deviations, the condition numbers, and
//! as its last line the validation torque error; writes a plot of the torque residual
//! (measured − predicted) on the validation run against the measurement noise, and the
//! samples it identified from as CSV (the format a robot's own log takes) next to the plot.
//!
//! `cargo run --release -p dynctl-examples --example identify [plot.svg]`

use dynctl::sim::plot::{Curve, Ink, Signals};
use dynctl_examples::identification::Report;
use dynctl_examples::identification::{run, PERIOD_S};
use dynctl_examples::output_path;

fn main() {
    let r = run();
    println!(
        "UR5 (generic model) with joint friction, 1 kHz samples with noise, an optimised \
         {PERIOD_S} s Fourier excitation.\n"
    );
    println!(
        "condition number of the stacked base regressor: random excitation {:.1}, optimised \
         {:.1}; of [Y_b Y_f] over {} samples: {:.1}\n",
        r.condition.0, r.condition.1, r.identified.1, r.identified.0
    );
    println!(
        "  {:>11} {:>11} {:>9}  base parameter",
        "true", "estimate", "σ"
    );
    for b in 0..r.names.len() {
        println!(
            "  {:>11.5} {:>11.5} {:>9.1e}  {}",
            r.truth[b], r.estimate[b], r.std[b], r.names[b]
        );
    }
    println!(
        "\n  {:<22} {:>24} {:>24} {:>27}",
        "joint friction", "true [F_v F_c τ_o]", "estimate", "σ"
    );
    for (j, (t, e, s)) in r.joints.iter().zip(&r.friction) {
        println!(
            "  {j:<22} {:>7.3} {:>7.3} {:>7.3}  {:>7.3} {:>7.3} {:>7.3}  {:>8.1e} {:>8.1e} {:>8.1e}",
            t[0], t[1], t[2], e[0], e[1], e[2], s[0], s[1], s[2]
        );
    }
    let (converged, iterations) = r.consistent_converged;
    println!(
        "\nphysically consistent parameters ({iterations} iterations, converged: {converged}): \
         validation torque error {:.2} %",
        r.consistent_error
    );
    let path = output_path("identify.svg");
    match residual_plot(&r).write(&path) {
        Ok(()) => println!("plot written to {}", path.display()),
        Err(e) => eprintln!("error: {e}"),
    }
    let log = path.with_extension("csv");
    match std::fs::write(&log, &r.log) {
        Ok(()) => println!(
            "the identification run's samples (CSV, the format of a robot's log) written to {}",
            log.display()
        ),
        Err(e) => eprintln!("error: {}: {e}", log.display()),
    }
    println!("validation torque error: {:.2} %", r.validation_error);
}

/// Panels per row of the residual plot.
const COLUMNS: usize = 3;

/// The validation run's residual `τ_measured − τ_predicted` per joint, with `±σ` of the
/// effort measurement noise: at the noise level the model explains the torque.
fn residual_plot(r: &Report) -> Signals {
    let residual = |i: usize| -> Vec<(f64, f64)> {
        r.validation
            .iter()
            .map(|(t, m, p)| (*t, m[i] - p[i]))
            .collect()
    };
    let level = |i: usize, sign: f64| -> Vec<(f64, f64)> {
        r.validation
            .iter()
            .map(|(t, _, _)| (*t, sign * r.effort_noise[i]))
            .collect()
    };
    let mut plot = Signals::new(
        "UR5 identification, validation run: torque residual τ_measured − τ_predicted",
    )
    .with_caption(
        "Predicted by the base parameters and friction identified on another excitation; \
             grey: ±σ of the simulated effort measurement noise.\nA residual at the noise level \
             means the identified model explains the torque; structure above it is model error.",
    )
    .with_columns(COLUMNS);
    for (i, joint) in r.joints.iter().enumerate() {
        let res = residual(i);
        let rms = (res.iter().map(|p| p.1 * p.1).sum::<f64>() / res.len().max(1) as f64).sqrt();
        let sigma = format!("±σ = {:.3} N·m", r.effort_noise[i]);
        let (up, down) = (level(i, 1.0), level(i, -1.0));
        plot = plot.panel(
            &format!("{joint}: RMS {rms:.3} N·m"),
            "residual [N·m]",
            &[
                Curve {
                    name: "",
                    color: Ink::Palette(i),
                    dashed: false,
                    points: &res,
                },
                Curve {
                    name: &sigma,
                    color: Ink::Grey,
                    dashed: true,
                    points: &up,
                },
                Curve {
                    name: "",
                    color: Ink::Grey,
                    dashed: true,
                    points: &down,
                },
            ],
        );
    }
    plot
}
