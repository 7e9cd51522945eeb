#!/usr/bin/env bash
# `train` resumed keeps the run's first start_time and records the resume; `eval --run` refuses
# to replace an evaluation the suite wrote unless --force, and records its sampling seed.
set -euo pipefail
exe=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run="$work/xpbd-ppo-seed0"
json() { python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {"d": d}))' "$@"; }

"$exe" train --task retraction --algo ppo --backend xpbd --steps 300 --out "$run" --json >/dev/null
first=$(json "$run/manifest.json" 'd["start_time"]')
test "$(json "$run/manifest.json" '"resumes" in d')" = False
sleep 1.1  # a later second, so a rewritten start_time would differ
"$exe" train --task retraction --algo ppo --backend xpbd --steps 600 --out "$run" --json >/dev/null
test "$(json "$run/manifest.json" 'd["start_time"]')" = "$first"
test "$(json "$run/manifest.json" 'len(d["resumes"])')" = 1
test "$(json "$run/manifest.json" 'd["resumes"][0]["checkpoint"]')" = step-000000000300.ckpt
test "$(json "$run/manifest.json" 'd["resumes"][0]["start_time"] > d["start_time"]')" = True

# eval on a train run folder: written, with its seed and writer.
"$exe" eval --run "$run" --grid 1x1 --seed 7 --json >/dev/null
test "$(json "$run/evaluation-xpbd.json" 'd["sampling_seed"]')" = 7
test "$(json "$run/evaluation-xpbd.json" 'd["written_by"]')" = eval

# The same folder as a suite wrote it before evaluation files recorded their writer.
python3 - "$run" <<'PY'
import json, sys
run = sys.argv[1]
for name, edit in (("manifest.json", lambda d: d.update(command="suite")),
                   ("evaluation-xpbd.json", lambda d: (d.pop("written_by"), d.pop("sampling_seed")))):
    d = json.load(open(f"{run}/{name}"))
    edit(d)
    json.dump(d, open(f"{run}/{name}", "w"), indent=2)
PY
cp "$run/evaluation-xpbd.json" "$work/suite-evaluation.json"
status=0
"$exe" eval --run "$run" --grid 1x1 2>"$work/err" >/dev/null || status=$?
test "$status" = 2 || { echo "eval over the suite's file: status $status, expected 2"; cat "$work/err"; exit 1; }
grep -q "written by the suite" "$work/err" && grep -q -- "--force" "$work/err" || { cat "$work/err"; exit 1; }
cmp "$run/evaluation-xpbd.json" "$work/suite-evaluation.json"  # untouched
"$exe" eval --run "$run" --grid 1x1 --force --json >/dev/null
test "$(json "$run/evaluation-xpbd.json" 'd["written_by"]')" = eval
test "$(json "$run/evaluation-xpbd.json" 'd["sampling_seed"]')" = 0
# Now eval's own file: replaced without --force.
"$exe" eval --run "$run" --grid 1x1 --seed 3 --json >/dev/null
test "$(json "$run/evaluation-xpbd.json" 'd["sampling_seed"]')" = 3
echo "train resume keeps start_time; eval refuses the suite's evaluation without --force"
