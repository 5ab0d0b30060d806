//! Physics of the constrained dynamics (`dynctl_runtime::constraints`) at seeded random states:
//! the constraint acceleration vanishes at `constraint_dynamics`' solution (checked against a
//! finite difference of the constraint velocity along the motion, so the 3D classical and 6D
//! spatial conventions are checked too), `contact_inverse_dynamics` is its inverse, an impulse
//! leaves the constraint velocity at `−e` times its value, Baumgarte keeps a simulated
//! four-bar closed, bad input gives a clear error, and `constraint_dynamics_derivatives`
//! matches central differences of `constraint_dynamics` (3D and 6D, both reference frames,
//! Baumgarte, the free flyer's tangent space, the damped loop).

use dynctl_runtime::constraints::TangentModel;
use dynctl_runtime::constraints::{
    constraint_dynamics, constraint_frame, contact_inverse_dynamics, impulse_dynamics, Actuation,
    Baumgarte, ConstraintSet, ContactType, ProximalSettings, ReferenceFrame, RigidConstraintModel,
};
use dynctl_runtime::constraints::{constraint_dynamics_derivatives, FixedBase, FloatingBase};
use dynctl_runtime::constraints::{ConstraintDynamicsDerivatives, WithDerivatives};
use dynctl_runtime::nalgebra::{SMatrix, SVector, Vector3, Vector6};
use dynctl_runtime::{ErrorKind, FloatingFramesModel, FloatingModel, FrameId, FramesModel};
use dynctl_runtime::{GenericFloatingFramesModel, GenericFramesModel, GenericModel};
use dynctl_tests::{floating_model, rel_err, workspace_path, Rng};

use ContactType::{Contact3D, Contact6D};
use ReferenceFrame::{Local, LocalWorldAligned};

/// Seed and number of the random states.
const SEED: u64 = 20261225;
const COUNT: usize = 20;
/// Agreement of two computations of the same quantity, relative to its norm.
const TOL: f64 = 1e-9;
/// Agreement of a forward–inverse–forward round trip (two solves of the KKT system).
const ROUND_TRIP: f64 = 1e-8;
/// Norm below which [`rel_err`] becomes an absolute error.
const FLOOR: f64 = 1e-6;
/// Step of the central differences (s) and their agreement relative to `1 + ‖q̈‖∞` (their
/// error is O(h²)).
const FD_STEP: f64 = 1e-6;
const FD_TOL: f64 = 1e-8;

type Solo = GenericFloatingFramesModel<19, 18, 4>;
const FEET: [&str; 4] = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];

fn solo() -> Solo {
    floating_model::<19, 18>("robots/solo12.urdf")
        .with_frames(FEET)
        .expect("Solo12 with its feet")
}

fn four_bar() -> GenericFramesModel<3, 2> {
    let model =
        dynctl_codegen::load_model(workspace_path("robots/four_bar.urdf")).expect("four-bar");
    GenericModel::<3>::new(model, None)
        .and_then(|m| m.with_frames(["coupler_tip", "rocker_tip"]))
        .expect("the four-bar with its tips")
}

/// Every foot of `robot` held to the world by `kind` in `reference`.
fn feet<const K: usize>(
    robot: &Solo,
    kind: ContactType,
    reference: ReferenceFrame,
) -> ConstraintSet<4, K> {
    let names = robot.frame_names();
    let per_foot = K / kind.dimension();
    let set = FEET[..per_foot].iter().map(|f| {
        let frame = constraint_frame(names, f).expect("a foot");
        RigidConstraintModel::to_world(kind, frame, reference)
    });
    ConstraintSet::new(set).expect("K rows")
}

/// The loop closure of the four-bar, with Baumgarte `gains`.
fn closure(reference: ReferenceFrame, gains: Option<Baumgarte>) -> ConstraintSet<2, 3> {
    let [tip1, tip2] = FrameId::<2>::all();
    let c = RigidConstraintModel::between(Contact3D, tip1, tip2, reference);
    ConstraintSet::new([match gains {
        Some(g) => c.with_baumgarte(g),
        None => c,
    }])
    .expect("3 rows")
}

/// Damping for the planar loop, whose out-of-plane row is redundant.
fn proximal() -> ProximalSettings {
    ProximalSettings::new(1e-8, 100, 1e-12).expect("valid settings")
}

/// A random floating state with the base unactuated: `(q, v, τ)`.
fn floating_state(
    rng: &mut Rng,
    robot: &Solo,
) -> (SVector<f64, 19>, SVector<f64, 18>, SVector<f64, 18>) {
    let x = rng.floating_arguments(robot);
    let mut tau = x.tau * 5.0;
    tau.fixed_rows_mut::<6>(0).fill(0.0);
    (x.q, x.v, tau)
}

