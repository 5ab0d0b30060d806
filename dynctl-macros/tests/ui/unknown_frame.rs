dynctl::robot_model!(
    "../robots/planar_2r.urdf",
    frames = ["tool", "no_such_link"]
);

fn main() {}
