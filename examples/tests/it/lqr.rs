//! The `lqr` example's core: the LQR balances the nonlinear 2R arm upright.

use dynctl_examples::lqr::{balance, DURATION};

#[test]
fn lqr_balances_the_2r_arm_upright() {
    let b = balance();
    let radius =
        |e: &[dynctl::nalgebra::Complex<f64>]| e.iter().map(|e| e.norm()).fold(0.0, f64::max);
    // Upright is unstable open loop and stable closed loop.
    assert!(radius(&b.open_loop) > 1.0, "{:?}", b.open_loop);
    assert!(radius(&b.closed_loop) < 1.0, "{:?}", b.closed_loop);
    // The nonlinear plant settles well within the run and ends at the equilibrium.
    let settled = b.settling_time.expect("settles");
    assert!(settled < DURATION / 2.0, "settled at {settled} s");
    assert!(
        b.record.final_error(0..2) < 1e-4,
        "{}",
        b.record.final_error(0..2)
    );
}
