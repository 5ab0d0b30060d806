//! [`FramesModel`]: the kinematics of several frames (the feet of a legged robot, both
//! grippers of a dual-arm one), each addressed by a [`FrameId`].

use crate::nalgebra::{IsometryMatrix3, SMatrix, SVector};
use crate::{Float, RobotModel};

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
/// own straight-line function and the `frame` argument selects it.
///
/// ```
/// use dynctl_runtime::nalgebra::SVector;
/// use dynctl_runtime::{FramesModel, GenericModel};
///
/// let model = dynctl_runtime::sim::models::planar_2r();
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

    /// Pose of `frame` in the base frame (as [`RobotModel::forward_kinematics`]).
    fn frame_pose<T: Float>(&self, frame: FrameId<F>, q: &SVector<T, N>) -> IsometryMatrix3<T>;

    /// Geometric Jacobian of `frame`, 6×N, rows `[v; ω]` in the base frame.
    fn frame_jacobian<T: Float>(&self, frame: FrameId<F>, q: &SVector<T, N>) -> SMatrix<T, 6, N>;

    /// `J̇(q, q̇) q̇` of `frame`: its acceleration at `q̈ = 0`, `[a; α]` in the base frame.
    fn frame_jacobian_dot_qdot<T: Float>(
        &self,
        frame: FrameId<F>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
    ) -> SVector<T, 6>;
}
