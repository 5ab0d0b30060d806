//! The facade's integration tests, one binary.

mod compile_fail;
mod readme;