/// The constraint velocity of each foot at `(q, v)`, as the constraint defines it: 3D the
/// point's velocity, 6D the twist, in `reference` axes.
fn foot_velocities(
    robot: &Solo,
    q: &SVector<f64, 19>,
    v: &SVector<f64, 18>,
    reference: ReferenceFrame,
) -> [Vector6<f64>; 4] {
    FrameId::<4>::all().map(|f| {
        let twist: Vector6<f64> = robot.frame_jacobian(f, q) * v;
        let r = robot.frame_pose(f, q).rotation;
        match reference {
            Local => {
                let (l, a) = (
                    r.inverse() * twist.fixed_rows::<3>(0),
                    r.inverse() * twist.fixed_rows::<3>(3),
                );
                Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
            }
            LocalWorldAligned => twist,
        }
    })
}

/// `d/dt` of the feet's constraint velocities along the motion with acceleration `qdd`, by
/// central differences; for 3D rows this is the classical acceleration only in world axes (in
/// local axes it differs by `ω × v`, which vanishes with the velocity at a held contact),
/// so the caller starts from a state where the feet are at rest.
fn foot_rates(
    robot: &Solo,
    q: &SVector<f64, 19>,
    v: &SVector<f64, 18>,
    qdd: &SVector<f64, 18>,
    reference: ReferenceFrame,
) -> [Vector6<f64>; 4] {
    let h = FD_STEP;
    let at = |s: f64| {
        let qs = robot.integrate(q, &(v * s + qdd * (0.5 * s * s)), 1.0);
        foot_velocities(robot, &qs, &(v + qdd * s), reference)
    };
    let (plus, minus) = (at(h), at(-h));
    core::array::from_fn(|k| (plus[k] - minus[k]) / (2.0 * h))
}

/// A velocity that keeps the four feet at rest: `v` projected on the null space of `Jc`.
fn resting_velocity(robot: &Solo, q: &SVector<f64, 19>, v: &SVector<f64, 18>) -> SVector<f64, 18> {
    let set = feet::<12>(robot, Contact3D, LocalWorldAligned);
    let jc = set
        .kinematics(&robot.frames_dynamics_terms(q, v), v)
        .jacobian;
    let jjt = (jc * jc.transpose())
        .cholesky()
        .expect("four independent feet");
    v - jc.transpose() * jjt.solve(&(jc * v))
}

#[test]
fn constraint_acceleration_vanishes_at_the_solution() {
    let robot = solo();
    let mut rng = Rng::new(SEED);
    let settings = ProximalSettings::default();
    for _ in 0..COUNT {
        let (q, v, tau) = floating_state(&mut rng, &robot);
        let v = resting_velocity(&robot, &q, &v);
        let terms = robot.frames_dynamics_terms(&q, &v);
        for reference in [Local, LocalWorldAligned] {
            // Four point feet.
            let set = feet::<12>(&robot, Contact3D, reference);
            let out = constraint_dynamics(&terms, &v, &tau, &set, &settings).expect("solvable");
            let kin = set.kinematics(&terms, &v);
            let residual = kin.jacobian * out.qdd + kin.drift;
            assert!(
                residual.amax() < 1e-9,
                "Jc q̈ + γ = {residual} ({reference:?})"
            );
            let rates = foot_rates(&robot, &q, &v, &out.qdd, reference);
            let tol = FD_TOL * (1.0 + out.qdd.amax());
            for (k, rate) in rates.iter().enumerate() {
                assert!(
                    rate.fixed_rows::<3>(0).amax() < tol,
                    "foot {k}: d/dt v = {rate} ({reference:?})"
                );
            }
            // Two surface feet: the whole twist is held.
            let set = feet::<12>(&robot, Contact6D, reference);
            let out = constraint_dynamics(&terms, &v, &tau, &set, &settings).expect("solvable");
            let rates = foot_rates(&robot, &q, &v, &out.qdd, reference);
            let tol = FD_TOL * (1.0 + out.qdd.amax());
            for (k, rate) in rates[..2].iter().enumerate() {
                assert!(
                    rate.amax() < tol,
                    "foot {k}: d/dt twist = {rate} ({reference:?})"
                );
            }
            // The other feet are free: their rate is not held at zero.
            assert!(rates[2].amax() > 1e-3, "a free foot's rate {}", rates[2]);
        }
    }
}

