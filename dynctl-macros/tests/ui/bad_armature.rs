dynctl::robot_model!("../robots/planar_2r.urdf", armature = [0.1, 0.2, 0.3]);

fn main() {}
