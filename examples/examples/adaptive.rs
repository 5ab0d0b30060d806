//! The Slotine–Li adaptive law against computed torque on the UR5, both starting from half
//! the description's inertial parameters, the plant carrying a payload neither knows. Prints
//! both tracking errors (RMS over the first and the last seconds) and how far the estimate
//! is from the plant's base parameters; writes a plot of the error norms (log scale).
//!
//! `cargo run --release -p dynctl-examples --example adaptive [plot.svg]`

use dynctl_examples::adaptive::{final_rms, run, DURATION_S, PAYLOAD_KG, WINDOW_S, WRONG};
use dynctl_examples::output_path;
use dynctl_runtime::sim::plot::Comparison;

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
    let runs = [
        ("computed torque", &r.computed_torque),
        ("adaptive", &r.adaptive),
    ];
    match Comparison::new("UR5: adaptive vs computed torque with the same wrong parameters")
        .panel("joint error norm", "|q_d - q| [rad]", 0..6, &runs)
        .write(&path)
    {
        Ok(()) => println!("plot written to {}", path.display()),
        Err(e) => eprintln!("error: {e}"),
    }
}