/// `M q̈ + n = τ + Jcᵀ λ` to [`TOL`].
fn assert_balanced(
    robot: &Solo,
    q: &SVector<f64, 19>,
    v: &SVector<f64, 18>,
    qdd: &SVector<f64, 18>,
    tau: &SVector<f64, 18>,
    jc_t_lambda: &SVector<f64, 18>,
) {
    let lhs = robot.inverse_dynamics(q, v, qdd);
    let rhs = tau + jc_t_lambda;
    assert!(
        rel_err(lhs.as_slice(), rhs.as_slice(), FLOOR) < TOL,
        "M q̈ + n = {lhs}, τ + Jcᵀλ = {rhs}"
    );
}

#[test]
fn contact_inverse_dynamics_inverts_constraint_dynamics() {
    let robot = solo();
    let mut rng = Rng::new(SEED + 1);
    let settings = ProximalSettings::default();
    for _ in 0..COUNT {
        let (q, v, tau) = floating_state(&mut rng, &robot);
        let terms = robot.frames_dynamics_terms(&q, &v);
        for reference in [Local, LocalWorldAligned] {
            // Four feet (K = 12 > 6): λ is not determined by q̈ alone; the least effort is.
            let set = feet::<12>(&robot, Contact3D, reference);
            let fd = constraint_dynamics(&terms, &v, &tau, &set, &settings).expect("solvable");
            let id = contact_inverse_dynamics(&terms, &v, &fd.qdd, &set, Actuation::UnactuatedBase)
                .expect("feasible");
            let jc = set.kinematics(&terms, &v).jacobian;
            assert_balanced(
                &robot,
                &q,
                &v,
                &fd.qdd,
                &id.tau,
                &(jc.transpose() * id.lambda),
            );
            assert!(id.tau.fixed_rows::<6>(0).amax() == 0.0 && id.constraint_error.amax() < 1e-9);
            assert!(
                id.tau.norm() <= tau.norm() * (1.0 + 1e-12),
                "least effort: {} > {}",
                id.tau.norm(),
                tau.norm()
            );
            // Its τ gives back the same q̈ and λ.
            let back = constraint_dynamics(&terms, &v, &id.tau, &set, &settings).expect("solvable");
            // (to ROUND_TRIP: Solo's light legs make q̈ reach 1e4 here, and the four feet's
            // KKT system loses digits)
            assert!(rel_err(back.qdd.as_slice(), fd.qdd.as_slice(), FLOOR) < ROUND_TRIP);
            assert!(rel_err(back.lambda.as_slice(), id.lambda.as_slice(), FLOOR) < ROUND_TRIP);
            // One surface foot (K = 6): the base rows determine λ, so both sides agree. (Two
            // point feet would not: squeezing along the line between them moves no base.)
            let set = feet::<6>(&robot, Contact6D, reference);
            let fd = constraint_dynamics(&terms, &v, &tau, &set, &settings).expect("solvable");
            let id = contact_inverse_dynamics(&terms, &v, &fd.qdd, &set, Actuation::UnactuatedBase)
                .expect("feasible");
            assert!(
                rel_err(id.lambda.as_slice(), fd.lambda.as_slice(), FLOOR) < TOL,
                "λ {} vs {}",
                id.lambda,
                fd.lambda
            );
            assert!(
                rel_err(id.tau.as_slice(), tau.as_slice(), FLOOR) < TOL,
                "τ {} vs {tau}",
                id.tau
            );
        }
    }
}

#[test]
fn impulse_leaves_the_restituted_velocity() {
    let robot = solo();
    let mut rng = Rng::new(SEED + 2);
    for _ in 0..COUNT {
        let (q, v, _) = floating_state(&mut rng, &robot);
        let terms = robot.frames_dynamics_terms(&q, &v);
        for e in [0.0, 0.4, 1.0] {
            let set = feet::<12>(&robot, Contact3D, Local);
            let jump = impulse_dynamics(&terms, &v, &set, e, &ProximalSettings::default())
                .expect("solvable");
            let kin = set.kinematics(&terms, &v);
            let after = kin.jacobian * jump.v_after;
            let miss = (after + kin.velocity * e).amax();
            assert!(
                miss < TOL * kin.velocity.amax(),
                "Jc v⁺ = {after}, −e Jc v = {}",
                kin.velocity * -e
            );
            // M (v⁺ − v) = Jcᵀ Λ, and the momentum jump is the impulse's (no joint acts).
            let m = robot.mass_matrix(&q);
            let lhs = m * (jump.v_after - v);
            let rhs = kin.jacobian.transpose() * jump.impulse;
            assert!(rel_err(lhs.as_slice(), rhs.as_slice(), FLOOR) < TOL);
            // A plastic impact dissipates energy, an elastic one keeps it.
            let energy = |x: &SVector<f64, 18>| 0.5 * x.dot(&(m * x));
            let (before, after) = (energy(&v), energy(&jump.v_after));
            if e == 1.0 {
                assert!(
                    (after - before).abs() < 1e-9 * before,
                    "{after} vs {before}"
                );
            } else {
                assert!(after < before, "{after} ≥ {before} at e = {e}");
            }
        }
    }
}

