//! Lanes equal the scalar call on the larger robots, in the `it` binary only (the core robots'
//! lanes, every group on every lane type, are `lanes_core.rs`): the 32-joint QuadPanda's split
//! pieces, and the 9-joint Panda and the UR5 as generic models.

use crate::lanes_core::{
    derivative_lanes_equal_scalar, fixed_lanes_equal_scalar, lane, regressor_lanes_equal_scalar,
    states,
};
use crate::robots::{Panda, QuadPanda, Ur5};
use dynctl_codegen::load_model;
use dynctl_runtime::{F64x4, GenericBaseModel, GenericModel, RobotModel};
use dynctl_tests::workspace_path;

#[test]
fn quad_panda_pieces_on_lanes_equal_scalar_bit_for_bit() {
    // 32 joints: M and τ are split into pieces over a workspace array.
    let (xs, x) = states::<F64x4, 32>("robots/quad_panda.urdf", 10);
    let m = QuadPanda.mass_matrix(&x.q);
    let tau = QuadPanda.inverse_dynamics(&x.q, &x.qd, &x.qdd);
    for (k, s) in xs.iter().enumerate() {
        assert_eq!(
            lane(m.as_slice(), k),
            QuadPanda.mass_matrix(&s.q).as_slice()
        );
        let one = QuadPanda.inverse_dynamics(&s.q, &s.qd, &s.qdd);
        assert_eq!(lane(tau.as_slice(), k), one.as_slice());
    }
}

#[test]
fn generic_lanes_equal_scalar_bit_for_bit() {
    let file = "robots/panda.urdf";
    let generic = GenericModel::<9>::new(load_model(workspace_path(file)).unwrap(), None).unwrap();
    derivative_lanes_equal_scalar::<F64x4, 9, _>(&generic, file, 11);
    let generic = generic.with_frames(Panda::FRAME_NAMES).unwrap();
    fixed_lanes_equal_scalar::<F64x4, 9, { Panda::FRAME_NAMES.len() }, _>(&generic, file, 12);
    let file = "robots/ur5.urdf";
    let generic: GenericBaseModel<6, { Ur5::BASE_PARAMETERS.len() }> =
        GenericModel::<6>::new(load_model(workspace_path(file)).unwrap(), None)
            .and_then(GenericModel::with_base_parameters)
            .unwrap();
    regressor_lanes_equal_scalar::<F64x4, 6, 60, { Ur5::BASE_PARAMETERS.len() }, _>(
        &generic, file, 13,
    );
}
