#!/usr/bin/env bash
# The compile-cost table: for each robot, generation time and size of the generated file, and
# the debug and release compile time of a crate holding only that file (dependencies prebuilt).
# Usage: scripts/compile-cost.sh [--cpu-time] [--regressor] [--derivatives] [--floating-base] [--batch] [ROBOT[:TIP] ...]
#   (--cpu-time: generation and builds in CPU seconds, user + sys of the process and its
#   children, rather than wall time: on a machine loaded by other builds wall time measures the
#   load; serial chains of N joints for the rows of larger N: scripts/chain-urdf.sh N)
#   (default: UR5, Panda, PUMA 560, quad_panda; --regressor also generates and instantiates the
#   regressor traits: RegressorModel, BaseRegressorModel; --derivatives the DerivativeModel trait
#   (with --floating-base: FloatingRegressorModel, FloatingBaseRegressorModel and
#   FloatingDerivativeModel);
#   --floating-base loads the robots on a free-flying base and instantiates FloatingModel, e.g.
#   `scripts/compile-cost.sh --floating-base robots/solo12.urdf TALOS.urdf` with TALOS from
#   `.venv/bin/python tests/pinocchio/reference.py --resolve erd:talos_data/robots/talos_reduced.urdf`;
#   --batch also calls each instantiated function of a fixed-base robot through its `_batch` form,
#   so the build compiles its lane instantiation too: the cost of naming lanes, against the same
#   crate without it, whose generated file is the same;
#   the functions instantiated are the ones `dynctl-codegen functions` lists for the same flags,
#   from the registry: every trait method the generated file implements)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
regressor=""
derivatives=""
floating=""
cpu=""
batch=""
while [ "${1:-}" = "--regressor" ] || [ "${1:-}" = "--derivatives" ] \
    || [ "${1:-}" = "--floating-base" ] || [ "${1:-}" = "--cpu-time" ] || [ "${1:-}" = "--batch" ]; do
  case "$1" in
    --batch) batch=1 ;;
    --cpu-time) cpu=1 ;;
    --regressor) regressor="--regressor" ;;
    --derivatives) derivatives="--derivatives" ;;
    --floating-base) floating="--floating-base" ;;
  esac
  shift
