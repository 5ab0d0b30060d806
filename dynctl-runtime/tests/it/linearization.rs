//! Linearisation (A, B; Euler and zero-order-hold discretisation; along a trajectory) and the
//! discrete LQR, on the hand-built planar 2R arm.

use dynctl_runtime::control::{finite_horizon_lqr, lqr, time_varying_lqr, Lqr, TimeVaryingLqr};
use dynctl_runtime::linearization::{linearize, linearize_along, state, Continuous, Discrete};
use dynctl_runtime::nalgebra::{DMatrix, SMatrix, SVector, Vector2};
use dynctl_runtime::trajectory::{Polynomial, Trajectory};
use dynctl_runtime::{model::examples, sim::Simulator};
use dynctl_runtime::{ErrorKind, GenericModel, JointReference, RobotModel};
use dynctl_test_rng::Rng;
use std::f64::consts::FRAC_PI_2;

type Arm = GenericModel<2>;

fn arm() -> Arm {
    GenericModel::new(examples::planar_2r(), None).unwrap()
}

fn random_point(rng: &mut Rng) -> (Vector2<f64>, Vector2<f64>, Vector2<f64>) {
    let mut v = |s: f64| Vector2::new(s * rng.normal(), s * rng.normal());
    (v(1.5), v(1.0), v(3.0))
}

/// `ẋ = f(x, u) = (q̇, q̈(q, q̇, τ))`.
fn f(robot: &Arm, x: &SVector<f64, 4>, u: &Vector2<f64>) -> SVector<f64, 4> {
    let (q, qd) = (x.fixed_rows::<2>(0).into(), x.fixed_rows::<2>(2).into());
    state::<f64, 2, 4>(&qd, &robot.forward_dynamics(&q, &qd, u))
}

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.amax()
}

#[test]
fn a_and_b_are_the_jacobians_of_the_state_equation() {
    let robot = arm();
    let mut rng = Rng::new(41);
    let h = 1e-6;
    for _ in 0..10 {
        let (q, qd, tau) = random_point(&mut rng);
        let lin: Continuous<f64, 2, 4> = linearize(&robot, &q, &qd, &tau);
        let x = state::<f64, 2, 4>(&q, &qd);
        for j in 0..4 {
            let mut e = SVector::<f64, 4>::zeros();
            e[j] = h;
            let col = (f(&robot, &(x + e), &tau) - f(&robot, &(x - e), &tau)) / (2.0 * h);
            assert!((col - lin.a.column(j)).amax() < 1e-6, "A column {j}");
        }
        for j in 0..2 {
            let mut e = Vector2::zeros();
            e[j] = h;
            let col = (f(&robot, &x, &(tau + e)) - f(&robot, &x, &(tau - e))) / (2.0 * h);
            assert!((col - lin.b.column(j)).amax() < 1e-6, "B column {j}");
        }
    }
}

#[test]
fn euler_is_identity_plus_a_h_and_zoh_is_the_matrix_exponential() {
    let robot = arm();
    let mut rng = Rng::new(42);
    for h in [1e-3, 0.05, 0.7] {
        let (q, qd, tau) = random_point(&mut rng);
        let lin = linearize::<f64, 2, 4, _>(&robot, &q, &qd, &tau);
        let euler = lin.euler(h);
        assert_eq!(euler.a, SMatrix::identity() + lin.a * h);
        assert_eq!(euler.b, lin.b * h);
        // exp([[A, B], [0, 0]] h) = [[A_d, B_d], [0, I]]
        let mut aug = DMatrix::<f64>::zeros(6, 6);
        aug.view_mut((0, 0), (4, 4)).copy_from(&(lin.a * h));
        aug.view_mut((0, 4), (4, 2)).copy_from(&(lin.b * h));
        let e = aug.exp();
        let zoh = lin.zoh(h);
        let scale = max_abs(&e).max(1.0);
        let ad = DMatrix::from_column_slice(4, 4, zoh.a.as_slice());
        let bd = DMatrix::from_column_slice(4, 2, zoh.b.as_slice());
        let err_a = max_abs(&(ad - e.view((0, 0), (4, 4)))) / scale;
        let err_b = max_abs(&(bd - e.view((0, 4), (4, 2)))) / scale;
        assert!(
            err_a < 1e-12 && err_b < 1e-12,
            "h = {h}: {err_a:e} {err_b:e}"
        );
        // Euler is ZOH to first order: the difference shrinks as h².
        let small = (lin.zoh(h / 10.0).a - lin.euler(h / 10.0).a).amax();
        let large = (zoh.a - euler.a).amax();
        if h < 0.1 {
            let ratio = large / small;
            assert!((80.0..120.0).contains(&ratio), "h = {h}: ratio {ratio}");
        }
    }
}

