#!/usr/bin/env bash
# How much of a grasped environment step runs inside the physics engine's own libraries
# (docs/PERFORMANCE.md, "Who does the physics"). Callgrind counts the instructions of two
# `bench env` runs with 100 and 200 grasped steps; their difference is 100 grasped steps with
# start-up, settling and the free steps cancelled.
# Usage: ci/engine-share.sh BACKEND [BINARY]   (needs valgrind; about a minute per backend)
set -euo pipefail
backend=${1:?usage: ci/engine-share.sh BACKEND [BINARY]}
bin=${2:-build/suite/retractbench}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for n in 100 200; do
  valgrind --tool=callgrind --callgrind-out-file="$work/cg.$n" \
    "$bin" bench env --backend "$backend" --json --grasped-steps "$n" --free-steps 1 >/dev/null 2>&1
  # Self cost per function, summed by the library it lives in (callgrind_annotate names the
  # object file of every function it cannot map to a source file, and the libraries ship none).
  callgrind_annotate --inclusive=no --threshold=100 "$work/cg.$n" 2>/dev/null | awk '
    /PROGRAM TOTALS/ {v = $1; gsub(",", "", v); total = v}
    /^ *[0-9,]+ / && /:/ {v = $1; gsub(",", "", v)
      if ($0 ~ /libBullet|libLinearMath/) bullet += v
      if ($0 ~ /libSimTK/) simtk += v}
    END {printf "%.0f %.0f %.0f\n", total, bullet, simtk}' >"$work/sum.$n"
done
read -r t1 b1 s1 <"$work/sum.100"
read -r t2 b2 s2 <"$work/sum.200"
awk -v b="$backend" -v t="$((t2 - t1))" -v bu="$((b2 - b1))" -v si="$((s2 - s1))" 'BEGIN {
  printf "{\"backend\": \"%s\", \"instructions_per_grasped_step\": %.0f, \"share_in_bullet\": %.4f, \"share_in_simbody\": %.4f}\n",
         b, t / 100, bu / t, si / t}'
