//! Solo-12 on a free-flying base (the README's floating-base snippet).
use dynctl::nalgebra::SVector;
use dynctl::{FloatingCentroidalModel, FloatingFramesModel, FloatingModel};

dynctl::robot_model!(
    "../robots/solo12.urdf",
    name = Solo,
    floating_base = true,
    frames = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"],
    centroidal = true
);

fn main() {
    // q (Solo::NQ = 19): base position (world), quaternion x y z w at q[3..7], 12 joints.
    // v: base linear and angular velocity (base frame), 12 joint rates: NV = 18.
    let q = Solo.neutral(); // base at the origin, identity quaternion (w last), joints at 0
    let v = SVector::<f64, { Solo::NV }>::repeat(0.1);
    let m = Solo.mass_matrix(&q); // 18 × 18; τ[0..6] is the wrench on the base
    let foot = Solo.frame_id("FL_FOOT").expect("a listed frame");
    let p = Solo.frame_pose(foot, &q).translation; // in the world
    let j = Solo.frame_jacobian(foot, &q); // 6 × 18, LOCAL_WORLD_ALIGNED
    let h = Solo.centroidal_momentum_matrix(&q) * v; // [p; L_G] = A_G v
    let q1 = Solo.integrate(&q, &v, 1e-2); // q ⊕ v dt on SE(3), never q + v dt
    let (mass, m00, jn) = (Solo.total_mass(), m[(0, 0)], j.norm());
    println!("{mass} kg, M00 {m00:.3}, foot at {p:?}, |J| {jn:.3}, A_G v {h:.3?}");
    println!("base after 10 ms {:.4?}", &q1.as_slice()[..7]);
}
