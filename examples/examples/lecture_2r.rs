//! The lecture's planar 2R under feed-forward, PD + gravity, PID + gravity and computed
//! torque, on a perfect model and with an unknown payload: prints each law's tracking errors
//! and the lecture's four claims, each checked on these numbers (the process fails if one does
//! not hold), and writes a plot of the errors on a log scale.
//!
//! `cargo run --release -p dynctl-examples --example lecture_2r [plot.svg]`

use dynctl::sim::plot::Comparison;
use dynctl::Record;
use dynctl_examples::lecture::{lecture, MOTION_S, OMEGA, PAYLOAD_KG};
use dynctl_examples::{named, output_path};

fn table(title: &str, runs: &[(&str, Record<2>)]) {
    println!("{title}");
    println!(
        "  {:<18} {:>10} {:>10} {:>10}",
        "law", "RMS [rad]", "max [rad]", "final [rad]"
    );
    for (name, rec) in runs {
        println!(
            "  {name:<18} {:>10.2e} {:>10.2e} {:>10.2e}",
            rec.rms_error(0..2),
            rec.max_error(0..2),
            rec.final_error(0..2)
        );
    }
    println!();
}

fn main() {
    let l = lecture();
    println!(
        "Planar 2R (Spong, vertical plane, generated code): quintic in {MOTION_S} s from 0.028 rad \
         off, laws at {OMEGA} rad/s, continuous-time, RK4 1 ms.\n"
    );
    table("Perfect model:", &l.perfect);
    table(
        &format!("Unknown {PAYLOAD_KG} kg payload at the tip:"),
        &l.payload,
    );
    let path = output_path("lecture_2r.svg");
    let plot = Comparison::new("Planar 2R: the joint-space laws of the lecture")
        .panel(
            "perfect model, started 0.028 rad off the trajectory",
            "|q_d - q| [rad]",
            0..2,
            &named(&l.perfect),
        )
        .panel(
            &format!("unknown {PAYLOAD_KG} kg payload at the tip"),
            "|q_d - q| [rad]",
            0..2,
            &named(&l.payload),
        )
        .write(&path);
    match plot {
        Ok(()) => println!("plot written to {}\n", path.display()),
        Err(e) => eprintln!("error: {e}"),
    }
    let mut failed = 0;
    for c in &l.claims {
        println!("[{}] {}", if c.holds { "ok" } else { "FAILED" }, c.text);
        failed += usize::from(!c.holds);
    }
    if failed > 0 {
        eprintln!("error: {failed} claim(s) not borne out by the runs");
        std::process::exit(1);
    }
}
