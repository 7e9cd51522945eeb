#!/usr/bin/env bash
# The README's Python example end to end, small: train the DAgger agent for 1,500 steps, score it
# on a 7x7 grid with short episodes, and check that a report shows it beside PPO and GAIL.
# Usage: run_example.sh PYTHON RETRACTBENCH MAKE_FAKE_RUNS WORK_DIR
set -euo pipefail
python=$1 exe=$2 fake=$3 work=$4
rm -rf "$work"
mkdir -p "$work"
"$fake" "$work/runs" --steps 20000 --seeds 1 --no-frames > /dev/null
"$python" examples/bc_agent.py --steps 1500 --rounds 3 --epochs 30 --eval-episode-steps 400 \
  --out "$work/runs/xpbd-bc-seed0" | tee "$work/log.txt"
grep -q "ATE" "$work/log.txt"
"$exe" report "$work/runs" --out "$work/report" --no-render --resamples 200 > /dev/null
for algo in ppo gail bc; do
  grep -q "^xpbd,$algo," "$work/report/tables/ate.csv" || { echo "no $algo row in ate.csv"; exit 1; }
done
echo "example: ok"
