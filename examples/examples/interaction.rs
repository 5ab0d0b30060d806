//! Interaction control on the Panda: the tool touches a compliant surface (k = 10 kN/m,
//! 2 cm below it) first under task-space impedance (the reference goes 2 cm into the
//! surface: the contact force is that of the impedance's spring in series with the
//! surface), then under hybrid force/motion control (10 N pressed down while the tool slides
//! 5 cm along the surface). Prints force tracking and position errors and writes an SVG
//! plot (contact force against its reference, position error).
//!
//! `cargo run --release -p dynctl-examples --example interaction [plot.svg]`

use dynctl::control::{
    HybridForceMotion, HybridGains, HybridReference, ImpedanceGains, NullSpacePosture, PdGains,
    Saturated, TaskImpedance, TaskReference,
};
use dynctl::nalgebra::{SVector, Vector3};
use dynctl::sim::plot::{Curve, Ink, Signals};
use dynctl::sim::{CompliantWall, Simulator};
use dynctl::trajectory::Lspb;
use dynctl::{GenericModel, Model, Record, RobotModel};
use dynctl_examples::{generic, load_robot, mass_diagonal, output_path, panda_ready, panda_tip};

/// The surface's stiffness (N/m) and damping (N·s/m): a soft rubber pad.
const WALL_STIFFNESS: f64 = 1e4;
const WALL_DAMPING: f64 = 60.0;
/// How far below the tool the surface starts (m).
const GAP: f64 = 0.02;
/// The impedance's vertical stiffness (N/m) and how far into the surface its reference goes.
const IMPEDANCE_Z: f64 = 500.0;
const INTO_WALL: f64 = 0.02;
/// The hybrid law's pressing force (N) and slide along x (m).
const PRESS: f64 = 10.0;
const SLIDE: f64 = 0.05;
/// Each phase's duration (s), and when its steady state is judged (s).
const DURATION: f64 = 4.0;
const SETTLED: f64 = 2.5;

/// The contact force on the tool (N, upwards) per sample.
fn contact_force<const N: usize>(rec: &Record<N>) -> Vec<(f64, f64)> {
    rec.t
        .iter()
        .zip(&rec.wrench)
        .map(|(t, w)| (*t, w[2]))
        .collect()
}

/// Component `i` of the position error (mm) per sample.
fn error_mm<const N: usize>(rec: &Record<N>, i: usize) -> Vec<(f64, f64)> {
    (0..rec.len())
        .map(|k| (rec.t[k], 1e3 * rec.error(k)[i]))
        .collect()
}

/// The largest |f − f_ref| after [`SETTLED`] (N).
fn force_error(force: &[(f64, f64)], reference: &[(f64, f64)]) -> f64 {
    force
        .iter()
        .zip(reference)
        .filter(|((t, _), _)| *t >= SETTLED)
        .map(|((_, f), (_, r))| (f - r).abs())
        .fold(0.0, f64::max)
}

/// What both phases share: the robot, its start, the surface and the posture.
struct Setup<const N: usize> {
    model: Model,
    robot: GenericModel<N>,
    q0: SVector<f64, N>,
    p0: Vector3<f64>,
    hold: TaskReference,
    wall: CompliantWall,
    posture: NullSpacePosture<N>,
    sim: Simulator<GenericModel<N>, N>,
}

