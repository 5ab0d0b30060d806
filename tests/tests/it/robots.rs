//! The generated models the tests share, each expanded once for the whole binary (the
//! generator runs once per robot, and its code is compiled once): every robot in robots/
//! through `robot_model!`, with the opt-in groups the tests exercise.

use dynctl_macros::robot_model;

// The SCARA and Solo12, expanded in the `robots_core` module (shared with the x86-64-v3 step's
// binary).
pub use crate::robots_core::*;

robot_model!("../robots/planar_2r.urdf", name = Planar2r, tip = "tool");
robot_model!("../robots/planar_2r.yaml", name = Planar2rDh);
robot_model!("../robots/puma560.yaml", name = Puma560, regressor = true);
robot_model!(
    "../robots/ur5.urdf",
    name = Ur5,
    tip = "tool0",
    regressor = true,
    parameters = true,
    derivatives = true
);
robot_model!(
    "../robots/panda.urdf",
    name = Panda,
    frames = [
        "panda_leftfinger",
        "panda_rightfinger",
        "panda_hand_tcp",
        "panda_link4",
        "panda_link0"
    ],
    centroidal = true,
    derivatives = true
);
// 32 joints: the long functions are split into pieces over a workspace array.
robot_model!("../robots/quad_panda.urdf", name = QuadPanda);

/// The last piece of each of QuadPanda's split functions (private items of its impl, visible in
/// this module): this fails to compile if the emitter did not split them that far
/// (`emit::PIECE_STATEMENTS`).
pub const QUAD_PANDA_LAST_PIECES: [*const (); 5] = [
    QuadPanda::mass_matrix_inverse_piece4::<f64> as *const (),
    QuadPanda::coriolis_matrix_piece3::<f64> as *const (),
    QuadPanda::forward_dynamics_piece2::<f64> as *const (),
    QuadPanda::inverse_dynamics_piece1::<f64> as *const (),
    QuadPanda::dynamics_terms_piece1::<f64> as *const (),
];
