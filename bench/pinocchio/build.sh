#!/usr/bin/env bash
# Build the Pinocchio C++ timing harness against the PyPI `pin` wheel and run it.
#
#   bench/pinocchio/build.sh [options] [URDF[:TIP[:LOCK1,LOCK2...]] ...]
#
# Options:
#   --build-only         build the harness binaries, run nothing
#   --variants LIST      comma-separated subset of "native,lib" (default: both)
#   --batches B          batches per function (default 50)
#   --batch-ms MS        target duration of one batch (default 20)
#   --out FILE           results file (default target/pinocchio-bench/results.json)
#   --paired             instead: build harness-paired (plain Pinocchio + CppADCodeGen, served
#                        one window per request to benches/benches/paired.rs) and generate,
#                        compile and check the CppADCodeGen libraries of the robots (default
#                        robots/ur5.urdf:tool0, robots/xarm7.urdf:link_eef,
#                        robots/panda.urdf:panda_hand_tcp) into target/pinocchio-bench/cg/ROBOT
#   -h, --help           this text
#
# Robots default to robots/ur5.urdf and robots/panda.urdf; while those are missing, the UR5
# and Panda of example-robot-data (a dependency of the venv) are used instead, the Panda with
# its two finger joints locked (7 DoF arm). TIP defaults to the first of tool0, panda_hand,
# panda_link8, ee_link, flange, tcp that the URDF names.
#
# See bench/pinocchio/README.md for what is timed and how the build is configured.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
HERE="$ROOT/bench/pinocchio"
OUT_DIR="$ROOT/target/pinocchio-bench"
VENV="$ROOT/.venv"
PY="$VENV/bin/python"
# Pinned: the versions that resolve with pin 4.1.0 and were checked here.
CPPAD_VERSION=20250000.2
CPPADCG_VERSION=2.4.3

die() { echo "bench-pinocchio: error: $*" >&2; exit 1; }
note() { echo "bench-pinocchio: $*" >&2; }

BUILD_ONLY=0
PAIRED=0
VARIANTS="native,lib"
BATCHES=50
BATCH_MS=20
RESULTS="$OUT_DIR/results.json"
SPECS=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-only) BUILD_ONLY=1 ;;
    --variants) VARIANTS="${2:?--variants needs a value}"; shift ;;
    --batches) BATCHES="${2:?--batches needs a value}"; shift ;;
    --batch-ms) BATCH_MS="${2:?--batch-ms needs a value}"; shift ;;
    --out) RESULTS="${2:?--out needs a value}"; shift ;;
    --paired) PAIRED=1 ;;
    -h|--help) sed -n '2,24p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) SPECS+=("$1") ;;
  esac
  shift