done
robots=("$@")
[ ${#robots[@]} -gt 0 ] || robots=(robots/ur5.urdf:tool0 robots/panda.urdf robots/puma560.yaml robots/quad_panda.urdf)
work=$root/target/compile-cost
mkdir -p "$work/src"
cargo build --release -q -p dynctl-codegen --bin dynctl-codegen
gen=$root/target/release/dynctl-codegen
cat > "$work/Cargo.toml" <<TOML
[package]
name = "compile-cost"
version = "0.0.0"
edition = "2021"
publish = false

[dependencies]
dynctl-runtime = { path = "$root/dynctl-runtime" }

[workspace]
TOML
# The functions to instantiate: the trait methods `generate` writes with the same flags, one a
# line `TRAIT GENERICS NAME INPUTS` (`dynctl-codegen functions`, from the registry).
# shellcheck disable=SC2086
"$gen" functions $regressor $derivatives $floating >"$work/functions"
[ -z "$batch" ] || [ -z "$floating" ] || { echo "compile-cost.sh: --batch is for fixed-base robots" >&2; exit 2; }
# size NAME: the generated constant a trait's generic argument NAME is.
size() {
  case $1 in
    N) echo "Robot::DOF" ;;
    NQ | NV) if [ -n "$floating" ]; then echo "Robot::$1"; else echo "Robot::DOF"; fi ;;
    P) echo "Robot::PARAMETERS.len()" ;;
    B) echo "Robot::BASE_PARAMETERS.len()" ;;
    *) echo "compile-cost.sh: no size for the generic argument $1" >&2; exit 1 ;;
  esac
}
# arguments INPUTS STATE: the call's arguments from STATE, a pair: `&STATE.0` for the
# configuration, `&STATE.1` for each velocity-like vector.
arguments() {
  local out="" k
  for k in ${1//,/ }; do
    if [ "$k" = q ]; then out+=", &$2.0"; else out+=", &$2.1"; fi
  done
  printf '%s' "$out"
}
{
  cat <<'RS'
//! Instantiates every generated function at f64 (the trait methods `dynctl-codegen functions`
//! lists for the script's flags; with `--batch` their `_batch` forms too), so the build
//! compiles all of them.
include!("robot.rs");
use dynctl_runtime::nalgebra::{IsometryMatrix3, SMatrix, SVector};

/// One number from a function's result, so that no call is optimised away.
trait Total {
    fn total(&self) -> f64;
}
impl<const R: usize, const C: usize> Total for SMatrix<f64, R, C> {
    fn total(&self) -> f64 {
        self.sum()
    }
}
impl Total for IsometryMatrix3<f64> {
    fn total(&self) -> f64 {
        self.translation.vector.sum()
    }
}
impl<const N: usize> Total for dynctl_runtime::DynamicsTerms<f64, N> {
    fn total(&self) -> f64 {
        self.mass_matrix.sum()
    }
}
impl<A: Total, B: Total> Total for (A, B) {
    fn total(&self) -> f64 {
        self.0.total() + self.1.total()
    }
}
impl<A: Total, B: Total, C: Total> Total for (A, B, C) {
    fn total(&self) -> f64 {
        self.0.total() + self.1.total() + self.2.total()
    }
}

/// The configuration and the velocity-like vector of a state from `x`.
fn state(x: &[f64]) -> (SVector<f64, NQ>, SVector<f64, NV>) {
    let q = SVector::from_fn(|i, _| x[i % x.len()]);
    (q, SVector::from_fn(|i, _| x[i % x.len()]))
}
RS
  [ -z "$batch" ] || printf '\n/// States in the `_batch` calls: one pack of lanes and a tail of one state.\nconst STATES: usize = 9;\n'
  for g in $( (echo NQ; echo NV; cut -d' ' -f2 "$work/functions" | tr ',' '\n') | sort -u); do
    value=$(size "$g")
    echo "const $g: usize = $value;"
  done
  while read -r trait generics name inputs; do
    path="dynctl_runtime::$trait::<${generics//,/, }>"
    cat <<RS

/// \`$trait::$name\` once$([ -n "$batch" ] && echo ", then through \`${name}_batch\`").
pub fn call_$name(x: &[f64]) -> f64 {
    let x = state(x);
    let one = $path::$name(&Robot$(arguments "$inputs" x));
RS
    if [ -n "$batch" ]; then
      cat <<RS
    let xs = (vec![x.0; STATES], vec![x.1; STATES]);
    let mut out = vec![one.clone(); STATES];
    let batch = $path::${name}_batch(&Robot$(arguments "$inputs" xs), &mut out);
    one.total() + batch.map_or(0.0, |()| out[STATES - 1].total())
}
RS
    else
      printf '    one.total()\n}\n'
    fi
  done <"$work/functions"
} >"$work/src/lib.rs"
# clock VAR: sets VAR to the seconds so far, wall or (--cpu-time) the CPU time of this shell's
# finished children (`times` must run in this shell: a subshell counts only its own).
clock() {
  if [ -n "$cpu" ]; then
    times >"$work/times"
    printf -v "$1" '%s' "$(awk 'NR == 2 { s = 0
      for (k = 1; k <= 2; k++) { split($k, m, "m"); s += m[1] * 60 + m[2] }; print s }' \
      "$work/times")"
  else
    printf -v "$1" '%s' "$(date +%s.%N)"
  fi
}
unit="s"
[ -n "$cpu" ] && unit="CPU s"
printf '| robot | DoF | generate (%s) | size (KiB) | lines | debug build (%s) | release build (%s) |\n|---|---|---|---|---|---|---|\n' "$unit" "$unit" "$unit"
for spec in "${robots[@]}"; do
  file=${spec%%:*}
  tip=""
  [[ $spec == *:* ]] && tip="--tip ${spec#*:}"
  clock t0
  # shellcheck disable=SC2086
  "$gen" generate "$file" $tip $regressor $derivatives $floating --name Robot -o "$work/src/robot.rs"
  clock t1
  dof=$(grep -m1 -o 'pub const DOF: usize = [0-9]*' "$work/src/robot.rs" | tr -dc 0-9)
  size=$(( $(stat -c %s "$work/src/robot.rs") / 1024 ))
  lines=$(wc -l < "$work/src/robot.rs")
  times=()
  for profile in dev release; do
    # Dependencies (and a first build of the crate): quiet, but a failure is shown and stops
    # the script rather than leaving a timing of nothing.
    log=$work/build-$profile.log
    if ! (cd "$work" && cargo build -q --profile "$profile" >"$log" 2>&1); then
      echo "compile-cost.sh: the $profile build of $file failed:" >&2
      cat "$log" >&2
      exit 1
    fi
    touch "$work/src/robot.rs" "$work/src/lib.rs"
    clock s
    (cd "$work" && cargo build -q --profile "$profile")
    clock e
    times+=("$(awk "BEGIN{print $e - $s}")")
  done
  printf '| %s | %s | %.2f | %s | %s | %.1f | %.1f |\n' "$file" "$dof" "$(awk "BEGIN{print $t1 - $t0}")" "$size" "$lines" "${times[0]}" "${times[1]}"
done