/// The four-bar's closure error `|p_coupler − p_rocker|` at `q`.
fn gap(robot: &GenericFramesModel<3, 2>, q: &SVector<f64, 3>) -> f64 {
    let [a, b] = FrameId::<2>::all().map(|f| robot.frame_pose(f, q).translation.vector);
    (a - b).norm()
}

/// A closed configuration of the four-bar with the crank at `crank` (Newton on the closure).
fn closed(robot: &GenericFramesModel<3, 2>, crank: f64) -> SVector<f64, 3> {
    // Near the closed branch with the coupler and rocker up (z > 0).
    let mut q = SVector::<f64, 3>::new(crank, -2.0, -2.1);
    let [tip1, tip2] = FrameId::<2>::all();
    for _ in 0..50 {
        let d: Vector3<f64> = robot.frame_pose(tip1, &q).translation.vector
            - robot.frame_pose(tip2, &q).translation.vector;
        let j = robot.frame_jacobian(tip1, &q) - robot.frame_jacobian(tip2, &q);
        // The x and z rows, in the coupler and rocker angles.
        let a = dynctl_runtime::nalgebra::Matrix2::new(j[(0, 1)], j[(0, 2)], j[(2, 1)], j[(2, 2)]);
        let step = a.try_inverse().expect("a regular closure")
            * dynctl_runtime::nalgebra::Vector2::new(d.x, d.z);
        q[1] -= step[0];
        q[2] -= step[1];
    }
    assert!(gap(robot, &q) < 1e-12, "the loop closes");
    q
}

/// The largest closure error along 2 s of motion under gravity from a closed rest state
/// (semi-implicit Euler, 1 ms steps).
fn simulated_drift(gains: Option<Baumgarte>) -> f64 {
    let robot = four_bar();
    let set = closure(Local, gains);
    let (mut q, mut v) = (closed(&robot, 0.7), SVector::<f64, 3>::zeros());
    let dt = 1e-3;
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        let terms = robot.frames_dynamics_terms(&q, &v);
        let out = constraint_dynamics(&terms, &v, &SVector::zeros(), &set, &proximal())
            .expect("the loop moves");
        v += out.qdd * dt;
        q += v * dt;
        worst = worst.max(gap(&robot, &q));
    }
    worst
}

/// Closure drift allowed with Baumgarte along the simulated motion (m): measured 1.6e-4 (the
/// semi-implicit Euler step's error, which the correction keeps from accumulating), against
/// 1.3e-2 without.
const BAUMGARTE_DRIFT: f64 = 2.5e-4;

#[test]
fn baumgarte_keeps_the_four_bar_closed() {
    // Critically damped at 100 rad/s (Kd = 2 √Kp).
    let gains = Baumgarte::new(1e4, 200.0).expect("valid gains");
    let with = simulated_drift(Some(gains));
    let without = simulated_drift(None);
    println!(
        "four-bar closure drift over 2 s: {with:.2e} m with Baumgarte, {without:.2e} m without"
    );
    assert!(with < BAUMGARTE_DRIFT, "drift {with} m with Baumgarte");
    assert!(
        without > 10.0 * with,
        "Baumgarte should matter: {without} vs {with}"
    );
}

