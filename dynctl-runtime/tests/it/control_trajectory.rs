//! Trajectory planners: boundary conditions of cubics and quintics, via-point heuristics and
//! continuity, the quintic line, and the SO(3) geodesic's endpoints, angular velocity and
//! angular acceleration against finite differences.

use crate::control_support;

use control_support::{vector, Rng};
use dynctl_runtime::nalgebra::{IsometryMatrix3, SVector, UnitQuaternion, Vector3};
use dynctl_runtime::trajectory::{
    Interpolation, LinearPath, Polynomial, PoseTrajectory, QuinticScaling, Slerp, Trajectory,
    ViaPoints,
};
use dynctl_runtime::{ErrorKind, JointReference};

fn state<const N: usize>(rng: &mut Rng) -> JointReference<N> {
    JointReference {
        pos: vector(rng, 2.0),
        vel: vector(rng, 1.0),
        acc: vector(rng, 3.0),
    }
}

fn close<const N: usize>(a: &SVector<f64, N>, b: &SVector<f64, N>, tol: f64) -> bool {
    (a - b).norm() <= tol * (1.0 + b.norm())
}

#[test]
fn quintic_meets_positions_velocities_and_accelerations_at_both_ends() {
    let mut rng = Rng::new(1);
    for _ in 0..50 {
        let (a, b) = (state::<4>(&mut rng), state::<4>(&mut rng));
        let t = rng.uniform(0.2, 5.0);
        let p = Polynomial::quintic(&a, &b, t).unwrap();
        let (s0, s1) = (p.sample(0.0), p.sample(t));
        assert!(close(&s0.pos, &a.pos, 1e-12) && close(&s0.vel, &a.vel, 1e-12));
        assert!(close(&s0.acc, &a.acc, 1e-12));
        assert!(close(&s1.pos, &b.pos, 1e-10), "{} vs {}", s1.pos, b.pos);
        assert!(close(&s1.vel, &b.vel, 1e-10) && close(&s1.acc, &b.acc, 1e-9));
        // Holds the boundary positions at rest outside [0, T] (the ends here move).
        assert_eq!(p.sample(-1.0), JointReference::hold(a.pos));
        assert_eq!(p.sample(t + 1e-9), JointReference::hold(b.pos));
        assert!(s1.vel.norm() > 0.1 && s1.acc.norm() > 0.1);
        // Velocity and acceleration are the derivatives of position.
        let (tm, h) = (0.37 * t, 1e-5);
        let d = |f: fn(&dynctl_runtime::JointReference<4>) -> SVector<f64, 4>| {
            (f(&p.sample(tm + h)) - f(&p.sample(tm - h))) / (2.0 * h)
        };
        assert!(close(&d(|s| s.pos), &p.sample(tm).vel, 1e-7));
        assert!(close(&d(|s| s.vel), &p.sample(tm).acc, 1e-7));
    }
}

#[test]
fn cubic_meets_positions_and_velocities_at_both_ends() {
    let mut rng = Rng::new(2);
    for _ in 0..50 {
        let (a, b) = (state::<3>(&mut rng), state::<3>(&mut rng));
        let t = rng.uniform(0.2, 5.0);
        let p = Polynomial::cubic(&a, &b, t).unwrap();
        let (s0, s1) = (p.sample(0.0), p.sample(t));
        assert!(close(&s0.pos, &a.pos, 1e-12) && close(&s0.vel, &a.vel, 1e-12));
        assert!(close(&s1.pos, &b.pos, 1e-10) && close(&s1.vel, &b.vel, 1e-10));
        // A cubic's acceleration is linear in time.
        let lin = (s0.acc + s1.acc) * 0.5;
        assert!(close(&p.sample(0.5 * t).acc, &lin, 1e-10));
        assert_eq!(p.coefficients()[4], SVector::<f64, 3>::zeros());
    }
}

/// A cubic ends with its own acceleration `2c₂ + 6c₃T` (non-zero in general, even between
/// rest states); held past its end it must be `(p, 0, 0)`, and so must a cubic via-point
/// trajectory past its last point.
#[test]
fn held_cubic_end_is_at_rest() {
    let mut rng = Rng::new(5);
    let a = JointReference::hold(vector::<3>(&mut rng, 1.0));
    let b = JointReference::hold(vector::<3>(&mut rng, 1.0));
    let p = Polynomial::cubic(&a, &b, 1.3).unwrap();
    let end = p.sample(1.3);
    // p̈(T) = 2c₂ + 6c₃T = −6h/T² between rest states.
    let h = b.pos - a.pos;
    assert!(close(&end.acc, &(h * (-6.0 / (1.3 * 1.3))), 1e-12));
    assert!(end.acc.norm() > 0.5);
    for t in [1.3 + 1e-12, 1.5, 10.0, f64::INFINITY] {
        assert_eq!(p.sample(t), JointReference::hold(b.pos), "t = {t}");
    }
    assert_eq!(p.sample(-0.1), JointReference::hold(a.pos));
    let pts = [a.pos, vector::<3>(&mut rng, 1.0), b.pos];
    let via = ViaPoints::new(&pts, &[0.7, 0.9], Interpolation::Cubic).unwrap();
    let t_end = via.duration();
    assert!(via.sample(t_end).acc.norm() > 0.1); // the last segment's own end acceleration
    for t in [t_end + 1e-12, 2.0, 50.0] {
        let s = via.sample(t);
        assert!(close(&s.pos, &b.pos, 1e-12), "t = {t}");
        assert_eq!(
            (s.vel, s.acc),
            (SVector::zeros(), SVector::zeros()),
            "t = {t}"
        );
    }
}

