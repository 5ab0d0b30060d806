//! [`FloatingModel`] and [`FloatingFramesModel`]: robots on a free-flying base (quadrupeds,
//! humanoids), in Pinocchio's `JointModelFreeFlyer` conventions.

use super::batched::batched;
use crate::model::free_flyer;
use crate::nalgebra::{IsometryMatrix3, SMatrix, SVector};
use crate::{Float, FrameId, FramesDynamicsTerms};

/// Turn of the joints' random coordinates: `[−π, π)`.
const JOINT_RANGE: f64 = core::f64::consts::TAU;

/// The dynamics of a robot with `n` joints on a free-flying base: `NQ = n + 7` configuration
/// and `NV = n + 6` velocity entries (Pinocchio's `JointModelFreeFlyer` root):
///
/// - `q = [p; quat; q_joints]`: the base position in the world (m), its orientation as a unit
///   quaternion `(x, y, z, w)` (scalar last; the algorithms assume it unit, as Pinocchio
///   does), then the joints in the model's order ([`joint_names`](Self::joint_names));
/// - `v = [v_lin; ω; q̇_joints]`: the base origin's linear velocity and the base's angular
///   velocity, **both in the base frame**, then the joint velocities; `q̈` and `τ` likewise;
/// - `τ[0..6]` is the wrench on the base `[f; n]` in the base frame (zero for a free-floating
///   motion: the robot has no actuator there), `τ[6..]` the joint efforts;
/// - gravity is in the world; `M`, `C` are NV×NV, `C` Christoffel-consistent (`Ṁ − 2C` skew).
///
/// The configuration space is not a vector space: move along `v` with
/// [`integrate`](Self::integrate) (`q ⊕ v dt`, the SE(3) exponential for the base) and compare
/// configurations with [`difference`](Self::difference), never `q + v dt`.
///
/// Implemented by [`GenericFloatingModel`](crate::GenericFloatingModel) (the run-time
/// algorithms) and by generated code for a floating-base description.
///
/// ```
/// use dynctl_runtime::model::{body_inertia, rpy_matrix, Root};
/// use dynctl_runtime::nalgebra::SVector;
/// use dynctl_runtime::{FloatingModel, GenericFloatingModel};
///
/// // The planar arm on a free-flying base of 2 kg.
/// let mut model = dynctl_runtime::model::examples::planar_2r();
/// let inertia = body_inertia(2.0, [0.0; 3], rpy_matrix([0.0; 3]), [0.1, 0.1, 0.1, 0.0, 0.0, 0.0]);
/// model.root = Root::FreeFlyer { inertia };
/// let robot = GenericFloatingModel::<9, 8>::new(model)?;
/// let mut q = SVector::<f64, 9>::zeros();
/// q[6] = 1.0; // the identity quaternion
/// // At rest the base wrench holds up the whole robot: m g upwards (2 + 1.5 + 0.8 kg).
/// let g = robot.gravity(&q);
/// assert!((g[2] - 4.3 * 9.81).abs() < 1e-9);
/// # Ok::<(), dynctl_runtime::Error>(())
/// ```
pub trait FloatingModel<const NQ: usize, const NV: usize> {
    /// The joint names (`NV − 6` of them), in the order of `q[7..]` and `v[6..]`.
    fn joint_names(&self) -> impl ExactSizeIterator<Item = &str>;

    /// The index `i` of the joint called `name` among the joints (its position in
    /// [`joint_names`](Self::joint_names)), `None` if the model has no joint of that name
    /// (exact match). Its coordinate is `q[7 + i]` and its velocity `v[6 + i]`
    /// ([`free_flyer::NQ`], [`free_flyer::NV`]). Siblings are in file order, where Pinocchio
    /// sorts them by name (a quadruped's `FR, FL, RR, RL` legs against Pinocchio's
    /// `FL, FR, RL, RR`): look joints up by name rather than assume an order.
    fn joint_index(&self, name: &str) -> Option<usize> {
        self.joint_names().position(|n| n == name)
    }

    /// The neutral configuration, Pinocchio's `neutral`: the base at the world origin with
    /// the identity orientation (the quaternion `(x, y, z, w) = (0, 0, 0, 1)` at `q[3..7]`,
    /// [`free_flyer::neutral`]), every joint at zero, also where a joint's limits exclude zero
    /// (the trait carries no limits; a continuous joint is one angle, zero).
    fn neutral(&self) -> SVector<f64, NQ> {
        let base = free_flyer::neutral();
        SVector::from_fn(|k, _| if k < free_flyer::NQ { base[k] } else { 0.0 })
    }

