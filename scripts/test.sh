#!/usr/bin/env bash
# The README's test command: every test of the workspace, Pinocchio conformance included,
# plus the formatting and lint gates.
set -euo pipefail
cd "$(dirname "$0")/.."
# Each step's wall time on stderr, to keep an eye on the CI budget (20 minutes on 2 cores).
step() { local start=$SECONDS; "$@"; echo "test.sh: $((SECONDS - start)) s: $*" >&2; }
step bash scripts/setup-python.sh
export DYNCTL_PYTHON="$PWD/.venv/bin/python"
# Build settings for a from-scratch run (each can be overridden from the environment): no
# incremental state, which a clean build would write by the gigabyte for the generated-code
# test crates, and line tables instead of full debug info (backtraces keep file and line).
export CARGO_INCREMENTAL="${CARGO_INCREMENTAL:-0}"
export CARGO_PROFILE_DEV_DEBUG="${CARGO_PROFILE_DEV_DEBUG:-line-tables-only}"
# The host as an explicit build target: cargo then builds build scripts and proc macros (the
# generator inside robot_model!, serde_derive, ...) without RUSTFLAGS, apart from the code under
# test, so the x86-64-v3 step and clippy reuse them instead of rebuilding that stack (RUSTFLAGS
# are part of an artifact's hash: both builds' target artifacts live side by side).
CARGO_BUILD_TARGET="${CARGO_BUILD_TARGET:-$(rustc -vV | sed -n 's/^host: //p')}"
export CARGO_BUILD_TARGET
step cargo fmt --all -- --check
# `dynctl-tests/parallel`: the `_batch_par` tests (rayon) run too.
step cargo test --workspace --features dynctl-tests/parallel
# Built for x86-64-v3, generated code's `fma(..)` and the runtime's primitives are FMA
# instructions (one rounding): generated still equals generic to 1e-12, and lanes (AVX
# registers, FMA) still equal the scalar calls bit for bit. The tests crate's `v3` binary
# (tests/tests/v3/main.rs) holds `it`'s modules for that, `generated_core`, `lanes_core` and
# `floating_groups`, on the core robots: every fixed-base group (robot, frames, centroidal,
# regressor, parameters, derivatives, batch) on the SCARA, generated and generic, on f64,
# F64x4, F64x8 and F32x8; the floating base's on Solo12 and a small floating tree. The other
# robots run in `it` only (their FMA build cost most of this step's 3.5 minutes), and without
# the tests crate's `full` feature neither the whole-body QP (clarabel) nor the generator's
# syn and prettyplease are built for x86-64-v3.
if bash scripts/has-x86-64-v3.sh; then
  RUSTFLAGS="-C target-cpu=x86-64-v3" \
    step cargo test -p dynctl-runtime --lib
  RUSTFLAGS="-C target-cpu=x86-64-v3" \
    step cargo test -p dynctl-tests --no-default-features --test v3
fi
# The runtime (and so generated code) builds without std.
step cargo build -q -p dynctl-runtime --no-default-features
# The description parser builds without the code generator, and without syn or prettyplease.
step cargo build -q -p dynctl-codegen --no-default-features
if cargo tree -q -p dynctl-codegen --no-default-features -e normal | grep -E '^.* (syn|prettyplease) v'; then
  echo "test.sh: dynctl-codegen --no-default-features depends on syn or prettyplease" >&2
  exit 1
fi
step cargo clippy --workspace --all-targets --features dynctl-tests/parallel -- -D warnings
# Fuzz smoke: every cargo-fuzz target for DYNCTL_FUZZ_SECONDS (default 6 s; 0 skips) from a
# debug, sanitizer-free build; skipped with a message without nightly or cargo-fuzz.
step bash scripts/fuzz.sh
