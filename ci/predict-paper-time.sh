#!/usr/bin/env bash
# Predicts the paper preset's wall time on 2 cores (`run --preset paper --jobs 2`: 12 jobs =
# 2 backends x {PPO, GAIL} x 3 seeds, 4M steps each, every policy evaluated on the 7x7 grid on
# both backends) from per-job rates measured on this machine:
#   training   `bench train` with its warm start (nearly every step grasped, the regime the
#              paper run's policies reach within ~0.1M steps), for each backend and algorithm:
#              env steps per CPU second, network updates included;
#   evaluation `eval` of the warm-started PPO policy (it parks grasped until the 2500-step
#              truncation, as the paper run's PPO policies do) on a small grid on each backend:
#              CPU seconds per episode, scaled to 49 starts.
# Each job then costs 4M / rate + 49 x (episode on xpbd + episode on Simbody); the jobs are
# list-scheduled in the suite's order on 2 workers, each worth one uncontended core (rates are
# per CPU second, so a shared machine does not bias them). Not included: a job's frames and
# policy field (one more episode and a few hundred network evaluations) and the report.
#
# Usage: ci/predict-paper-time.sh [BUILD_DIR]     (default build)
#   env STEPS=62000   training steps timed per backend and algorithm: six updates of the presets'
#                     10,240-step buffer (an update comes every ~10,300 steps), so the update
#                     share is not diluted by a partial buffer at the end
#       GRID=3x3      evaluation grid timed (per episode, so process start-up and the flap's
#                     settling are spread over its episodes)
#       KEEP=DIR      keep the measurements (JSON) in DIR instead of a temporary folder
#       REUSE=1       with KEEP: measure nothing, recompute from the files already in DIR
# Takes about 4 x STEPS / 1,000 CPU seconds plus the evaluations (~7 CPU minutes by default).
set -euo pipefail
BIN=${1:-build}/suite/retractbench
STEPS=${STEPS:-62000}
GRID=${GRID:-3x3}
PAPER_STEPS=4000000
START_COUNT=49
if [ -n "${REUSE:-}" ] && [ -z "${KEEP:-}" ]; then
  echo "REUSE=1 needs KEEP=DIR (the folder of an earlier run's measurements)" >&2
  exit 2
fi
if [ -n "${KEEP:-}" ]; then
  OUT=$KEEP
  mkdir -p "$OUT"
else
  OUT=$(mktemp -d)
  trap 'rm -rf "$OUT"' EXIT
fi

# A number field of a one-line JSON object.
field() { grep -o "\"$1\":[-0-9.eE+]*" "$2" | head -1 | cut -d: -f2; }

measure() {
  for backend in xpbd simbody; do
    for algo in ppo gail; do
      keep=()
      [ "$algo" = ppo ] && keep=(--out "$OUT/run-$backend")
      echo "bench train --algo $algo --backend $backend --steps $STEPS ..." >&2
      nice "$BIN" bench train --task retraction --algo "$algo" --backend "$backend" \
        --steps "$STEPS" --json "${keep[@]}" > "$OUT/train-$backend-$algo.json"
    done
  done
  for backend in xpbd simbody; do
    echo "eval --run (xpbd ppo) --backend $backend --grid $GRID ..." >&2
    /usr/bin/time -f '%U %S' -o "$OUT/eval-$backend.time" nice "$BIN" eval --run "$OUT/run-xpbd" \
      --backend "$backend" --grid "$GRID" --json > "$OUT/eval-$backend.json"
  done
}
[ -n "${REUSE:-}" ] || measure

echo "backend algo env_steps_per_cpu_s grasped_step_fraction physics inference trajectory update other train_h_per_job"
declare -A rate
for backend in xpbd simbody; do
  for algo in ppo gail; do
    f="$OUT/train-$backend-$algo.json"
    rate[$backend-$algo]=$(field env_steps_per_cpu_s "$f")
    awk -v b=$backend -v a=$algo -v r="${rate[$backend-$algo]}" -v g="$(field grasped_step_fraction "$f")" \
        -v p="$(field physics_share "$f")" -v i="$(field inference_share "$f")" \
        -v t="$(field trajectory_share "$f")" -v u="$(field update_share "$f")" \
        -v o="$(field other_share "$f")" -v n=$PAPER_STEPS \
        'BEGIN { printf "%s %s %.0f %.3f %.3f %.3f %.3f %.3f %.3f %.2f\n", b, a, r, g, p, i, t, u, o, n / r / 3600 }'
  done
done
echo "backend eval_cpu_s_per_episode mean_episode_steps eval_min_per_job_per_backend"
declare -A episode
for backend in xpbd simbody; do
  starts=$(field starts "$OUT/eval-$backend.json")
  steps=$(grep -o '"steps":[0-9]*' "$OUT/eval-$backend.json" | cut -d: -f2 | awk '{s += $1} END {print s}')
  episode[$backend]=$(awk -v s="$starts" '{print ($1 + $2) / s}' "$OUT/eval-$backend.time")
  awk -v b=$backend -v e="${episode[$backend]}" -v st="$steps" -v s="$starts" -v n=$START_COUNT \
      'BEGIN { printf "%s %.2f %.0f %.1f\n", b, e, st / s, n * e / 60 }'
done

# Jobs in the suite's order, each to the worker that frees first. Per job: its CPU seconds and
# the part of them outside the physics (training's non-physics shares; the evaluation counts as
# physics, which it almost all is), to tell how much faster the physics must get for 2 hours.
eval_s=$(awk -v a="${episode[xpbd]}" -v b="${episode[simbody]}" -v n=$START_COUNT 'BEGIN {print n * (a + b)}')
for backend in xpbd simbody; do
  for algo in ppo gail; do
    learner=$(awk -v p="$(field physics_share "$OUT/train-$backend-$algo.json")" 'BEGIN {print 1 - p}')
    for seed in 0 1 2; do
      awk -v r="${rate[$backend-$algo]}" -v n=$PAPER_STEPS -v e="$eval_s" -v l="$learner" \
        'BEGIN {print n / r + e, l * n / r}'
    done
  done
done | awk -v e="$eval_s" '{ if (w0 <= w1) w0 += $1; else w1 += $1; total += $1; learner += $2 }
  END {
    printf "predicted wall time on 2 cores: %.2f h (12 jobs, %.1f core-hours; evaluation %.2f of them)\n",
           (w0 > w1 ? w0 : w1) / 3600, total / 3600, 12 * e / 3600
    budget = 2 * 7200 - learner  # core-seconds left for the physics within 2 hours on 2 cores
    printf "outside the physics: %.2f core-hours; ", learner / 3600
    if (budget > 0) printf "2 h on 2 cores needs the physics %.1fx faster\n", (total - learner) / budget
    else printf "2 h on 2 cores cannot be met by faster physics alone\n"
  }'
