//! Fuzz target `xacro`: see `dynctl_fuzz::xacro`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| dynctl_fuzz::xacro(data));
