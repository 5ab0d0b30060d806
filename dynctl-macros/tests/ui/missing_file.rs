dynctl::robot_model!("robots/does_not_exist.urdf");

fn main() {}
