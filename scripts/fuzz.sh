#!/usr/bin/env bash
# Fuzzing: each libFuzzer target of fuzz/ for DYNCTL_FUZZ_SECONDS seconds (default 6, a smoke
# within the CI budget: every target runs 6 s, its seed corpus included; 0
# skips), over a corpus seeded from robots/ (and, for MJCF, the MJCF test fixtures of
# dynctl-codegen; for xacro, tests/data/xacro/). Targets: DYNCTL_FUZZ_TARGETS (default "urdf
# xacro mjcf yaml pipeline").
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
#
# Time budgets. Every case runs under libFuzzer's `-timeout` of DYNCTL_FUZZ_CASE_SECONDS
# (default 60 s of wall time, about 10x the slowest case seen on a machine loaded about
# tenfold; libFuzzer's default, 1200 s, would let a hang sit for 20 minutes). A timeout cannot
# see a quadratic path at the mutations' 64 KiB (it costs a fraction of a second there), so the
# parser targets first run a scaling check: the CPU time (user + sys: other load on the machine
# counts little) of two serial chains (scripts/chain-urdf.sh), the second with 4x the joints,
# may grow at most SCALING_RATIO times (linear: 4, quadratic: 16). URDF: 1,000 and 4,000 joints
# (0.5 and 2.0 s of CPU in this build); YAML, a `parent` field per joint: 250 and 1,000 (0.6
# and 2.4 s: the YAML parser is slower per joint in the debug build).
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${DYNCTL_FUZZ_SECONDS:-6}"
case_secs="${DYNCTL_FUZZ_CASE_SECONDS:-60}"
# The scaling check: its smaller size per parser target, and the growth of CPU time it
# accepts for 4x the joints (4x when linear, 16x when quadratic; 8 leaves room for noise); its
# runs are judged by CPU time, their wall timeout (SCALING_TIMEOUT s) only stops a hang.
declare -A scaling_small=([urdf]=1000 [yaml]=250)
SCALING_RATIO=8
SCALING_TIMEOUT=600
targets="${DYNCTL_FUZZ_TARGETS:-urdf xacro mjcf yaml pipeline}"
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
for t in urdf xacro mjcf yaml pipeline; do mkdir -p "fuzz/corpus/$t"; done
find tests/data/xacro -name '*.xacro' -exec cp {} fuzz/corpus/xacro/ \;
for f in dynctl-codegen/tests/fixtures/*.xml dynctl-codegen/tests/fixtures/mjcf_parts/*.xml; do
  cp "$f" "fuzz/corpus/mjcf/$(basename "$(dirname "$f")")_$(basename "$f")"
done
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
scaling=fuzz/target/scaling
mkdir -p "$scaling"
for t in "${!scaling_small[@]}"; do
  for n in "${scaling_small[$t]}" $((4 * scaling_small[$t])); do
    flag=()
    [ "$t" = yaml ] && flag=(--yaml)
    bash scripts/chain-urdf.sh "${flag[@]}" "$n" >"$scaling/$t-$n"
  done
done
# cpu_of TARGET FILE: the CPU seconds (user + sys) of one run of TARGET on FILE; exits on a
# failure.
cpu_of() {
  local TIMEFORMAT='%U %S' t
  if ! t=$( { time "fuzz/target/$host/debug/$1" -timeout="$SCALING_TIMEOUT" \
      -artifact_prefix="fuzz/artifacts/$1/" "$2" >"$2.log" 2>&1; } 2>&1 ); then
    tail -n 20 "$2.log" >&2
    echo "fuzz: $1 failed on $2" >&2
    exit 1
  fi
  awk -v t="$t" 'BEGIN { split(t, a, " "); printf "%.3f", a[1] + a[2] }'
}
for t in $targets; do
  mkdir -p "fuzz/artifacts/$t"
  if [ -n "${scaling_small[$t]:-}" ]; then
    n=${scaling_small[$t]}
    small=$(cpu_of "$t" "$scaling/$t-$n")
    large=$(cpu_of "$t" "$scaling/$t-$((4 * n))")
    echo "fuzz: $t: $n joints ${small}s, $((4 * n)) joints ${large}s of CPU"
    if awk -v s="$small" -v l="$large" -v r="$SCALING_RATIO" 'BEGIN { exit !(l > r * s) }'; then
      echo "fuzz: $t: the load time grew more than ${SCALING_RATIO}x for 4x the joints (super-linear)"
      exit 1
    fi
  fi
  echo "fuzz: $t for ${secs}s, at most ${case_secs}s a case"
  "fuzz/target/$host/debug/$t" -artifact_prefix="fuzz/artifacts/$t/" -timeout="$case_secs" \
    -max_total_time="$secs" -max_len=65536 -print_final_stats=1 "fuzz/corpus/$t" 2>&1 |
    grep -E "^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::slowest_unit_time_sec|stat::peak_rss|==[0-9]+==|SUMMARY|INFO: Running)" || true
  [ "${PIPESTATUS[0]}" = 0 ] || { echo "fuzz: $t found a failure (fuzz/artifacts/$t/)"; exit 1; }
done