#[test]
fn bad_durations_are_errors() {
    let a = JointReference::hold(SVector::<f64, 1>::zeros());
    for t in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = Polynomial::quintic(&a, &a, t).unwrap_err();
        assert!(e.message().contains("duration"), "{e}");
        assert_eq!(e.kind(), ErrorKind::Trajectory);
    }
    let pts = [SVector::<f64, 1>::zeros(); 3];
    let e = ViaPoints::new(&pts, &[1.0], Interpolation::Cubic).unwrap_err();
    assert!(e.message().contains("3 via"), "{e}");
    assert_eq!(e.kind(), ErrorKind::Trajectory);
    assert!(ViaPoints::new(&pts[..1], &[], Interpolation::Cubic).is_err());
    assert!(ViaPoints::new(&pts, &[1.0, 0.0], Interpolation::Cubic).is_err());
}

/// Durations that are positive but so short that the coefficients overflow (`1/T⁵` for a
/// quintic over 1e-70 s, `1/T²` for the scaling over 1e-200 s) are errors, not ∞/NaN
/// references; short but representable ones still work.
#[test]
fn tiny_durations_whose_coefficients_overflow_are_errors() {
    let a = JointReference::hold(SVector::<f64, 2>::zeros());
    let b = JointReference::hold(SVector::<f64, 2>::new(0.5, -0.2));
    for (from, to) in [(&a, &b), (&a, &a)] {
        let e = Polynomial::quintic(from, to, 1e-70).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::Trajectory);
        assert!(
            e.message().contains("1e-70") && e.message().contains("not finite"),
            "{e}"
        );
        assert!(Polynomial::cubic(from, to, 1e-170).is_err());
    }
    let e = QuinticScaling::new(1e-200).unwrap_err();
    assert!(e.message().contains("1e-200"), "{e}");
    assert!(LinearPath::new(Vector3::zeros(), Vector3::x(), 1e-200).is_err());
    // Short but representable: every sample finite.
    let fast = Polynomial::quintic(&a, &b, 1e-6).unwrap();
    let r = fast.sample(0.3e-6);
    assert!(r
        .pos
        .iter()
        .chain(&r.vel)
        .chain(&r.acc)
        .all(|x| x.is_finite()));
    let (s, sd, sdd) = QuinticScaling::new(1e-100).unwrap().eval(0.3e-100);
    assert!(s.is_finite() && sd.is_finite() && sdd.is_finite());
}

/// Via points: passes every point at its time with the heuristic velocity, continuous in
/// position and velocity (cubic) or also acceleration (quintic), at rest at both ends.
#[test]
#[allow(clippy::needless_range_loop)]
fn via_points_follow_the_velocity_heuristic_and_are_continuous() {
    let mut rng = Rng::new(3);
    let pts: Vec<SVector<f64, 2>> = (0..6).map(|_| vector(&mut rng, 1.5)).collect();
    let durs: Vec<f64> = (0..5).map(|_| rng.uniform(0.3, 1.5)).collect();
    for interp in [Interpolation::Cubic, Interpolation::Quintic] {
        let traj = ViaPoints::new(&pts, &durs, interp).unwrap();
        let times: Vec<f64> = traj.via_times().collect();
        assert_eq!(times.len(), 6);
        assert!((traj.duration() - durs.iter().sum::<f64>()).abs() < 1e-12);
        for (k, &tk) in times.iter().enumerate() {
            let s = traj.sample(tk);
            assert!(close(&s.pos, &pts[k], 1e-10), "point {k}");
            for j in 0..2 {
                let expected = if k == 0 || k == 5 {
                    0.0
                } else {
                    let d0 = (pts[k][j] - pts[k - 1][j]) / durs[k - 1];
                    let d1 = (pts[k + 1][j] - pts[k][j]) / durs[k];
                    if d0 * d1 > 0.0 {
                        0.5 * (d0 + d1)
                    } else {
                        0.0
                    }
                };
                assert!(
                    (s.vel[j] - expected).abs() < 1e-9,
                    "velocity at via {k}, joint {j}"
                );
            }
            // Continuity across the join.
            let (a, b) = (traj.sample(tk - 1e-9), traj.sample(tk + 1e-9));
            assert!(close(&a.pos, &b.pos, 1e-8) && close(&a.vel, &b.vel, 1e-7));
            if interp == Interpolation::Quintic {
                assert!(close(&a.acc, &b.acc, 1e-6), "acceleration jump at via {k}");
            }
        }
        assert_eq!(traj.sample(-3.0).pos, pts[0]);
        assert!(close(&traj.sample(100.0).pos, &pts[5], 1e-10));
        assert_eq!(traj.sample(100.0).vel, SVector::<f64, 2>::zeros());
        assert_eq!(traj.sample(100.0).acc, SVector::<f64, 2>::zeros());
    }
}