/// Phase 1: impedance with the robot's own inertia, the reference 2 cm into the surface.
/// The record and the series-spring prediction of the force.
fn impedance_phase<const N: usize>(s: &Setup<N>) -> (Record<N>, Vec<(f64, f64)>) {
    let down = Lspb::new(GAP + INTO_WALL, 0.05, 0.2).expect("valid limits");
    let stiffness = SVector::<f64, 6>::from([1000.0, 1000.0, IMPEDANCE_Z, 60.0, 60.0, 60.0]);
    let inertia = SVector::<f64, 6>::from([3.0, 3.0, 3.0, 0.05, 0.05, 0.05]);
    let gains = ImpedanceGains::damping_ratio(stiffness, &inertia, 1.0).expect("positive gains");
    let law = TaskImpedance::<_, N, 6>::new(s.robot.clone(), gains).with_posture(s.posture);
    let mut law = Saturated::from_effort_limits(law, &s.robot, &s.model).expect("effort limits");
    let reference = |t: f64| {
        let (x, xd, xdd) = down.sample(t);
        TaskReference {
            position: s.p0 - Vector3::z() * x,
            linear_velocity: -Vector3::z() * xd,
            linear_acceleration: -Vector3::z() * xdd,
            ..s.hold
        }
    };
    let rec = s
        .sim
        .run_with_environment(
            &mut law,
            reference,
            &s.wall,
            &s.q0,
            &SVector::zeros(),
            DURATION,
        )
        .expect("valid settings");
    // Springs in series: f = K k/(K + k) · (depth of the reference in the surface).
    let series = IMPEDANCE_Z * WALL_STIFFNESS / (IMPEDANCE_Z + WALL_STIFFNESS);
    let prediction = rec
        .t
        .iter()
        .map(|&t| (t, series * (down.position(t) - GAP).max(0.0)))
        .collect();
    (rec, prediction)
}

/// Phase 2: hybrid force/motion, z force-controlled, x, y and the orientation tracked. The
/// record and the commanded force.
fn hybrid_phase<const N: usize>(s: &Setup<N>) -> (Record<N>, Vec<(f64, f64)>) {
    let ramp = Lspb::new(1.0, 1.0, 2.0).expect("valid limits"); // force ramp over 1.5 s
    let slide = Lspb::new(SLIDE, 0.04, 0.1).expect("valid limits");
    let gains = HybridGains::new(
        SVector::repeat(400.0),
        SVector::repeat(40.0),
        SVector::repeat(0.1),
        SVector::repeat(50.0),
    )
    .expect("positive gains");
    let axes = [true, true, false, true, true, true];
    let law = HybridForceMotion::<_, N, 6>::new(s.robot.clone(), gains, axes)
        .expect("one force axis")
        .with_posture(s.posture);
    let mut law = Saturated::from_effort_limits(law, &s.robot, &s.model).expect("effort limits");
    let pressing = |t: f64| PRESS * ramp.position(t);
    let reference = |t: f64| {
        let (x, xd, xdd) = slide.sample(t - 1.0);
        HybridReference {
            motion: TaskReference {
                position: s.p0 + Vector3::x() * x,
                linear_velocity: Vector3::x() * xd,
                linear_acceleration: Vector3::x() * xdd,
                ..s.hold
            },
            force: SVector::from([0.0, 0.0, -pressing(t), 0.0, 0.0, 0.0]),
        }
    };
    let rec = s
        .sim
        .run_with_sensor(
            &mut law,
            reference,
            &s.wall,
            &s.q0,
            &SVector::zeros(),
            DURATION,
        )
        .expect("valid settings");
    let commanded = rec.t.iter().map(|&t| (t, pressing(t))).collect();
    (rec, commanded)
}

/// The largest tangential (x, y) position error after [`SETTLED`] (m).
fn tangential<const N: usize>(rec: &Record<N>) -> f64 {
    (0..rec.len())
        .filter(|&k| rec.t[k] >= SETTLED)
        .map(|k| rec.error(k)[0].abs().max(rec.error(k)[1].abs()))
        .fold(0.0, f64::max)
}

