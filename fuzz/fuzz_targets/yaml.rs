//! Fuzz target `yaml`: see `dynctl_fuzz::yaml`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| dynctl_fuzz::yaml(data));
