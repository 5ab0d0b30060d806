//! The build.rs path: `Builder` wrote `scara_built.rs` and `ur10e_xacro.rs` (from a xacro file,
//! with an argument and a package) into OUT_DIR (see tests/build.rs); the included types agree
//! with the generic model, as does the macro's expansion of the same xacro file with another
//! argument.

use dynctl_codegen::{load_description, load_model, Model, ParseOptions, XacroOptions};
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::{GenericModel, RobotModel};
use dynctl_tests::{rel_err, workspace_path, Rng};

/// The Builder's output, as a user's crate includes it (its constants are public items; this
/// module of the test binary reads only some of them).
#[allow(dead_code)]
mod built {
    include!(concat!(env!("OUT_DIR"), "/scara_built.rs"));
    include!(concat!(env!("OUT_DIR"), "/ur10e_xacro.rs"));
}
use built::{ScaraBuilt, Ur10eXacro};

dynctl_macros::robot_model!(
    "data/xacro/ur/urdf/ur.urdf.xacro",
    name = Ur5eXacro,
    tip = "tool0",
    xacro_args = { ur_type = "ur5e", safety_limits = true },
    packages = { dynctl_ur_description = "data/xacro/ur" }
);

/// The UR-style test arm of `ur_type`, read through dynctl's xacro expansion.
fn ur_xacro(ur_type: &str) -> Model {
    let file = "tests/data/xacro/ur/urdf/ur.urdf.xacro";
    let options = XacroOptions::default().arg("ur_type", ur_type).package(
        "dynctl_ur_description",
        workspace_path("tests/data/xacro/ur"),
    );
    load_description(
        workspace_path(file),
        file,
        ParseOptions::default(),
        &options,
    )
    .unwrap()
    .parsed
    .model
}

/// The generated `robot`'s τ and M agree with the generic model of `model` at random states;
/// returns M at the last one.
fn agrees<R: RobotModel<6>>(robot: &R, model: Model, tip: &str, seed: u64) -> Vec<f64> {
    let generic = GenericModel::<6>::new(model.clone(), Some(tip)).unwrap();
    let mut rng = Rng::new(seed);
    let mut m = Vec::new();
    for _ in 0..10 {
        let q = SVector::<f64, 6>::from_column_slice(&rng.configuration(&model));
        let qd = SVector::<f64, 6>::from_column_slice(&rng.normal_vec(6));
        let qdd = SVector::<f64, 6>::from_column_slice(&rng.normal_vec(6));
        let a = robot.inverse_dynamics(&q, &qd, &qdd);
        let b = generic.inverse_dynamics(&q, &qd, &qdd);
        assert!(rel_err(a.as_slice(), b.as_slice(), 1.0) < 1e-12);
        let (ma, mb) = (robot.mass_matrix(&q), generic.mass_matrix(&q));
        assert!(rel_err(ma.as_slice(), mb.as_slice(), 1.0) < 1e-12);
        m = ma.as_slice().to_vec();
    }
    m
}

#[test]
fn xacro_builder_and_macro_follow_their_arguments() {
    let ur10e = agrees(&Ur10eXacro, ur_xacro("ur10e"), Ur10eXacro::TIP, 45);
    let ur5e = agrees(&Ur5eXacro, ur_xacro("ur5e"), Ur5eXacro::TIP, 45);
    // The same random states: the argument chose different parameter files.
    assert!(rel_err(&ur10e, &ur5e, 1.0) > 0.1);
}

#[test]
fn builder_output_matches_generic_model() {
    let model = load_model(workspace_path("robots/scara.urdf")).unwrap();
    let generic = GenericModel::<4>::new(model.clone(), Some(ScaraBuilt::TIP)).unwrap();
    let mut rng = Rng::new(44);
    for _ in 0..10 {
        let q = SVector::<f64, 4>::from_column_slice(&rng.configuration(&model));
        let qd = SVector::<f64, 4>::from_column_slice(&rng.normal_vec(4));
        let qdd = SVector::<f64, 4>::from_column_slice(&rng.normal_vec(4));
        let a = ScaraBuilt.inverse_dynamics(&q, &qd, &qdd);
        let b = generic.inverse_dynamics(&q, &qd, &qdd);
        assert!(rel_err(a.as_slice(), b.as_slice(), 1.0) < 1e-12);
        let (ma, mb) = (ScaraBuilt.mass_matrix(&q), generic.mass_matrix(&q));
        assert!(rel_err(ma.as_slice(), mb.as_slice(), 1.0) < 1e-12);
    }
    assert_eq!(ScaraBuilt::DOF, 4);
}
