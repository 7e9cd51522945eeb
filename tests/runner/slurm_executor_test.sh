#!/usr/bin/env bash
# The Slurm executor against a real single-node Slurm (ci/slurm-up.sh): the tiny suite with
# variants and validation, run through sbatch, cancelled once training has started and
# submitted again, must give the same files, bit for bit, as the local executor.
set -euo pipefail
exe=$1
src=$2
suite="$src/tests/runner/tiny-variants-suite.yaml"
work=$(mktemp -d)
trap 'scancel --name retractbench-tiny-variants >/dev/null 2>&1 || true; rm -rf "$work"' EXIT
if ! sinfo -h >/dev/null 2>&1; then
  echo "no Slurm cluster answers (run ci/slurm-up.sh as root first)" >&2
  exit 1
fi
"$exe" run --preset "$suite" --out "$work/local" --executor local --no-estimate

# Cancel the array once some job has written a checkpoint (or finished: either way the second
# submission must complete the rest), then submit again: unfinished jobs resume.
"$exe" run --preset "$suite" --out "$work/slurm" --executor slurm --no-estimate 2>"$work/first.log" &
runner=$!
for _ in $(seq 1 600); do
  ls "$work"/slurm/runs/*/checkpoints/*.ckpt >/dev/null 2>&1 && break
  sleep 0.05
done
scancel --name retractbench-tiny-variants || true
wait "$runner" || true  # the executor reports the cancelled jobs as not finished
echo "first submission: $(grep -cE '^  xpbd-[a-z0-9_-]+$' "$work/first.log" || true) job(s) reported unfinished"
"$exe" run --preset "$suite" --out "$work/slurm" --executor slurm --no-estimate 2>"$work/second.log" ||
  { cat "$work/first.log" "$work/second.log"; exit 1; }

for job in xpbd-ppo-seed0 xpbd-gail-seed0 xpbd-ppo-units-m-seed0 xpbd-gail-normalize-seed0; do
  for f in episodes.csv updates.csv config.yaml validation-xpbd.json evaluation-xpbd.json policy_field.csv done.json; do
    cmp "$work/local/runs/$job/$f" "$work/slurm/runs/$job/$f"
  done
done
test -s "$work/slurm/runs/slurm/array.sh"
test -f "$work/slurm/report/tables/variants.csv"
echo "slurm (cancelled and resubmitted) and local executors agree bit for bit"