#[test]
fn zoh_of_non_finite_a_does_not_hang() {
    let lin = Continuous::<f64, 2, 4> {
        a: SMatrix::from_element(f64::INFINITY),
        b: SMatrix::zeros(),
    };
    let d = lin.zoh(0.01);
    assert!(d.a.iter().any(|x| !x.is_finite()));
}

#[test]
fn along_a_trajectory_is_the_pointwise_linearisation() {
    let robot = arm();
    let mut rng = Rng::new(43);
    let points: Vec<_> = (0..5).map(|_| random_point(&mut rng)).collect();
    let all = linearize_along::<f64, 2, 4, _>(&robot, &points);
    assert_eq!(all.len(), 5);
    for (lin, (q, qd, tau)) in all.iter().zip(&points) {
        assert_eq!(*lin, linearize(&robot, q, qd, tau));
    }
}

/// The 2R arm upright, `q* = (π/2, 0)` (g(q*) = 0), ZOH at `H`.
const H: f64 = 0.01;

fn upright() -> (Arm, Vector2<f64>, Discrete<f64, 2, 4>) {
    let robot = arm();
    let up = Vector2::new(FRAC_PI_2, 0.0);
    let zero = Vector2::zeros();
    assert!(robot.gravity(&up).amax() < 1e-12);
    let sys = linearize::<f64, 2, 4, _>(&robot, &up, &zero, &zero).zoh(H);
    (robot, up, sys)
}

#[test]
fn lqr_solves_the_riccati_equation_and_stabilises_the_linearisation() {
    let (_, _, sys) = upright();
    let (q, r) = (
        SMatrix::<f64, 4, 4>::identity() * 10.0,
        SMatrix::<f64, 2, 2>::identity(),
    );
    let sol = lqr(&sys, &q, &r).unwrap();
    // DARE residual: P = Q + Aᵀ P A − Aᵀ P B K.
    let (a, b, p) = (sys.a, sys.b, sol.p);
    let residual = q + a.transpose() * p * a - a.transpose() * p * b * sol.k - p;
    assert!(residual.amax() < 1e-8 * p.amax(), "{residual}");
    // The open loop is unstable upright, the closed loop inside the unit circle.
    let open = a
        .complex_eigenvalues()
        .iter()
        .map(|e| e.norm())
        .fold(0.0, f64::max);
    let closed = (a - b * sol.k)
        .complex_eigenvalues()
        .iter()
        .map(|e| e.norm())
        .fold(0.0, f64::max);
    assert!(open > 1.01 && closed < 1.0, "open {open}, closed {closed}");
}

fn spectral_radius(m: &SMatrix<f64, 4, 4>) -> f64 {
    m.complex_eigenvalues()
        .iter()
        .map(|e| e.norm())
        .fold(0.0, f64::max)
}