#[test]
fn quintic_scaling_and_line() {
    let s = QuinticScaling::new(1.5).unwrap();
    assert_eq!(s.eval(0.0), (0.0, 0.0, 0.0));
    assert_eq!(s.eval(1.5), (1.0, 0.0, 0.0));
    // Peak velocity 15/8 /T at the middle.
    assert!((s.eval(0.75).1 - 1.875 / 1.5).abs() < 1e-12);
    let (p0, p1) = (Vector3::new(0.3, -0.2, 0.5), Vector3::new(-0.1, 0.4, 0.2));
    let line = LinearPath::new(p0, p1, 2.0).unwrap();
    let (a, va, aa) = line.sample(0.0);
    let (b, vb, ab) = line.sample(2.0);
    assert_eq!((a, va, aa), (p0, Vector3::zeros(), Vector3::zeros()));
    assert!((b - p1).norm() < 1e-15 && vb == Vector3::zeros() && ab.norm() < 1e-12);
    // Stays on the segment.
    let (m, _, _) = line.sample(0.7);
    assert!(((m - p0).cross(&(p1 - p0))).norm() < 1e-12);
}

/// The geodesic: endpoints, constant rotation axis, and ω, ω̇ against finite differences of
/// the sampled rotations: `ω ≈ log(R(t+h) R(t−h)ᵀ) / 2h`.
#[test]
fn slerp_endpoints_and_angular_velocity_by_finite_differences() {
    let mut rng = Rng::new(4);
    for _ in 0..30 {
        let r0 = UnitQuaternion::from_scaled_axis(vector::<3>(&mut rng, 3.0));
        let r1 = UnitQuaternion::from_scaled_axis(vector::<3>(&mut rng, 3.0));
        let t = rng.uniform(0.5, 3.0);
        let slerp = Slerp::new(r0, r1, t).unwrap();
        assert!(slerp.rotation_vector().norm() <= std::f64::consts::PI + 1e-12);
        assert!(slerp.sample(0.0).0.angle_to(&r0) < 1e-12);
        assert!(slerp.sample(t).0.angle_to(&r1) < 1e-12);
        assert!(slerp.sample(-1.0).0.angle_to(&r0) < 1e-12);
        assert!(slerp.sample(t + 1.0).0.angle_to(&r1) < 1e-12);
        assert_eq!(slerp.sample(t + 1.0).1, Vector3::zeros());
        let h = 1e-5;
        for frac in [0.1, 0.35, 0.5, 0.8] {
            let tm = frac * t;
            let (_, w, alpha) = slerp.sample(tm);
            let fd = (slerp.sample(tm + h).0 * slerp.sample(tm - h).0.inverse()).scaled_axis()
                / (2.0 * h);
            assert!((fd - w).norm() < 1e-7 * (1.0 + w.norm()), "ω {w} vs {fd}");
            let fd_a = (slerp.sample(tm + h).1 - slerp.sample(tm - h).1) / (2.0 * h);
            assert!((fd_a - alpha).norm() < 1e-6 * (1.0 + alpha.norm()));
        }
    }
    // Shortest way: a rotation by 3π/2 about z is taken as −π/2.
    let r1 = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.5 * std::f64::consts::PI);
    let s = Slerp::new(UnitQuaternion::identity(), r1, 1.0).unwrap();
    assert!(
        (s.rotation_vector() - Vector3::new(0.0, 0.0, -std::f64::consts::FRAC_PI_2)).norm() < 1e-12
    );
}

#[test]
fn pose_trajectory_combines_line_and_slerp() {
    let a = IsometryMatrix3::new(Vector3::new(0.4, 0.1, 0.3), Vector3::new(0.1, -0.2, 0.3));
    let b = IsometryMatrix3::new(Vector3::new(0.2, 0.3, 0.5), Vector3::new(-0.5, 0.4, 1.0));
    let traj = PoseTrajectory::new(&a, &b, 1.2).unwrap();
    let s0 = traj.sample(0.0);
    let s1 = traj.sample(1.2);
    assert!((s0.pose().to_homogeneous() - a.to_homogeneous()).norm() < 1e-12);
    assert!((s1.pose().to_homogeneous() - b.to_homogeneous()).norm() < 1e-12);
    for s in [s0, s1] {
        assert_eq!(s.linear_velocity, Vector3::zeros());
        assert_eq!(s.angular_velocity, Vector3::zeros());
    }
    let h = 1e-6;
    let fd = (traj.sample(0.5 + h).position - traj.sample(0.5 - h).position) / (2.0 * h);
    assert!((fd - traj.sample(0.5).linear_velocity).norm() < 1e-8);
    assert_eq!(traj.duration(), 1.2);
}
