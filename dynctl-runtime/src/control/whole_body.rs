//! The task interface of the whole-body laws of a floating-base robot in contact
//! ([`ContactInverseDynamicsControl`](super::ContactInverseDynamicsControl) and, with the `wbc`
//! feature, `WholeBodyQp`): the measured [`WholeBodyState`], the [`WholeBodyReference`]
//! (centre of mass, base orientation and posture, one [`FootTask`] per frame), the
//! [`WholeBodyGains`] and [`TaskWeights`], and the weighted least squares over `q̈` that both
//! laws minimise.
//!
//! Every task asks for an acceleration `A q̈ ≈ b` with PD feedback on its error:
//!
//! | task | `A` | `b` |
//! | --- | --- | --- |
//! | centre of mass | `J_c` (3×NV) | `c̈_d + K_p (c_d − c) + K_d (ċ_d − J_c v) − J̇_c v` |
//! | base orientation | the rows `v̇[3..6]` (the base's angular acceleration, base axes) | `K_p Rᵀ log(R_d Rᵀ) − K_d ω` |
//! | swing foot `k` | `J_k[0..3]` (its origin's linear rows, world axes) | `p̈_d + K_p (p_d − p) + K_d (ṗ_d − J_k v) − J̇_k v` |
//! | posture | the joint rows `v̇[6..]` | `K_p (q_d − q)[7..] − K_d v[6..]` |
//!
//! and the laws minimise `Σ wᵢ ‖Aᵢ q̈ − bᵢ‖² + ε ‖q̈‖²` ([`TaskWeights`]) with the stance
//! feet held (`J_k[0..3] q̈ = −J̇_k v`, no slip, no lift-off).

use crate::nalgebra::{Quaternion, SMatrix, SVector, UnitQuaternion, Vector3};
use crate::{Error, ErrorKind, FloatingCentroidalModel, FloatingFramesModel, FramesDynamicsTerms};
use alloc::format;

/// Entries of `v` (and `q̈`) that belong to the free flyer: its linear and angular velocity.
pub(crate) const BASE_NV: usize = 6;
/// Entries of `q` that belong to the free flyer: its position and quaternion.
const BASE_NQ: usize = 7;
/// Offset of the base's angular velocity (base axes) in `v`.
const ANGULAR: usize = 3;

/// The measured state of a floating-base robot and the terms every whole-body law needs at
/// it: the frames' poses, Jacobians and `J̇ v` with `M` and `n`
/// ([`FloatingFramesModel::frames_dynamics_terms`]) and the centre of mass `c`, its Jacobian
/// `J_c` and `J̇_c v` ([`FloatingCentroidalModel`]). Built once per control step; a plant that
/// needs the same terms reads them from here.
#[derive(Clone, Debug)]
pub struct WholeBodyState<const NQ: usize, const NV: usize, const F: usize> {
    /// The configuration `q` (base position, quaternion `x y z w`, joints).
    pub q: SVector<f64, NQ>,
    /// The velocity `v` (base linear and angular velocity in base axes, joints).
    pub v: SVector<f64, NV>,
    /// The frames' terms at `(q, v)`.
    pub terms: FramesDynamicsTerms<f64, NV, F>,
    /// The centre of mass in the world (m).
    pub com: Vector3<f64>,
    /// `J_c`, 3×NV: `ċ = J_c v`.
    pub com_jacobian: SMatrix<f64, 3, NV>,
    /// `J̇_c v`: the centre of mass's acceleration at `q̈ = 0` (the linear rows of
    /// `Ȧ_G v` over the total mass).
    pub com_bias: Vector3<f64>,
}