/// Writes the four panels: each phase's force against its reference and position error.
fn plot<const N: usize>(
    imp: &Record<N>,
    imp_ref: &[(f64, f64)],
    hyb: &Record<N>,
    hyb_ref: &[(f64, f64)],
) {
    let path = output_path("interaction.svg");
    let (imp_f, hyb_f) = (contact_force(imp), contact_force(hyb));
    let (ix, iz) = (error_mm(imp, 0), error_mm(imp, 2));
    let (hx, hy) = (error_mm(hyb, 0), error_mm(hyb, 1));
    let line = |name, color, dashed, points| Curve {
        name,
        color,
        dashed,
        points,
    };
    let figure = Signals::new("Panda on a compliant surface: impedance, then hybrid force/motion")
        .panel(
            "impedance: contact force",
            "f_z [N]",
            &[
                line("measured", Ink::Palette(0), false, &imp_f),
                line("series-spring prediction", Ink::Black, true, imp_ref),
            ],
        )
        .panel(
            "impedance: position error p_d − p",
            "error [mm]",
            &[
                line("x", Ink::Palette(0), false, &ix),
                line("z (into the surface)", Ink::Palette(2), false, &iz),
            ],
        )
        .panel(
            "hybrid: contact force",
            "f_z [N]",
            &[
                line("measured", Ink::Palette(0), false, &hyb_f),
                line("commanded", Ink::Black, true, hyb_ref),
            ],
        )
        .panel(
            "hybrid: position error p_d − p along the surface",
            "error [mm]",
            &[
                line("x (sliding)", Ink::Palette(0), false, &hx),
                line("y", Ink::Palette(2), false, &hy),
            ],
        );
    match figure.write(&path) {
        Ok(()) => println!("  plot written to {}", path.display()),
        Err(e) => eprintln!("error: {e}"),
    }
}

fn run<const N: usize>(model: Model) {
    let tip = panda_tip(&model);
    let robot: GenericModel<N> = generic::<N>(model.clone(), tip);
    let q0 = panda_ready::<N>();
    let start = robot.forward_kinematics(&q0);
    let p0 = start.translation.vector;
    let wall = CompliantWall::new(
        p0 - Vector3::z() * GAP,
        Vector3::z(),
        WALL_STIFFNESS,
        WALL_DAMPING,
    )
    .expect("a valid surface");
    let posture = NullSpacePosture {
        q_rest: q0,
        gains: PdGains::critically_damped(5.0)
            .and_then(|g| g.scaled(&mass_diagonal(&robot, &q0)))
            .expect("valid gains"),
    };
    let sim = Simulator::new(robot.clone(), 1e-3);
    let setup = Setup {
        model,
        robot,
        q0,
        p0,
        hold: TaskReference::hold(&start),
        wall,
        posture,
        sim,
    };
    let (imp, imp_ref) = impedance_phase(&setup);
    let (hyb, hyb_ref) = hybrid_phase(&setup);
    let (imp_f, hyb_f) = (contact_force(&imp), contact_force(&hyb));
    println!("Panda ({N} joints) on a compliant surface (k = {WALL_STIFFNESS} N/m, {GAP} m below the tool):");
    println!("  impedance (K_z = {IMPEDANCE_Z} N/m, reference {INTO_WALL} m into the surface):");
    println!(
        "    contact force {:.3} N, series-spring prediction {:.3} N (largest gap after {SETTLED} s {:.3e} N)",
        imp_f.last().expect("samples").1,
        imp_ref.last().expect("samples").1,
        force_error(&imp_f, &imp_ref)
    );
    println!(
        "    z error {:.2} mm (the compliance at work), x/y error after {SETTLED} s {:.3e} m",
        1e3 * imp.error(imp.len() - 1)[2],
        tangential(&imp)
    );
    println!("  hybrid force/motion ({PRESS} N down, {SLIDE} m slide along x):");
    println!(
        "    contact force {:.3} N, largest force error after {SETTLED} s {:.3e} N",
        hyb_f.last().expect("samples").1,
        force_error(&hyb_f, &hyb_ref)
    );
    println!(
        "    x/y error after {SETTLED} s {:.3e} m, orientation {:.3e} rad",
        tangential(&hyb),
        hyb.max_error_after(SETTLED, 3..6)
    );
    plot(&imp, &imp_ref, &hyb, &hyb_ref);
}

fn main() {
    let model = load_robot("panda.urdf");
    match model.dof() {
        9 => run::<9>(model),
        7 => run::<7>(model),
        n => eprintln!("error: expected the Panda with 7 or 9 joints, got {n}"),
    }
}
