//! The identification workflow on the UR5 (`robots/ur5.urdf`, generic model): an optimised
//! Fourier excitation within limits, a simulated run of the plant with joint friction and
//! measurement noise, weighted least squares on the base parameters and friction, and a
//! validation on a different trajectory; then the closest physically consistent parameters.
//!
//! The `identify` example prints the report; the crate's test checks it.

use crate::load_robot;
use dynctl::control::{ComputedTorque, PdGains};
use dynctl::friction::Coulomb;
use dynctl::identification::{
    excitation_condition, identify, optimise_excitation, parse_samples, physically_consistent,
    samples_to_csv, ConsistencyOptions, ExcitationLimits, FourierTrajectory, IdentificationOptions,
    Identified, Samples, SavitzkyGolay,
};
use dynctl::nalgebra::SVector;
use dynctl::sim::Simulator;
use dynctl::{
    Actuator, BaseRegressorModel, GenericBaseModel, GenericModel, Model, RegressorModel, RobotModel,
};
use dynctl_test_rng::Rng;

/// The UR5's joints.
pub const N: usize = 6;
/// Its base parameters.
pub const B: usize = 36;
/// Standard parameters (10 per body).
const P: usize = 10 * N;

/// The simulation and sampling step (s): 1 kHz, like a robot's log.
pub const DT: f64 = 1e-3;
/// The excitation's fundamental period (s) and its harmonics.
pub const PERIOD_S: f64 = 10.0;
const HARMONICS: usize = 5;
/// Periods recorded for identification (validation records one).
const PERIODS: f64 = 2.0;
/// Optimiser: instants per period scored and iterations.
const SCORE_SAMPLES: usize = 60;
const OPTIMISER_ITERATIONS: usize = 150;
/// Half-width of the differentiator for q̈ (samples): a 41 ms window, whose gain shortfall at
/// the fastest harmonic (π rad/s) is 4e-4 and whose noise gain is 1/(h·76).
const FILTER_HALF_WIDTH: usize = 20;
/// Measurement noise (standard deviations): positions (rad), velocities (rad/s), and
/// efforts as a fraction of each joint's effort limit.
const Q_NOISE: f64 = 1e-5;
const QD_NOISE: f64 = 1e-3;
const TAU_NOISE: f64 = 0.002;
/// The plant's Coulomb shape (and the identification's): tanh(q̇ / 0.1 rad/s).
const COULOMB: Coulomb = Coulomb::Smooth { velocity: 0.1 };

/// The UR5's home configuration and the excitation's range about it (rad), speed (rad/s)
/// and acceleration (rad/s²) limits.
const HOME: [f64; N] = [0.0, -1.57, 1.57, -1.57, -1.57, 0.0];
const RANGE: f64 = 1.0;
const SPEED: f64 = 1.0;
const ACCELERATION: f64 = 3.0;

/// What the workflow found.
pub struct Report {
    /// The base parameters' names, true values, estimates and standard deviations.
    pub names: Vec<String>,
    /// True base parameters.
    pub truth: Vec<f64>,
    /// Identified.
    pub estimate: Vec<f64>,
    /// Their standard deviations.
    pub std: Vec<f64>,
    /// True and identified friction `[F_v, F_c, τ_o]` per joint, and the standard deviations.
    pub friction: Vec<([f64; 3], [f64; 3], [f64; 3])>,
    /// Condition number of the stacked base regressor: random and optimised excitation.
    pub condition: (f64, f64),
    /// The identification's stacked `[Y_b Y_f]` condition number and samples used.
    pub identified: (f64, usize),
    /// Validation: RMS prediction error over RMS effort (%), with the least-squares and the
    /// physically consistent parameters.
    pub validation_error: f64,
    /// The same with the physically consistent parameters.
    pub consistent_error: f64,
    /// Whether the consistent refinement converged, and its iterations.
    pub consistent_converged: (bool, usize),
    /// Validation samples `(t, measured τ, predicted τ)`, every tenth.
    pub validation: Vec<(f64, SVector<f64, N>, SVector<f64, N>)>,
    /// The joint names.
    pub joints: Vec<String>,
    /// The standard deviation of each joint's effort measurement noise (N·m).
    pub effort_noise: Vec<f64>,
    /// The identification run's log in the CSV format (`identification::csv`).
    pub log: String,
}

/// The plant's joint friction (its URDF has none): viscous (N·m·s/rad), Coulomb (N·m) and
/// offset (N·m) per joint. The wrist's are small because its links are light (joint 6 moves
/// 1.3e-4 kg·m²): friction much stiffer than `M/h` would make the fixed-step plant unstable.
const FRICTION: [[f64; 3]; N] = [
    [2.0, 3.0, 0.3],
    [2.0, 3.0, -0.5],
    [1.0, 1.5, 0.2],
    [0.5, 0.8, 0.1],
    [0.2, 0.3, -0.05],
    [0.01, 0.01, 0.005],
];

/// The UR5 with this example's joint friction (viscous, Coulomb, offset per joint).
pub fn ur5_with_friction() -> Model {
    let mut m = load_robot("ur5.urdf");
    for (j, [viscous, coulomb, offset]) in m.joints.iter_mut().zip(FRICTION) {
        j.actuator = Actuator {
            armature: 0.0,
            viscous,
            coulomb,
            offset,
        };
    }
    m
}

fn limits() -> ExcitationLimits<N> {
    let home = SVector::from(HOME);
    ExcitationLimits::new(
        home.add_scalar(-RANGE),
        home.add_scalar(RANGE),
        SVector::repeat(SPEED),
        SVector::repeat(ACCELERATION),
    )
    .expect("valid limits")
}