#[test]
fn bad_input_is_a_clear_error() {
    let robot = solo();
    let constraint = |e: dynctl_runtime::Error| {
        assert_eq!(e.kind(), ErrorKind::Constraint, "{e}");
        e.to_string()
    };
    let e = constraint(constraint_frame(robot.frame_names(), "FL_HAND").unwrap_err());
    assert!(e.contains("`FL_HAND`") && e.contains("FR_FOOT"), "{e}");
    let foot = FrameId::<4>::new(0).expect("a frame");
    let point = RigidConstraintModel::to_world(Contact3D, foot, Local);
    let e = constraint(ConstraintSet::<4, 6>::new([point]).unwrap_err());
    assert!(e.contains("3 rows") && e.contains("K = 6"), "{e}");
    for (kp, kd) in [(-1.0, 0.0), (0.0, f64::NAN), (f64::INFINITY, 1.0)] {
        constraint(Baumgarte::new(kp, kd).unwrap_err());
    }
    let pulls = point.with_baumgarte(Baumgarte::new(10.0, 1.0).expect("valid"));
    let e = constraint(ConstraintSet::<4, 3>::new([pulls]).unwrap_err());
    assert!(e.contains("anchored_at"), "{e}");
    constraint(ProximalSettings::new(f64::NAN, 10, 1e-12).unwrap_err());
    constraint(ProximalSettings::new(1e-8, 10, 0.0).unwrap_err());

    let mut rng = Rng::new(SEED + 3);
    let (q, v, tau) = floating_state(&mut rng, &robot);
    let terms = robot.frames_dynamics_terms(&q, &v);
    // The same foot held twice: D is singular; damped, the force splits evenly.
    let twice = ConstraintSet::<4, 6>::new([point, point]).expect("6 rows");
    let e = constraint(
        constraint_dynamics(&terms, &v, &tau, &twice, &ProximalSettings::default()).unwrap_err(),
    );
    assert!(e.contains("singular") && e.contains("mu > 0"), "{e}");
    let damped = constraint_dynamics(&terms, &v, &tau, &twice, &proximal()).expect("damped");
    let (l1, l2) = (
        damped.lambda.fixed_rows::<3>(0),
        damped.lambda.fixed_rows::<3>(3),
    );
    assert!(
        (l1 - l2).amax() < 1e-6 * l1.amax() && l1.amax() > 0.0,
        "{l1} vs {l2}"
    );
    // A non-finite state is an error, not a NaN.
    let mut bad = v;
    bad[7] = f64::NAN;
    let nan_terms = robot.frames_dynamics_terms(&q, &bad);
    constraint(constraint_dynamics(&nan_terms, &bad, &tau, &twice, &proximal()).unwrap_err());
    let set = feet::<12>(&robot, Contact3D, Local);
    constraint(
        constraint_dynamics(&nan_terms, &bad, &tau, &set, &ProximalSettings::default())
            .unwrap_err(),
    );
    constraint(impulse_dynamics(&terms, &v, &set, 1.5, &ProximalSettings::default()).unwrap_err());
    // One point foot cannot produce an arbitrary base acceleration.
    let one = feet::<3>(&robot, Contact3D, Local);
    let qdd = SVector::<f64, 18>::from_column_slice(&rng.normal_vec(18));
    let e = constraint(
        contact_inverse_dynamics(&terms, &v, &qdd, &one, Actuation::UnactuatedBase).unwrap_err(),
    );
    assert!(e.contains("cannot produce"), "{e}");
}

#[test]
fn redundant_and_contradictory_loops() {
    let robot = four_bar();
    let q = closed(&robot, 0.3);
    let v = SVector::<f64, 3>::new(0.5, -0.2, 0.1);
    let terms = robot.frames_dynamics_terms(&q, &v);
    let tau = SVector::<f64, 3>::new(1.0, -0.5, 0.2);
    // The planar loop's out-of-plane row is zero: exact fails, damped solves it.
    let set = closure(LocalWorldAligned, None);
    let e = constraint_dynamics(&terms, &v, &tau, &set, &ProximalSettings::default()).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Constraint);
    let out = constraint_dynamics(&terms, &v, &tau, &set, &proximal()).expect("damped");
    let kin = set.kinematics(&terms, &v);
    assert!((kin.jacobian * out.qdd + kin.drift).amax() < 1e-10);
    assert!(
        out.lambda[1].abs() < 1e-9,
        "no out-of-plane force: {}",
        out.lambda
    );
    // Fully actuated inverse dynamics at that q̈: τ with the same q̈, least effort.
    let id =
        contact_inverse_dynamics(&terms, &v, &out.qdd, &set, Actuation::Full).expect("feasible");
    let back = constraint_dynamics(&terms, &v, &id.tau, &set, &proximal()).expect("damped");
    assert!(rel_err(back.qdd.as_slice(), out.qdd.as_slice(), FLOOR) < 1e-8);
    assert!(id.tau.norm() <= tau.norm() * (1.0 + 1e-9));
    // An out-of-plane offset with a Baumgarte pull cannot be closed: a clear error.
    let [tip1, tip2] = FrameId::<2>::all();
    let offset = dynctl_runtime::nalgebra::IsometryMatrix3::translation(0.0, 0.05, 0.0);
    let gains = Baumgarte::new(100.0, 0.0).expect("valid");
    let c = RigidConstraintModel::between(Contact3D, tip1, tip2, Local)
        .with_placements(
            offset,
            dynctl_runtime::nalgebra::IsometryMatrix3::identity(),
        )
        .with_baumgarte(gains);
    let impossible = ConstraintSet::<2, 3>::new([c]).expect("3 rows");
    let e = constraint_dynamics(&terms, &v, &tau, &impossible, &proximal()).unwrap_err();
    assert!(e.to_string().contains("cannot be satisfied"), "{e}");
}

