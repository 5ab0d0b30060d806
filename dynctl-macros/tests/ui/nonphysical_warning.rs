// The accepted inertia is reported as a `deprecated` warning at the path literal; denying the
// lint makes it visible to this compile-fail test.
#![deny(deprecated)]

dynctl::robot_model!("tests/ui/nonphysical.urdf", allow_nonphysical_inertia = true);

fn main() {}
