#!/usr/bin/env bash
# Benchmarks: generated code vs the generic algorithms vs Pinocchio, as one table.
#
#   scripts/bench.sh [--no-pinocchio] [--target-cpu CPU | --portable] [-- CRITERION_ARGS...]
#
# 1. `cargo bench -p dynctl-benches` (criterion; release): every RobotModel function of the
#    UR5, the Panda and the PUMA 560, generated (`robot_model!`) and generic (`GenericModel`).
# 2. bench/pinocchio/build.sh (when present and not --no-pinocchio): Pinocchio's C++ functions
#    on the same URDFs (UR5 and Panda; the PUMA is YAML-only). Its results of this run only:
#    a failure leaves the Pinocchio columns empty, never stale.
# 3. bench-table: one Markdown table (robot × function), also written to
#    target/bench-LEVEL/bench-table.md (under $CARGO_TARGET_DIR when set).
#
# The Rust code is built for this machine like the Pinocchio harness (-march=native):
# `-C target-cpu=x86-64-v3` (AVX2 + FMA) when the CPU has those, so generated code's fused
# multiply-adds become FMA instructions. `--target-cpu CPU` picks another level (e.g. native),
# `--portable` builds for baseline x86-64 (SSE2). Each level has its own target directory,
# target/bench-LEVEL, so the test build is not invalidated.
#
# CRITERION_ARGS after `--` go to the criterion binary, e.g. `-- ur5/generated` to run a subset
# (the table then mixes in older results of the other benchmarks). See docs/benchmarks.md.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PIN=1
CRIT_ARGS=()
CPU_LEVEL=auto
while [[ $# -gt 0 ]]; do
  case "$1" in
    --no-pinocchio) PIN=0 ;;
    --target-cpu) CPU_LEVEL="${2:?--target-cpu needs a value}"; shift ;;
    --portable) CPU_LEVEL=portable ;;
    --) shift; CRIT_ARGS=("$@"); break ;;
    -h|--help) sed -n '2,22p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

if [[ "$CPU_LEVEL" == auto ]]; then
  CPU_LEVEL=portable
  if bash scripts/has-x86-64-v3.sh; then
    CPU_LEVEL=x86-64-v3
  fi
fi
if [[ "$CPU_LEVEL" == portable ]]; then
  RUST_TARGET="default target (no target-cpu)"
else
  export RUSTFLAGS="${RUSTFLAGS:-} -C target-cpu=$CPU_LEVEL"
  RUST_TARGET="-C target-cpu=$CPU_LEVEL"
fi
TARGET="${CARGO_TARGET_DIR:-$ROOT/target}/bench-$CPU_LEVEL"
export CARGO_TARGET_DIR="$TARGET"
echo "bench.sh: Rust built with $RUST_TARGET, in $TARGET" >&2

load() { cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo unknown; }
echo "bench.sh: building the benchmarks (release)" >&2
cargo build --release -p dynctl-benches --bin bench-table
cargo bench -p dynctl-benches --bench dynamics --no-run
LOAD_BEFORE="$(load)"
echo "bench.sh: running the Rust benchmarks" >&2
cargo bench -p dynctl-benches --bench dynamics -- "${CRIT_ARGS[@]}"

PIN_OUT="$TARGET/pinocchio-bench/results-bench-sh.json"
mkdir -p "$(dirname "$PIN_OUT")"
rm -f "$PIN_OUT"
if [[ $PIN -eq 0 ]]; then
  echo "bench.sh: --no-pinocchio: skipping the Pinocchio harness" >&2
elif [[ ! -f bench/pinocchio/build.sh ]]; then
  echo "bench.sh: bench/pinocchio/build.sh not found: no Pinocchio columns" >&2
elif ! bash bench/pinocchio/build.sh --out "$PIN_OUT" >&2; then
  echo "bench.sh: the Pinocchio harness failed: no Pinocchio columns" >&2
  rm -f "$PIN_OUT"
fi

LOAD_AFTER="$(load)"

CPU="$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2- | sed 's/^ *//')"
{
  "$TARGET/release/bench-table" --criterion "$TARGET/criterion" --pinocchio "$PIN_OUT"
  echo
  echo "Machine: ${CPU:-unknown CPU}, $(nproc) cores; load average before/after: $LOAD_BEFORE / $LOAD_AFTER."
  echo "Rust: $RUST_TARGET."
} | tee "$TARGET/bench-table.md"
