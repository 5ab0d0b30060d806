//! LQR: an infinite-horizon discrete LQR balances the planar 2R arm upright from an offset.
//!
//! The generated closed-form `forward_dynamics_derivatives` of `robots/planar_2r.urdf` give the
//! linearisation at the upright equilibrium; it is discretised by zero-order hold at 100 Hz,
//! the gain comes from the discrete Riccati equation, and the nonlinear generated plant is
//! simulated at 1 kHz from 0.2 rad / −0.3 rad off upright. Prints the weights Q and R, the
//! gain K with the state behind each column, the open- and closed-loop eigenvalues in
//! discrete time and in continuous time (`s = ln(λ)/h`, with `ω_n` and `ζ`) and the settling
//! time, and writes an SVG plot of the motion, errors and torques.
//!
//! `cargo run --release -p dynctl-examples --example lqr [plot.svg]`

use dynctl::sim::plot;
use dynctl_examples::lqr::{
    balance, Balance, INPUT_WEIGHT, OFFSET, PERIOD, SETTLING_FRACTION, STATE_WEIGHTS,
};
use dynctl_examples::{load_robot, output_path};

fn main() {
    let b = balance();
    println!(
        "planar 2R upright (q* = ({:.4}, {:.4}) rad), ZOH at 100 Hz, LQR by {} doubling steps",
        b.upright[0], b.upright[1], b.solution.iterations
    );
    print_gain(&b);
    let h = PERIOD;
    for (name, eig) in [("open loop", &b.open_loop), ("closed loop", &b.closed_loop)] {
        println!("  {name} eigenvalues:");
        println!(
            "    {:>21} {:>8}   {:>23} {:>11} {:>6}",
            "discrete λ", "|λ|", "s = ln(λ)/h [1/s]", "ω_n [rad/s]", "ζ"
        );
        for e in eig.iter() {
            let s = e.ln() / h;
            let (wn, zeta) = (s.norm(), -s.re / s.norm());
            println!(
                "    {:>10.4}{:+10.4}i {:>8.4}   {:>11.3}{:+11.3}i {:>11.3} {:>6.3}",
                e.re,
                e.im,
                e.norm(),
                s.re,
                s.im,
                wn,
                zeta
            );
        }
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
    let caption = format!(
        "Gain from the linearisation at upright, ZOH at {:.0} Hz; the plant is the nonlinear \
         generated model itself (no model error, noise or delay), RK4 at 1 kHz.\nQ = diag{STATE_WEIGHTS:?} \
         on (q₁, q₂, q̇₁, q̇₂), R = {INPUT_WEIGHT} I; no effort limits.",
        1.0 / PERIOD
    );
    let figure = plot::Figure::new(&title)
        .with_caption(&caption)
        .with_joint_kinds(&load_robot("planar_2r.urdf"));
    match figure.write(&b.record, &path) {
        Ok(()) => println!("  plot written to {}", path.display()),
        Err(e) => eprintln!("error: {e}"),
    }
}

/// Prints Q, R and the gain `K` (`τ = τ* − K (x − x*)`), each column under its state.
fn print_gain(b: &Balance) {
    let states = ["q₁ [rad]", "q₂ [rad]", "q̇₁ [rad/s]", "q̇₂ [rad/s]"];
    println!(
        "  state x = (q₁, q₂, q̇₁, q̇₂) − upright; Q = diag{STATE_WEIGHTS:?}, R = {INPUT_WEIGHT} I"
    );
    print!("  {:<12}", "K");
    for s in states {
        print!(" {s:>12}");
    }
    println!();
    for i in 0..2 {
        print!("    τ{} [N·m] =", i + 1);
        for j in 0..4 {
            print!(" {:>12.3}", b.solution.k[(i, j)]);
        }
        println!();
    }
}
