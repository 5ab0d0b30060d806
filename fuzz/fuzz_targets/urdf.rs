//! Fuzz target `urdf`: see `dynctl_fuzz::urdf`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| dynctl_fuzz::urdf(data));
