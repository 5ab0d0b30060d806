//! Solo12 dropped from 0.1 m onto rigid ground (`FloatingSimulator` with Moreau–Jean contacts)
//! under the whole-body QP (`WholeBodyQp`: friction cones, unilateral normal forces, torque
//! limits): it catches itself, stands, moves its centre of mass along a circle, then lifts
//! its front-right foot while the other three hold. Prints the contact forces, the centre of
//! mass's tracking error, the friction-cone margin and the QP's solve time, and writes a plot
//! (the centre of mass against its reference, each foot's normal force).
//!
//! `cargo run --release -p dynctl-examples --example stand [plot.svg]`

use dynctl::control::{ComReference, FootTask, TaskGains, TaskWeights, WholeBodyController};
use dynctl::control::{WholeBodyCommand, WholeBodyState};
use dynctl::control::{WholeBodyGains, WholeBodyQp, WholeBodyQpSettings, WholeBodyReference};
use dynctl::nalgebra::{SVector, Vector3};
use dynctl::sim::plot::{Curve, Ink, Signals};
use dynctl::sim::{ContactModel, ContactReport, Contacts, FloatingSimulator, Plane, RigidContact};
use dynctl::GenericFloatingModel;
use dynctl::{FloatingFramesModel, FloatingModel, FrameId, GenericFloatingFramesModel};
use dynctl_examples::{output_path, workspace_root};
use std::time::Instant;

type Solo = GenericFloatingFramesModel<19, 18, 4>;
type State = WholeBodyState<19, 18, 4>;
const FEET: [&str; 4] = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];
/// The legs' standing angles (rad): hip abduction, hip flexion, knee; front and hind.
const FRONT: [f64; 3] = [0.0, 0.8, -1.6];
const HIND: [f64; 3] = [0.0, -0.8, 1.6];
/// Control and simulation step (s): the QP runs at 1 kHz.
const DT: f64 = 0.001;
/// Drop height of the feet (m).
const DROP: f64 = 0.1;
/// Ground friction (the QP plans with 0.8 of it, a margin for the simulator's impulses).
const MU: f64 = 0.8;
const PLAN_MU: f64 = 0.8 * MU;
/// Solo12's joint effort limit (N m, its actuators' peak).
const TORQUE_LIMIT: f64 = 2.7;
/// The phases (s after touchdown): stand up to the nominal height, circle, shift over the
/// three feet that will hold, lift the front-right foot; the end.
const STAND: f64 = 0.6;
const CIRCLE: f64 = 1.0;
const SHIFT: f64 = 4.2;
const LIFT: f64 = 5.0;
const END: f64 = 6.2;
/// The circle: radius (m) and angular rate (rad/s), two turns.
const RADIUS: f64 = 0.02;
const RATE: f64 = 2.0 * std::f64::consts::PI * 2.0 / (SHIFT - CIRCLE);
/// The lifted foot, how high and how fast (m, s).
const LIFTED: usize = 1;
const LIFT_HEIGHT: f64 = 0.04;
const LIFT_TIME: f64 = 0.3;
/// How far the centre of mass moves towards the three feet's centroid before the lift.
const SHIFT_FRACTION: f64 = 0.7;
/// The rows printed: one every this many steps.
const PRINT_EVERY: usize = 250;

fn solo() -> Result<Solo, dynctl::Error> {
    let options = dynctl_codegen::ParseOptions {
        floating_base: true,
        ..Default::default()
    };
    let path = workspace_root().join("robots/solo12.urdf");
    let model = dynctl_codegen::load_model_with(&path, options)
        .map_err(|e| dynctl::Error::new(dynctl::ErrorKind::Model, e.to_string()))?
        .model;
    GenericFloatingModel::<19, 18>::new(model)?.with_frames(FEET)
}

