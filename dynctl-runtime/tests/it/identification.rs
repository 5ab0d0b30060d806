//! Identification: excitation within limits, the zero-phase differentiator, least squares
//! that recover the base parameters from noise-free data and whose standard deviations
//! shrink with more samples, and the CSV format.

use crate::control_support;

use control_support::{arm6, planar_2r, Rng};
use dynctl_runtime::friction::Coulomb;
use dynctl_runtime::identification::{
    excitation_condition, identify, optimise_excitation, parse_samples, samples_to_csv,
    Butterworth, ExcitationLimits, FourierTrajectory, IdentificationOptions, Samples,
    SavitzkyGolay,
};
use dynctl_runtime::nalgebra::{SVector, Vector1};
use dynctl_runtime::{Actuator, BaseRegressorModel, ErrorKind, GenericBaseModel, GenericModel};
use dynctl_runtime::{Model, RobotModel};

fn with_friction(mut m: Model) -> Model {
    for (i, j) in m.joints.iter_mut().enumerate() {
        let k = i as f64;
        j.actuator = Actuator {
            armature: 0.0,
            viscous: 0.5 + 0.1 * k,
            coulomb: 0.3 + 0.05 * k,
            offset: 0.1 - 0.04 * k,
        };
    }
    m
}

fn robot_6() -> GenericBaseModel<6, 36> {
    GenericModel::new(with_friction(arm6()), Some("tool"))
        .unwrap()
        .with_base_parameters::<36>()
        .unwrap()
}

fn robot_2r() -> GenericBaseModel<2, 6> {
    GenericModel::new(with_friction(planar_2r()), Some("tip"))
        .unwrap()
        .with_base_parameters::<6>()
        .unwrap()
}

fn limits<const N: usize>() -> ExcitationLimits<N> {
    ExcitationLimits::new(
        SVector::repeat(-1.2),
        SVector::repeat(1.0),
        SVector::repeat(1.5),
        SVector::repeat(4.0),
    )
    .unwrap()
}

/// The friction effort of `model`'s actuators with `sign`.
fn friction_of<const N: usize, const B: usize>(
    model: &GenericBaseModel<N, B>,
    qd: &SVector<f64, N>,
) -> SVector<f64, N> {
    let a: [Actuator; N] = core::array::from_fn(|i| model.model().joints[i].actuator);
    dynctl_runtime::friction::effort(&a, qd, Coulomb::Sign)
}

/// Samples of `traj` every `h` seconds for `n` samples: exact `q, q̇` (and `q̈` when
/// `measured`), `τ = ID + τ_f` plus Gaussian noise of `noise` N·m.
fn record<const N: usize, const B: usize>(
    model: &GenericBaseModel<N, B>,
    traj: &FourierTrajectory<N>,
    h: f64,
    n: usize,
    measured: bool,
    noise: f64,
    rng: &mut Rng,
) -> Samples<N> {
    let mut s = Samples::default();
    let mut acc = Vec::new();
    for k in 0..n {
        let t = k as f64 * h;
        let r = traj.sample(t);
        let tau = model.inverse_dynamics(&r.pos, &r.vel, &r.acc) + friction_of(model, &r.vel);
        s.t.push(t);
        s.q.push(r.pos);
        s.qd.push(r.vel);
        acc.push(r.acc);
        s.tau
            .push(tau + SVector::from_fn(|_, _| noise * rng.normal()));
    }
    if measured {
        s.qdd = Some(acc);
    }
    s
}

fn excitation<const N: usize>(seed: u64) -> FourierTrajectory<N> {
    FourierTrajectory::random(&limits(), 2.0 * std::f64::consts::PI / 10.0, 5, seed).unwrap()
}

