//! The generic rigid-body algorithms, each written once over a scalar [`Real`](crate::Real)
//! and a [`Storage`](crate::Storage) policy for its per-body temporaries.
//!
//! Inputs `q`, `qd`, `qdd`, `tau` are slices of length `model.dof()`. Matrix outputs are
//! written column-major into slices of length `n·n` (`n × n`) or `6·n` (`6 × n`), the layout
//! of nalgebra's `as_mut_slice`.
//!
//! On a free-flying base ([`Root::FreeFlyer`](crate::Root)) `q` has `model.nq()` = n + 7
//! entries (base position, quaternion `(x, y, z, w)`, joints), `qd`, `qdd`, `tau` and the
//! outputs' n become `model.nv()` = n + 6 (base linear and angular velocity in the base frame,
//! joints), and frame quantities are in the world (`docs/floating-base.md`). [`rnea`], [`crba`],
//! [`coriolis_matrix`], [`aba`], the `LᵀDL` functions, both `M⁻¹`, the frame kinematics, the
//! centroidal functions, the energies, the regressors (π then has the base body's ten
//! parameters first: [`parameter_count`]) and the derivatives (`∂/∂q` in the free flyer's
//! tangent space: [`configuration_tangent`]) support it. Every algorithm is one forward and/or one backward loop over
//! the parent array, named as in Featherstone's *Rigid Body Dynamics Algorithms*.

mod aba;
mod analytical_derivatives;
pub mod base_parameters;
mod centroidal;
mod coriolis;
mod crba;
pub mod derivatives;
mod energy;
mod inertias;
mod kinematics;
mod ltdl;
mod regressor;
mod rnea;
mod root;

pub use aba::{aba, mass_matrix_inverse_aba};
pub use analytical_derivatives::{gravity_derivative_analytical, rnea_derivatives_analytical};
pub use centroidal::{
    centre_of_mass, centre_of_mass_jacobian, centroidal_momentum_bias, centroidal_momentum_matrix,
    total_mass,
};
pub use coriolis::coriolis_matrix;
pub use crba::{crba, crba_with};
pub use derivatives::{
    forward_dynamics_derivatives, forward_dynamics_derivatives_aba, gravity_derivative,
    mass_matrix_dot, rnea_derivatives, Elimination, InverseDynamicsDerivatives,
};
pub use energy::{kinetic_energy, potential_energy};
pub use inertias::{
    model_parameters, parameter_bodies, parameter_count, Inertias, ModelInertias, Parameters,
    BODY_PARAMETERS,
};
pub use kinematics::{body_placements, frame_jacobian, frame_jacobian_dot_qdot, frame_placement};
pub use ltdl::{forward_dynamics_ltdl, ltdl_factor, ltdl_solve, mass_matrix_inverse};
pub use regressor::{
    joint_torque_regressor, reference_regressor, reference_torques, reference_torques_model,
    Columns,
};
pub use rnea::{rnea, rnea_with};
pub use root::configuration_tangent;

/// Column-major index of entry `(row, col)` of a matrix with `rows` rows.
#[inline(always)]
pub(crate) fn at(rows: usize, row: usize, col: usize) -> usize {
    col * rows + row
}

/// Copies the lower triangle of the column-major n×n `m` into its upper triangle.
pub(crate) fn mirror_lower<T: Copy>(n: usize, m: &mut [T]) {
    for j in 0..n {
        for i in 0..j {
            // (i, j) above the diagonal takes (j, i) below it.
            m[at(n, i, j)] = m[at(n, j, i)];
        }
    }
}
