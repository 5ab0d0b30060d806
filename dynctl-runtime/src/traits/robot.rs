//! The [`RobotModel`] trait: the interface generated code and the generic model share.

use super::batched::batched;
use crate::nalgebra::{IsometryMatrix3, SMatrix, SVector};
use crate::Real;

/// The dynamics of a fixed-base robot with `N` joints and one tip frame.
///
/// Conventions (all quantities SI, expressed in the base frame):
/// - `q`, `qd`, `qdd`, `tau`: joint positions (rad or m), velocities, accelerations and
///   efforts (N·m or N), in the model's joint order ([`joint_names`](Self::joint_names)).
/// - The Jacobian is 6×N with rows `[v; ω]`: the linear velocity of the tip origin, then the
///   angular velocity, both in base-frame axes (Pinocchio's `LOCAL_WORLD_ALIGNED`).
/// - [`jacobian_dot_qdot`](Self::jacobian_dot_qdot) is `J̇ q̇` in the same frame, with the
///   classical (not spatial) linear acceleration of the tip origin.
/// - The Coriolis matrix is the Christoffel one, so `Ṁ − 2C` is skew-symmetric.
///
/// Implemented by [`GenericModel`](crate::GenericModel) (run-time algorithms on a model) and by
/// the code `dynctl-codegen` generates; every controller takes either.
pub trait RobotModel<const N: usize> {
    /// The joint names, in the order of `q`.
    fn joint_names(&self) -> [&str; N];

    /// The position in `q` of the joint called `name` (the description's name, e.g. the URDF
    /// joint's), `None` if the model has no joint of that name (names match exactly, no
    /// prefix or case folding). Joints are in depth-first order of the description, siblings
    /// in file order (Pinocchio sorts them by name), so look joints up by name rather than
    /// assume an order:
    ///
    /// ```
    /// use dynctl_runtime::{GenericModel, RobotModel};
    /// let arm = GenericModel::<2>::new(dynctl_runtime::model::examples::planar_2r(), None)?;
    /// assert_eq!(arm.joint_index("j2"), Some(1));
    /// assert_eq!(arm.joint_index("elbow"), None);
    /// # Ok::<(), dynctl_runtime::Error>(())
    /// ```
    fn joint_index(&self, name: &str) -> Option<usize> {
        self.joint_names().iter().position(|n| *n == name)
    }

    /// The neutral configuration, Pinocchio's `neutral`: every joint at zero, revolute and
    /// prismatic alike, also where a joint's limits exclude zero (the trait carries no
    /// limits; clamp with the description's `Model::joints[i].limits` where that matters). A
    /// continuous joint is one angle here, so zero (Pinocchio: `(cos, sin) = (1, 0)`).
    fn neutral(&self) -> SVector<f64, N> {
        SVector::zeros()
    }

    batched! {
        /// Pose of the tip frame in the base frame: rotation matrix (the tip's axes as columns, in
        /// base coordinates) and the tip origin. Like Pinocchio's `SE3`, the rotation is kept as a
        /// matrix, exactly as the kinematic chain produces it; convert with
        /// `UnitQuaternion::from_rotation_matrix(&pose.rotation)` where a quaternion is wanted.
        fn forward_kinematics, forward_kinematics_batch, forward_kinematics_batch_par(
            &self,
            q: SVector<T, N>,
        ) -> IsometryMatrix3<T>;

        /// Geometric Jacobian of the tip, 6×N, rows `[v; ω]` in the base frame.
        fn jacobian, jacobian_batch, jacobian_batch_par(
            &self,
            q: SVector<T, N>,
        ) -> SMatrix<T, 6, N>;

        /// `J̇(q, q̇) q̇`: the tip's acceleration at `q̈ = 0`, `[a; α]` in the base frame, with the
        /// classical linear acceleration of the tip origin.
        fn jacobian_dot_qdot, jacobian_dot_qdot_batch, jacobian_dot_qdot_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
        ) -> SVector<T, 6>;

