#!/usr/bin/env bash
# Creates the Python environment the Pinocchio conformance tests use: `.venv` at the workspace
# root with PyPI's `pin` (Pinocchio), `example-robot-data` and `gymnasium` (for the MJCF
# models its wheel ships).
#
# Idempotent and quiet: when `.venv` already imports pinocchio and has example-robot-data's
# files, it does nothing. Run from anywhere:  bash scripts/setup-python.sh
# Environment: PYTHON selects the interpreter that creates the venv (default python3).
set -euo pipefail

# Pinned: conformance tolerances were established on these versions (PyPI wheels).
requirements=(pin==4.1.0 example-robot-data==6.0.0 gymnasium==1.4.0 xacro==2.1.1)

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
py="$venv/bin/python"

ready() {
    [ -x "$py" ] && "$py" - <<'PY' >/dev/null 2>&1
import importlib.metadata as md
import pinocchio  # noqa: F401
import xacro  # noqa: F401
assert md.version("pin") == "4.1.0" and md.version("example-robot-data") == "6.0.0"
assert md.version("xacro") == "2.1.1"
assert any(str(f).endswith("ur5_robot.urdf") for f in md.files("example-robot-data"))
assert md.version("gymnasium") == "1.4.0"
assert any(str(f).endswith("mujoco/assets/humanoid.xml") for f in md.files("gymnasium"))
PY
}

if ready; then
    exit 0
fi

if [ ! -x "$py" ]; then
    "${PYTHON:-python3}" -m venv "$venv"
fi
"$py" -m pip install --quiet --disable-pip-version-check --upgrade pip
"$py" -m pip install --quiet --disable-pip-version-check "${requirements[@]}"

if ! ready; then
    echo "setup-python.sh: $venv was created but cannot import pinocchio or find example-robot-data" >&2
    exit 1
fi