#[test]
fn noise_free_data_recover_the_base_parameters_and_friction() {
    let model = robot_6();
    let traj = excitation::<6>(1);
    let s = record(&model, &traj, 0.01, 1000, true, 0.0, &mut Rng::new(1));
    let opts = IdentificationOptions::default();
    let id = identify(&model, &s, &opts).unwrap();
    let truth = model.base_parameters();
    let rel = (id.base - truth).norm() / truth.norm();
    let fr_err = (0..6)
        .map(|i| {
            let a = model.model().joints[i].actuator;
            let f = id.friction[i];
            (f[0] - a.viscous).abs() + (f[1] - a.coulomb).abs() + (f[2] - a.offset).abs()
        })
        .fold(0.0, f64::max);
    eprintln!(
        "6-DoF, exact q̈: ‖π̂_b − π_b‖/‖π_b‖ = {rel:.2e}, friction error {fr_err:.2e}, cond {:.3e}",
        id.condition
    );
    assert!(rel < 1e-9 && fr_err < 1e-9, "{rel} {fr_err}");
    // With q̈ from the differentiator instead: its O((mωh)²) gain error on the fastest
    // harmonic (5 ω_f) bounds what is left.
    let mut s = s;
    s.qdd = None;
    let id = identify(&model, &s, &opts).unwrap();
    let rel = (id.base - truth).norm() / truth.norm();
    let w = 5.0 * traj.omega;
    let gain_error = 1.0 - opts.filter.gain(w, 0.01) / w;
    eprintln!("filtered q̈: relative error {rel:.2e} (filter gain error at 5 ω_f {gain_error:.2e})");
    assert!(rel < 10.0 * gain_error, "{rel}");
    assert_eq!(id.samples, 1000 - 2 * opts.filter.half_width());
}

#[test]
fn standard_deviations_shrink_with_more_samples_and_cover_the_error() {
    let model = robot_2r();
    let traj = excitation::<2>(7);
    let opts = IdentificationOptions::default();
    let truth = model.base_parameters();
    let mut stds = Vec::new();
    let noise = 0.05;
    for n in [2000, 8000] {
        let s = record(
            &model,
            &traj,
            0.005,
            n,
            true,
            noise,
            &mut Rng::new(n as u64),
        );
        let id = identify(&model, &s, &opts).unwrap();
        let z = (id.base - truth).component_div(&id.base_std);
        eprintln!(
            "{n} samples: σ {:.3e}, |π̂ − π|/σ max {:.2}, residual σ {:?}",
            id.base_std.transpose(),
            z.amax(),
            id.residual_std.transpose()
        );
        // The estimate is within a few of its own standard deviations, and the residual is
        // the noise.
        assert!(z.amax() < 4.5, "{z:?}");
        for i in 0..2 {
            assert!((id.residual_std[i] / noise - 1.0).abs() < 0.1);
        }
        stds.push(id.base_std);
    }
    // Four times the samples: σ halves (1/√n).
    let ratio = stds[0].component_div(&stds[1]);
    eprintln!("σ(2000)/σ(8000) = {ratio:?}");
    assert!(ratio.iter().all(|r| (1.7..2.3).contains(r)), "{ratio:?}");
}

#[test]
fn differentiator_has_zero_phase_and_its_predicted_gain_on_a_sinusoid() {
    let f = SavitzkyGolay::new(8).unwrap();
    let (h, w) = (1e-3, 2.0 * std::f64::consts::PI * 3.0);
    let x: Vec<Vector1<f64>> = (0..2000)
        .map(|k| Vector1::new((w * k as f64 * h).sin()))
        .collect();
    let d = f.differentiate(&x, h);
    // Fit d ≈ A cos(ωt) + B sin(ωt) on the output's times (t = (k + m) h).
    let (mut cc, mut ss, mut cs, mut dc, mut ds) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (k, v) in d.iter().enumerate() {
        let t = (k + 8) as f64 * h;
        let (s, c) = (w * t).sin_cos();
        (cc, ss, cs) = (cc + c * c, ss + s * s, cs + c * s);
        (dc, ds) = (dc + v[0] * c, ds + v[0] * s);
    }
    let det = cc * ss - cs * cs;
    let a = (dc * ss - ds * cs) / det;
    let b = (ds * cc - dc * cs) / det;
    let gain = f.gain(w, h);
    eprintln!("amplitude {a:.9} (ω {w:.9}, predicted {gain:.9}), quadrature {b:.2e}");
    // Zero phase: no sine (lag) component; the amplitude is the predicted gain G(ω), whose
    // shortfall is (ωh)²(3m² + 3m − 1)/30 to leading order (2.5e-3 here).
    assert!(b.abs() < 1e-9 * w, "phase component {b}");
    assert!((a - gain).abs() < 1e-9 * w);
    let x = w * h;
    let leading = x * x * (3.0 * 64.0 + 3.0 * 8.0 - 1.0) / 30.0;
    assert!(
        ((1.0 - gain / w) - leading).abs() < 1e-2 * leading,
        "{} vs {leading}",
        1.0 - gain / w
    );
    // Exact on a parabola; too few samples give none; a zero half-width is an error.
    let p: Vec<Vector1<f64>> = (0..30)
        .map(|k| Vector1::new(3.0 * (k as f64 * 0.1).powi(2) - k as f64))
        .collect();
    let dp = f.differentiate(&p, 0.1);
    for (k, v) in dp.iter().enumerate() {
        let t = (k + 8) as f64 * 0.1;
        assert!((v[0] - (6.0 * t - 10.0)).abs() < 1e-12);
    }
    assert!(f.differentiate(&p[..16], 0.1).is_empty());
    assert!(SavitzkyGolay::new(0).is_err());
}