/// `max |Q + AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA − P|` relative to `max |P|`, computed here from `P`
/// alone (not from the solver's `K`).
fn dare_residual(
    sys: &Discrete<f64, 2, 4>,
    q: &SMatrix<f64, 4, 4>,
    r: &SMatrix<f64, 2, 2>,
    p: &SMatrix<f64, 4, 4>,
) -> f64 {
    let (a, b) = (sys.a, sys.b);
    let s = (r + b.transpose() * p * b).try_inverse().unwrap();
    let res = q + a.transpose() * p * a - a.transpose() * p * b * s * b.transpose() * p * a - p;
    res.amax() / p.amax()
}

fn upright_at(h: f64) -> Discrete<f64, 2, 4> {
    let up = Vector2::new(FRAC_PI_2, 0.0);
    linearize::<f64, 2, 4, _>(&arm(), &up, &Vector2::zeros(), &Vector2::zeros()).zoh(h)
}

fn diagonal(d: [f64; 4]) -> SMatrix<f64, 4, 4> {
    SMatrix::from_diagonal(&SVector::from(d))
}

#[test]
fn lqr_without_state_cost_is_an_error_upright_and_zero_gain_for_a_stable_system() {
    // Upright, Q = 0: the unstable modes are not seen by the cost, so no stabilising
    // solution exists (K = 0 would leave ρ = 1.063).
    let sys = upright_at(H);
    let open = spectral_radius(&sys.a);
    let e = lqr(&sys, &SMatrix::zeros(), &SMatrix::identity()).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Control);
    let text = e.to_string();
    assert!(text.contains("not detectable"), "{text}");
    assert!(text.contains(&format!("{open:.6}")), "{open} in {text}");
    // Beside it: a stable system needs no feedback when nothing is weighted.
    let stable = Discrete {
        a: sys.a * (0.9 / open),
        b: sys.b,
    };
    let sol = lqr(&stable, &SMatrix::zeros(), &SMatrix::identity()).unwrap();
    assert_eq!((sol.k.amax(), sol.p.amax()), (0.0, 0.0));
    assert!((sol.spectral_radius - 0.9).abs() < 1e-12);
}

#[test]
fn lqr_converges_in_few_doublings_at_1_khz_with_a_small_residual() {
    let (q, r) = (diagonal([10.0; 4]), SMatrix::<f64, 2, 2>::identity());
    for h in [1e-3, H] {
        let sys = upright_at(h);
        let sol = lqr(&sys, &q, &r).unwrap();
        let res = dare_residual(&sys, &q, &r, &sol.p);
        let rho = spectral_radius(&(sys.a - sys.b * sol.k));
        eprintln!(
            "h = {h}: {} doublings, DARE residual {res:.1e} (reported {:.1e}), ρ(A − BK) = {rho:.6}",
            sol.iterations, sol.residual
        );
        // Riccati iteration took 4 410 steps at 1 ms; each doubling squares the horizon.
        assert!(sol.iterations <= 20, "{}", sol.iterations);
        assert!(
            res < 1e-12 && sol.residual < 1e-12,
            "{res} {}",
            sol.residual
        );
        assert!(rho < 1.0 && (rho - sol.spectral_radius).abs() < 1e-12);
        // P is symmetric positive definite (Q ≻ 0).
        assert!((sol.p - sol.p.transpose()).amax() < 1e-12 * sol.p.amax());
        assert!(sol.p.symmetric_eigenvalues().min() > 0.0);
    }
}