done
for v in ${VARIANTS//,/ }; do
  [[ "$v" == native || "$v" == lib ]] || die "--variants: unknown variant '$v' (native, lib)"
done

command -v g++ >/dev/null || die "g++ not found (apt-get install g++)"
mkdir -p "$OUT_DIR"

# ---------------------------------------------------------------------------------------------
# 1. The venv with the `pin` wheel, plus the headers the wheel does not ship.
PIP=("$PY" -m pip install --quiet --disable-pip-version-check)
(
  # One builder at a time creates or extends the venv.
  exec 9>"$OUT_DIR/.venv.lock"
  if command -v flock >/dev/null; then flock 9; fi
  if [[ -f "$ROOT/scripts/setup-python.sh" ]]; then
    # The project's own setup (idempotent; creates .venv with pin and example-robot-data).
    bash "$ROOT/scripts/setup-python.sh" || die "scripts/setup-python.sh failed"
  elif [[ ! -x "$PY" ]]; then
    note "no scripts/setup-python.sh: creating .venv with pin and example-robot-data"
    python3 -m venv "$VENV" || die "python3 -m venv failed (apt-get install python3-venv)"
    "${PIP[@]}" pin example-robot-data || die "pip install pin example-robot-data failed"
  fi
  [[ -x "$PY" ]] || die "$VENV/bin/python missing: run scripts/setup-python.sh"
  "$PY" -m cmeel cmake >/dev/null 2>&1 \
    || die "the venv has no cmeel/pin wheel: run scripts/setup-python.sh (pip install pin)"
  PREFIX="$("$PY" -m cmeel cmake 2>/dev/null | tail -n 1)"
  [[ -f "$PREFIX/lib/libpinocchio_default.so" ]] \
    || die "no libpinocchio_default.so under $PREFIX: the venv lacks the pin wheel"
  # The wheel's libraries are built against Eigen 3.4 and urdfdom_headers 3 but ship neither.
  if [[ ! -f "$PREFIX/include/eigen3/Eigen/Core" \
        || ! -f "$PREFIX/include/urdfdom_headers/urdf_model/model.h" ]]; then
    note "installing the headers the pin wheel lacks (cmeel-eigen, cmeel-urdfdom-headers)"
    "${PIP[@]}" "cmeel-eigen>=3.4.1,<3.5" "cmeel-urdfdom-headers>=3,<4" \
      || die "pip install cmeel-eigen cmeel-urdfdom-headers failed"
  fi
  # CppAD and CppADCodeGen (header-only; Pinocchio's codegen headers ship with the wheel).
  if [[ $PAIRED -eq 1 && ( ! -f "$PREFIX/include/cppad/cg.hpp" \
        || ! -f "$PREFIX/include/cppad/cppad.hpp" ) ]]; then
    note "installing CppAD and CppADCodeGen (cmeel-cppad, cmeel-cppadcodegen)"
    "${PIP[@]}" "cmeel-cppad==$CPPAD_VERSION" "cmeel-cppadcodegen==$CPPADCG_VERSION" \
      || die "pip install cmeel-cppad cmeel-cppadcodegen failed"
  fi
)
PREFIX="$("$PY" -m cmeel cmake 2>/dev/null | tail -n 1)"
[[ -n "$PREFIX" && -d "$PREFIX" ]] || die "cannot locate the cmeel prefix ('$PY -m cmeel cmake')"
INC="$PREFIX/include"
LIB="$PREFIX/lib"
TARGETS="$LIB/cmake/pinocchio/pinocchioTargets.cmake"
for f in "$INC/pinocchio/config.hpp" "$INC/eigen3/Eigen/Core" \
         "$INC/urdfdom_headers/urdf_model/model.h" "$LIB/libpinocchio_default.so" \
         "$LIB/libpinocchio_parsers.so" "$TARGETS"; do
  [[ -e "$f" ]] || die "missing $f: the pin wheel in .venv is incomplete"
done

# ---------------------------------------------------------------------------------------------
# 2. Compile definitions exactly as the wheel's CMake targets export them (boost MPL limits,
#    urdfdom headers version, template instantiation), minus collision support.
DEFS="$("$PY" - "$TARGETS" <<'EOF'
import re, sys
text = open(sys.argv[1]).read()
defs = []
for target in ("pinocchio_headers", "pinocchio_default", "pinocchio_parsers"):
    m = re.search(r'set_target_properties\(pinocchio::%s PROPERTIES(.*?)\n\)' % target, text, re.S)
    if not m:
        sys.exit("no target pinocchio::%s in %s" % (target, sys.argv[1]))
    d = re.search(r'INTERFACE_COMPILE_DEFINITIONS "([^"]*)"', m.group(1))
    for item in (d.group(1).split(";") if d else []):
        if item.startswith("$<") or item.startswith("\\$<") or not item:
            continue
        if item in ("PINOCCHIO_WITH_COLLISION", "PINOCCHIO_WITH_HPP_FCL"):
            continue
        if item not in defs:
            defs.append(item)
print(" ".join("-D" + d for d in defs))
EOF
)" || die "cannot read the compile definitions from $TARGETS"
[[ "$DEFS" == *PINOCCHIO_WITH_URDFDOM* ]] || die "unexpected definitions in $TARGETS: $DEFS"

# -march=native against SSE2-built libraries: pin Eigen's alignment to the libraries' 16 bytes,
# or objects allocated inside libpinocchio (the parsed Model) are freed with the wrong allocator.
BASE_FLAGS=(-O3 -march=native -std=c++17 -DNDEBUG
            -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MALLOC_ALREADY_ALIGNED=1)
INCS=(-I"$INC" -I"$INC/eigen3" -I"$INC/urdfdom_headers" -I"$INC/pinocchio/deprecated")
LINK=(-L"$LIB" -Wl,-rpath,"$LIB" -lpinocchio_parsers -lpinocchio_default)