/// The standing configuration with the feet `height` above the ground.
fn standing(robot: &Solo, height: f64) -> SVector<f64, 19> {
    let mut q = robot.neutral();
    for (leg, angles) in [("FL", FRONT), ("FR", FRONT), ("HL", HIND), ("HR", HIND)] {
        for (joint, angle) in ["HAA", "HFE", "KFE"].iter().zip(angles) {
            let i = robot
                .joint_index(&format!("{leg}_{joint}"))
                .expect("a Solo12 joint");
            q[7 + i] = angle;
        }
    }
    let lowest = FrameId::<4>::all()
        .map(|k| robot.frame_pose(k, &q).translation.vector.z)
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    q[2] += height - lowest;
    q
}

/// A smooth step from 0 to 1 over `[0, 1]` (zero velocity at both ends) and its derivative.
fn smooth(s: f64) -> (f64, f64) {
    let s = s.clamp(0.0, 1.0);
    (s * s * (3.0 - 2.0 * s), 6.0 * s * (1.0 - s))
}

/// The plan: the centre of mass's reference and each foot's task at `t` after touchdown.
struct Plan {
    touchdown_com: Vector3<f64>,
    home: Vector3<f64>,
    over_three: Vector3<f64>,
    feet: [Vector3<f64>; 4],
}

impl Plan {
    fn at(&self, t: f64) -> (ComReference, [FootTask; 4]) {
        let mut feet = [FootTask::Stance; 4];
        let com = if t < CIRCLE {
            let (s, ds) = smooth(t / STAND);
            let d = self.home - self.touchdown_com;
            let mut r = ComReference::at(self.touchdown_com + d * s);
            r.velocity = d * (ds / STAND);
            r
        } else if t < SHIFT {
            let a = RATE * (t - CIRCLE);
            let (c, s) = (a.cos(), a.sin());
            ComReference {
                position: self.home + Vector3::new(RADIUS * (c - 1.0), RADIUS * s, 0.0),
                velocity: Vector3::new(-s, c, 0.0) * (RADIUS * RATE),
                acceleration: Vector3::new(-c, -s, 0.0) * (RADIUS * RATE * RATE),
            }
        } else {
            let (s, ds) = smooth((t - SHIFT) / (LIFT - SHIFT - 0.2));
            let d = self.over_three - self.home;
            let mut r = ComReference::at(self.home + d * s);
            r.velocity = d * (ds / (LIFT - SHIFT - 0.2));
            r
        };
        if t >= LIFT {
            let (s, ds) = smooth((t - LIFT) / LIFT_TIME);
            feet[LIFTED] = FootTask::Swing {
                position: self.feet[LIFTED] + Vector3::z() * (LIFT_HEIGHT * s),
                velocity: Vector3::z() * (LIFT_HEIGHT * ds / LIFT_TIME),
                acceleration: Vector3::zeros(),
            };
        }
        (com, feet)
    }
}

/// What the run recorded, one entry per step after touchdown.
#[derive(Default)]
struct Log {
    t: Vec<f64>,
    com: Vec<Vector3<f64>>,
    reference: Vec<Vector3<f64>>,
    normal: [Vec<(f64, f64)>; 4],
    solve: Vec<f64>,
    /// Clarabel's own time of each solve (s).
    clarabel: Vec<f64>,
    /// Over the stance feet, once standing: least normal force, largest |f_t| / (μ f_n).
    min_normal: f64,
    max_ratio: f64,
}