#[test]
fn lqr_with_a_tiny_cost_on_one_angle_is_detectable_and_stabilises() {
    // Q = diag(1e-4, 0, 0, 0) sees every mode of the coupled arm through the shoulder angle
    // (the PBH test passes), so the stabilising solution exists: the unstable modes are
    // mirrored inside the unit circle (|λ| → 1/|λ|, the minimum-energy stabilisation).
    let r = SMatrix::<f64, 2, 2>::identity();
    for h in [1e-3, H] {
        let sys = upright_at(h);
        let q = diagonal([1e-4, 0.0, 0.0, 0.0]);
        let sol = lqr(&sys, &q, &r).unwrap();
        let res = dare_residual(&sys, &q, &r, &sol.p);
        let mirrored = sys
            .a
            .complex_eigenvalues()
            .iter()
            .map(|e| e.norm())
            .filter(|&n| n > 1.0)
            .map(|n| 1.0 / n)
            .fold(0.0, f64::max);
        eprintln!(
            "h = {h}: ρ = {:.6} (largest mirrored mode {mirrored:.6}), residual {res:.1e}",
            sol.spectral_radius
        );
        assert!(
            sol.spectral_radius < 1.0 && res < 1e-10,
            "{} {res}",
            sol.spectral_radius
        );
        assert!(sol.spectral_radius >= mirrored - 1e-6);
    }
}

#[test]
fn lqr_errors_name_what_is_wrong() {
    let sys = upright_at(H);
    let (q, r) = (
        SMatrix::<f64, 4, 4>::identity(),
        SMatrix::<f64, 2, 2>::identity(),
    );
    let err = |sys: &Discrete<f64, 2, 4>, q: &SMatrix<f64, 4, 4>, r: &SMatrix<f64, 2, 2>| {
        let e = lqr(sys, q, r).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::Control);
        e.to_string()
    };
    // No input reaches anything: not stabilisable, naming the largest unstable mode.
    let mut dead = sys;
    dead.b = SMatrix::zeros();
    let text = err(&dead, &q, &r);
    assert!(
        text.contains("not stabilisable")
            && text.contains(&format!("{:.6}", spectral_radius(&sys.a))),
        "{text}"
    );
    // Inputs that reach only a stable mode of a decoupled system.
    let mut split = Discrete::<f64, 2, 4> {
        a: SMatrix::from_diagonal(&SVector::from([1.2, 0.5, 0.8, 0.3])),
        b: SMatrix::zeros(),
    };
    split.b[(1, 0)] = 1.0;
    split.b[(2, 1)] = 1.0;
    assert!(err(&split, &q, &r).contains("λ = 1.200000"));
    split.b[(0, 0)] = 1.0;
    assert!(lqr(&split, &q, &r).unwrap().spectral_radius < 1.0);
    // The costs.
    let mut asym = q;
    asym[(0, 1)] = 0.5;
    assert!(err(&sys, &asym, &r).contains("Q is not symmetric"));
    assert!(err(&sys, &diagonal([1.0, -1e-3, 1.0, 1.0]), &r)
        .contains("Q is not positive semi-definite"));
    assert!(err(&sys, &q, &-r).contains("R is not positive definite"));
    assert!(err(&sys, &q, &SMatrix::zeros()).contains("R is not positive definite"));
    let mut r_asym = r;
    r_asym[(1, 0)] = 0.1;
    assert!(err(&sys, &q, &r_asym).contains("R is not symmetric"));
    let mut nan = q;
    nan[(2, 2)] = f64::NAN;
    assert!(err(&sys, &nan, &r).contains("Q[(2, 2)] = NaN is not finite"));
    let mut bad = sys;
    bad.a[(0, 0)] = f64::INFINITY;
    assert!(err(&bad, &q, &r).contains("linearisation is not finite"));
}