impl<const NQ: usize, const NV: usize, const F: usize> WholeBodyState<NQ, NV, F> {
    /// The terms of `robot` at `(q, v)`.
    pub fn new<R>(robot: &R, q: &SVector<f64, NQ>, v: &SVector<f64, NV>) -> Self
    where
        R: FloatingFramesModel<NQ, NV, F> + FloatingCentroidalModel<NQ, NV>,
    {
        let bias = robot.centroidal_momentum_bias(q, v);
        WholeBodyState {
            q: *q,
            v: *v,
            terms: robot.frames_dynamics_terms(q, v),
            com: robot.centre_of_mass(q),
            com_jacobian: robot.centre_of_mass_jacobian(q),
            com_bias: bias.fixed_rows::<3>(0) / robot.total_mass(),
        }
    }

    /// The base orientation `R` (world from base), from the quaternion `q[3..7]`.
    pub fn base_orientation(&self) -> UnitQuaternion<f64> {
        base_orientation(&self.q)
    }

    /// The centre of mass's velocity `ċ = J_c v`.
    pub fn com_velocity(&self) -> Vector3<f64> {
        self.com_jacobian * self.v
    }
}

/// The orientation encoded in a free flyer's `q[3..7]` (`x y z w`).
fn base_orientation<const NQ: usize>(q: &SVector<f64, NQ>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]))
}

/// What one frame of the model does in a control step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FootTask {
    /// A stance foot: a point contact with the ground, its acceleration held at zero, its
    /// force a decision of the law (inside the friction cone for the QP).
    Stance,
    /// A swing foot tracking a position in the world (m, m/s, m/s²), exerting no force.
    Swing {
        /// Desired position of the frame origin.
        position: Vector3<f64>,
        /// Desired velocity.
        velocity: Vector3<f64>,
        /// Desired acceleration (feed-forward).
        acceleration: Vector3<f64>,
    },
    /// Neither held nor tracked, exerting no force (a frame that is not a foot).
    Free,
}

/// The desired motion of the centre of mass in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComReference {
    /// Desired position (m).
    pub position: Vector3<f64>,
    /// Desired velocity (m/s).
    pub velocity: Vector3<f64>,
    /// Desired acceleration (m/s², feed-forward).
    pub acceleration: Vector3<f64>,
}

impl ComReference {
    /// Holding still at `position`.
    pub fn at(position: Vector3<f64>) -> Self {
        ComReference {
            position,
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
        }
    }
}

/// The reference of a whole-body law: the centre of mass, a configuration whose base
/// quaternion is the desired base orientation (at rest) and whose joints are the posture (its
/// base position is not used), and one [`FootTask`] per frame of the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WholeBodyReference<const NQ: usize, const F: usize> {
    /// The centre of mass's desired motion.
    pub com: ComReference,
    /// The desired base orientation (`q[3..7]`) and joint posture (`q[7..]`).
    pub posture: SVector<f64, NQ>,
    /// What each frame does.
    pub feet: [FootTask; F],
}

/// A PD gain pair `(K_p, K_d)` of one task, the same on its every axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskGains {
    /// Stiffness (1/s²).
    pub kp: f64,
    /// Damping (1/s).
    pub kd: f64,
}

impl TaskGains {
    /// `K_p = ω²`, `K_d = 2ω`: the task's error critically damped at `omega` rad/s (finite
    /// and > 0, else an error).
    pub fn critically_damped(omega: f64) -> Result<Self, Error> {
        if !(omega.is_finite() && omega > 0.0) {
            return Err(control_error(format!(
                "task natural frequency ω must be finite and > 0 rad/s, got {omega}"
            )));
        }
        Ok(TaskGains {
            kp: omega * omega,
            kd: 2.0 * omega,
        })
    }

    fn check(&self, task: &str) -> Result<(), Error> {
        for (name, g) in [("K_p", self.kp), ("K_d", self.kd)] {
            if !(g.is_finite() && g >= 0.0) {
                return Err(control_error(format!(
                    "whole-body gains: the {task} task's {name} must be finite and ≥ 0, got {g}"
                )));
            }
        }
        Ok(())
    }
}

/// The PD gains of the four tasks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WholeBodyGains {
    /// Centre of mass.
    pub com: TaskGains,
    /// Base orientation.
    pub orientation: TaskGains,
    /// Swing feet.
    pub foot: TaskGains,
    /// Joint posture.
    pub posture: TaskGains,
}