        /// Joint-space mass matrix `M(q)`, N×N, symmetric positive definite.
        fn mass_matrix, mass_matrix_batch, mass_matrix_batch_par(
            &self,
            q: SVector<T, N>,
        ) -> SMatrix<T, N, N>;

        /// `M(q)⁻¹`.
        fn mass_matrix_inverse, mass_matrix_inverse_batch, mass_matrix_inverse_batch_par(
            &self,
            q: SVector<T, N>,
        ) -> SMatrix<T, N, N>;

        /// Christoffel-consistent Coriolis matrix `C(q, q̇)`, N×N, with `Ṁ − 2C` skew.
        fn coriolis_matrix, coriolis_matrix_batch, coriolis_matrix_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
        ) -> SMatrix<T, N, N>;

        /// Coriolis and centrifugal effort `V = C(q, q̇) q̇`.
        fn coriolis, coriolis_batch, coriolis_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
        ) -> SVector<T, N>;

        /// Gravity effort `g(q)`.
        fn gravity, gravity_batch, gravity_batch_par(&self, q: SVector<T, N>) -> SVector<T, N>;

        /// Nonlinear effects `n = C(q, q̇) q̇ + g(q)`.
        fn nonlinear_effects, nonlinear_effects_batch, nonlinear_effects_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
        ) -> SVector<T, N>;

        /// Inverse dynamics `τ = M(q) q̈ + n(q, q̇)`.
        fn inverse_dynamics, inverse_dynamics_batch, inverse_dynamics_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
            qdd: SVector<T, N>,
        ) -> SVector<T, N>;

        /// Forward dynamics `q̈ = M(q)⁻¹ (τ − n(q, q̇))`.
        fn forward_dynamics, forward_dynamics_batch, forward_dynamics_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
            tau: SVector<T, N>,
        ) -> SVector<T, N>;

        /// Everything a computed-torque controller needs at one `(q, q̇)`, in one call.
        ///
        /// The default calls the separate functions; generated code overrides it with one fused
        /// function sharing sin/cos and common subexpressions.
        fn dynamics_terms, dynamics_terms_batch, dynamics_terms_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
        ) -> DynamicsTerms<T, N> {
            DynamicsTerms {
                tip_pose: self.forward_kinematics(q),
                jacobian: self.jacobian(q),
                jacobian_dot_qdot: self.jacobian_dot_qdot(q, qd),
                mass_matrix: self.mass_matrix(q),
                nonlinear_effects: self.nonlinear_effects(q, qd),
            }
        }
    }
}

/// The terms of [`RobotModel::dynamics_terms`].
#[derive(Clone, Copy, Debug)]
pub struct DynamicsTerms<T: Real, const N: usize> {
    /// Tip pose in the base frame.
    pub tip_pose: IsometryMatrix3<T>,
    /// Tip Jacobian, 6×N.
    pub jacobian: SMatrix<T, 6, N>,
    /// `J̇ q̇`.
    pub jacobian_dot_qdot: SVector<T, 6>,
    /// `M(q)`.
    pub mass_matrix: SMatrix<T, N, N>,
    /// `n(q, q̇)`.
    pub nonlinear_effects: SVector<T, N>,
}

// By hand: nalgebra compares isometries only for a `RealField` scalar (see
// `FramesDynamicsTerms`).
impl<T: Real, const N: usize> PartialEq for DynamicsTerms<T, N>
where
    IsometryMatrix3<T>: PartialEq,
{
    fn eq(&self, other: &Self) -> bool {
        self.tip_pose == other.tip_pose
            && self.jacobian == other.jacobian
            && self.jacobian_dot_qdot == other.jacobian_dot_qdot
            && self.mass_matrix == other.mass_matrix
            && self.nonlinear_effects == other.nonlinear_effects
    }
}