#[test]
fn doubling_agrees_with_the_steady_state_of_a_long_finite_horizon() {
    let sys = upright_at(H);
    let (q, r) = (
        diagonal([50.0, 50.0, 1.0, 1.0]),
        SMatrix::<f64, 2, 2>::identity() * 0.5,
    );
    let sol = lqr(&sys, &q, &r).unwrap();
    for terminal in [SMatrix::zeros(), q * 100.0] {
        let mut gains = vec![SMatrix::<f64, 2, 4>::zeros(); 2000];
        let p0 = finite_horizon_lqr(&sys, &q, &r, &terminal, &mut gains).unwrap();
        let (dp, dk) = (
            (p0 - sol.p).amax() / sol.p.amax(),
            (gains[0] - sol.k).amax() / sol.k.amax(),
        );
        eprintln!("finite horizon of 2000 steps vs doubling: P {dp:.1e}, K {dk:.1e}");
        assert!(dp < 1e-10 && dk < 1e-10, "{dp} {dk}");
        // Near the end the gains feel the terminal cost; the last is (R + BᵀQ_fB)⁻¹BᵀQ_fA.
        let last = (r + sys.b.transpose() * terminal * sys.b)
            .try_inverse()
            .unwrap()
            * sys.b.transpose()
            * terminal
            * sys.a;
        assert!((gains[1999] - last).amax() < 1e-12 * last.amax().max(1.0));
    }
    // The time-varying recursion over copies of one system is the finite horizon.
    let mut a = vec![SMatrix::<f64, 2, 4>::zeros(); 50];
    let mut b = a.clone();
    let pa = finite_horizon_lqr(&sys, &q, &r, &q, &mut a).unwrap();
    let pb = time_varying_lqr(&vec![sys; 50], &q, &r, &q, &mut b).unwrap();
    assert_eq!((pa, &a), (pb, &b));
    assert!(time_varying_lqr(&vec![sys; 49], &q, &r, &q, &mut b)
        .unwrap_err()
        .to_string()
        .contains("49 linearisations but 50 gains"));
    assert!(finite_horizon_lqr(&sys, &q, &r, &-q, &mut b)
        .unwrap_err()
        .to_string()
        .contains("terminal cost is not positive semi-definite"));
}

/// The cost `Σ δxᵀQδx + δuᵀRδu + δx_Nᵀ Q_f δx_N` of the linear time-varying closed loop
/// `δu_k = −K_k δx_k` from `x0`.
fn closed_loop_cost(
    systems: &[Discrete<f64, 2, 4>],
    gains: &[SMatrix<f64, 2, 4>],
    costs: (
        &SMatrix<f64, 4, 4>,
        &SMatrix<f64, 2, 2>,
        &SMatrix<f64, 4, 4>,
    ),
    x0: SVector<f64, 4>,
) -> f64 {
    let (q, r, terminal) = costs;
    let mut x = x0;
    let mut cost = 0.0;
    for (sys, k) in systems.iter().zip(gains) {
        let u = -k * x;
        cost += (x.transpose() * q * x)[0] + (u.transpose() * r * u)[0];
        x = sys.a * x + sys.b * u;
    }
    cost + (x.transpose() * terminal * x)[0]
}

#[test]
fn time_varying_gains_are_optimal_and_p0_is_their_cost() {
    let robot = arm();
    let mut rng = Rng::new(44);
    let points: Vec<_> = (0..40).map(|_| random_point(&mut rng)).collect();
    let systems: Vec<Discrete<f64, 2, 4>> = linearize_along::<f64, 2, 4, _>(&robot, &points)
        .iter()
        .map(|c| c.zoh(H))
        .collect();
    let (q, r, terminal) = (
        diagonal([5.0, 3.0, 0.5, 0.2]),
        SMatrix::<f64, 2, 2>::new(1.0, 0.2, 0.2, 0.5),
        diagonal([20.0; 4]),
    );
    let mut gains = vec![SMatrix::zeros(); systems.len()];
    let p0 = time_varying_lqr(&systems, &q, &r, &terminal, &mut gains).unwrap();
    for _ in 0..5 {
        let x0 = SVector::<f64, 4>::from_fn(|_, _| rng.normal());
        let cost = closed_loop_cost(&systems, &gains, (&q, &r, &terminal), x0);
        let predicted = (x0.transpose() * p0 * x0)[0];
        assert!(
            (cost - predicted).abs() < 1e-10 * predicted,
            "{cost} vs {predicted}"
        );
        // Any change of any one gain costs more (the gains minimise the quadratic cost).
        for k in [0, 17, 39] {
            let mut other = gains.clone();
            other[k] += SMatrix::from_fn(|_, _| 0.05 * rng.normal());
            assert!(closed_loop_cost(&systems, &other, (&q, &r, &terminal), x0) > cost);
        }
    }
}

