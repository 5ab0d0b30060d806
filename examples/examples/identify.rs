//! Identification of the UR5's base parameters and joint friction from a simulated run with
//! measurement noise: an optimised Fourier excitation, weighted least squares, validation on
//! another trajectory, and the closest physically consistent parameters. Prints estimated
//! against true base parameters with their standard deviations, the condition numbers, and
//! as its last line the validation torque error; writes a plot of measured against
//! predicted torque on the validation run, and the samples it identified from as CSV (the
//! format a robot's own log takes) next to the plot.
//!
//! `cargo run --release -p dynctl-examples --example identify [plot.svg]`

use dynctl_examples::identification::{run, PERIOD_S};
use dynctl_examples::output_path;
use dynctl_runtime::sim::plot::{Curve, Signals};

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
    let series = |i: usize, predicted: bool| -> Vec<(f64, f64)> {
        r.validation
            .iter()
            .map(|(t, m, p)| (*t, if predicted { p[i] } else { m[i] }))
            .collect()
    };
    let mut plot = Signals::new("UR5 identification: validation run, measured vs predicted torque");
    for (i, j) in r.joints.iter().enumerate() {
        let (m, p) = (series(i, false), series(i, true));
        plot = plot.panel(
            j,
            "τ [N·m]",
            &[
                Curve {
                    name: "measured",
                    color: i,
                    dashed: false,
                    points: &m,
                },
                Curve {
                    name: "predicted",
                    color: i,
                    dashed: true,
                    points: &p,
                },
            ],
        );
    }
    match plot.write(&path) {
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