build_variant() {  # $1 = native | lib
  local v="$1" defs="$DEFS"
  if [[ "$v" == native ]]; then
    # Header-only: the algorithms are instantiated here with -O3 -march=native.
    defs="${defs//-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION/}"
  fi
  # shellcheck disable=SC2206
  local cmd=(g++ "${BASE_FLAGS[@]}" $defs "${INCS[@]}"
             -DHARNESS_VARIANT="\"$v\""
             -DHARNESS_CXXFLAGS="\"${BASE_FLAGS[*]}\""
             "$HERE/harness.cpp" -o "$OUT_DIR/harness-$v.tmp" "${LINK[@]}")
  local stamp="$OUT_DIR/harness-$v.cmd" bin="$OUT_DIR/harness-$v"
  # Up to date = same command, same compiler, same installed libraries (a reinstalled wheel
  # changes their mtime), binary newer than the source.
  local want; want="$(printf '%q ' "${cmd[@]}"; echo; g++ --version | head -n 1
                      stat -c '%n %s %Y' "$LIB/libpinocchio_default.so" "$LIB/libpinocchio_parsers.so" \
                        "$INC/pinocchio/config.hpp" "$INC/eigen3/Eigen/Core")"
  if [[ -x "$bin" && -f "$stamp" && "$bin" -nt "$HERE/harness.cpp" \
        && "$(cat "$stamp")" == "$want" ]]; then
    note "harness-$v is up to date"
    return 0
  fi
  note "compiling harness-$v (a few minutes; log: target/pinocchio-bench/build-$v.log)"
  printf '%q ' "${cmd[@]}" > "$OUT_DIR/build-$v.log"; echo >> "$OUT_DIR/build-$v.log"
  if ! "${cmd[@]}" >> "$OUT_DIR/build-$v.log" 2>&1; then
    grep -m 20 -E 'error|Error' "$OUT_DIR/build-$v.log" >&2 || tail -n 20 "$OUT_DIR/build-$v.log" >&2
    echo "bench-pinocchio: error: compiling harness-$v failed (see $OUT_DIR/build-$v.log)" >&2
    return 1
  fi
  mv -f "$OUT_DIR/harness-$v.tmp" "$bin"
  printf '%s' "$want" > "$stamp"
}

