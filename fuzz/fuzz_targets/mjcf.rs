//! Fuzz target `mjcf`: see `dynctl_fuzz::mjcf`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| dynctl_fuzz::mjcf(data));
