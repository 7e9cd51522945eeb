#!/usr/bin/env bash
# A suite killed with SIGKILL midway and run again ends with the same run files and report, bit
# for bit, as an uninterrupted run (but for the measured speed); a finished suite is skipped.
set -euo pipefail
exe=$1
src=$2
suite="$src/tests/runner/tiny-suite.yaml"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$exe" run --preset "$suite" --out "$work/whole" --no-estimate --jobs 2 2>"$work/whole.log" || { cat "$work/whole.log"; exit 1; }

# Kill the run and its job processes (one process group) once training has started.
setsid "$exe" run --preset "$suite" --out "$work/killed" --no-estimate --jobs 2 2>/dev/null &
leader=$!
for _ in $(seq 1 200); do
  ls "$work"/killed/runs/*/checkpoints/*.ckpt >/dev/null 2>&1 && break
  sleep 0.05
done
kill -9 -- "-$leader" 2>/dev/null || true
wait "$leader" 2>/dev/null || true
if ls "$work"/killed/runs/*/done.json >/dev/null 2>&1 && [ "$(ls "$work"/killed/runs/*/done.json | wc -l)" = 2 ]; then
  echo "note: the run finished before it could be killed" >&2
fi
"$exe" run --preset "$suite" --out "$work/killed" --no-estimate --jobs 2 2>"$work/killed.log" || { cat "$work/killed.log"; exit 1; }
for job in xpbd-ppo-seed0 xpbd-gail-seed0; do
  for f in episodes.csv updates.csv config.yaml evaluation-xpbd.json policy_field.csv done.json; do
    cmp "$work/whole/runs/$job/$f" "$work/killed/runs/$job/$f"
  done
done
# The reports agree too, but for the speed and suite-time tables: they are measured wall time.
diff -r -x 'speed.*' -x 'suite_time.*' -x index.html "$work/whole/report" "$work/killed/report"
strip_speed() { python3 -c 'import re,sys; print(re.sub(r"<div class=\"table\" id=\"(speed|suite_time)\">.*?</div>", "", open(sys.argv[1]).read(), flags=re.S))' "$1"; }
diff <(strip_speed "$work/whole/report/index.html") <(strip_speed "$work/killed/report/index.html")
# Each manifest records the suite's episode cap, so a report of the run folders alone (no
# --episode-steps; the grid is the suite's) normalises and counts successes as the run's own report does.
grep -q '"max_episode_steps": 300' "$work/whole/runs/xpbd-ppo-seed0/manifest.json"
# The suite's evaluation records its writer and its first sampling seed (EvaluationSeed(0, test)).
grep -q '"written_by": "suite"' "$work/whole/runs/xpbd-ppo-seed0/evaluation-xpbd.json"
grep -q '"sampling_seed": 1000003' "$work/whole/runs/xpbd-ppo-seed0/evaluation-xpbd.json"
"$exe" report "$work/whole/runs" --out "$work/plain" --grid 2x2 --no-render >/dev/null
for t in sample_efficiency training; do diff "$work/whole/report/tables/$t.csv" "$work/plain/tables/$t.csv"; done
start=$(date +%s.%N)
again=$("$exe" run --preset "$suite" --out "$work/killed" --no-estimate 2>&1)
grep -q "2/2 jobs already done" <<<"$again"
end=$(date +%s.%N)
echo "resumed run matches the uninterrupted one; rerun of a finished suite took $(echo "$end - $start" | bc) s"
