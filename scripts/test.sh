#!/usr/bin/env bash
# The README's test command: every test of the workspace, Pinocchio conformance included,
# plus the formatting and lint gates.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-python.sh
export DYNCTL_PYTHON="$PWD/.venv/bin/python"
# Build settings for a from-scratch run (each can be overridden from the environment): no
# incremental state, which a clean build would write by the gigabyte for the generated-code
# test crates, and line tables instead of full debug info (backtraces keep file and line).
# The compile_fail test's trybuild project inherits both; it rebuilds every dependency.
export CARGO_INCREMENTAL="${CARGO_INCREMENTAL:-0}"
export CARGO_PROFILE_DEV_DEBUG="${CARGO_PROFILE_DEV_DEBUG:-line-tables-only}"
cargo fmt --all -- --check
cargo test --workspace
# Built for x86-64-v3, generated code's `fma(..)` and the runtime's primitives are FMA
# instructions (one rounding): generated still equals generic to 1e-12 (own target directory).
if bash scripts/has-x86-64-v3.sh; then
  RUSTFLAGS="-C target-cpu=x86-64-v3" CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target}/test-x86-64-v3" \
    cargo test -p dynctl-runtime --lib -p dynctl-tests --test generated
fi
# The runtime (and so generated code) builds without std.
cargo build -q -p dynctl-runtime --no-default-features
cargo clippy --workspace --all-targets -- -D warnings
# Fuzz smoke: every cargo-fuzz target for DYNCTL_FUZZ_SECONDS (default 20 s; 0 skips) from a
# debug, sanitizer-free build; skipped with a message without nightly or cargo-fuzz.
bash scripts/fuzz.sh
