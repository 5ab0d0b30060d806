//! LQR: an infinite-horizon discrete LQR balances the planar 2R arm upright from an offset.
//!
//! The generated closed-form `forward_dynamics_derivatives` of `robots/planar_2r.urdf` give the
//! linearisation at the upright equilibrium; it is discretised by zero-order hold at 100 Hz,
//! the gain comes from the discrete Riccati equation, and the nonlinear generated plant is
//! simulated at 1 kHz from 0.2 rad / −0.3 rad off upright. Prints the open- and closed-loop
//! eigenvalues and the settling time, and writes an SVG plot of the errors and torques.
//!
//! `cargo run --release -p dynctl-examples --example lqr [plot.svg]`

use dynctl_examples::lqr::{balance, OFFSET, SETTLING_FRACTION};
use dynctl_examples::output_path;
use dynctl_runtime::sim::plot;

fn main() {
    let b = balance();
    println!(
        "planar 2R upright (q* = ({:.4}, {:.4}) rad), ZOH at 100 Hz, LQR by {} doubling steps",
        b.upright[0], b.upright[1], b.solution.iterations
    );
    println!("  gain K =\n{:.3}", b.solution.k);
    for (name, eig) in [("open loop", &b.open_loop), ("closed loop", &b.closed_loop)] {
        let text: Vec<String> = eig
            .iter()
            .map(|e| format!("{:.4}{:+.4}i (|λ| {:.4})", e.re, e.im, e.norm()))
            .collect();
        println!("  {name:<12} eigenvalues: {}", text.join(", "));
    }
    match b.settling_time {
        Some(t) => println!(
            "  settled within {:.0} % of the offset after {t:.2} s",
            SETTLING_FRACTION * 100.0
        ),
        None => println!("  did not settle"),
    }
    println!("  final error {:.3e} rad", b.record.final_error(0..2));
    println!("  peak torque {:.2?} N·m", b.record.max_torque().as_slice());
    let path = output_path("lqr.svg");
    let title =
        format!("planar 2R: discrete LQR balancing upright from an offset of {OFFSET:?} rad");
    match plot::Figure::new(&title).write(&b.record, &path) {
        Ok(()) => println!("  plot written to {}", path.display()),
        Err(e) => eprintln!("error: {e}"),
    }
}