    batched! {
        /// Mass matrix `M(q)`, NV×NV, symmetric positive definite; `M[0..6, 0..6]` is the whole
        /// robot's spatial inertia about the base origin in base coordinates, `[lin; ang]`.
        fn mass_matrix, mass_matrix_batch, mass_matrix_batch_par(
            &self,
            q: SVector<T, NQ>,
        ) -> SMatrix<T, NV, NV>;

        /// `M(q)⁻¹`.
        fn mass_matrix_inverse, mass_matrix_inverse_batch, mass_matrix_inverse_batch_par(
            &self,
            q: SVector<T, NQ>,
        ) -> SMatrix<T, NV, NV>;

        /// Christoffel-consistent Coriolis matrix `C(q, v)`, NV×NV, with `Ṁ − 2C` skew.
        fn coriolis_matrix, coriolis_matrix_batch, coriolis_matrix_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
        ) -> SMatrix<T, NV, NV>;

        /// Coriolis and centrifugal effort `C(q, v) v`.
        fn coriolis, coriolis_batch, coriolis_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
        ) -> SVector<T, NV>;

        /// Gravity effort `g(q)` (its first six entries the base wrench that holds the robot up).
        fn gravity, gravity_batch, gravity_batch_par(&self, q: SVector<T, NQ>) -> SVector<T, NV>;

        /// Nonlinear effects `n = C(q, v) v + g(q)`.
        fn nonlinear_effects, nonlinear_effects_batch, nonlinear_effects_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
        ) -> SVector<T, NV>;

        /// Inverse dynamics `τ = M(q) a + n(q, v)`, `τ[0..6]` the base wrench.
        fn inverse_dynamics, inverse_dynamics_batch, inverse_dynamics_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
            a: SVector<T, NV>,
        ) -> SVector<T, NV>;

        /// Forward dynamics `a = M(q)⁻¹ (τ − n(q, v))`, `a[0..6]` the base's spatial acceleration
        /// (`v̇` in the base frame).
        fn forward_dynamics, forward_dynamics_batch, forward_dynamics_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
            tau: SVector<T, NV>,
        ) -> SVector<T, NV>;
    }

    /// `q ⊕ v dt`: the base moved by the SE(3) exponential of its twist
    /// ([`free_flyer::integrate`], quaternion kept unit), the joints by `v dt`.
    fn integrate<T: Float>(&self, q: &SVector<T, NQ>, v: &SVector<T, NV>, dt: T) -> SVector<T, NQ> {
        let base = free_flyer::integrate(
            &q.fixed_rows::<{ free_flyer::NQ }>(0).into_owned(),
            &v.fixed_rows::<{ free_flyer::NV }>(0).into_owned(),
            dt,
        );
        SVector::from_fn(|k, _| match k {
            0..free_flyer::NQ => base[k],
            _ => q[k] + v[k - 1] * dt,
        })
    }

    /// `q₁ ⊖ q₀`: the velocity that takes `q₀` to `q₁` in unit time
    /// ([`free_flyer::difference`] for the base, `q₁ − q₀` for the joints).
    fn difference<T: Float>(&self, q0: &SVector<T, NQ>, q1: &SVector<T, NQ>) -> SVector<T, NV> {
        let base = free_flyer::difference(
            &q0.fixed_rows::<{ free_flyer::NQ }>(0).into_owned(),
            &q1.fixed_rows::<{ free_flyer::NQ }>(0).into_owned(),
        );
        SVector::from_fn(|k, _| match k {
            0..free_flyer::NV => base[k],
            _ => q1[k + 1] - q0[k + 1],
        })
    }

    /// A configuration from `NV` numbers `u` uniform in `[0, 1)`: the base position uniform
    /// in the box `[lower, upper]` and its orientation uniform over the rotations (`u[0..6]`,
    /// [`free_flyer::random_configuration`]), each joint uniform in `[−π, π)` (`u[6..]`; the
    /// trait carries no joint limits).
    fn random_configuration(
        &self,
        u: &SVector<f64, NV>,
        lower: [f64; 3],
        upper: [f64; 3],
    ) -> SVector<f64, NQ> {
        let base_u = core::array::from_fn(|k| u[k]);
        let base = free_flyer::random_configuration(base_u, lower, upper);
        SVector::from_fn(|k, _| match k {
            0..free_flyer::NQ => base[k],
            _ => (u[k - 1] - 0.5) * JOINT_RANGE,
        })
    }
}