fn main() -> Result<(), dynctl::Error> {
    let robot = solo()?;
    let nominal = standing(&robot, 0.0);
    let q_drop = standing(&robot, DROP);
    let ground = RigidContact::new(Plane::ground(), MU)?;
    let contacts = Contacts::<4, 12>::new(robot.frame_names(), &FEET, ContactModel::Rigid(ground))?;
    let sim = FloatingSimulator::new(robot.clone(), DT);
    let gains = WholeBodyGains {
        com: TaskGains::critically_damped(8.0)?,
        orientation: TaskGains::critically_damped(10.0)?,
        foot: TaskGains::critically_damped(25.0)?,
        posture: TaskGains::critically_damped(6.0)?,
    };
    let weights = TaskWeights {
        com: 1.0,
        orientation: 0.5,
        foot: 1.0,
        posture: 1e-3,
        regularisation: 1e-6,
    };
    let settings = WholeBodyQpSettings::new(PLAN_MU, TORQUE_LIMIT);
    let home_state = State::new(&robot, &nominal, &SVector::zeros());
    let hold = |feet| WholeBodyReference {
        com: ComReference::at(home_state.com),
        posture: nominal,
        feet,
    };
    let mut qp = WholeBodyQp::new(
        &home_state,
        &hold([FootTask::Stance; 4]),
        gains,
        weights,
        settings,
    )?;
    let feet0 = home_state.terms.poses.map(|p| p.translation.vector);
    let centroid = (feet0[0] + feet0[2] + feet0[3]) / 3.0;
    let home = home_state.com;
    let over_three = home + (Vector3::new(centroid.x, centroid.y, home.z) - home) * SHIFT_FRACTION;

    // Flight: every foot free, the posture held; touchdown when a foot reports a force.
    let (mut q, mut v) = (q_drop, SVector::<f64, 18>::zeros());
    let mut reports = [ContactReport::default(); 4];
    let mut t = 0.0;
    while reports.iter().all(|r| r.normal_force == 0.0) {
        let state = State::new(&robot, &q, &v);
        let cmd = qp.control(&state, &hold([FootTask::Free; 4]))?;
        (q, v) = sim.step_with_contacts(&contacts, t, (&q, &v), |_, _, _| cmd.tau, &mut reports)?;
        t += DT;
    }
    let touchdown = t;
    let state = State::new(&robot, &q, &v);
    println!(
        "touchdown at t = {touchdown:.3} s, base falling at {:.2} m/s",
        (state.base_orientation() * v.fixed_rows::<3>(0)).z
    );
    let plan = Plan {
        touchdown_com: state.com,
        home,
        over_three,
        feet: feet0,
    };
    let log = stand(
        &robot,
        &sim,
        &contacts,
        &mut qp,
        &plan,
        nominal,
        (q, v),
        touchdown,
    )?;
    summary(&log)
}

/// Runs the plan from touchdown and logs it.
#[allow(clippy::too_many_arguments)]
fn stand(
    robot: &Solo,
    sim: &FloatingSimulator<Solo, 19, 18>,
    contacts: &Contacts<4, 12>,
    qp: &mut WholeBodyQp<19, 18, 4>,
    plan: &Plan,
    posture: SVector<f64, 19>,
    (mut q, mut v): (SVector<f64, 19>, SVector<f64, 18>),
    touchdown: f64,
) -> Result<Log, dynctl::Error> {
    let mut log = Log {
        min_normal: f64::INFINITY,
        ..Log::default()
    };
    let mut reports = [ContactReport::default(); 4];
    println!(
        "    t  phase   f_z FL    FR    HL    HR [N]  CoM err [mm]  cone margin  QP [ms] iters"
    );
    for step in 0..(END / DT) as usize {
        let t = step as f64 * DT;
        let (com, feet) = plan.at(t);
        let state = State::new(robot, &q, &v);
        let reference = WholeBodyReference { com, posture, feet };
        let clock = Instant::now();
        let cmd: WholeBodyCommand<18, 4> = qp.control(&state, &reference)?;
        let elapsed = clock.elapsed().as_secs_f64();
        (q, v) = sim.step_with_contacts(
            contacts,
            touchdown + t,
            (&q, &v),
            |_, _, _| cmd.tau,
            &mut reports,
        )?;
        log.t.push(t);
        log.com.push(state.com);
        log.reference.push(com.position);
        log.solve.push(elapsed);
        log.clarabel.push(qp.report().solve_time);
        let stance = feet.map(|f| f == FootTask::Stance);
        let mut ratio = 0.0_f64;
        for k in 0..4 {
            log.normal[k].push((t, reports[k].normal_force));
            if stance[k] && t > STAND {
                log.min_normal = log.min_normal.min(reports[k].normal_force);
                ratio = ratio.max(reports[k].friction_ratio() / MU);
            }
        }
        log.max_ratio = log.max_ratio.max(ratio);
        if step % PRINT_EVERY == 0 {
            let phase = match t {
                t if t < CIRCLE => "stand ",
                t if t < SHIFT => "circle",
                t if t < LIFT => "shift ",
                _ => "3 feet",
            };
            let report = qp.report();
            println!(
                "{t:5.2}  {phase} {:6.2} {:5.2} {:5.2} {:5.2}      {:8.3}      {:7.3}    {:6.3} {:4}",
                reports[0].normal_force,
                reports[1].normal_force,
                reports[2].normal_force,
                reports[3].normal_force,
                (state.com - com.position).norm() * 1e3,
                1.0 - ratio,
                elapsed * 1e3,
                report.iterations
            );
        }
    }
    Ok(log)
}