#[test]
fn excitation_stays_within_its_limits_and_the_optimiser_lowers_the_condition() {
    let model = robot_2r();
    let lim = limits::<2>();
    let start = excitation::<2>(3);
    assert!(start.within(&lim));
    // Densely sampled, the motion respects every limit (the bounds are conservative).
    for k in 0..10_000 {
        let r = start.sample(k as f64 * start.period() / 10_000.0);
        for i in 0..2 {
            assert!(r.pos[i] >= lim.lower[i] && r.pos[i] <= lim.upper[i]);
            assert!(r.vel[i].abs() <= lim.velocity[i] && r.acc[i].abs() <= lim.acceleration[i]);
        }
    }
    // Some limit is met exactly by the bound of each joint (the motion is as large as allowed).
    let (p, v, a) = start.bounds();
    for i in 0..2 {
        let tight = [p[i] / 1.1, v[i] / 1.5, a[i] / 4.0];
        assert!(tight.iter().any(|x| (x - 1.0).abs() < 1e-12), "{tight:?}");
    }
    let c0 = excitation_condition::<_, 2, 6>(&model, &start, 100);
    let (best, c1) = optimise_excitation::<_, 2, 6>(&model, start, &lim, 100, 60, 9);
    eprintln!("condition number: random {c0:.3e}, optimised {c1:.3e}");
    assert!(c1 < 0.8 * c0 && best.within(&lim));
    assert_eq!(c1, excitation_condition::<_, 2, 6>(&model, &best, 100));
    assert!(ExcitationLimits::<1>::new(
        Vector1::new(1.0),
        Vector1::new(0.0),
        Vector1::new(1.0),
        Vector1::new(1.0)
    )
    .is_err());
}

#[test]
fn bad_samples_are_errors() {
    let model = robot_2r();
    let traj = excitation::<2>(5);
    let opts = IdentificationOptions::default();
    let mut rng = Rng::new(3);
    // Non-uniform times when q̈ must be filtered.
    let mut s = record(&model, &traj, 0.01, 200, false, 0.0, &mut rng);
    s.t[50] += 0.003;
    let e = identify(&model, &s, &opts).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Identification);
    assert!(e.to_string().contains("sample 50 at t = 0.503 s"), "{e}");
    // Too few samples.
    let s = record(&model, &traj, 0.01, 3, true, 0.0, &mut rng);
    assert!(identify(&model, &s, &opts)
        .unwrap_err()
        .to_string()
        .contains("equations"));
    // A joint that does not move excites nothing of it.
    let mut still = traj.clone();
    still.a[1].iter_mut().for_each(|x| *x = 0.0);
    still.b[1].iter_mut().for_each(|x| *x = 0.0);
    let s = record(&model, &still, 0.01, 300, true, 0.0, &mut rng);
    let e = identify(&model, &s, &opts).unwrap_err();
    assert!(e.to_string().contains("do not excite"), "{e}");
    // Lengths that disagree.
    let mut s = record(&model, &traj, 0.01, 100, true, 0.0, &mut rng);
    s.tau.pop();
    assert!(identify(&model, &s, &opts).is_err());
}

