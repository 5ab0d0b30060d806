//! [`FramesModel`]: the kinematics of several frames (the feet of a legged robot, both
//! grippers of a dual-arm one), each addressed by a [`FrameId`], and
//! [`FramesDynamicsTerms`], every frame's kinematics with `M` and `n` at one state.

use super::batched::batched;
use crate::nalgebra::{IsometryMatrix3, SMatrix, SVector};
use crate::{Real, RobotModel};

/// One of the `F` frames of a [`FramesModel`]: an index below `F`, checked when it is made,
/// so addressing a frame cannot fail. Generated models also define an enum of their frames
/// that converts into it (`PandaFrame::Hand.into()`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FrameId<const F: usize>(usize);

impl<const F: usize> FrameId<F> {
    /// Frame `index` (its position in [`FramesModel::frame_names`]), `None` unless
    /// `index < F`.
    pub const fn new(index: usize) -> Option<Self> {
        if index < F {
            Some(FrameId(index))
        } else {
            None
        }
    }

    /// Its index, below `F`.
    pub const fn index(self) -> usize {
        self.0
    }

    /// Every frame, in order.
    pub fn all() -> [Self; F] {
        core::array::from_fn(FrameId)
    }
}

/// The pose, Jacobian and `J̇ q̇` of each of `F` frames of a robot with `N` joints, in the
/// conventions of [`RobotModel`]'s tip: poses in the base frame, Jacobians 6×N with rows
/// `[v; ω]` of the frame origin in base-frame axes (Pinocchio's `LOCAL_WORLD_ALIGNED`), `J̇ q̇`
/// with the classical linear acceleration.
///
/// Implemented by [`GenericFramesModel`](crate::GenericFramesModel) and by generated code
/// (`robot_model!(…, frames = ["left_gripper", "right_gripper"])`), where each frame is its
/// own straight-line function and the `frame` argument selects it; there
/// [`frames_dynamics_terms`](Self::frames_dynamics_terms) is one straight-line function over
/// all frames, `M` and `n`.
///
/// ```
/// use dynctl_runtime::nalgebra::SVector;
/// use dynctl_runtime::{FramesModel, GenericModel};
///
/// let model = dynctl_runtime::model::examples::planar_2r();
/// let arm = GenericModel::<2>::new(model, None)?.with_frames(["j2_link", "tip"])?;
/// let elbow = arm.frame_id("j2_link").expect("a frame of the model");
/// let q = SVector::<f64, 2>::zeros();
/// // Stretched along x: the elbow is 1 m out, and joint 1 (about −y) lifts it along z.
/// assert!((arm.frame_pose(elbow, &q).translation.x - 1.0).abs() < 1e-12);
/// assert!((arm.frame_jacobian(elbow, &q)[(2, 0)] - 1.0).abs() < 1e-12);
/// # Ok::<(), dynctl_runtime::Error>(())
/// ```
pub trait FramesModel<const N: usize, const F: usize>: RobotModel<N> {
    /// The frames' names, in [`FrameId`] order.
    fn frame_names(&self) -> [&str; F];

    /// The frame called `name`.
    fn frame_id(&self, name: &str) -> Option<FrameId<F>> {
        let k = self.frame_names().iter().position(|n| *n == name)?;
        FrameId::new(k)
    }

    batched! {
        /// Pose of `frame` in the base frame (as [`RobotModel::forward_kinematics`]).
        fn frame_pose, frame_pose_batch, frame_pose_batch_par(
            &self,
            frame: FrameId<F>;
            q: SVector<T, N>,
        ) -> IsometryMatrix3<T>;

        /// Geometric Jacobian of `frame`, 6×N, rows `[v; ω]` in the base frame.
        fn frame_jacobian, frame_jacobian_batch, frame_jacobian_batch_par(
            &self,
            frame: FrameId<F>;
            q: SVector<T, N>,
        ) -> SMatrix<T, 6, N>;

        /// `J̇(q, q̇) q̇` of `frame`: its acceleration at `q̈ = 0`, `[a; α]` in the base frame.
        fn frame_jacobian_dot_qdot,
            frame_jacobian_dot_qdot_batch,
            frame_jacobian_dot_qdot_batch_par(
            &self,
            frame: FrameId<F>;
            q: SVector<T, N>,
            qd: SVector<T, N>,
        ) -> SVector<T, 6>;

        /// Every frame's pose, Jacobian and `J̇ q̇` with `M(q)` and `n(q, q̇)`, at one `(q, q̇)`:
        /// what a computed-torque or whole-body controller needs for all its feet or hands.
        ///
        /// The default calls the separate functions; generated code overrides it with one fused
        /// function, which shares the sines and cosines, the kinematic chain and the common
        /// subexpressions between the frames and the dynamics.
        fn frames_dynamics_terms, frames_dynamics_terms_batch, frames_dynamics_terms_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
        ) -> FramesDynamicsTerms<T, N, F> {
            let frames = FrameId::<F>::all();
            FramesDynamicsTerms {
                poses: frames.map(|k| self.frame_pose(k, q)),
                jacobians: frames.map(|k| self.frame_jacobian(k, q)),
                jacobian_dot_qdots: frames.map(|k| self.frame_jacobian_dot_qdot(k, q, qd)),
                mass_matrix: self.mass_matrix(q),
                nonlinear_effects: self.nonlinear_effects(q, qd),
            }
        }
    }
}

/// The terms of [`FramesModel::frames_dynamics_terms`] and (with `N` = NV, the velocity
/// entries, and the world for the base) of
/// [`FloatingFramesModel::frames_dynamics_terms`](crate::FloatingFramesModel::frames_dynamics_terms):
/// the `F` frames' kinematics, each array in [`FrameId`] order, with the joint-space dynamics.
#[derive(Clone, Copy, Debug)]
pub struct FramesDynamicsTerms<T: Real, const N: usize, const F: usize> {
    /// Each frame's pose (as [`FramesModel::frame_pose`]).
    pub poses: [IsometryMatrix3<T>; F],
    /// Each frame's Jacobian, 6×N, rows `[v; ω]` (as [`FramesModel::frame_jacobian`]).
    pub jacobians: [SMatrix<T, 6, N>; F],
    /// Each frame's `J̇ q̇` (as [`FramesModel::frame_jacobian_dot_qdot`]).
    pub jacobian_dot_qdots: [SVector<T, 6>; F],
    /// `M(q)`, N×N.
    pub mass_matrix: SMatrix<T, N, N>,
    /// `n(q, q̇) = C(q, q̇) q̇ + g(q)`.
    pub nonlinear_effects: SVector<T, N>,
}

// By hand: nalgebra compares isometries only for a `RealField` scalar, which lane scalars are
// not, so a derive (which would demand it of every `T`) cannot be used.
impl<T: Real, const N: usize, const F: usize> PartialEq for FramesDynamicsTerms<T, N, F>
where
    IsometryMatrix3<T>: PartialEq,
{
    fn eq(&self, other: &Self) -> bool {
        self.poses == other.poses
            && self.jacobians == other.jacobians
            && self.jacobian_dot_qdots == other.jacobian_dot_qdots
            && self.mass_matrix == other.mass_matrix
            && self.nonlinear_effects == other.nonlinear_effects
    }
}
