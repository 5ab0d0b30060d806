//! Timing under limits: the trapezoidal profile's closed forms (area = distance, peak
//! velocity and acceleration at the limits, both regimes), the synchronised joint motion
//! that reaches a limit and exceeds none, minimum-time scaling that keeps every
//! limit and has one active almost everywhere (and agrees with the trapezoid on a line),
//! and the limit check that names the first violation.

use dynctl_runtime::nalgebra::{SVector, Vector3};
use dynctl_runtime::trajectory::{
    first_violation, JointBounds, JointPath, LimitKind, Lspb, MinimumTimeScaling, Trajectory,
    Trapezoidal,
};
use dynctl_test_rng::Rng;

/// Samples per profile for the numerical checks.
const SAMPLES: usize = 20_000;

#[test]
fn lspb_closed_forms() {
    let mut rng = Rng::new(7);
    let (mut trapezoids, mut triangles) = (0, 0);
    for _ in 0..40 {
        let (h, v, a) = (
            rng.uniform(0.01, 2.0),
            rng.uniform(0.2, 2.0),
            rng.uniform(0.5, 5.0),
        );
        let p = Lspb::new(h, v, a).unwrap();
        let big_t = p.duration();
        let dt = big_t / SAMPLES as f64;
        let (mut area, mut vmax, mut amax) = (0.0, 0.0f64, 0.0f64);
        for k in 0..SAMPLES {
            let (t0, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
            area += 0.5 * (p.sample(t0).1 + p.sample(t1).1) * dt;
            vmax = vmax.max(p.sample(t0).1);
            amax = amax.max(p.sample(t0).2.abs());
        }
        assert!((area - h).abs() < 1e-6 * h, "∫ṡ = {area} ≠ {h}");
        assert_eq!(p.position(big_t), h);
        assert_eq!(amax, a, "peak acceleration");
        if h * a >= v * v {
            trapezoids += 1;
            assert!((vmax - v).abs() < 1e-12, "peak velocity {vmax} ≠ limit {v}");
            assert!((big_t - (h / v + v / a)).abs() < 1e-12);
        } else {
            triangles += 1;
            assert!((p.peak_velocity() - (h * a).sqrt()).abs() < 1e-12 && vmax <= v);
            assert!((big_t - 2.0 * (h / a).sqrt()).abs() < 1e-12);
        }
    }
    assert!(
        trapezoids > 5 && triangles > 5,
        "{trapezoids} trapezoids, {triangles} triangles"
    );
}

#[test]
fn trapezoidal_motion_reaches_a_limit_and_exceeds_none() {
    let mut rng = Rng::new(11);
    for _ in 0..10 {
        let start = SVector::<f64, 3>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        let end = SVector::<f64, 3>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        let v = SVector::<f64, 3>::from_fn(|_, _| rng.uniform(0.5, 2.0));
        let a = SVector::<f64, 3>::from_fn(|_, _| rng.uniform(2.0, 8.0));
        let traj = Trapezoidal::new(&start, &end, &v, &a).unwrap();
        let dt = traj.duration() / SAMPLES as f64;
        let mut ratio = SVector::<f64, 3>::zeros();
        for k in 0..=SAMPLES {
            let r = traj.sample(k as f64 * dt);
            ratio = ratio.sup(
                &r.vel
                    .abs()
                    .component_div(&v)
                    .sup(&r.acc.abs().component_div(&a)),
            );
        }
        assert!(ratio.max() <= 1.0 + 1e-12, "a limit exceeded: {ratio:?}");
        assert!(
            (ratio.max() - 1.0).abs() < 1e-9,
            "no limit reached: {ratio:?}"
        );
        assert!((traj.sample(traj.duration()).pos - end).norm() < 1e-12);
    }
}

/// A curved joint path: a line plus a bump, `q(s) = q₀ + s Δ + b sin(π s)`.
struct Bump {
    q0: Vector3<f64>,
    delta: Vector3<f64>,
    bump: Vector3<f64>,
}

impl JointPath<3> for Bump {
    fn derivatives(&self, s: f64) -> [Vector3<f64>; 3] {
        let pi = std::f64::consts::PI;
        [
            self.q0 + self.delta * s + self.bump * (pi * s).sin(),
            self.delta + self.bump * (pi * (pi * s).cos()),
            -self.bump * (pi * pi * (pi * s).sin()),
        ]
    }
}

/// Per sample, the largest ratio of |q̇ᵢ|/vᵢ and |q̈ᵢ|/aᵢ over the joints.
fn limit_ratios<T: Trajectory<Output = dynctl_runtime::JointReference<3>>>(
    traj: &T,
    v: &Vector3<f64>,
    a: &Vector3<f64>,
) -> Vec<(f64, f64)> {
    let dt = traj.duration() / SAMPLES as f64;
    (0..=SAMPLES)
        .map(|k| {
            let r = traj.sample(k as f64 * dt);
            (
                r.vel.abs().component_div(v).max(),
                r.acc.abs().component_div(a).max(),
            )
        })
        .collect()
}

#[test]
fn minimum_time_scaling_saturates_a_limit_and_exceeds_none() {
    let mut rng = Rng::new(13);
    for _ in 0..4 {
        let path = Bump {
            q0: Vector3::from_fn(|_, _| rng.uniform(-1.0, 1.0)),
            delta: Vector3::from_fn(|_, _| rng.uniform(-1.5, 1.5)),
            bump: Vector3::from_fn(|_, _| rng.uniform(-0.3, 0.3)),
        };
        let v = Vector3::from_fn(|_, _| rng.uniform(0.5, 2.0));
        let a = Vector3::from_fn(|_, _| rng.uniform(1.0, 6.0));
        let m = MinimumTimeScaling::new(path, &v, &a, 1000).unwrap();
        let ratios = limit_ratios(&m, &v, &a);
        let (vmax, amax) = ratios
            .iter()
            .fold((0.0f64, 0.0f64), |(x, y), (v, a)| (x.max(*v), y.max(*a)));
        assert!(
            vmax <= 1.001 && amax <= 1.01,
            "limits exceeded: v {vmax:.4}, a {amax:.4}"
        );
        // Time-optimal: bang–bang, so some limit is active (within 2 %) almost all the time.
        let active = ratios.iter().filter(|(v, a)| v.max(*a) > 0.98).count() as f64;
        assert!(
            active / ratios.len() as f64 > 0.95,
            "a limit active {active} of {} samples",
            ratios.len()
        );
        let end = m.sample(m.duration());
        assert!(end.vel.norm() < 1e-9 && (end.pos - m.sample(1e9).pos).norm() < 1e-12);
    }
}

#[test]
fn minimum_time_scaling_of_a_line_is_the_trapezoid() {
    let (start, end) = (Vector3::new(0.1, -0.4, 0.3), Vector3::new(1.2, 0.5, -0.2));
    let (v, a) = (Vector3::new(1.0, 0.8, 1.5), Vector3::new(3.0, 2.0, 4.0));
    let trap = Trapezoidal::new(&start, &end, &v, &a).unwrap();
    let line = Bump {
        q0: start,
        delta: end - start,
        bump: Vector3::zeros(),
    };
    let m = MinimumTimeScaling::new(line, &v, &a, 2000).unwrap();
    let rel = (m.duration() - trap.duration()).abs() / trap.duration();
    assert!(
        rel < 1e-3,
        "{} s against the trapezoid's {} s",
        m.duration(),
        trap.duration()
    );
    for k in 0..=20 {
        let t = k as f64 / 20.0 * trap.duration();
        assert!(
            (m.sample(t).pos - trap.sample(t).pos).amax() < 5e-3,
            "t = {t}"
        );
    }
    // Bad input: a grid too coarse, a limit that is not positive, a path that does not move.
    let still = Bump {
        q0: start,
        delta: Vector3::zeros(),
        bump: Vector3::zeros(),
    };
    assert!(MinimumTimeScaling::new(still, &v, &a, 100).is_err());
    let line = || Bump {
        q0: start,
        delta: end - start,
        bump: Vector3::zeros(),
    };
    assert!(MinimumTimeScaling::new(line(), &v, &a, 1).is_err());
    assert!(MinimumTimeScaling::new(line(), &Vector3::new(1.0, 0.0, 1.0), &a, 100).is_err());
}

#[test]
fn first_violation_names_joint_time_and_value() {
    let start = Vector3::new(0.0, 0.0, 0.0);
    let end = Vector3::new(0.4, -1.0, 0.2);
    let v = Vector3::repeat(1.0);
    let a = Vector3::repeat(2.0);
    let traj = Trapezoidal::new(&start, &end, &v, &a).unwrap();
    let inf = Vector3::repeat(f64::INFINITY);
    let loose = JointBounds {
        lower: -inf,
        upper: inf,
        velocity: v * 1.001,
        acceleration: a * 1.001,
    };
    assert_eq!(first_violation(&traj, &loose, 1e-3).unwrap(), None);
    // Joint 1 passes −0.5 at half time (the motion is symmetric).
    let mut bounds = loose;
    bounds.lower[1] = -0.5;
    let hit = first_violation(&traj, &bounds, 1e-3).unwrap().unwrap();
    assert_eq!(
        (hit.joint, hit.kind, hit.limit),
        (1, LimitKind::Lower, -0.5)
    );
    assert!(
        (hit.time - traj.duration() / 2.0).abs() < 2e-3 && hit.value < -0.5,
        "{hit:?}"
    );
    // Joint 0 moves at 0.4 of the joint-1 rate: a velocity bound of 0.3 breaks first there.
    let mut bounds = loose;
    bounds.velocity[0] = 0.3;
    let hit = first_violation(&traj, &bounds, 1e-3).unwrap().unwrap();
    assert_eq!((hit.joint, hit.kind), (0, LimitKind::Velocity));
    assert!(
        (hit.time - 0.3 / (0.4 * 2.0)).abs() < 2e-3 && hit.value > 0.3,
        "{hit:?}"
    );
    assert!(first_violation(&traj, &loose, 0.0).is_err());
    assert!(first_violation(&traj, &loose, f64::NAN).is_err());
}

#[test]
fn joint_bounds_read_the_model_and_check_its_size() {
    let model = dynctl_runtime::model::examples::planar_2r();
    let a = SVector::<f64, 2>::repeat(3.0);
    let b = JointBounds::<2>::from_model(&model, a).unwrap();
    for (i, j) in model.joints.iter().enumerate() {
        match j.limits {
            Some(l) => assert_eq!(
                (b.lower[i], b.upper[i], b.velocity[i]),
                (l.lower, l.upper, l.velocity)
            ),
            None => assert!(b.lower[i] == f64::NEG_INFINITY && b.upper[i] == f64::INFINITY),
        }
    }
    assert_eq!(b.acceleration, a);
    let err = JointBounds::<3>::from_model(&model, SVector::repeat(1.0)).unwrap_err();
    assert!(err.to_string().contains("has 2"), "{err}");
}
