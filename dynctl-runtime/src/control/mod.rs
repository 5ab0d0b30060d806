//! Controllers: joint-space and task-space laws over any [`RobotModel`](crate::RobotModel).
//!
//! Every law implements [`Controller`]: given the time, the measured state `(q, q̇)` and a
//! reference, it returns the joint efforts `τ`. The laws work on `f64`, keep their state in
//! fixed-size nalgebra types and never allocate in `torque` ([`TimeVaryingLqr`] holds its
//! gains in a vector allocated when it is built).
//!
//! | law | type | reference |
//! | --- | --- | --- |
//! | `τ = M(q_d) q̈_d + n(q_d, q̇_d)` | [`InverseDynamicsFeedforward`] | [`JointReference`] |
//! | `τ = M(q_d) q̈_d + n(q_d, q̇_d) + K_p e + K_d ė` | [`PdFeedforward`] | [`JointReference`] |
//! | `τ = K_p e + K_d ė + g(q)` | [`PdGravity`] | [`JointReference`] |
//! | `τ = K_p e + K_i ∫e + K_d ė + g(q)` | [`PidGravity`] | [`JointReference`] |
//! | `τ = M(q)(q̈_d + K_d ė + K_p e) + n(q, q̇)` | [`ComputedTorque`] | [`JointReference`] |
//! | `q̇_r = q̇_d + Λe`, `τ = M(q̈_r + K(q̇_r − q̇)) + n` | [`Backstepping`] | [`JointReference`] |
//! | `τ = Jᵀ(K_p ẽ + K_d ė̃) + g(q) − D q̇` | [`TaskPdGravity`] | [`TaskReference`] |
//! | `τ = Jᵀ(K_p ẽ + K_i ∫ẽ + K_d ė̃) + g(q) − D q̇` | [`TaskPidGravity`] | [`TaskReference`] |
//! | `τ = M J⁺(ẍ_d − J̇q̇ + K_d ė̃ + K_p ẽ) + n` | [`TaskComputedTorque`] | [`TaskReference`] |
//! | the same with `J`, `J̇q̇` at `(q_d, q̇_d)` | [`TaskComputedTorque::at_desired_state`] | [`TaskJointReference`] |
//! | `F = M_μ(μ̈_d + Γ₁ė + Γ₂e) + n_μ`, `τ = JᵀF` | [`OperationalSpaceControl`] | [`TaskReference`] |
//! | `q̇_r = J⁺(ẋ_d + Λẽ)`, `τ = M(q̈_r + K(q̇_r − q̇)) + n` | [`TaskBackstepping`] | [`TaskReference`] |
//! | `τ = M̂q̈_r + Ĉq̇_r + ĝ + K_D s + K sat(s/φ)` | [`SlidingMode`] | [`JointReference`] |
//! | `τ = Y_b(q, q̇, q̇_r, q̈_r) π̂_b + K_D s`, `π̂̇_b = Γ Y_bᵀ s` | [`SlotineLi`] | [`JointReference`] |
//! | `τ = τ* − K(x − x*)`, `K` from [`lqr`] | [`Lqr`] | [`JointReference`] |
//! | `τ = τ_k − K_k(x − x_d)`, `K_k` from [`time_varying_lqr`] | [`TimeVaryingLqr`] | [`JointReference`] |
//! | `τ = M q̈_d + C q̇_d + g + K e + D ė` | [`PadenPanja`], [`JointImpedance::new`] | [`JointReference`] |
//! | `τ = M q̈_r + C q̇_r + g + K_D s` | [`PassivityBased`] | [`JointReference`] |
//! | `τ = M(q̈_d + M_d⁻¹(Ke + Dė + τ_ext)) + n − τ_ext` | [`JointImpedance::with_inertia`] | [`JointReference`] |
//! | `F = Λẍ_d + n_μ + Ke + Dė` | [`TaskImpedance::new`] | [`TaskReference`] |
//! | `F = Λ(ẍ_d + M_d⁻¹(Ke + Dė + w)) + n_μ − w` | [`TaskImpedance::with_inertia`] | [`TaskReference`] |
//! | `M_d ẍ_c + D ẋ_c + K x_c = f`, inner law on `x_d + x_c` | [`Admittance`] | [`TaskReference`] |
//! | `F = Λ(Ωa_m + Ω̃a_f) + n_μ − w` | [`HybridForceMotion`] | [`HybridReference`] |
//!
//! Interaction: the laws that read a force/torque sensor implement [`ForceFeedback`]
//! ([`Simulator::run_with_sensor`](crate::sim::Simulator::run_with_sensor) feeds it); the
//! guide's `interaction.md` page gives each law's closed loop and what its test shows.
//!
//! Joint errors are `e = q_d − q`, `ė = q̇_d − q̇`. The task error is
//! `ẽ = [p_d − p; log(R_d Rᵀ)]` (the orientation part is the rotation vector taking the
//! actual orientation to the desired one, in the base frame, see [`orientation_error`]), and
//! `ė̃ = [ṗ_d − v; ω_d − ω]` with `[v; ω] = J q̇`. Task-space laws take the task dimension `D`
//! as a parameter: `D = 3` controls the tip position only (the first three rows of `J`),
//! `D = 6` the full pose.
//!
//! Redundant arms: every task law takes an optional posture for the directions the task
//! leaves free. Where it enters decides the inverse it needs:
//! - at the acceleration level ([`TaskComputedTorque`], [`TaskBackstepping`]) through the
//!   kinematic projector `I − J⁺J` of the [`DampedPseudoInverse`] — `J(I − J⁺J) = 0`, so the
//!   task is untouched;
//! - at the torque level ([`TaskPdGravity`], [`TaskPidGravity`], [`OperationalSpaceControl`])
//!   through the dynamically consistent `Nᵀ = I − Jᵀ J̄ᵀ`, `J̄ = M⁻¹Jᵀ(JM⁻¹Jᵀ)⁻¹`
//!   ([`OperationalSpace`]): a torque `Nᵀτ₀` produces no task acceleration
//!   (`J M⁻¹ Nᵀ = 0`), whereas the kinematic `I − Jᵀ J⁺ᵀ` would push the tip while the
//!   posture moves.
//!
//! Friction: the model-based joint laws ([`ComputedTorque`], [`PdGravity`], [`PdFeedforward`],
//! [`SlidingMode`], [`SlotineLi`]) add a friction model's effort with `with_friction_compensation`
//! ([`JointFriction`](crate::model::friction::JointFriction), e.g. the description's actuators): at
//! the measured velocity, except [`PdFeedforward`], which stays a feed-forward (`q̇_d`).
//!
//! Floating-base robots in contact: the [`WholeBodyController`]s take a [`WholeBodyState`]
//! (the frames' and centre of mass's terms at `(q, v)`) and a [`WholeBodyReference`] (centre
//! of mass, base orientation, posture, one [`FootTask`] per frame) and return a
//! [`WholeBodyCommand`] (`τ`, the planned `q̈`, the feet's forces):
//! [`ContactInverseDynamicsControl`] (the tasks' least squares under the stance, then
//! `contact_inverse_dynamics`; no cones, no limits, allocation-free) and, with the `wbc`
//! feature, `WholeBodyQp` (a second-order cone program over `(q̈, λ, τ)` with friction cones,
//! unilateral normal forces and torque limits, solved by Clarabel).
//!
//! [`Saturated`] wraps any controller with symmetric torque limits and tells it when the
//! output saturated (anti-windup for the integral laws); a non-finite command becomes zero
//! effort, and the wrapper records it. [`PdGains`] and [`PidGains`] build critically damped
//! gains from a natural frequency or a rise time; every gain constructor returns an error for
//! a value the law's stability argument does not allow (not finite, or not positive where
//! it must be).

