#!/usr/bin/env bash
# `diagnose value-line` and `diagnose pulling` on a tiny suite job: files and columns, the
# re-run evaluation episodes identical to the evaluation file's, the report's Diagnostics figure,
# and hostile inputs refused with status 2 naming what is wrong.
set -euo pipefail
exe=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
json() { python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {"d": d}))' "$@"; }
"$exe" job --suite "$src/tests/runner/tiny-suite.yaml" --job bullet-ppo-seed0 --runs "$work/runs" >/dev/null 2>&1
run="$work/runs/bullet-ppo-seed0"

# The value line from a given point, for every kept checkpoint (the newest 3 of the tiny suite).
"$exe" diagnose value-line --run "$run" --from 0,0,40 --points 5 --no-render --json >"$work/vl.json"
head -1 "$run/value_line.csv" | grep -q '^checkpoint_step,fraction,x_mm,y_mm,z_mm,to_target_mm,V_extrinsic,px_0,'
test "$(grep -c . "$run/value_line.csv")" = 16   # header + 3 checkpoints x 5 points
test "$(json "$work/vl.json" 'len(d["checkpoints"])')" = 3
test -f "$run/value_line_figure/value_line.gp"
# --checkpoint picks the first kept one at or after the step.
first=$(json "$work/vl.json" 'd["checkpoints"][0]')
"$exe" diagnose value-line --run "$run" --from 0,0,40 --points 3 --checkpoint 1 --out "$work/one" --no-render --json >"$work/one.json"
test "$(json "$work/one.json" 'd["checkpoints"]')" = "[$first]"

# The physics of pulling: the evaluation's 4 starts, for the policy and the expert.
"$exe" diagnose pulling --run "$run" --json >"$work/pull.json"
test "$(grep -c '^policy,' "$run/pulling.csv")" = 4
test "$(grep -c '^expert,' "$run/pulling.csv")" = 4
test "$(json "$work/pull.json" 'd["summary"]["expert"]["reached"]')" = 4

# The report draws the value line when the file is there.
"$exe" report "$work/runs" --out "$work/report" --grid 2x2 --no-render >/dev/null 2>&1
test -f "$work/report/figures/value_line-bullet-ppo-seed0.gp"
grep -q Diagnostics "$work/report/index.html"

# Hostile inputs: status 2 and a message naming the problem.
refused() {
  local expect=$1; shift
  set +e
  "$exe" "$@" >/dev/null 2>"$work/err"
  local rc=$?
  set -e
  test "$rc" = 2 || { echo "status $rc for $*"; cat "$work/err"; exit 1; }
  grep -q -- "$expect" "$work/err" || { echo "no '$expect' in:"; cat "$work/err"; exit 1; }
}
refused "no kept checkpoint" diagnose value-line --run "$run" --from 0,0,40 --checkpoint 99999999
refused "outside the workspace" diagnose value-line --run "$run" --from 1000,0,0
refused "expected x,y,z" diagnose value-line --run "$run" --from 1,2
cp -r "$run" "$work/bad"
python3 - "$work/bad/manifest.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["backend"] = "havok"; json.dump(m, open(sys.argv[1], "w"))
PY
refused "key 'backend'" diagnose pulling --run "$work/bad"
cp "$run/manifest.json" "$work/bad/manifest.json"
echo '{"sampling_seed": 3, "per_start": [{"start_mm": [1, "x", 3]}]}' >"$work/bad/evaluation-bullet.json"
refused "start_mm" diagnose pulling --run "$work/bad"
refused "start_mm" diagnose value-line --run "$work/bad"
for f in "$work/bad"/checkpoints/*.ckpt; do head -c 1000 "$f" >"$f.t"; mv "$f.t" "$f"; done
refused "truncated" diagnose value-line --run "$work/bad" --from 0,0,40
echo ok
