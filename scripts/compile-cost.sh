#!/usr/bin/env bash
# The compile-cost table: for each robot, generation time and size of the generated file, and
# the debug and release compile time of a crate holding only that file (dependencies prebuilt).
# Usage: scripts/compile-cost.sh [--cpu-time] [--regressor] [--derivatives] [--floating-base] [ROBOT[:TIP] ...]
#   (--cpu-time: generation and builds in CPU seconds, user + sys of the process and its
#   children, rather than wall time: on a machine loaded by other builds wall time measures the
#   load; serial chains of N joints for the rows of larger N: scripts/chain-urdf.sh N)
#   (default: UR5, Panda, PUMA 560, quad_panda; --regressor also generates and instantiates the
#   regressor traits: RegressorModel, BaseRegressorModel; --derivatives the DerivativeModel trait;
#   --floating-base loads the robots on a free-flying base and instantiates FloatingModel, e.g.
#   `scripts/compile-cost.sh --floating-base robots/solo12.urdf TALOS.urdf` with TALOS from
#   `.venv/bin/python tests/pinocchio/reference.py --resolve erd:talos_data/robots/talos_reduced.urdf`)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
regressor=""
derivatives=""
floating=""
cpu=""
while [ "${1:-}" = "--regressor" ] || [ "${1:-}" = "--derivatives" ] \
    || [ "${1:-}" = "--floating-base" ] || [ "${1:-}" = "--cpu-time" ]; do
  case "$1" in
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
if [ -n "$floating" ]; then
  cat > "$work/src/lib.rs" <<'RS'
//! Instantiates every generated function of a floating-base model at f64.
include!("robot.rs");
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::FloatingModel;

fn all<const NQ: usize, const NV: usize, R: FloatingModel<NQ, NV>>(r: &R, x: &[f64]) -> f64 {
    let q = SVector::<f64, NQ>::from_fn(|i, _| x[i % x.len()]);
    let v = SVector::<f64, NV>::from_fn(|i, _| x[i % x.len()]);
    r.mass_matrix(&q).sum()
        + r.mass_matrix_inverse(&q).sum()
        + r.coriolis_matrix(&q, &v).sum()
        + r.coriolis(&q, &v).sum()
        + r.gravity(&q).sum()
        + r.nonlinear_effects(&q, &v).sum()
        + r.inverse_dynamics(&q, &v, &v).sum()
        + r.forward_dynamics(&q, &v, &v).sum()
}

/// Evaluates everything once.
pub fn run(x: &[f64]) -> f64 {
    all::<{ Robot::NQ }, { Robot::NV }, _>(&Robot, x)
}
RS
else
cat > "$work/src/lib.rs" <<'RS'
//! Instantiates every generated function at f64, so the build compiles all of them.
include!("robot.rs");
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::RobotModel;

fn all<const N: usize, R: RobotModel<N>>(r: &R, x: &[f64]) -> f64 {
    let q = SVector::<f64, N>::from_fn(|i, _| x[i % x.len()]);
    r.forward_kinematics(&q).translation.vector.sum()
        + r.jacobian(&q).sum()
        + r.jacobian_dot_qdot(&q, &q).sum()
        + r.mass_matrix(&q).sum()
        + r.mass_matrix_inverse(&q).sum()
        + r.coriolis_matrix(&q, &q).sum()
        + r.coriolis(&q, &q).sum()
        + r.gravity(&q).sum()
        + r.nonlinear_effects(&q, &q).sum()
        + r.inverse_dynamics(&q, &q, &q).sum()
        + r.forward_dynamics(&q, &q, &q).sum()
        + r.dynamics_terms(&q, &q).mass_matrix.sum()
}

/// Evaluates everything once.
pub fn run(x: &[f64]) -> f64 {
    all::<{ Robot::DOF }, _>(&Robot, x)
}
RS
fi
if [ -n "$regressor" ]; then
  cat >> "$work/src/lib.rs" <<'RS'

/// The regressor functions once.
pub fn run_regressors(x: &[f64]) -> f64 {
    use dynctl_runtime::{BaseRegressorModel, RegressorModel};
    const N: usize = Robot::DOF;
    const P: usize = Robot::PARAMETERS.len();
    const B: usize = Robot::BASE_PARAMETERS.len();
    let q = SVector::<f64, N>::from_fn(|i, _| x[i % x.len()]);
    RegressorModel::<N, P>::regressor(&Robot, &q, &q, &q).sum()
        + RegressorModel::<N, P>::regressor_reference(&Robot, &q, &q, &q, &q).sum()
        + BaseRegressorModel::<N, B>::base_regressor(&Robot, &q, &q, &q).sum()
        + BaseRegressorModel::<N, B>::base_regressor_reference(&Robot, &q, &q, &q, &q).sum()
}
RS
fi
if [ -n "$derivatives" ]; then
  cat >> "$work/src/lib.rs" <<'RS'

/// The derivative functions once.
pub fn run_derivatives(x: &[f64]) -> f64 {
    use dynctl_runtime::DerivativeModel;
    const N: usize = Robot::DOF;
    let q = SVector::<f64, N>::from_fn(|i, _| x[i % x.len()]);
    let (a, b) = Robot.inverse_dynamics_derivatives(&q, &q, &q);
    let (c, d, e) = Robot.forward_dynamics_derivatives(&q, &q, &q);
    a.sum() + b.sum() + c.sum() + d.sum() + e.sum()
        + Robot.mass_matrix_dot(&q, &q).sum()
        + Robot.gravity_derivative(&q).sum()
}
RS
fi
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