# ---------------------------------------------------------------------------------------------
# --paired: harness-paired (paired.cpp at -O3 -march=native; the taping code, cg_generate.cpp,
# in its own translation unit at -O1: it runs once and holds the heavy CG templates), then the
# CppADCodeGen libraries of each robot, generated once and cached (a second run only loads them).
if [[ $PAIRED -eq 1 ]]; then
  # shellcheck disable=SC2206
  flags=("${BASE_FLAGS[@]:1}" $DEFS "${INCS[@]}")
  bin="$OUT_DIR/harness-paired" log="$OUT_DIR/build-paired.log"
  libs_id="$(g++ --version | head -n 1; stat -c '%n %s %Y' "$LIB/libpinocchio_default.so" \
             "$INC/cppad/cg.hpp" "$INC/pinocchio/config.hpp")"
  # compile_object SRC OBJ OPT [EXTRA...]: in the background, unless OBJ is up to date (same
  # command, compiler, libraries and sources); sets $! to the job or leaves none.
  objects_changed=0
  compile_object() {
    local src="$1" obj="$2" opt="$3"; shift 3
    local cmd=(g++ "$opt" "${flags[@]}" "$@" -c "$src" -o "$obj")
    local want; want="$(printf '%q ' "${cmd[@]}"; echo; echo "$libs_id"
                        cat "$src" "$HERE/cg_generate.hpp" "$HERE/common.hpp" | cksum)"
    if [[ -f "$obj" && -f "$obj.cmd" && "$(cat "$obj.cmd")" == "$want" ]]; then return 1; fi
    objects_changed=1
    ( nice -n 10 "${cmd[@]}" >> "$log" 2>&1 && printf '%s' "$want" > "$obj.cmd" ) &
  }
  : > "$log"
  jobs_=()
  note "compiling harness-paired where needed (minutes; log: target/pinocchio-bench/build-paired.log)"
  cg_changed=0
  if compile_object "$HERE/cg_generate.cpp" "$OUT_DIR/cg_generate.o" -O1; then
    jobs_+=($!) cg_changed=1
  fi
  # -fopenmp: Pinocchio's own batching (rneaInParallel / abaInParallel over a ModelPool).
  if compile_object "$HERE/paired.cpp" "$OUT_DIR/paired.o" -O3 -fopenmp \
       -DHARNESS_CXXFLAGS="\"${BASE_FLAGS[*]} -fopenmp\""; then jobs_+=($!); fi
  ok=1
  for j in "${jobs_[@]}"; do wait "$j" || ok=0; done
  [[ $ok -eq 1 ]] || { grep -m 20 -E 'error' "$log" >&2; die "compiling harness-paired failed (see $log)"; }
  if [[ $objects_changed -eq 1 || ! -x "$bin" ]]; then
    g++ -fopenmp "$OUT_DIR/paired.o" "$OUT_DIR/cg_generate.o" -o "$bin" "${LINK[@]}" -lurdfdom_model \
      -lconsole_bridge -lboost_filesystem -lboost_serialization -lcppad_lib -ldl >> "$log" 2>&1 \
      || { tail -n 20 "$log" >&2; die "linking harness-paired failed (see $log)"; }
    if [[ $cg_changed -eq 1 ]]; then rm -rf "$OUT_DIR/cg"; fi  # an older generator's libraries
  else
    note "harness-paired is up to date"
  fi
  [[ ${#SPECS[@]} -gt 0 ]] || SPECS=("$ROOT/robots/ur5.urdf:tool0" "$ROOT/robots/xarm7.urdf:link_eef"
                                      "$ROOT/robots/panda.urdf:panda_hand_tcp")
  [[ $BUILD_ONLY -eq 1 ]] && exit 0
  mkdir -p "$OUT_DIR/cg"
  # One process per robot, in parallel (each its own cache directory and gcc temporaries).
  pids=() robots=()
  for spec in "${SPECS[@]}"; do
    urdf="${spec%:*}" tip="${spec##*:}"
    [[ -f "$urdf" && "$tip" != "$spec" ]] || die "--paired: expected URDF:TIP, got '$spec'"
    robot="$(basename "${urdf%.*}")"
    note "CppADCodeGen libraries of $robot (first time: minutes of gcc)"
    nice -n 10 "$bin" "$urdf" "$tip" --cache "$OUT_DIR/cg/$robot" --generate-only \
      > "$OUT_DIR/cg/$robot.ready" & pids+=($!) robots+=("$robot")
  done
  fail=0
  for i in "${!pids[@]}"; do
    if wait "${pids[$i]}"; then sed 's/^ready //' "$OUT_DIR/cg/${robots[$i]}.ready" >&2; echo >&2
    else echo "bench-pinocchio: error: harness-paired failed on ${robots[$i]}" >&2; fail=1; fi
  done
  exit $fail
fi

pids=()
for v in ${VARIANTS//,/ }; do
  build_variant "$v" & pids+=($!)
done
fail=0
for p in "${pids[@]}"; do wait "$p" || fail=1; done
[[ $fail -eq 0 ]] || die "build failed"
[[ $BUILD_ONLY -eq 1 ]] && { note "built: $(cd "$OUT_DIR" && ls harness-native harness-lib 2>/dev/null | tr '\n' ' ')"; exit 0; }

# ---------------------------------------------------------------------------------------------
# 3. Robots.
ERD="$PREFIX/share/example-robot-data/robots"
if [[ ${#SPECS[@]} -eq 0 ]]; then
  if [[ -f "$ROOT/robots/ur5.urdf" ]]; then SPECS+=("$ROOT/robots/ur5.urdf")
  else
    note "robots/ur5.urdf not there: using example-robot-data's ur5_robot.urdf"
    SPECS+=("$ERD/ur_description/urdf/ur5_robot.urdf:tool0")
  fi
  if [[ -f "$ROOT/robots/panda.urdf" ]]; then SPECS+=("$ROOT/robots/panda.urdf")
  else
    note "robots/panda.urdf not there: using example-robot-data's panda.urdf, fingers locked"
    SPECS+=("$ERD/panda_description/urdf/panda.urdf:panda_hand:panda_finger_joint1,panda_finger_joint2")
  fi
  [[ -f "$ROOT/robots/xarm7.urdf" ]] && SPECS+=("$ROOT/robots/xarm7.urdf:link_eef")
  [[ -f "$ROOT/robots/puma560.urdf" ]] && SPECS+=("$ROOT/robots/puma560.urdf")
fi

RUN_DIR="$OUT_DIR/runs"
rm -rf "$RUN_DIR"; mkdir -p "$RUN_DIR"
STARTED="$(date -u +%Y-%m-%dT%H:%M:%SZ)"
LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo unknown)"
i=0
for spec in "${SPECS[@]}"; do
  # URDF[:TIP[:LOCKS]] -- split from the right so that the path keeps any ':' it has.
  urdf="$spec" tip="" locks=""
  if [[ ! -f "$urdf" ]]; then
    rest="${spec##*:}"; head="${spec%:*}"
    if [[ -f "$head" ]]; then urdf="$head"; tip="$rest"
    else
      head2="${head%:*}"
      [[ -f "$head2" ]] || die "no URDF file in '$spec' (expected URDF[:TIP[:LOCK,...]])"
      urdf="$head2"; tip="${head##*:}"; locks="$rest"
    fi
  fi
  if [[ -z "$tip" ]]; then
    for cand in tool0 panda_hand panda_link8 ee_link flange tcp; do
      if grep -q "<link[^>]*name=\"$cand\"" "$urdf"; then tip="$cand"; break; fi
    done
    [[ -n "$tip" ]] || die "$urdf: no default tip link found; pass URDF:TIP"
  fi
  for v in ${VARIANTS//,/ }; do
    args=("$urdf" "$tip" --json --batches "$BATCHES" --batch-ms "$BATCH_MS")
    [[ -n "$locks" ]] && args+=(--lock "$locks")
    note "timing $(basename "$urdf") tip=$tip ${locks:+lock=$locks }[$v]"
    i=$((i + 1))
    "$OUT_DIR/harness-$v" "${args[@]}" > "$RUN_DIR/$(printf '%02d' $i).json" \
      || die "harness-$v failed on $urdf"
  done
done
LOAD_AFTER="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo unknown)"

# ---------------------------------------------------------------------------------------------
# 4. results.json and a summary table.
"$PY" - "$RUN_DIR" "$RESULTS" "$STARTED" "$LOAD_BEFORE" "$LOAD_AFTER" "$ROOT" <<'EOF'
import glob, json, os, platform, subprocess, sys
run_dir, out, started, load_before, load_after, root = sys.argv[1:7]
runs = [json.load(open(p)) for p in sorted(glob.glob(os.path.join(run_dir, "*.json")))]
for r in runs:  # repo-relative paths where possible
    if os.path.abspath(r["urdf"]).startswith(root + os.sep):
        r["urdf"] = os.path.relpath(r["urdf"], root)
    elif "example-robot-data" in r["urdf"]:
        r["urdf"] = "example-robot-data:" + r["urdf"].split("example-robot-data/", 1)[1]
cpu = "unknown"
try:
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip(); break
except OSError:
    pass
gxx = subprocess.run(["g++", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
doc = {
    "generated": started,
    "machine": {"cpu": cpu, "cores": os.cpu_count(), "kernel": platform.release(),
                "loadavg_before": load_before, "loadavg_after": load_after},
    "compiler": gxx,
    "runs": runs,
}
tmp = out + ".tmp"
with open(tmp, "w") as f:
    json.dump(doc, f, indent=2)
    f.write("\n")
os.replace(tmp, out)
names = list(runs[0]["functions"]) if runs else []
heads = ["%s(%d)/%s" % (r["robot"], r["nv"], r["variant"]) for r in runs]
print("median ns/call (min)  %s" % cpu)
print("%-13s" % "function" + "".join("%22s" % h for h in heads))
for n in names:
    row = "%-13s" % n
    for r in runs:
        t = r["functions"][n]
        row += "%22s" % ("%.0f (%.0f)" % (t["median_ns"], t["min_ns"]))
    print(row)
print("load average before/after: %s / %s" % (load_before, load_after))
print("wrote " + os.path.relpath(out, root) if out.startswith(root) else "wrote " + out)
EOF
