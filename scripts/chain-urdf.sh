#!/usr/bin/env bash
# Prints a serial chain of N revolute joints (alternating x and y axes, 1 kg links), one
# element per line as real files are: URDF, or with --yaml the YAML `joints` convention with a
# `parent` field on every joint after the first. The input of scripts/load-cost.sh, of the fuzz
# smoke's scaling case (scripts/fuzz.sh) and of the larger rows of the compile-cost table
# (`scripts/compile-cost.sh target/load-cost/chain-64.urdf`).
# Usage: scripts/chain-urdf.sh [--yaml] N
set -euo pipefail
if [ "${1:-}" = "--yaml" ]; then
  awk -v n="${2:?usage: chain-urdf.sh [--yaml] N}" 'BEGIN {
    print "name: chain"
    print "convention: joints"
    print "joints:"
    for (k = 1; k <= n; k++) {
      printf "  - name: j%d\n", k
      print "    type: revolute"
      if (k > 1) printf "    parent: j%d\n", k - 1
      print "    origin: {xyz: [0, 0, 0.1]}"
      printf "    axis: [%d, %d, 0]\n", k % 2, 1 - k % 2
      print "    limits: {lower: -3, upper: 3, velocity: 2, effort: 10}"
      print "    link:"
      print "      mass: 1.0"
      print "      com: [0, 0, 0.05]"
      print "      inertia: {ixx: 0.01, iyy: 0.01, izz: 0.005, ixy: 0, ixz: 0, iyz: 0}"
    }
  }'
  exit 0
fi
awk -v n="${1:?usage: chain-urdf.sh [--yaml] N}" 'BEGIN {
  print "<robot name=\"chain\">"
  print "  <link name=\"l0\"/>"
  for (k = 1; k <= n; k++) {
    printf "  <joint name=\"j%d\" type=\"revolute\">\n", k
    printf "    <parent link=\"l%d\"/>\n", k - 1
    printf "    <child link=\"l%d\"/>\n", k
    print "    <origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/>"
    printf "    <axis xyz=\"%d %d 0\"/>\n", k % 2, 1 - k % 2
    print "    <limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"2\"/>"
    print "  </joint>"
    printf "  <link name=\"l%d\">\n", k
    print "    <inertial>"
    print "      <origin xyz=\"0 0 0.05\" rpy=\"0 0 0\"/>"
    print "      <mass value=\"1\"/>"
    print "      <inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.005\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>"
    print "    </inertial>"
    print "  </link>"
  }
  print "</robot>"
}'