impl WholeBodyGains {
    /// Fails unless every gain is finite and ≥ 0, naming the task and the gain.
    pub fn validated(self) -> Result<Self, Error> {
        self.com.check("centre-of-mass")?;
        self.orientation.check("base-orientation")?;
        self.foot.check("swing-foot")?;
        self.posture.check("posture")?;
        Ok(self)
    }
}

/// The weights `wᵢ` of the tasks' squared acceleration errors, and `ε` of `‖q̈‖²`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskWeights {
    /// Centre of mass ((m/s²)⁻²).
    pub com: f64,
    /// Base orientation.
    pub orientation: f64,
    /// Swing feet.
    pub foot: f64,
    /// Joint posture.
    pub posture: f64,
    /// `ε`, which makes the least squares strictly convex where the tasks leave `q̈` free.
    pub regularisation: f64,
}

impl TaskWeights {
    /// Fails unless every weight is finite and ≥ 0 and `ε` is > 0, naming the weight.
    pub fn validated(self) -> Result<Self, Error> {
        let named = [
            ("centre-of-mass", self.com),
            ("base-orientation", self.orientation),
            ("swing-foot", self.foot),
            ("posture", self.posture),
        ];
        for (name, w) in named {
            if !(w.is_finite() && w >= 0.0) {
                return Err(control_error(format!(
                    "task weights: the {name} weight must be finite and ≥ 0, got {w}"
                )));
            }
        }
        let eps = self.regularisation;
        if !(eps.is_finite() && eps > 0.0) {
            return Err(control_error(format!(
                "task weights: the regularisation ε must be finite and > 0 (it keeps the \
                 least squares strictly convex), got {eps}"
            )));
        }
        Ok(self)
    }
}

/// What a whole-body law commands, and what it expects of the contacts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WholeBodyCommand<const NV: usize, const F: usize> {
    /// The efforts `τ` (`τ[0..6] = 0`: the base is not actuated).
    pub tau: SVector<f64, NV>,
    /// The acceleration `q̈` the law planned.
    pub qdd: SVector<f64, NV>,
    /// Each frame's expected contact force in world axes (N; zero where not in stance):
    /// `M q̈ + n = τ + Σ J_k[0..3]ᵀ f_k`.
    pub forces: [Vector3<f64>; F],
}

/// A whole-body law: the efforts for the measured state and the reference.
pub trait WholeBodyController<const NQ: usize, const NV: usize, const F: usize> {
    /// The command at `state` for `reference`; an error (never a NaN) if the law has none.
    fn control(
        &mut self,
        state: &WholeBodyState<NQ, NV, F>,
        reference: &WholeBodyReference<NQ, F>,
    ) -> Result<WholeBodyCommand<NV, F>, Error>;
}

/// The weighted least squares of the tasks over `q̈`: `H = Σ wᵢ Aᵢᵀ Aᵢ + ε I` and
/// `g = Σ wᵢ Aᵢᵀ bᵢ`, so the cost is `q̈ᵀ H q̈ − 2 gᵀ q̈` plus a constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TaskLeastSquares<const NV: usize> {
    pub hessian: SMatrix<f64, NV, NV>,
    pub gradient: SVector<f64, NV>,
}