/// Prints the solve times and the summary line, writes the plot.
fn summary(log: &Log) -> Result<(), dynctl::Error> {
    let mut times = log.solve.clone();
    times.sort_by(f64::total_cmp);
    let pick = |p: f64| times[((times.len() - 1) as f64 * p) as usize] * 1e3;
    let mean = times.iter().sum::<f64>() / times.len() as f64 * 1e3;
    println!(
        "QP per control step ({} steps, 42 variables, 4 friction cones): mean {mean:.3} ms, \
         median {:.3} ms, p99 {:.3} ms, max {:.3} ms; Clarabel's solve alone: mean {:.3} ms",
        times.len(),
        pick(0.5),
        pick(0.99),
        pick(1.0),
        log.clarabel.iter().sum::<f64>() / log.clarabel.len() as f64 * 1e3
    );
    let tracked: Vec<f64> = (0..log.t.len())
        .filter(|&i| log.t[i] > STAND)
        .map(|i| (log.com[i] - log.reference[i]).norm_squared())
        .collect();
    let rms = (tracked.iter().sum::<f64>() / tracked.len() as f64).sqrt();
    let path = output_path("stand.svg");
    let series = |i: usize, of: &[Vector3<f64>]| -> Vec<(f64, f64)> {
        log.t
            .iter()
            .zip(of)
            .map(|(&t, c)| (t, c[i] * 1e3))
            .collect()
    };
    let (x, xr) = (series(0, &log.com), series(0, &log.reference));
    let (y, yr) = (series(1, &log.com), series(1, &log.reference));
    let line = |name, color, dashed, points| Curve {
        name,
        color,
        dashed,
        points,
    };
    let normals: Vec<Curve> = (0..4)
        .map(|k| line(FEET[k], Ink::Palette(k), false, &log.normal[k][..]))
        .collect();
    Signals::new("Solo12 under the whole-body QP: touchdown, stand, circle, three feet")
        .with_caption(
            "t = 0 at touchdown; rigid ground (Moreau–Jean), μ = 0.8, the QP planning with 0.64",
        )
        .panel(
            "centre of mass x",
            "x [mm]",
            &[
                line("measured", Ink::Palette(0), false, &x),
                line("reference", Ink::Black, true, &xr),
            ],
        )
        .panel(
            "centre of mass y",
            "y [mm]",
            &[
                line("measured", Ink::Palette(1), false, &y),
                line("reference", Ink::Black, true, &yr),
            ],
        )
        .panel("normal force per foot", "f_n [N]", &normals)
        .write(&path)?;
    println!("plot: {}", path.display());
    println!(
        "stand: CoM RMS error {:.2} mm, min normal force {:.2} N, max friction ratio {:.3}",
        rms * 1e3,
        log.min_normal,
        log.max_ratio
    );
    Ok(())
}
