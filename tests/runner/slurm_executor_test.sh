#!/usr/bin/env bash
# The Slurm executor against a real single-node Slurm (ci/slurm-up.sh): the tiny suite run
# through sbatch must give the same metrics, bit for bit, as the local executor.
set -euo pipefail
exe=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if ! sinfo -h >/dev/null 2>&1; then
  echo "no Slurm cluster answers (run ci/slurm-up.sh as root first)" >&2
  exit 1
fi
"$exe" run --preset "$src/tests/runner/tiny-suite.yaml" --out "$work/local" --executor local --no-estimate
"$exe" run --preset "$src/tests/runner/tiny-suite.yaml" --out "$work/slurm" --executor slurm --no-estimate
for job in bullet-ppo-seed0 bullet-gail-seed0; do
  for f in episodes.csv updates.csv evaluation-bullet.json policy_field.csv done.json; do
    cmp "$work/local/runs/$job/$f" "$work/slurm/runs/$job/$f"
  done
done
test -s "$work/slurm/runs/slurm/array.sh"
echo "slurm and local executors agree bit for bit"
