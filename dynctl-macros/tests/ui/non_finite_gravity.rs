dynctl::robot_model!("../robots/planar_2r.urdf", gravity = [0.0, 0.0, -1e999]);

fn main() {}
