//! `robot_model!` turns bad input into compile errors: a missing file and a malformed
//! description at the path literal, an unknown tip or frame, an invalid type name, non-finite
//! gravity and a wrong armature at the option they are about; a non-physical inertia is
//! refused, and accepted with `allow_nonphysical_inertia = true` as a warning at the path
//! literal; generated code whose contract differs from the runtime's fails to compile, saying
//! so.

#[test]
fn robot_model_compile_errors() {
    // trybuild compiles each case in a scratch crate: resolve paths against this one.
    std::env::set_var("DYNCTL_MANIFEST_DIR_OVERRIDE", env!("CARGO_MANIFEST_DIR"));
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