/// Joint `i`'s effort limit (N·m; 100 where the description has none): the scale of its
/// measurement noise.
fn effort_limit(model: &Model, i: usize) -> f64 {
    model.joints[i].limits.map_or(100.0, |l| l.effort)
}

/// Runs the plant along `traj` for `duration` under computed torque on its own model and logs
/// `(t, q, q̇, τ)` with measurement noise.
fn record(
    plant: &GenericModel<N>,
    traj: &FourierTrajectory<N>,
    duration: f64,
    rng: &mut Rng,
) -> Samples<N> {
    let a = RegressorModel::<N, P>::actuators(plant);
    let sim = Simulator::new(plant.clone(), DT)
        .with_friction(a, COULOMB)
        .expect("valid friction");
    let mut law = ComputedTorque::new(
        plant.clone(),
        PdGains::critically_damped(20.0).expect("valid gains"),
    );
    let r0 = traj.sample(0.0);
    let rec = sim
        .run(&mut law, |t| traj.sample(t), &r0.pos, &r0.vel, duration)
        .expect("valid settings");
    let limit: SVector<f64, N> = SVector::from_fn(|i, _| effort_limit(plant.model(), i));
    let mut noise = |s: f64| SVector::<f64, N>::from_fn(|_, _| s * rng.normal());
    let mut s = Samples::default();
    for k in 0..rec.len() {
        s.t.push(rec.t[k]);
        s.q.push(rec.q[k] + noise(Q_NOISE));
        s.qd.push(rec.qd[k] + noise(QD_NOISE));
        s.tau
            .push(rec.tau[k] + noise(TAU_NOISE).component_mul(&limit));
    }
    s
}

/// The identified parameters with `base` in place of the least-squares estimate.
fn with_base(id: &Identified<N, B>, base: &[f64]) -> Identified<N, B> {
    Identified {
        base: SVector::from_column_slice(base),
        ..id.clone()
    }
}

/// The whole workflow (deterministic: seeded excitation and noise).
pub fn run() -> Report {
    let model = ur5_with_friction();
    let plant = GenericModel::<N>::new(model.clone(), Some("tool0")).expect("the UR5");
    let base: GenericBaseModel<N, B> = plant.clone().with_base_parameters().expect("B = 36");
    let lim = limits();
    let omega = core::f64::consts::TAU / PERIOD_S;
    let start = FourierTrajectory::random(&lim, omega, HARMONICS, 1).expect("excitation");
    let c0 = excitation_condition::<_, N, B>(&base, &start, SCORE_SAMPLES);
    let (traj, c1) =
        optimise_excitation::<_, N, B>(&base, start, &lim, SCORE_SAMPLES, OPTIMISER_ITERATIONS, 2);
    let mut rng = Rng::new(3);
    // Through the CSV format, the path a robot's own log takes (`read_samples` for a file).
    let names = plant.joint_names();
    let logged = samples_to_csv(&record(&plant, &traj, PERIODS * PERIOD_S, &mut rng), &names);
    let samples = parse_samples(&logged, &names).expect("the CSV just written");
    let opts = IdentificationOptions {
        coulomb: COULOMB,
        filter: SavitzkyGolay::new(FILTER_HALF_WIDTH).expect("a positive half-width"),
        ..IdentificationOptions::default()
    };
    let id = identify::<_, N, B>(&base, &samples, &opts).expect("identifiable");
    let other = FourierTrajectory::random(&lim, omega, HARMONICS, 4).expect("excitation");
    let validation = record(&plant, &other, PERIOD_S, &mut rng)
        .with_accelerations(&opts.filter)
        .expect("uniform samples");
    let err = id.relative_error(&base, &validation).expect("q̈");
    // A deliberately rough prior (the CAD values off by 30 %) for the directions the data
    // do not determine.
    let prior: Vec<f64> = RegressorModel::<N, P>::parameters(&plant)
        .iter()
        .map(|x| 1.3 * x)
        .collect();
    let consistent =
        physically_consistent(base.base(), &id, &prior, &ConsistencyOptions::default())
            .expect("sizes match");
    let cons_err = with_base(&id, &consistent.base)
        .relative_error(&base, &validation)
        .expect("q̈");
    let qdd = validation.qdd.as_deref().unwrap_or_default();
    let points = (0..validation.len())
        .step_by(10)
        .map(|k| {
            let p = id.predict(&base, &validation.q[k], &validation.qd[k], &qdd[k]);
            (validation.t[k], validation.tau[k], p)
        })
        .collect();
    let truth = base.base_parameters();
    Report {
        names: base
            .base_parameter_names()
            .iter()
            .map(|s| s.to_string())
            .collect(),
        truth: truth.iter().copied().collect(),
        estimate: id.base.iter().copied().collect(),
        std: id.base_std.iter().copied().collect(),
        friction: (0..N)
            .map(|i| {
                let a = model.joints[i].actuator;
                (
                    [a.viscous, a.coulomb, a.offset],
                    id.friction[i],
                    id.friction_std[i],
                )
            })
            .collect(),
        condition: (c0, c1),
        identified: (id.condition, id.samples),
        validation_error: err,
        consistent_error: cons_err,
        consistent_converged: (consistent.converged, consistent.iterations),
        validation: points,
        joints: plant.joint_names().iter().map(|s| s.to_string()).collect(),
        effort_noise: (0..N)
            .map(|i| TAU_NOISE * effort_limit(&model, i))
            .collect(),
        log: logged,
    }
}
