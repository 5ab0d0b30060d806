//! The core robots, expanded once per test binary: this module is shared by `it` (through
//! `robots`) and the x86-64-v3 step's `v3`, whose checks (`generated_core`, `lanes_core`) run on
//! them. Between them they carry every function group: the 4-joint SCARA every fixed-base one,
//! Solo12 the floating base with frames and centroidal (the floating regressor, parameter and
//! derivative groups: `floating_groups`' own small tree).

use dynctl_macros::robot_model;

robot_model!(
    "../robots/scara.urdf",
    name = Scara,
    regressor = true,
    parameters = true,
    derivatives = true,
    frames = ["link2", "tool"],
    centroidal = true
);
// A quadruped on a free-flying base (FloatingModel<19, 18>), its feet and base as frames.
robot_model!(
    "../robots/solo12.urdf",
    name = Solo12,
    floating_base = true,
    frames = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT", "base_link"],
    centroidal = true
);