/// The pose, Jacobian and `J̇ v` of each of `F` frames of a [`FloatingModel`], in the world
/// frame: poses in the world, Jacobians 6×NV with rows `[v; ω]` of the frame origin in world
/// axes (Pinocchio's `LOCAL_WORLD_ALIGNED`; the first six columns map the base twist), `J̇ v`
/// with the classical linear acceleration — [`FramesModel`](crate::FramesModel)'s conventions
/// with the world for the base.
pub trait FloatingFramesModel<const NQ: usize, const NV: usize, const F: usize>:
    FloatingModel<NQ, NV>
{
    /// The frames' names, in [`FrameId`] order.
    fn frame_names(&self) -> [&str; F];

    /// The frame called `name`.
    fn frame_id(&self, name: &str) -> Option<FrameId<F>> {
        let k = self.frame_names().iter().position(|n| *n == name)?;
        FrameId::new(k)
    }

    batched! {
        /// Pose of `frame` in the world.
        fn frame_pose, frame_pose_batch, frame_pose_batch_par(
            &self,
            frame: FrameId<F>;
            q: SVector<T, NQ>,
        ) -> IsometryMatrix3<T>;

        /// Geometric Jacobian of `frame`, 6×NV, rows `[v; ω]` in the world.
        fn frame_jacobian, frame_jacobian_batch, frame_jacobian_batch_par(
            &self,
            frame: FrameId<F>;
            q: SVector<T, NQ>,
        ) -> SMatrix<T, 6, NV>;

        /// `J̇(q, v) v` of `frame`: its acceleration at `a = 0`, `[a; α]` in the world.
        fn frame_jacobian_dot_qdot,
            frame_jacobian_dot_qdot_batch,
            frame_jacobian_dot_qdot_batch_par(
            &self,
            frame: FrameId<F>;
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
        ) -> SVector<T, 6>;

        /// Every frame's pose, Jacobian (6×NV) and `J̇ v` in the world with `M(q)` and `n(q, v)`,
        /// at one `(q, v)`: the terms of a whole-body controller for all feet (the floating
        /// form of [`FramesModel::frames_dynamics_terms`](crate::FramesModel::frames_dynamics_terms),
        /// same name and result type with NV columns; a floating model has no single-tip
        /// `dynamics_terms`).
        ///
        /// The default calls the separate functions; generated code overrides it with one fused
        /// function sharing the sines and cosines, the kinematic chain and the common
        /// subexpressions.
        fn frames_dynamics_terms, frames_dynamics_terms_batch, frames_dynamics_terms_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
        ) -> FramesDynamicsTerms<T, NV, F> {
            let frames = FrameId::<F>::all();
            FramesDynamicsTerms {
                poses: frames.map(|k| self.frame_pose(k, q)),
                jacobians: frames.map(|k| self.frame_jacobian(k, q)),
                jacobian_dot_qdots: frames.map(|k| self.frame_jacobian_dot_qdot(k, q, v)),
                mass_matrix: self.mass_matrix(q),
                nonlinear_effects: self.nonlinear_effects(q, v),
            }
        }
    }
}

/// The centre of mass and the centroidal momentum of a [`FloatingModel`] in the world
/// (Pinocchio's `centerOfMass`, `jacobianCenterOfMass`, `ccrba` and
/// `computeCentroidalMomentumTimeVariation` on a free-flyer model): `h_G = [p; L_G] = A_G(q) v`,
/// the linear momentum and the angular momentum about the centre of mass of all bodies, the
/// base's included, in world axes; [`CentroidalModel`](crate::CentroidalModel)'s conventions
/// with the world for the base. For a robot floating freely without gravity `h_G` is constant.
pub trait FloatingCentroidalModel<const NQ: usize, const NV: usize>: FloatingModel<NQ, NV> {
    /// The total mass of the bodies, the base's included (kg).
    fn total_mass(&self) -> f64;

    batched! {
        /// The centre of mass `c(q)` in the world.
        fn centre_of_mass, centre_of_mass_batch, centre_of_mass_batch_par(
            &self,
            q: SVector<T, NQ>,
        ) -> SVector<T, 3>;

        /// The Jacobian of the centre of mass, 3×NV: `ċ = J_c v`.
        fn centre_of_mass_jacobian,
            centre_of_mass_jacobian_batch,
            centre_of_mass_jacobian_batch_par(
            &self,
            q: SVector<T, NQ>,
        ) -> SMatrix<T, 3, NV>;

        /// The centroidal momentum matrix `A_G(q)`, 6×NV: `[p; L_G] = A_G v`.
        fn centroidal_momentum_matrix,
            centroidal_momentum_matrix_batch,
            centroidal_momentum_matrix_batch_par(
            &self,
            q: SVector<T, NQ>,
        ) -> SMatrix<T, 6, NV>;

        /// `Ȧ_G(q, v) v`: the rate of the centroidal momentum at `a = 0`.
        fn centroidal_momentum_bias,
            centroidal_momentum_bias_batch,
            centroidal_momentum_bias_batch_par(
            &self,
            q: SVector<T, NQ>,
            v: SVector<T, NV>,
        ) -> SVector<T, 6>;
    }
}