/// The tasks of `reference` at `state` ([module docs](self)); `hard_com` leaves the centre
/// of mass out (a law that makes it a constraint) and returns its rows instead.
pub(crate) fn task_least_squares<const NQ: usize, const NV: usize, const F: usize>(
    state: &WholeBodyState<NQ, NV, F>,
    reference: &WholeBodyReference<NQ, F>,
    gains: &WholeBodyGains,
    weights: &TaskWeights,
    hard_com: bool,
) -> TaskLeastSquares<NV> {
    let mut ls = TaskLeastSquares {
        hessian: SMatrix::identity() * weights.regularisation,
        gradient: SVector::zeros(),
    };
    if !hard_com {
        let (a, b) = com_task(state, &reference.com, &gains.com);
        ls.hessian += a.transpose() * a * weights.com;
        ls.gradient += a.transpose() * b * weights.com;
    }
    // The orientation and posture rows select entries of q̈: A = Eᵀ adds w to H's diagonal.
    let rotation = state.base_orientation();
    let desired = base_orientation(&reference.posture);
    let error = rotation.inverse() * (desired * rotation.inverse()).scaled_axis();
    for k in 0..3 {
        let i = ANGULAR + k;
        let b = gains.orientation.kp * error[k] - gains.orientation.kd * state.v[i];
        ls.hessian[(i, i)] += weights.orientation;
        ls.gradient[i] += weights.orientation * b;
    }
    for i in BASE_NV..NV {
        let e = reference.posture[i + 1] - state.q[i + 1];
        let b = gains.posture.kp * e - gains.posture.kd * state.v[i];
        ls.hessian[(i, i)] += weights.posture;
        ls.gradient[i] += weights.posture * b;
    }
    for (k, task) in reference.feet.iter().enumerate() {
        if let FootTask::Swing { .. } = task {
            let (a, b) = swing_task(state, k, task, &gains.foot);
            ls.hessian += a.transpose() * a * weights.foot;
            ls.gradient += a.transpose() * b * weights.foot;
        }
    }
    ls
}

/// The centre of mass's rows `(J_c, b)`.
pub(crate) fn com_task<const NQ: usize, const NV: usize, const F: usize>(
    state: &WholeBodyState<NQ, NV, F>,
    reference: &ComReference,
    gains: &TaskGains,
) -> (SMatrix<f64, 3, NV>, Vector3<f64>) {
    let b = reference.acceleration
        + (reference.position - state.com) * gains.kp
        + (reference.velocity - state.com_velocity()) * gains.kd
        - state.com_bias;
    (state.com_jacobian, b)
}

/// A swing foot's rows `(J_k[0..3], b)`.
fn swing_task<const NQ: usize, const NV: usize, const F: usize>(
    state: &WholeBodyState<NQ, NV, F>,
    k: usize,
    task: &FootTask,
    gains: &TaskGains,
) -> (SMatrix<f64, 3, NV>, Vector3<f64>) {
    let (j, drift) = foot_rows(&state.terms, k);
    let FootTask::Swing {
        position,
        velocity,
        acceleration,
    } = task
    else {
        return (j, -drift);
    };
    let p = state.terms.poses[k].translation.vector;
    let b = acceleration + (position - p) * gains.kp + (velocity - j * state.v) * gains.kd - drift;
    (j, b)
}

/// Frame `k`'s linear rows: `J_k[0..3]` (world axes) and `J̇_k v`'s classical acceleration.
pub(crate) fn foot_rows<const NV: usize, const F: usize>(
    terms: &FramesDynamicsTerms<f64, NV, F>,
    k: usize,
) -> (SMatrix<f64, 3, NV>, Vector3<f64>) {
    (
        terms.jacobians[k].fixed_rows::<3>(0).into_owned(),
        terms.jacobian_dot_qdots[k].fixed_rows::<3>(0).into_owned(),
    )
}

/// Fails unless `NQ = NV + 1 ≥ 7`: the model is a free flyer and its joints.
pub(crate) fn check_floating<const NQ: usize, const NV: usize>(law: &str) -> Result<(), Error> {
    if NV < BASE_NV || NQ != NV + 1 || NQ < BASE_NQ {
        return Err(control_error(format!(
            "{law}: a floating base needs NQ = NV + 1 ≥ 7, got NQ = {NQ}, NV = {NV}"
        )));
    }
    Ok(())
}

/// An error of kind [`ErrorKind::Control`].
pub(crate) fn control_error(message: alloc::string::String) -> Error {
    Error::new(ErrorKind::Control, message)
}
