#!/usr/bin/env bash
# Fuzzing: each libFuzzer target of fuzz/ for DYNCTL_FUZZ_SECONDS seconds (default 10; 0
# skips), over a corpus seeded from robots/. Targets: DYNCTL_FUZZ_TARGETS (default "urdf yaml
# pipeline").
#
# The smoke needs no cargo-fuzz: it builds the targets the way `cargo fuzz build --dev -s none`
# does (libfuzzer-sys, SanitizerCoverage passes, `--cfg fuzzing`, an explicit `--target` so
# build scripts and proc macros stay uninstrumented), all in one cargo invocation, as a debug
# build without a sanitizer: libFuzzer's coverage guidance stays, and the build costs a
# fraction of the default release + AddressSanitizer one (13.5 min here from scratch under
# load); the code under test is safe Rust, so ASan has little to find. It uses the nightly
# toolchain when there is one (as cargo-fuzz does), else the default one.
# For a campaign with cargo-fuzz (`cargo install cargo-fuzz --locked`):
#   cargo +nightly fuzz run TARGET fuzz/corpus/TARGET -- -max_total_time=600
# (findings land in fuzz/artifacts/TARGET/).
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${DYNCTL_FUZZ_SECONDS:-10}"
targets="${DYNCTL_FUZZ_TARGETS:-urdf yaml pipeline}"
if [ "$secs" = 0 ]; then
  echo "fuzz: skipped (DYNCTL_FUZZ_SECONDS=0)"
  exit 0
fi
toolchain=()
if cargo +nightly --version >/dev/null 2>&1; then
  toolchain=(+nightly)
fi
host="$(rustc "${toolchain[@]}" -vV | sed -n 's/^host: //p')"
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
sancov=(
  -Cpasses=sancov-module
  -Cllvm-args=-sanitizer-coverage-level=4
  -Cllvm-args=-sanitizer-coverage-inline-8bit-counters
  -Cllvm-args=-sanitizer-coverage-pc-table
  -Cllvm-args=-sanitizer-coverage-trace-compares
  --cfg fuzzing
  -Cdebug-assertions
)
RUSTFLAGS="${sancov[*]}" cargo "${toolchain[@]}" build -q --manifest-path fuzz/Cargo.toml \
  --target "$host" --bins
for t in $targets; do
  echo "fuzz: $t for ${secs}s"
  mkdir -p "fuzz/artifacts/$t"
  "fuzz/target/$host/debug/$t" -artifact_prefix="fuzz/artifacts/$t/" \
    -max_total_time="$secs" -max_len=65536 -print_final_stats=1 "fuzz/corpus/$t" 2>&1 |
    grep -E "^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss|==[0-9]+==|SUMMARY|INFO: Running)" || true
  [ "${PIPESTATUS[0]}" = 0 ] || { echo "fuzz: $t found a failure (fuzz/artifacts/$t/)"; exit 1; }
done