#[test]
fn lqr_stabilises_the_nonlinear_arm_upright_from_an_offset() {
    let (robot, up, sys) = upright();
    let q = SMatrix::<f64, 4, 4>::from_diagonal(&SVector::from([50.0, 50.0, 1.0, 1.0]));
    let sol = lqr(&sys, &q, &SMatrix::identity()).unwrap();
    let mut ctrl = Lqr::<2, 4>::new(sol.k, robot.gravity(&up));
    let reference = JointReference::hold(up);
    let offset = up + Vector2::new(0.15, -0.2);
    let sim = Simulator::new(robot, 1e-3).with_control_period(H);
    let rec = sim
        .run(&mut ctrl, |_| reference, &offset, &Vector2::zeros(), 4.0)
        .unwrap();
    assert!(rec.final_error(0..2) < 1e-4, "{}", rec.final_error(0..2));
    // Without feedback the arm falls.
    let mut hold = Lqr::<2, 4>::new(SMatrix::zeros(), Vector2::zeros());
    let (robot, ..) = upright();
    let fall = Simulator::new(robot, 1e-3)
        .run(&mut hold, |_| reference, &offset, &Vector2::zeros(), 2.0)
        .unwrap();
    assert!(fall.final_error(0..2) > 0.5);
}

/// The swing-up of the 2R arm: hanging (shoulder −π/2, elbow bent 0.6 rad) to upright in
/// `SWING` seconds along a quintic, then held upright for `HOLD` seconds.
const SWING: f64 = 2.0;
const HOLD: f64 = 1.0;
/// The knot (control) period of the time-varying LQR: 1 kHz.
const KNOT: f64 = 1e-3;

/// The cost `Σ_{k<K} δxₖᵀQδxₖ + δuₖᵀRδuₖ + δx_Kᵀ P δx_K` of a simulated run about the nominal
/// `points` (its samples are the knots).
fn run_cost(
    rec: &dynctl_runtime::Record<2>,
    points: &[(Vector2<f64>, Vector2<f64>, Vector2<f64>)],
    (q, r, p): (
        &SMatrix<f64, 4, 4>,
        &SMatrix<f64, 2, 2>,
        &SMatrix<f64, 4, 4>,
    ),
) -> f64 {
    let dx = |k: usize| state::<f64, 2, 4>(&(rec.q[k] - points[k].0), &(rec.qd[k] - points[k].1));
    let last = points.len() - 1;
    let stages: f64 = (0..last)
        .map(|k| {
            let du = rec.tau[k] - points[k].2;
            (dx(k).transpose() * q * dx(k))[0] + (du.transpose() * r * du)[0]
        })
        .sum();
    stages + (dx(last).transpose() * p * dx(last))[0]
}

