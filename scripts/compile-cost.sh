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
#   crate without it, whose generated file is the same)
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
if [ -n "$regressor" ] && [ -n "$floating" ]; then
  cat >> "$work/src/lib.rs" <<'RS'

/// The regressor functions once (floating base).
pub fn run_regressors(x: &[f64]) -> f64 {
    use dynctl_runtime::{FloatingBaseRegressorModel, FloatingRegressorModel};
    const NQ: usize = Robot::NQ;
    const NV: usize = Robot::NV;
    const P: usize = Robot::PARAMETERS.len();
    const B: usize = Robot::BASE_PARAMETERS.len();
    let q = SVector::<f64, NQ>::from_fn(|i, _| x[i % x.len()]);
    let v = SVector::<f64, NV>::from_fn(|i, _| x[i % x.len()]);
    FloatingRegressorModel::<NQ, NV, P>::regressor(&Robot, &q, &v, &v).sum()
        + FloatingRegressorModel::<NQ, NV, P>::regressor_reference(&Robot, &q, &v, &v, &v).sum()
        + FloatingBaseRegressorModel::<NQ, NV, B>::base_regressor(&Robot, &q, &v, &v).sum()
        + FloatingBaseRegressorModel::<NQ, NV, B>::base_regressor_reference(&Robot, &q, &v, &v, &v)
            .sum()
}
RS
elif [ -n "$regressor" ]; then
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
if [ -n "$derivatives" ] && [ -n "$floating" ]; then
  cat >> "$work/src/lib.rs" <<'RS'

/// The derivative functions once (floating base, in the tangent space).
pub fn run_derivatives(x: &[f64]) -> f64 {
    use dynctl_runtime::FloatingDerivativeModel;
    const NQ: usize = Robot::NQ;
    const NV: usize = Robot::NV;
    let q = SVector::<f64, NQ>::from_fn(|i, _| x[i % x.len()]);
    let v = SVector::<f64, NV>::from_fn(|i, _| x[i % x.len()]);
    let (a, b) = Robot.inverse_dynamics_derivatives(&q, &v, &v);
    let (c, d, e) = Robot.forward_dynamics_derivatives(&q, &v, &v);
    a.sum() + b.sum() + c.sum() + d.sum() + e.sum()
        + Robot.mass_matrix_dot(&q, &v).sum()
        + Robot.gravity_derivative(&q).sum()
}
RS
elif [ -n "$derivatives" ]; then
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
if [ -n "$batch" ]; then
  [ -z "$floating" ] || { echo "compile-cost.sh: --batch is for fixed-base robots" >&2; exit 2; }
  cat >> "$work/src/lib.rs" <<'RS'

/// The functions of `all` (and of the opted-in groups) once more through their `_batch` forms,
/// on a pack of states and a scalar tail: their lane instantiations are compiled too.
pub fn run_batch(x: &[f64]) -> f64 {
    const N: usize = Robot::DOF;
    /// One pack of lanes and a tail of one state.
    const STATES: usize = 9;
    let q = vec![SVector::<f64, N>::from_fn(|i, _| x[i % x.len()]); STATES];
    let r = Robot;
    let mut s = 0.0;
    let mut v = vec![SVector::<f64, N>::zeros(); STATES];
    let mut m = vec![dynctl_runtime::nalgebra::SMatrix::<f64, N, N>::zeros(); STATES];
    let mut j = vec![dynctl_runtime::nalgebra::SMatrix::<f64, 6, N>::zeros(); STATES];
    let mut p = vec![dynctl_runtime::nalgebra::IsometryMatrix3::identity(); STATES];
    let mut terms = vec![r.dynamics_terms(&q[0], &q[0]); STATES];
    let ok = [
        r.forward_kinematics_batch(&q, &mut p),
        r.jacobian_batch(&q, &mut j),
        r.jacobian_dot_qdot_batch(&q, &q, &mut v),
        r.mass_matrix_batch(&q, &mut m),
        r.mass_matrix_inverse_batch(&q, &mut m),
        r.coriolis_matrix_batch(&q, &q, &mut m),
        r.coriolis_batch(&q, &q, &mut v),
        r.gravity_batch(&q, &mut v),
        r.nonlinear_effects_batch(&q, &q, &mut v),
        r.inverse_dynamics_batch(&q, &q, &q, &mut v),
        r.forward_dynamics_batch(&q, &q, &q, &mut v),
        r.dynamics_terms_batch(&q, &q, &mut terms),
    ];
    s += ok.iter().filter(|o| o.is_ok()).count() as f64;
    s + v[0].sum() + m[0].sum() + j[0].sum() + p[0].translation.vector.sum()
        + terms[0].mass_matrix.sum()
}
RS
  if [ -n "$derivatives" ]; then
    cat >> "$work/src/lib.rs" <<'RS'

/// The derivative functions once more through their `_batch` forms.
pub fn run_derivatives_batch(x: &[f64]) -> f64 {
    use dynctl_runtime::nalgebra::SMatrix;
    use dynctl_runtime::DerivativeModel;
    const N: usize = Robot::DOF;
    const STATES: usize = 9;
    let q = vec![SVector::<f64, N>::from_fn(|i, _| x[i % x.len()]); STATES];
    let z = SMatrix::<f64, N, N>::zeros;
    let (mut d2, mut d3, mut m) = (vec![(z(), z()); STATES], vec![(z(), z(), z()); STATES], vec![z(); STATES]);
    let mut g = vec![z(); STATES];
    let ok = [
        Robot.inverse_dynamics_derivatives_batch(&q, &q, &q, &mut d2),
        Robot.forward_dynamics_derivatives_batch(&q, &q, &q, &mut d3),
        Robot.mass_matrix_dot_batch(&q, &q, &mut m),
        Robot.gravity_derivative_batch(&q, &mut g),
    ];
    ok.iter().filter(|o| o.is_ok()).count() as f64 + d2[0].0.sum() + d3[0].2.sum() + m[0].sum()
        + g[0].sum()
}
RS
  fi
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