/// Step of the central differences of the derivatives, and their agreement with
/// `constraint_dynamics_derivatives` relative to `1 + ‖∂‖∞`: O(h²) truncation plus the
/// roundoff of the solves over `h`.
const DERIVATIVE_STEP: f64 = 1e-5;
const DERIVATIVE_TOL: f64 = 1e-6;
/// The damped loop's: its proximal solve stops at a residual of `accuracy`, whose noise over
/// the step is the differences' error.
const DAMPED_DERIVATIVE_TOL: f64 = 1e-5;

/// `max |a − b| / (1 + max |b|)`.
fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    diff / (1.0 + b.iter().fold(0.0_f64, |m, y| m.max(y.abs())))
}

/// Checks every derivative of `constraint_dynamics_derivatives` against central differences
/// of `constraint_dynamics` (`q` moved along each tangent direction by `step(q, δ)` =
/// `q ⊕ δ`).
fn check_derivatives<M, const NQ: usize, const NV: usize, const F: usize, const K: usize>(
    label: &str,
    model: &M,
    step: impl Fn(&SVector<f64, NQ>, &SVector<f64, NV>) -> SVector<f64, NQ>,
    (q, v, tau): (&SVector<f64, NQ>, &SVector<f64, NV>, &SVector<f64, NV>),
    (set, settings, tol): (&ConstraintSet<F, K>, &ProximalSettings, f64),
) where
    M: TangentModel<NQ, NV, F>,
{
    let d = constraint_dynamics_derivatives(model, q, v, tau, set, settings).expect(label);
    let solve = |q: &SVector<f64, NQ>, v: &SVector<f64, NV>, tau: &SVector<f64, NV>| {
        let out = constraint_dynamics(&model.terms(q, v), v, tau, set, settings).expect(label);
        (out.qdd, out.lambda)
    };
    let h = DERIVATIVE_STEP;
    let mut fd = [(); 3].map(|_| {
        (
            SMatrix::<f64, NV, NV>::zeros(),
            SMatrix::<f64, K, NV>::zeros(),
        )
    });
    for k in 0..NV {
        let e = SVector::<f64, NV>::from_fn(|i, _| if i == k { h } else { 0.0 });
        let moves = [
            (solve(&step(q, &e), v, tau), solve(&step(q, &-e), v, tau)),
            (solve(q, &(v + e), tau), solve(q, &(v - e), tau)),
            (solve(q, v, &(tau + e)), solve(q, v, &(tau - e))),
        ];
        for ((plus, minus), (a, l)) in moves.into_iter().zip(fd.iter_mut()) {
            a.set_column(k, &((plus.0 - minus.0) / (2.0 * h)));
            l.set_column(k, &((plus.1 - minus.1) / (2.0 * h)));
        }
    }
    let ours = [
        (&d.ddq_dq, &d.dlambda_dq, "q"),
        (&d.ddq_dv, &d.dlambda_dv, "v"),
        (&d.ddq_dtau, &d.dlambda_dtau, "tau"),
    ];
    for ((a, l, wrt), (fa, fl)) in ours.into_iter().zip(&fd) {
        let (ea, el) = (
            max_rel(a.as_slice(), fa.as_slice()),
            max_rel(l.as_slice(), fl.as_slice()),
        );
        assert!(
            ea < tol,
            "{label}: ∂q̈/∂{wrt} is off the differences by {ea:e}"
        );
        assert!(
            el < tol,
            "{label}: ∂λ/∂{wrt} is off the differences by {el:e}"
        );
    }
    let out = constraint_dynamics(&model.terms(q, v), v, tau, set, settings).expect(label);
    assert_eq!(d.dynamics.qdd, out.qdd, "{label}: the solution");
}

/// Every foot of `robot` held by `kind` in `reference` at its pose in `q` moved by 1 cm
/// (so the Baumgarte position term pulls) with `gains`.
fn anchored_feet<const K: usize>(
    robot: &Solo,
    q: &SVector<f64, 19>,
    (kind, reference): (ContactType, ReferenceFrame),
    gains: Baumgarte,
) -> ConstraintSet<4, K> {
    let off = dynctl_runtime::nalgebra::Translation3::new(0.01, -0.01, 0.005);
    let turn = dynctl_runtime::nalgebra::Rotation3::from_euler_angles(0.02, -0.03, 0.01);
    let frames = FrameId::<4>::all();
    let set = frames[..K / kind.dimension()].iter().map(|&f| {
        let at = robot.frame_pose(f, q);
        let anchor = dynctl_runtime::nalgebra::IsometryMatrix3::from_parts(
            at.translation * off,
            at.rotation * turn,
        );
        RigidConstraintModel::to_world(kind, f, reference)
            .anchored_at(anchor)
            .with_baumgarte(gains)
    });
    ConstraintSet::new(set).expect("K rows")
}