#[test]
fn csv_round_trip_and_errors_with_line_and_column() {
    let model = robot_2r();
    let names = model.joint_names();
    let traj = excitation::<2>(2);
    let mut rng = Rng::new(4);
    for measured in [true, false] {
        let s = record(&model, &traj, 0.01, 50, measured, 0.01, &mut rng);
        let text = samples_to_csv(&s, &names);
        assert_eq!(parse_samples(&text, &names).unwrap(), s);
    }
    let (a, b) = (names[0], names[1]);
    let header = format!("t,q_{a},q_{b},qd_{a},qd_{b},tau_{a},tau_{b}");
    let ok = format!("# a log\n{header}\n\n0,1,2,3,4,5,6\n0.1,1,2,3,4,5,6\n");
    let s = parse_samples(&ok, &names).unwrap();
    assert_eq!((s.len(), s.qd[1][1], s.qdd.is_none()), (2, 4.0, true));
    // Columns in another order map by name.
    let swapped = format!("tau_{b},tau_{a},qd_{b},qd_{a},q_{b},q_{a},t\n6,5,4,3,2,1,0\n");
    assert_eq!(
        parse_samples(&swapped, &names).unwrap().slice(0..1),
        s.slice(0..1)
    );
    let err = |text: &str| parse_samples(text, &names).unwrap_err().to_string();
    assert_eq!(
        err(&format!("{header}\n0,1,2,3,4,5,6\n0.1,1,2,x3,4,5,6\n")),
        format!("line 3, column 4 (`qd_{a}`): `x3` is not a number")
    );
    assert_eq!(
        err(&format!("{header}\n0,1,2,3,4,5,inf\n")),
        format!("line 2, column 7 (`tau_{b}`): `inf` is not a finite number")
    );
    assert_eq!(
        err(&format!("{header}\n0,1,2,3,4,5\n")),
        "line 2: 6 fields, the header has 7"
    );
    assert_eq!(
        err(&format!("{header}\n0.1,1,2,3,4,5,6\n0.1,1,2,3,4,5,6\n")),
        "line 3, column 1 (`t`): time 0.1 does not follow 0.1"
    );
    assert!(err(&format!("t,q_{a},q_{b},qd_{a},qd_{b},tau_{a}\n"))
        .contains(&format!("no column `tau_{b}`")));
    assert!(err(&format!("{header},qdd_{a}\n")).contains("all or none"));
    assert!(
        err(&format!("{header},torque\n")).starts_with("line 1, column 8: unknown column `torque`")
    );
    assert!(err(&format!("{header},q_{a}\n")).contains("duplicate column"));
    assert_eq!(err(""), "the CSV has no header line");
}

/// Gaussian noise of `sq` rad on the positions and `sqd` rad/s on the velocities of `s`.
fn with_state_noise<const N: usize>(
    mut s: Samples<N>,
    sq: f64,
    sqd: f64,
    rng: &mut Rng,
) -> Samples<N> {
    for (q, qd) in s.q.iter_mut().zip(s.qd.iter_mut()) {
        *q += SVector::from_fn(|_, _| sq * rng.normal());
        *qd += SVector::from_fn(|_, _| sqd * rng.normal());
    }
    s
}

/// The processing of a 1 kHz log: a 10 Hz order-4 zero-phase low-pass (the excitation's
/// highest harmonic is 0.5 Hz), q̈ over 2·20 + 1 samples, decimation by 10.
fn processed() -> IdentificationOptions {
    IdentificationOptions {
        low_pass: Some(Butterworth::new(4, 10.0).unwrap()),
        filter: SavitzkyGolay::new(20).unwrap(),
        decimation: 10,
        ..IdentificationOptions::default()
    }
}

#[test]
fn butterworth_is_zero_phase_with_its_predicted_gain_and_noise_gain() {
    let h = 1e-3;
    for order in 1..=5 {
        let f = Butterworth::new(order, 20.0).unwrap();
        for hz in [1.0, 10.0, 20.0, 45.0] {
            let w = 2.0 * std::f64::consts::PI * hz;
            let x: Vec<f64> = (0..4000).map(|k| (w * k as f64 * h).sin()).collect();
            let y = f.filter(&x, h).unwrap();
            // Fit y ≈ a sin + b cos away from the ends: a is the gain, b the phase.
            let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for (k, v) in y.iter().enumerate().take(3000).skip(1000) {
                let (s, c) = (w * k as f64 * h).sin_cos();
                (ss, sc, cc) = (ss + s * s, sc + s * c, cc + c * c);
                (ys, yc) = (ys + v * s, yc + v * c);
            }
            let det = ss * cc - sc * sc;
            let (a, b) = ((ys * cc - yc * sc) / det, (yc * ss - ys * sc) / det);
            let gain = f.gain(hz, h);
            assert!(
                (a - gain).abs() < 1e-9 && b.abs() < 1e-9,
                "order {order}, {hz} Hz: {a} {b} vs {gain}"
            );
        }
        assert!((f.gain(20.0, h) - 0.5).abs() < 1e-12);
        // Filtered white noise: its variance over the noise's is the noise gain.
        let mut rng = Rng::new(order as u64);
        let noise: Vec<f64> = (0..200_000).map(|_| rng.normal()).collect();
        let y = f.filter(&noise, h).unwrap();
        let variance = y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64;
        let gain = f.noise_gain(h).unwrap();
        assert!(
            (variance / gain - 1.0).abs() < 0.05,
            "order {order}: {variance} vs {gain}"
        );
    }
    for (order, cutoff) in [(0, 10.0), (9, 10.0), (2, 0.0), (2, f64::NAN)] {
        assert!(Butterworth::new(order, cutoff).is_err());
    }
    let e = Butterworth::new(2, 600.0)
        .unwrap()
        .filter(&[0.0; 10], h)
        .unwrap_err();
    assert!(e.to_string().contains("Nyquist"), "{e}");
}

