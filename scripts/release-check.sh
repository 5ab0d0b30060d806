#!/usr/bin/env bash
# Checks before publishing, kept out of scripts/test.sh for its time budget (about 2 min for the
# packaging and 1.5 min for the documentation on the 2-core machine, beyond the test script's
# 12): every published crate packages and builds from its package alone (`cargo package`
# verifies by building the extracted tarball against the other members' packages), and the
# documentation of the whole workspace builds without a warning (broken intra-doc links,
# missing docs).
set -euo pipefail
cd "$(dirname "$0")/.."
# Not published: tests, examples, benchmarks, the test-only RNG and dispatch (publish = false).
cargo package --workspace \
  --exclude dynctl-tests --exclude dynctl-examples --exclude dynctl-benches \
  --exclude dynctl-test-rng --exclude dynctl-test-dispatch "$@"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps
