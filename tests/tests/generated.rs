//! Every robot in robots/ through `robot_model!`, compared with the generic algorithms
//! (`GenericModel`) at seeded random states: every registry function to 1e-12 relative.

use dynctl_codegen::load_model;
use dynctl_macros::robot_model;
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::registry::Arguments;
use dynctl_runtime::{Function, GenericModel, RobotModel};
use dynctl_tests::{rel_err, workspace_path, Rng};

robot_model!("../robots/planar_2r.urdf", name = Planar2r, tip = "tool");
robot_model!("../robots/planar_2r.yaml", name = Planar2rDh);
robot_model!("../robots/puma560.yaml", name = Puma560);
robot_model!("../robots/scara.urdf", name = Scara);
robot_model!("../robots/ur5.urdf", name = Ur5, tip = "tool0");
robot_model!("../robots/panda.urdf", name = Panda);
// 32 joints: the long functions are split into pieces over a workspace array.
robot_model!("../robots/quad_panda.urdf", name = QuadPanda);

const TOL: f64 = 1e-12;

/// Compares `generated` with the generic model of the same description and tip.
fn compare<const N: usize, R: RobotModel<N>>(generated: &R, file: &str, tip: &str, seed: u64) {
    let model = load_model(workspace_path(file)).unwrap();
    let generic = GenericModel::<N>::new(model.clone(), Some(tip)).unwrap();
    assert_eq!(
        generated.joint_names(),
        generic.joint_names(),
        "{file}: joint order"
    );
    let mut rng = Rng::new(seed);
    for _ in 0..20 {
        let args = Arguments {
            q: SVector::<f64, N>::from_column_slice(&rng.configuration(&model)),
            qd: SVector::<f64, N>::from_column_slice(&rng.normal_vec(N)),
            qdd: SVector::<f64, N>::from_column_slice(&rng.normal_vec(N)),
            tau: SVector::<f64, N>::from_column_slice(&rng.normal_vec(N)),
        };
        for f in Function::ALL {
            let (a, b) = (f.invoke(generated, &args), f.invoke(&generic, &args));
            let e = rel_err(&a.to_vec(), &b.to_vec(), 1.0);
            assert!(e < TOL, "{file}: {}: relative error {e:e}", f.name());
        }
    }
}

#[test]
fn planar_2r() {
    compare(&Planar2r, "robots/planar_2r.urdf", "tool", 1);
    assert_eq!(Planar2r::TIP, "tool");
}

#[test]
fn planar_2r_dh() {
    let tip = load_model(workspace_path("robots/planar_2r.yaml")).unwrap();
    let tip = tip.frames[tip.default_tip()].name.clone();
    compare(&Planar2rDh, "robots/planar_2r.yaml", &tip, 2);
}

#[test]
fn puma560() {
    compare(&Puma560, "robots/puma560.yaml", Puma560::TIP, 3);
}

#[test]
fn scara() {
    compare(&Scara, "robots/scara.urdf", Scara::TIP, 4);
}

#[test]
fn ur5() {
    compare(&Ur5, "robots/ur5.urdf", "tool0", 5);
}

#[test]
fn panda() {
    compare(&Panda, "robots/panda.urdf", Panda::TIP, 6);
}

#[test]
fn quad_panda_split_into_pieces() {
    compare(&QuadPanda, "robots/quad_panda.urdf", QuadPanda::TIP, 7);
}

#[test]
fn f32_evaluation_is_close() {
    let q = SVector::<f32, 6>::from([0.1, -0.4, 0.7, 0.2, -0.3, 0.5]);
    let m32 = Ur5.mass_matrix(&q);
    let m64 = Ur5.mass_matrix(&q.map(f64::from));
    assert!(rel_err(m32.map(f64::from).as_slice(), m64.as_slice(), 1.0) < 1e-5);
}
