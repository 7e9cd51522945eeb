#!/usr/bin/env bash
# A suite with variants: each variant trains in its own run folder, its manifest says what it
# changes, each job writes a validation file, the report has the variants table; killed midway
# and run again, it ends with the same files as an uninterrupted run.
set -euo pipefail
exe=$1
src=$2
suite="$src/tests/runner/tiny-variants-suite.yaml"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
jobs="xpbd-ppo-seed0 xpbd-gail-seed0 xpbd-ppo-units-m-seed0 xpbd-gail-normalize-seed0"
"$exe" run --preset "$suite" --out "$work/whole" --no-estimate --jobs 2 2>"$work/whole.log" || { cat "$work/whole.log"; exit 1; }
for job in $jobs; do
  test -f "$work/whole/runs/$job/done.json"
  test -f "$work/whole/runs/$job/validation-xpbd.json"
done
test "$(ls "$work/whole/runs" | grep -c seed0)" = 4

# A variant's manifest names it and its changes; a baseline's has neither.
python3 - "$work/whole/runs" <<'PY'
import json, sys
runs = sys.argv[1]
m = json.load(open(f"{runs}/xpbd-ppo-units-m-seed0/manifest.json"))
assert m["algo"] == "ppo" and m["variant"] == "ppo-units-m", m
assert m["variant_changes"] == "task {observation_units: m}", m["variant_changes"]
assert m["task_options"]["observation_scale"] == 1, m["task_options"]
g = json.load(open(f"{runs}/xpbd-gail-normalize-seed0/manifest.json"))
assert g["variant"] == "gail-normalize" and "task_options" not in g, g
b = json.load(open(f"{runs}/xpbd-ppo-seed0/manifest.json"))
assert "variant" not in b and "task_options" not in b, b
v = json.load(open(f"{runs}/xpbd-ppo-units-m-seed0/validation-xpbd.json"))
assert len(v["per_start"]) == 36 and v["variant"] == "ppo-units-m" and v["algo"] == "ppo", v.keys()
e = json.load(open(f"{runs}/xpbd-ppo-units-m-seed0/evaluation-xpbd.json"))
assert len(e["per_start"]) == 4
PY
grep -q "normalize: true" "$work/whole/runs/xpbd-gail-normalize-seed0/config.yaml"
grep -q "normalize: false" "$work/whole/runs/xpbd-gail-seed0/config.yaml"
# The variants table: each baseline, then its variant.
cut -d, -f2,3 "$work/whole/report/tables/variants.csv" | tr '\n' ' ' | grep -q "Variant,Of ppo, ppo-units-m,ppo gail, gail-normalize,gail"
# The variants' curves: a panel each against its baseline; the learning curves keep the baselines.
grep -c "^  set title 'ppo-units-m'\|^  set title 'gail-normalize'" "$work/whole/report/figures/variant_curves-xpbd.gp" | grep -qx 2
if command -v gnuplot >/dev/null; then test -s "$work/whole/report/figures/variant_curves-xpbd.png"; fi
cmp "$work/whole/report/figures/variant_curves-xpbd-gail.csv" "$work/whole/report/figures/learning_curves-xpbd-gail.csv"
cut -d, -f2 "$work/whole/report/figures/learning_curves.csv" | sort -u | tr '\n' ' ' | grep -qx "algo gail ppo "

# Kill the run and its job processes (one process group) once training has started.
setsid "$exe" run --preset "$suite" --out "$work/killed" --no-estimate --jobs 2 2>/dev/null &
leader=$!
for _ in $(seq 1 200); do
  ls "$work"/killed/runs/*/checkpoints/*.ckpt >/dev/null 2>&1 && break
  sleep 0.05
done
kill -9 -- "-$leader" 2>/dev/null || true
wait "$leader" 2>/dev/null || true
"$exe" run --preset "$suite" --out "$work/killed" --no-estimate --jobs 2 2>"$work/killed.log" || { cat "$work/killed.log"; exit 1; }
for job in $jobs; do
  for f in episodes.csv updates.csv config.yaml validation-xpbd.json evaluation-xpbd.json policy_field.csv done.json; do
    cmp "$work/whole/runs/$job/$f" "$work/killed/runs/$job/$f"
  done
done
diff -r -x 'speed.*' -x 'suite_time.*' -x index.html "$work/whole/report" "$work/killed/report"
again=$("$exe" run --preset "$suite" --out "$work/killed" --no-estimate 2>&1)
grep -q "4/4 jobs already done" <<<"$again"
# One job by index, as a Slurm array task runs it: a finished variant is skipped.
"$exe" job --suite "$suite" --index 3 --runs "$work/killed/runs" 2>&1 | grep -q "xpbd-gail-normalize-seed0: already done"
echo "variants: own folders, manifests, validation files and table; resumed run matches"
