//! Constrained dynamics as a run-time composition over the frames traits: constraint models
//! named after Pinocchio's `RigidConstraintModel` ([`RigidConstraintModel`], [`ContactType`],
//! [`ReferenceFrame`], [`Baumgarte`]) gathered in a [`ConstraintSet`] of `K` rows, their
//! [`ConstraintKinematics`], and the algorithms [`constraint_dynamics`] (Pinocchio's
//! `constraintDynamics`, with [`ProximalSettings`]), its derivatives
//! [`constraint_dynamics_derivatives`] (`computeConstraintDynamicsDerivatives`, on a
//! [`TangentModel`]: [`FixedBase`] or [`FloatingBase`]), [`impulse_dynamics`]
//! (`impulseDynamics`) and [`contact_inverse_dynamics`].
//!
//! Every function takes the [`FramesDynamicsTerms`](crate::FramesDynamicsTerms) of one state,
//! which a fixed-base [`FramesModel`](crate::FramesModel) and a
//! [`FloatingFramesModel`](crate::FloatingFramesModel) (generic or generated) both return from
//! `frames_dynamics_terms(q, v)`: the one place the two bases differ is the length of `q`,
//! which the algorithms never see. Each is written once over the scalar (`T: Float`) and
//! runs on the stack (`K` rows, `NV` velocity entries).

mod analytical;
mod cholesky;
mod derivatives;
mod dynamics;
mod factor;
mod impulse;
mod inverse;
mod kinematics;
mod model;
mod solve;

pub use derivatives::{constraint_dynamics_derivatives, ConstraintDynamicsDerivatives};
pub use derivatives::{BaseDerivatives, FixedBase, FloatingBase, TangentModel, WithDerivatives};
pub use dynamics::{constraint_dynamics, ConstraintDynamics};
pub use impulse::{impulse_dynamics, ImpulseDynamics};
pub use inverse::{contact_inverse_dynamics, Actuation, ContactInverseDynamics};
pub use kinematics::{ConstraintKinematics, ConstraintScalar};
pub use model::{constraint_frame, Anchor, Baumgarte, ConstraintSet, ContactType};
pub use model::{ReferenceFrame, RigidConstraintModel};
pub(crate) use solve::Delassus;
pub use solve::{Convergence, ProximalSettings};