#[test]
fn time_varying_lqr_tracks_a_swing_up_at_its_predicted_cost_where_open_loop_falls() {
    let robot = arm();
    let up = Vector2::new(FRAC_PI_2, 0.0);
    let swing = Polynomial::quintic(
        &JointReference::hold(Vector2::new(-FRAC_PI_2, 0.6)),
        &JointReference::hold(up),
        SWING,
    )
    .unwrap();
    let knots = ((SWING + HOLD) / KNOT).round() as usize + 1;
    // The nominal (q, q̇, τ) at every knot: τ by inverse dynamics (the arm is fully actuated).
    let points: Vec<_> = (0..knots)
        .map(|k| {
            let r = swing.sample(k as f64 * KNOT);
            (r.pos, r.vel, robot.inverse_dynamics(&r.pos, &r.vel, &r.acc))
        })
        .collect();
    let (q, r) = (
        diagonal([100.0, 100.0, 1.0, 1.0]),
        SMatrix::<f64, 2, 2>::identity(),
    );
    // Terminal cost: the infinite-horizon solution upright, where the motion ends (so the
    // cost-to-go stays P∞ along the hold and the last gains are the upright LQR's).
    let upright = lqr(&upright_at(KNOT), &q, &r).unwrap();
    let systems: Vec<Discrete<f64, 2, 4>> = linearize_along::<f64, 2, 4, _>(&robot, &points)
        .iter()
        .map(|c| c.zoh(KNOT))
        .collect();
    let mut gains = vec![SMatrix::zeros(); knots];
    let p0 = time_varying_lqr(&systems, &q, &r, &upright.p, &mut gains).unwrap();
    let mut law = TimeVaryingLqr::<2, 4>::along(&robot, &points, KNOT, &q, &r, &upright.p).unwrap();
    assert_eq!(law.gains(), &gains[..]);
    assert!((gains[knots - 1] - upright.k).amax() < 1e-9 * upright.k.amax());
    let efforts: Vec<_> = points.iter().map(|p| p.2).collect();
    let offset = Vector2::new(0.05, -0.05);
    let start = swing.sample(0.0).pos + offset;
    let sim = Simulator::new(robot.clone(), KNOT);
    let run = |law: &mut TimeVaryingLqr<2, 4>| {
        sim.run(
            law,
            |t| swing.sample(t),
            &start,
            &Vector2::zeros(),
            SWING + HOLD,
        )
        .unwrap()
    };
    let rec = run(&mut law);
    assert_eq!(rec.len(), knots);
    // The realised cost on the nonlinear arm is the linear prediction δx₀ᵀ P₀ δx₀.
    let costs = (&q, &r, &upright.p);
    let dx0 = state::<f64, 2, 4>(&offset, &Vector2::zeros());
    let (cost, predicted) = (
        run_cost(&rec, &points, costs),
        (dx0.transpose() * p0 * dx0)[0],
    );
    // The same nominal efforts without feedback, and with the upright gain all along.
    let fall = run(
        &mut TimeVaryingLqr::new(vec![SMatrix::zeros(); knots], efforts.clone(), KNOT).unwrap(),
    );
    let fixed = run(&mut TimeVaryingLqr::new(vec![upright.k; knots], efforts, KNOT).unwrap());
    let fixed_cost = run_cost(&fixed, &points, costs);
    eprintln!(
        "TV-LQR: cost {cost:.6} (predicted {predicted:.6}), error after 0.5 s {:.2e}, final {:.2e} rad; \
         upright gain throughout: cost {fixed_cost:.6}; open loop: final {:.3} rad",
        rec.max_error_after(0.5, 0..2),
        rec.final_error(0..2),
        fall.final_error(0..2)
    );
    assert!(
        (cost / predicted - 1.0).abs() < 0.02,
        "{cost} vs {predicted}"
    );
    assert!(fixed_cost > 1.5 * cost, "{fixed_cost} vs {cost}");
    assert!(rec.max_error_after(0.5, 0..2) < 0.2 * offset.norm());
    assert!(rec.final_error(0..2) < 1e-4, "{}", rec.final_error(0..2));
    assert!(fall.final_error(0..2) > 0.5, "{}", fall.final_error(0..2));
    // The law's errors: mismatched lengths, a bad step, a non-finite gain.
    let zero = || vec![SMatrix::<f64, 2, 4>::zeros()];
    assert!(TimeVaryingLqr::<2, 4>::new(vec![SMatrix::zeros(); 2], vec![up], KNOT).is_err());
    assert!(TimeVaryingLqr::<2, 4>::new(zero(), vec![up], 0.0).is_err());
    let e =
        TimeVaryingLqr::<2, 4>::new(zero(), vec![Vector2::new(f64::NAN, 0.0)], KNOT).unwrap_err();
    assert!(e.to_string().contains("knot 0"), "{e}");
}