#[test]
fn constraint_dynamics_derivatives_match_finite_differences() {
    let robot = solo();
    let mut rng = Rng::new(SEED + 7);
    let exact = ProximalSettings::default();
    let step = |q: &SVector<f64, 19>, d: &SVector<f64, 18>| robot.integrate(q, d, 1.0);
    let gains = Baumgarte::new(50.0, 10.0).expect("valid");
    for _ in 0..3 {
        let (q, v, tau) = floating_state(&mut rng, &robot);
        let x = (&q, &v, &tau);
        // The analytical route (the four-bar's below takes the dual one).
        let model = WithDerivatives(FloatingBase(&robot), robot.generic());
        for reference in [Local, LocalWorldAligned] {
            let label = format!("solo12 four 3D feet {reference:?}");
            let set = feet::<12>(&robot, Contact3D, reference);
            check_derivatives(&label, &model, step, x, (&set, &exact, DERIVATIVE_TOL));
            let label = format!("solo12 four 3D feet {reference:?}, Baumgarte");
            let set = anchored_feet::<12>(&robot, &q, (Contact3D, reference), gains);
            check_derivatives(&label, &model, step, x, (&set, &exact, DERIVATIVE_TOL));
            let label = format!("solo12 two 6D feet {reference:?}, Baumgarte");
            let set = anchored_feet::<12>(&robot, &q, (Contact6D, reference), gains);
            check_derivatives(&label, &model, step, x, (&set, &exact, DERIVATIVE_TOL));
        }
    }
    let arm = four_bar();
    let damped = ProximalSettings::new(1e-8, 200, 1e-14).expect("valid settings");
    let step = |q: &SVector<f64, 3>, d: &SVector<f64, 3>| q + d;
    for crank in [0.3, -0.7] {
        let q = closed(&arm, crank);
        let v = SVector::<f64, 3>::new(0.5, -0.2, 0.1);
        let tau = SVector::<f64, 3>::new(1.0, -0.5, 0.2);
        let gains = Baumgarte::new(40.0, 8.0).expect("valid");
        for (reference, gains) in [(Local, Some(gains)), (LocalWorldAligned, None)] {
            let label = format!("four-bar {reference:?} loop at {crank}");
            let set = closure(reference, gains);
            let settings = (&set, &damped, DAMPED_DERIVATIVE_TOL);
            check_derivatives(&label, &FixedBase(&arm), step, (&q, &v, &tau), settings);
        }
    }
}

#[test]
fn constraint_dynamics_derivatives_refuse_what_they_cannot_differentiate() {
    let arm = four_bar();
    let q = closed(&arm, 0.3);
    let (v, tau) = (SVector::<f64, 3>::new(0.5, -0.2, 0.1), SVector::zeros());
    // The planar loop's out-of-plane row: K is singular without damping.
    let set = closure(Local, None);
    let exact = ProximalSettings::default();
    let e = constraint_dynamics_derivatives(&FixedBase(&arm), &q, &v, &tau, &set, &exact);
    let e = e.expect_err("a singular KKT matrix");
    assert_eq!(e.kind(), ErrorKind::Constraint);
    assert!(
        e.to_string().contains("singular") && e.to_string().contains("mu > 0"),
        "{e}"
    );
    // A non-finite state: an error, never a NaN.
    let robot = solo();
    let (q, mut v, tau) = floating_state(&mut Rng::new(SEED + 8), &robot);
    v[9] = f64::INFINITY;
    let set = feet::<12>(&robot, Contact3D, Local);
    let e = constraint_dynamics_derivatives(&FloatingBase(&robot), &q, &v, &tau, &set, &exact);
    assert_eq!(e.expect_err("not finite").kind(), ErrorKind::Constraint);
}

/// Agreement of the analytical and the dual routes of `constraint_dynamics_derivatives`
/// relative to `1 + ‖∂‖∞` (both exact: roundoff of the solves).
const ROUTES_TOL: f64 = 1e-9;

/// The six derivatives of `a` and `b` agree to [`ROUTES_TOL`].
fn assert_same_derivatives<const NV: usize, const K: usize>(
    label: &str,
    a: &ConstraintDynamicsDerivatives<f64, NV, K>,
    b: &ConstraintDynamicsDerivatives<f64, NV, K>,
) {
    let pairs = [
        (a.ddq_dq.as_slice(), b.ddq_dq.as_slice(), "∂q̈/∂q"),
        (a.ddq_dv.as_slice(), b.ddq_dv.as_slice(), "∂q̈/∂v"),
        (a.ddq_dtau.as_slice(), b.ddq_dtau.as_slice(), "∂q̈/∂τ"),
        (a.dlambda_dq.as_slice(), b.dlambda_dq.as_slice(), "∂λ/∂q"),
        (a.dlambda_dv.as_slice(), b.dlambda_dv.as_slice(), "∂λ/∂v"),
        (
            a.dlambda_dtau.as_slice(),
            b.dlambda_dtau.as_slice(),
            "∂λ/∂τ",
        ),
    ];
    for (x, y, what) in pairs {
        let e = max_rel(x, y);
        assert!(
            e < ROUTES_TOL,
            "{label}: {what} of the two routes differ by {e:e}"
        );
    }
    assert!(
        b.ddq_dq.amax() > 1e-3 && b.dlambda_dq.amax() > 1e-3,
        "{label}: trivial"
    );
}

