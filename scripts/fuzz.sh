#!/usr/bin/env bash
# Fuzzing with cargo-fuzz (nightly): each target of fuzz/ for DYNCTL_FUZZ_SECONDS seconds
# (default 20; 0 skips), over a corpus seeded from robots/. Targets: DYNCTL_FUZZ_TARGETS
# (default "urdf yaml pipeline"). Skipped, with a message, without a nightly toolchain or
# cargo-fuzz (`cargo install cargo-fuzz --locked`).
#
# The smoke builds every target in one cargo invocation as a debug build without a sanitizer
# (`--dev -s none`): libFuzzer's coverage guidance stays, the build costs a fraction of the
# default release + AddressSanitizer one (which took 13.5 min here from scratch under load), and
# the code under test is safe Rust, so ASan has little to find. For a campaign:
#   DYNCTL_FUZZ_SECONDS=600 DYNCTL_FUZZ_FLAGS="" bash scripts/fuzz.sh
# (DYNCTL_FUZZ_FLAGS replaces "--dev -s none"; findings land in fuzz/artifacts/TARGET/.)
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${DYNCTL_FUZZ_SECONDS:-20}"
targets="${DYNCTL_FUZZ_TARGETS:-urdf yaml pipeline}"
flags="${DYNCTL_FUZZ_FLAGS---dev -s none}"
if [ "$secs" = 0 ]; then
  echo "fuzz: skipped (DYNCTL_FUZZ_SECONDS=0)"
  exit 0
fi
if ! cargo +nightly --version >/dev/null 2>&1; then
  echo "fuzz: skipped: no nightly toolchain (rustup toolchain install nightly)"
  exit 0
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
  echo "fuzz: skipped: cargo-fuzz is not installed (cargo install cargo-fuzz --locked)"
  exit 0
fi
# Seed corpora from the shipped descriptions; the pipeline target's first byte is the format.
for t in urdf yaml pipeline; do mkdir -p "fuzz/corpus/$t"; done
for f in robots/*.urdf; do
  cp "$f" fuzz/corpus/urdf/
  { printf U; cat "$f"; } >"fuzz/corpus/pipeline/$(basename "$f")"
done
for f in robots/*.yaml; do
  cp "$f" fuzz/corpus/yaml/
  { printf Y; cat "$f"; } >"fuzz/corpus/pipeline/$(basename "$f")"
done
# shellcheck disable=SC2086 # $flags is a list of options
cargo +nightly fuzz build $flags
for t in $targets; do
  echo "fuzz: $t for ${secs}s"
  # shellcheck disable=SC2086
  cargo +nightly fuzz run $flags "$t" "fuzz/corpus/$t" -- \
    -max_total_time="$secs" -max_len=65536 -print_final_stats=1
done
