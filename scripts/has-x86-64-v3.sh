#!/usr/bin/env bash
# Exits 0 when this machine runs x86-64-v3 code (x86-64 with AVX2, FMA and BMI2), for the
# scripts that build a fused-multiply-add variant (bench.sh, test.sh).
[[ "$(uname -m)" == x86_64 ]] && grep -qw avx2 /proc/cpuinfo && grep -qw fma /proc/cpuinfo \
  && grep -qw bmi2 /proc/cpuinfo
