dynctl::robot_model!("tests/ui/malformed.urdf");

fn main() {}
