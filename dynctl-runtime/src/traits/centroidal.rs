//! [`CentroidalModel`]: the centre of mass and the centroidal momentum.

use super::batched::batched;
use crate::nalgebra::{SMatrix, SVector};
use crate::RobotModel;

/// The centre of mass and the centroidal momentum of a robot with `N` joints (Pinocchio's
/// `centerOfMass`, `jacobianCenterOfMass`, `ccrba` and
/// `computeCentroidalMomentumTimeVariation`), in base-frame axes.
///
/// The centroidal momentum `h_G = [p; L_G]` is the linear momentum and the angular momentum
/// about the centre of mass of all bodies: `h_G = A_G(q) q̇`, `ḣ_G = A_G q̈ + Ȧ_G q̇`. Its rows
/// follow Pinocchio's force layout, linear first. A model without mass has its centre of mass
/// at the base origin and zero momentum.
///
/// ```
/// use dynctl_runtime::nalgebra::SVector;
/// use dynctl_runtime::{CentroidalModel, GenericModel};
///
/// let arm = GenericModel::<2>::new(dynctl_runtime::model::examples::planar_2r(), None)?;
/// let (q, qd) = (SVector::from([0.3, -0.5]), SVector::from([1.0, 2.0]));
/// // The linear momentum is the total mass times the centre of mass's velocity.
/// let p = arm.centroidal_momentum_matrix(&q) * qd;
/// let c_dot = arm.centre_of_mass_jacobian(&q) * qd;
/// assert!((p.fixed_rows::<3>(0) - c_dot * arm.total_mass()).norm() < 1e-12);
/// # Ok::<(), dynctl_runtime::Error>(())
/// ```
pub trait CentroidalModel<const N: usize>: RobotModel<N> {
    /// The total mass M of the bodies (kg).
    fn total_mass(&self) -> f64;

    batched! {
        /// The centre of mass `c(q)` in the base frame.
        fn centre_of_mass, centre_of_mass_batch, centre_of_mass_batch_par(
            &self,
            q: SVector<T, N>,
        ) -> SVector<T, 3>;

        /// The Jacobian of the centre of mass, 3×N: `ċ = J_c q̇`.
        fn centre_of_mass_jacobian,
            centre_of_mass_jacobian_batch,
            centre_of_mass_jacobian_batch_par(
            &self,
            q: SVector<T, N>,
        ) -> SMatrix<T, 3, N>;

        /// The centroidal momentum matrix `A_G(q)`, 6×N: `[p; L_G] = A_G q̇`.
        fn centroidal_momentum_matrix,
            centroidal_momentum_matrix_batch,
            centroidal_momentum_matrix_batch_par(
            &self,
            q: SVector<T, N>,
        ) -> SMatrix<T, 6, N>;

        /// `Ȧ_G(q, q̇) q̇`: the rate of the centroidal momentum at `q̈ = 0`.
        fn centroidal_momentum_bias,
            centroidal_momentum_bias_batch,
            centroidal_momentum_bias_batch_par(
            &self,
            q: SVector<T, N>,
            qd: SVector<T, N>,
        ) -> SVector<T, 6>;
    }
}
