dynctl::robot_model!("../robots/planar_2r.urdf", name = r#match);

fn main() {}
