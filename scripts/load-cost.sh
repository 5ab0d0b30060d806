#!/usr/bin/env bash
# Load time against description size: writes a serial chain of N revolute joints as URDF and
# as YAML (scripts/chain-urdf.sh), one element per line as real files are, and times
# `dynctl-codegen check` on each (CPU time, user + sys, so that other load on the machine
# counts less than in wall time).
# Usage: scripts/load-cost.sh [N ...] (default: 1000 4000 16000). DYNCTL_CODEGEN: the binary
# (default: target/release/dynctl-codegen, built here).
set -euo pipefail
cd "$(dirname "$0")/.."
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(1000 4000 16000)
work=target/load-cost
mkdir -p "$work"
bin="${DYNCTL_CODEGEN:-}"
if [ -z "$bin" ]; then
  cargo build --release -q -p dynctl-codegen --bin dynctl-codegen
  bin=target/release/dynctl-codegen
fi
# cpu FILE: the CPU time (user + sys, s) of `check FILE`.
cpu() {
  local TIMEFORMAT='%U %S' t
  t=$( { time "$bin" check "$1" >/dev/null; } 2>&1 | tail -1)
  awk -v t="$t" 'BEGIN { split(t, a, " "); printf "%.3f", a[1] + a[2] }'
}
printf '| joints | URDF (KiB) | check URDF, CPU (s) | YAML (KiB) | check YAML, CPU (s) |\n'
printf '|---|---|---|---|---|\n'
for n in "${sizes[@]}"; do
  urdf=$work/chain-$n.urdf
  yaml=$work/chain-$n.yaml
  bash scripts/chain-urdf.sh "$n" >"$urdf"
  bash scripts/chain-urdf.sh --yaml "$n" >"$yaml"
  printf '| %s | %s | %s | %s | %s |\n' "$n" "$(( $(stat -c %s "$urdf") / 1024 ))" "$(cpu "$urdf")" \
    "$(( $(stat -c %s "$yaml") / 1024 ))" "$(cpu "$yaml")"
done
