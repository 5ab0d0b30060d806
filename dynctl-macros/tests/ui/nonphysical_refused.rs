dynctl::robot_model!("tests/ui/nonphysical.urdf");

fn main() {}
