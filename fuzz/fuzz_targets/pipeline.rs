//! Fuzz target `pipeline`: see `dynctl_fuzz::pipeline`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| dynctl_fuzz::pipeline(data));
