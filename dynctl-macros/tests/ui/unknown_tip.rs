dynctl::robot_model!("../robots/planar_2r.urdf", tip = "no_such_link");

fn main() {}
