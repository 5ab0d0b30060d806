#!/usr/bin/env bash
# Paired, interleaved benchmark: generated, generic, Pinocchio and Pinocchio + CppADCodeGen
# alternating in short windows, and the README's tables from that one run.
#
#   scripts/bench-paired.sh [--no-pinocchio] [--target-cpu CPU | --portable] [--rounds R]
#                           [--window-ms MS] [--robots ur5,xarm7,panda,solo12,talos]
#
# 1. builds bench-table and the `paired` bench (release; Rust for x86-64-v3 when the CPU has
#    it, like scripts/bench.sh; `--target-cpu`/`--portable` as there, target/bench-LEVEL);
# 2. bench/pinocchio/build.sh --paired: the C++ harness (plain Pinocchio from the `pin` wheel's
#    library, and Pinocchio + CppADCodeGen) and the CppADCodeGen libraries of each robot,
#    generated once into target/pinocchio-bench/cg/ROBOT (first time: minutes of gcc; later
#    runs only load them), each checked against plain Pinocchio to 1e-12;
# 3. runs the paired bench (default 100 rounds of 5 ms CPU-time windows per column and function:
#    12 s of CPU per robot, longer in wall time on a loaded machine) and writes
#    target/bench-LEVEL/paired.json;
# 4. bench-table --paired: the tables, also written to target/bench-LEVEL/paired-table.md.
#
# See docs/benchmarks.md ("Paired, interleaved runs").
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PIN=1
CPU_LEVEL=auto
BENCH_ARGS=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --no-pinocchio) PIN=0 ;;
    --target-cpu) CPU_LEVEL="${2:?--target-cpu needs a value}"; shift ;;
    --portable) CPU_LEVEL=portable ;;
    --rounds|--window-ms|--robots) BENCH_ARGS+=("$1" "${2:?$1 needs a value}"); shift ;;
    -h|--help) sed -n '2,19p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench-paired.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

if [[ "$CPU_LEVEL" == auto ]]; then
  CPU_LEVEL=portable
  if bash scripts/has-x86-64-v3.sh; then CPU_LEVEL=x86-64-v3; fi
fi
if [[ "$CPU_LEVEL" == portable ]]; then
  RUST_TARGET="default target (no target-cpu)"
else
  export RUSTFLAGS="${RUSTFLAGS:-} -C target-cpu=$CPU_LEVEL"
  RUST_TARGET="-C target-cpu=$CPU_LEVEL"
fi
TARGET="${CARGO_TARGET_DIR:-$ROOT/target}/bench-$CPU_LEVEL"
export CARGO_TARGET_DIR="$TARGET"
echo "bench-paired.sh: Rust built with $RUST_TARGET, in $TARGET" >&2

cargo build --release -p dynctl-benches --bin bench-table
# TALOS (45k generated lines) is generated and compiled only when asked for (benches/build.rs).
if [[ " ${BENCH_ARGS[*]} " == *talos* ]]; then export DYNCTL_BENCH_TALOS=1; fi
cargo bench -p dynctl-benches --bench paired --no-run

PIN_DIR="$ROOT/target/pinocchio-bench"
if [[ $PIN -eq 1 ]]; then
  bash bench/pinocchio/build.sh --paired >&2 \
    || { echo "bench-paired.sh: the Pinocchio harness failed (run with --no-pinocchio to skip it)" >&2; exit 1; }
  BENCH_ARGS+=(--pinocchio "$PIN_DIR/harness-paired" --cache "$PIN_DIR/cg")
fi

CPU="$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2- | sed 's/^ *//')"
LABEL="Rust: $RUST_TARGET; C++: g++ -O3 -march=native; ${CPU:-unknown CPU}, $(nproc) cores."
cargo bench -p dynctl-benches --bench paired -- "${BENCH_ARGS[@]}" --label "$LABEL" \
  --out "$TARGET/paired.json"
"$TARGET/release/bench-table" --paired "$TARGET/paired.json" | tee "$TARGET/paired-table.md"
