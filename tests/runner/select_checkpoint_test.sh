#!/usr/bin/env bash
# evaluation: {select: best-validation}: the first checkpoint of each checkpoint_every interval and
# the final one are evaluated on the validation starts, the best by validation ATE (ties: the later)
# on the grid; training is what it is without selection, and the report has the selection table.
set -euo pipefail
exe=$1
src=$2
suite="$src/tests/runner/tiny-select-suite.yaml"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$exe" run --preset "$suite" --out "$work/select" --no-estimate --jobs 1 2>"$work/select.log" || { cat "$work/select.log"; exit 1; }
run="$work/select/runs/xpbd-ppo-seed0"
grep -q "^keep_checkpoint_every: 1000$" "$run/config.yaml"
python3 - "$run" <<'PY'
import json, os, sys
run = sys.argv[1]
s = json.load(open(f"{run}/selection-xpbd.json"))
steps = [c["step"] for c in s["candidates"]]
# checkpoints every 500+ steps at episode ends: the first of each 1000-step interval and the final
assert steps == sorted(steps) and len(steps) == 4 and steps[-1] == s["final_step"] == 3000, steps
assert [x // 1000 for x in steps[:3]] == [0, 1, 2], steps
for c in s["candidates"]:
    v = json.load(open(os.path.join(run, c["validation_file"])))
    assert len(v["per_start"]) == 36 and abs(v["ate"] - c["validation_ate"]) < 1e-12, c
    assert v["sampling_seed"] == 1000003 + 500000, v["sampling_seed"]  # the final's seeds, every checkpoint
    if c["step"] != 3000:
        assert v["checkpoint_step"] == c["step"], c
best = max(c["validation_ate"] for c in s["candidates"])
chosen = max(c["step"] for c in s["candidates"] if c["validation_ate"] == best)  # ties: the later
assert s["selected_step"] == chosen and s["selected_validation_ate"] == best, s
e = json.load(open(f"{run}/selected-evaluation-xpbd.json"))
assert e["checkpoint_step"] == chosen and len(e["per_start"]) == 4 and e["sampling_seed"] == 1000003, e.keys()
PY
test -f "$work/select/report/tables/selection.csv"
grep -q "^xpbd,ppo,1," "$work/select/report/tables/selection.csv"
# The same suite without selection trains the same numbers and has no selection files.
sed -e '/select: best-validation/d' -e '/checkpoint_every: 1000/d' -e 's/^name: tiny-select/name: tiny-final/' "$suite" >"$work/final.yaml"
"$exe" run --preset "$work/final.yaml" --out "$work/final" --no-estimate --jobs 1 2>"$work/final.log" || { cat "$work/final.log"; exit 1; }
for f in episodes.csv updates.csv diagnostics.csv evaluation-xpbd.json validation-xpbd.json; do
  cmp "$run/$f" "$work/final/runs/xpbd-ppo-seed0/$f"
done
test ! -e "$work/final/runs/xpbd-ppo-seed0/selection-xpbd.json"
test ! -e "$work/final/report/tables/selection.csv"
echo "checkpoint selection: ok"