/// Two feet of Solo12 held to each other (a loop closure on the floating base), the contact
/// frames offset from the feet, with Baumgarte gains.
fn feet_loop<const K: usize>(kind: ContactType, reference: ReferenceFrame) -> ConstraintSet<4, K> {
    let [fl, fr, hl, hr] = FrameId::<4>::all();
    let gains = Baumgarte::new(30.0, 6.0).expect("valid");
    let offset = |x: f64| {
        dynctl_runtime::nalgebra::IsometryMatrix3::from_parts(
            dynctl_runtime::nalgebra::Translation3::new(x, -0.5 * x, 0.02),
            dynctl_runtime::nalgebra::Rotation3::from_euler_angles(0.1, x, -0.2),
        )
    };
    let held = RigidConstraintModel::between(kind, fl, fr, reference)
        .with_placements(offset(0.03), offset(-0.01))
        .with_baumgarte(gains);
    let rest = [hl, hr].map(|f| RigidConstraintModel::to_world(kind, f, reference));
    let all = [held].into_iter().chain(rest).take(K / kind.dimension());
    ConstraintSet::new(all).expect("K rows")
}

#[test]
fn analytical_route_equals_dual_route() {
    let robot = solo();
    let mut rng = Rng::new(SEED + 9);
    let exact = ProximalSettings::default();
    let gains = Baumgarte::new(50.0, 10.0).expect("valid");
    let (dual, analytical) = (
        FloatingBase(&robot),
        WithDerivatives(FloatingBase(&robot), robot.generic()),
    );
    for _ in 0..2 {
        let (q, v, tau) = floating_state(&mut rng, &robot);
        for reference in [Local, LocalWorldAligned] {
            let sets: [(String, ConstraintSet<4, 12>); 4] = [
                (
                    "four 3D feet".into(),
                    feet::<12>(&robot, Contact3D, reference),
                ),
                (
                    "four 3D feet, Baumgarte".into(),
                    anchored_feet::<12>(&robot, &q, (Contact3D, reference), gains),
                ),
                (
                    "two 6D feet, Baumgarte".into(),
                    anchored_feet::<12>(&robot, &q, (Contact6D, reference), gains),
                ),
                (
                    "two 6D feet held to each other".into(),
                    feet_loop::<12>(Contact6D, reference),
                ),
            ];
            let three = feet_loop::<9>(Contact3D, reference);
            for (name, set) in &sets {
                let label = format!("solo12 {name} {reference:?}");
                let a = constraint_dynamics_derivatives(&analytical, &q, &v, &tau, set, &exact);
                let d = constraint_dynamics_derivatives(&dual, &q, &v, &tau, set, &exact);
                assert_same_derivatives(&label, &a.expect(&label), &d.expect(&label));
            }
            let label = format!("solo12 three 3D feet, two held to each other {reference:?}");
            let a = constraint_dynamics_derivatives(&analytical, &q, &v, &tau, &three, &exact);
            let d = constraint_dynamics_derivatives(&dual, &q, &v, &tau, &three, &exact);
            assert_same_derivatives(&label, &a.expect(&label), &d.expect(&label));
        }
    }
    // A fixed base: the four-bar's damped loop.
    let arm = four_bar();
    let damped = ProximalSettings::new(1e-8, 200, 1e-14).expect("valid settings");
    let (dual, analytical) = (
        FixedBase(&arm),
        WithDerivatives(FixedBase(&arm), arm.generic()),
    );
    for crank in [0.3, -0.7] {
        let q = closed(&arm, crank);
        let v = SVector::<f64, 3>::from_fn(|_, _| rng.uniform(-0.5, 0.5));
        let tau = SVector::<f64, 3>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        for reference in [Local, LocalWorldAligned] {
            let label = format!("four-bar {reference:?} loop at {crank}");
            let set = closure(reference, Some(gains));
            let a = constraint_dynamics_derivatives(&analytical, &q, &v, &tau, &set, &damped);
            let d = constraint_dynamics_derivatives(&dual, &q, &v, &tau, &set, &damped);
            assert_same_derivatives(&label, &a.expect(&label), &d.expect(&label));
        }
    }
}