#[test]
fn jittered_timestamps_are_accepted_and_a_gap_is_refused() {
    let model = robot_2r();
    let traj = excitation::<2>(21);
    let mut rng = Rng::new(22);
    let s = record(&model, &traj, 1e-3, 6000, false, 0.02, &mut rng);
    let opts = IdentificationOptions::default();
    let uniform = identify(&model, &s, &opts).unwrap();
    for jitter in [1e-6, 5e-5] {
        // Every timestamp off by up to ±jitter (1 µs, then 50 µs at 1 kHz).
        let mut j = s.clone();
        for t in j.t.iter_mut().skip(1) {
            *t += rng.uniform(-jitter, jitter);
        }
        let id = identify(&model, &j, &opts).unwrap();
        let shift = (id.base - uniform.base)
            .component_div(&uniform.base_std)
            .amax();
        eprintln!("jitter {jitter:e} s: estimate moved by {shift:.2e} σ");
        assert!(shift < 0.1, "{shift}");
        // The full processing (low-pass, decimation) takes it too.
        assert!(identify(&model, &j, &processed()).is_ok());
    }
    // Three missing samples: a gap, named.
    let mut gap = s.slice(0..s.len());
    gap.t.drain(500..503);
    gap.q.drain(500..503);
    gap.qd.drain(500..503);
    gap.tau.drain(500..503);
    let e = identify(&model, &gap, &opts).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Identification);
    assert!(
        e.to_string().contains("a gap of") && e.to_string().contains("before sample 500"),
        "{e}"
    );
    // Jitter beyond a tenth of a step is refused, naming the sample.
    let mut late = s.clone();
    late.t[700] += 2e-4;
    let e = identify(&model, &late, &opts).unwrap_err();
    assert!(
        e.to_string().contains("sample 700") && e.to_string().contains("off the uniform grid"),
        "{e}"
    );
    // With measured q̈ and no filtering, any increasing times are fine.
    let mut measured = record(&model, &traj, 1e-3, 600, true, 0.0, &mut rng);
    measured.t[300] += 4e-4;
    assert!(identify(&model, &measured, &opts).is_ok());
}

#[test]
fn processed_noisy_logs_give_estimates_within_their_stated_standard_deviations() {
    // Noise on q (1e-5 rad), q̇ (1e-3 rad/s) and τ (0.05 N·m) at 1 kHz, q̈ differentiated:
    // over seeded trials, the fraction of the 12 unknowns (base parameters and friction)
    // within 1 σ and 2 σ of the truth is the normal distribution's 68.3 % and 95.4 %.
    let model = robot_2r();
    let traj = excitation::<2>(31);
    let truth = model.base_parameters();
    let friction: Vec<[f64; 3]> = (0..2)
        .map(|i| {
            let a = model.model().joints[i].actuator;
            [a.viscous, a.coulomb, a.offset]
        })
        .collect();
    let opts = processed();
    let (mut inside1, mut inside2, mut total) = (0, 0, 0);
    let trials = 30;
    for trial in 0..trials {
        let mut rng = Rng::new(100 + trial);
        let s = record(&model, &traj, 1e-3, 10_000, false, 0.05, &mut rng);
        let s = with_state_noise(s, 1e-5, 1e-3, &mut rng);
        let id = identify(&model, &s, &opts).unwrap();
        let mut z: Vec<f64> = (0..6)
            .map(|b| (id.base[b] - truth[b]) / id.base_std[b])
            .collect();
        for (i, truth) in friction.iter().enumerate() {
            for (k, t) in truth.iter().enumerate() {
                z.push((id.friction[i][k] - t) / id.friction_std[i][k]);
            }
        }
        if trial == 0 {
            eprintln!("trial 0: {} samples used, z = {z:.2?}", id.samples);
        }
        inside1 += z.iter().filter(|z| z.abs() < 1.0).count();
        inside2 += z.iter().filter(|z| z.abs() < 2.0).count();
        total += z.len();
    }
    let (f1, f2) = (inside1 as f64 / total as f64, inside2 as f64 / total as f64);
    eprintln!(
        "{total} estimates: {:.1} % within 1 σ, {:.1} % within 2 σ",
        100.0 * f1,
        100.0 * f2
    );
    assert!((0.60..0.77).contains(&f1), "{f1}");
    assert!((0.92..0.985).contains(&f2), "{f2}");
}