mod adaptive;
mod backstepping;
mod compensated;
mod contact_inverse;
mod gains;
mod hybrid;
mod impedance;
mod integral;
mod joint;
mod limits;
mod linalg;
pub mod linearization;
mod lqr;
mod operational;
mod passivity;
mod sliding;
mod task;
mod task_ct;
mod tv_lqr;
mod whole_body;
#[cfg(feature = "wbc")]
mod whole_body_qp;

pub use adaptive::{AdaptiveGains, SlotineLi};
pub use backstepping::{Backstepping, DualLoopGains, TaskBackstepping, VelocityPosture};
pub use contact_inverse::ContactInverseDynamicsControl;
pub use gains::{PdGains, PidGains};
pub use hybrid::{HybridForceMotion, HybridGains, HybridReference};
pub use impedance::{Admittance, ForceFeedback, JointImpedance, TaskImpedance};
pub use joint::{ComputedTorque, InverseDynamicsFeedforward, PdFeedforward, PdGravity, PidGravity};
pub use limits::Saturated;
pub use linalg::DampedPseudoInverse;
pub use lqr::{lqr, Lqr, LqrGain};
pub use operational::{OperationalSpace, OperationalSpaceControl};
pub use passivity::{ImpedanceGains, PadenPanja, PassivityBased, PassivityGains};
pub use sliding::{SlidingMode, SlidingModeBound, SlidingModeGains};
pub use task::{orientation_error, task_error, NullSpacePosture, TaskPdGravity, TaskPidGravity};
pub use task_ct::{AtDesiredState, AtMeasuredState, TaskComputedTorque};
pub use tv_lqr::{finite_horizon_lqr, time_varying_lqr, TimeVaryingLqr};
pub use whole_body::{ComReference, FootTask, TaskGains, TaskWeights, WholeBodyCommand};
pub use whole_body::{WholeBodyController, WholeBodyGains, WholeBodyReference, WholeBodyState};
#[cfg(feature = "wbc")]
pub use whole_body_qp::{QpReport, WholeBodyQp, WholeBodyQpSettings};

pub use crate::trajectory::{JointReference, TaskJointReference, TaskReference};

use crate::nalgebra::SVector;

/// A feedback (or feed-forward) law producing joint efforts.
pub trait Controller<const N: usize> {
    /// What the law tracks: [`JointReference`] or [`TaskReference`].
    type Reference;

    /// The efforts `τ` (N·m or N) at time `t` (s) for the measured positions `q` and
    /// velocities `qd` and the desired motion `reference`. Stateful laws (integral terms)
    /// advance their state by the time elapsed since the previous call.
    fn torque(
        &mut self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        reference: &Self::Reference,
    ) -> SVector<f64, N>;

    /// Forgets the internal state (integrals, the previous call's time). Stateless laws do
    /// nothing.
    fn reset(&mut self) {}

    /// Anti-windup: a wrapper that limits the efforts (such as [`Saturated`]) calls this right
    /// after each [`torque`](Self::torque) with what the law asked for (`commanded`), what was
    /// applied instead (`applied`, within `±limit`) and the limits. Laws with an integral use
    /// it (back-calculation and the integral's clamp, see [`PidGravity`]); the default ignores
    /// it.
    fn effort_limited(
        &mut self,
        commanded: &SVector<f64, N>,
        applied: &SVector<f64, N>,
        limit: &SVector<f64, N>,
    ) {
        let _ = (commanded, applied, limit);
    }
}