/// The smallest pseudo-inertia eigenvalue of body parameters `p` (10 entries).
fn min_pseudo_eigenvalue(p: &[f64]) -> f64 {
    let [m, hx, hy, hz, xx, xy, yy, xz, yz, zz] = core::array::from_fn(|k| p[k]);
    let half = 0.5 * (xx + yy + zz);
    dynctl_runtime::nalgebra::Matrix4::new(
        half - xx,
        -xy,
        -xz,
        hx,
        -xy,
        half - yy,
        -yz,
        hy,
        -xz,
        -yz,
        half - zz,
        hz,
        hx,
        hy,
        hz,
        m,
    )
    .symmetric_eigenvalues()
    .min()
}

#[test]
fn physically_consistent_parameters_fit_consistent_data_and_repair_inconsistent_ones() {
    use dynctl_runtime::identification::{physically_consistent, ConsistencyOptions};
    use dynctl_runtime::RegressorModel;
    let model = robot_2r();
    let traj = excitation::<2>(11);
    let s = record(&model, &traj, 0.01, 1500, true, 0.02, &mut Rng::new(12));
    let mut id = identify(&model, &s, &IdentificationOptions::default()).unwrap();
    let truth: SVector<f64, 20> = RegressorModel::<2, 20>::parameters(&model);
    // A wrong prior (half the true parameters): the data decide what they can see.
    let prior: Vec<f64> = truth.iter().map(|x| 0.5 * x).collect();
    let opts = ConsistencyOptions::default();
    let c = physically_consistent(model.base(), &id, &prior, &opts).unwrap();
    let fit = (0..6)
        .map(|b| ((c.base[b] - id.base[b]) / id.base_std[b]).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "consistent data: {} iterations (converged {}), max |Kπ − π̂_b|/σ {fit:.2e}, min eig {:?}",
        c.iterations, c.converged, c.min_eigenvalues
    );
    // Consistent: every body's pseudo-inertia is PSD (checked independently here).
    for j in 0..2 {
        assert!(min_pseudo_eigenvalue(&c.parameters[10 * j..10 * j + 10]) >= -1e-12);
    }
    // The estimate is (to noise) consistent already, so the fit stays within its σ.
    assert!(fit < 0.5, "{fit}");
    assert!(c.converged);
    // An unphysical estimate: the second link's inertia about its axis, YY2, negative.
    let yy2 = model
        .base_parameter_names()
        .iter()
        .position(|n| n.starts_with("YY2"))
        .unwrap();
    id.base[yy2] = -0.05;
    let c = physically_consistent(model.base(), &id, &prior, &opts).unwrap();
    eprintln!(
        "YY2 = −0.05 repaired to {:.4e}, min eig {:?}",
        c.base[yy2], c.min_eigenvalues
    );
    for j in 0..2 {
        assert!(min_pseudo_eigenvalue(&c.parameters[10 * j..10 * j + 10]) >= -1e-12);
    }
    // YY2 (Σxx + Σzz of body 2) is repaired to a physical value: positive, and at least the
    // parallel-axis share MX2²/m2 of the result's own second body.
    assert!(c.converged, "{} iterations", c.iterations);
    let (m2, mx2) = (c.parameters[10], c.parameters[11]);
    assert!(c.base[yy2] > 0.0 && c.base[yy2] >= mx2 * mx2 / m2 - 1e-12);
    // Bad input is an error.
    assert!(physically_consistent(model.base(), &id, &prior[..10], &opts).is_err());
}
