#!/usr/bin/env python3
"""Throughput of make_vec(N) against N single environments stepped from Python, with the fat
grasped (the expensive phase) and in free motion (docs/PERFORMANCE.md, "Python module").

    PYTHONPATH=build/python python3 python/tools/bench_vec.py --backend xpbd --envs 2 --steps 300

Grasped: every environment starts above the fat at x = 0..10 mm, descends until the gripper
closes, then moves up and down in turn (it stays grasped); the timed steps are those. Free: the
same number of steps of a hovering tip from training starts. Prints one JSON object."""

import argparse
import json
import os
import time

import numpy as np

import retractbench

UP, DOWN = 2, 1
LIMIT = 1000000  # no truncation inside a timed run


def starts(n):
    return np.array([[10.0 * i / max(1, n - 1), 0.0, 50.0] for i in range(n)])


def grasp_all_single(envs, s):
    for e, start in zip(envs, s):
        e.reset(options={"start_mm": start.tolist()})
        while not e.step([0, 0, DOWN])[4]["grasped"]:
            pass


def grasp_all_vec(vec, s):
    vec.reset(options={"start_mm": s})
    held = np.zeros(vec.num_envs, dtype=bool)
    while not held.all():
        a = np.zeros((vec.num_envs, 3), dtype=np.int64)
        a[~held, 2] = DOWN
        _, _, _, _, info = vec.step(a)
        held |= info["grasped"]


def timed(fn, steps):
    w0, c0 = time.perf_counter(), time.process_time()
    fn(steps)
    return time.perf_counter() - w0, time.process_time() - c0


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--backend", default="xpbd")
    p.add_argument("--envs", type=int, default=2)
    p.add_argument("--threads", type=int, default=0, help="make_vec worker threads (0: one per core)")
    p.add_argument("--steps", type=int, default=300, help="timed steps per environment")
    args = p.parse_args()
    n = args.envs
    s = starts(n)
    out = {"backend": args.backend, "envs": n, "steps_per_env": args.steps}

    singles = [retractbench.make(backend=args.backend, measure_exposure=False, max_episode_steps=LIMIT)
               for _ in range(n)]
    vec = retractbench.make_vec(num_envs=n, backend=args.backend, num_threads=args.threads, max_episode_steps=LIMIT,
                                measure_exposure=False)
    out["threads"] = vec.num_threads

    def run_single(steps):
        for t in range(steps):
            a = [0, 0, UP if t % 2 == 0 else DOWN]
            for e in singles:
                e.step(a)

    def run_vec(steps):
        for t in range(steps):
            vec.step(np.tile([0, 0, UP if t % 2 == 0 else DOWN], (n, 1)))

    grasp_all_single(singles, s)
    wall, cpu = timed(run_single, args.steps)
    assert all(e._core.needs_reset() is False for e in singles)
    out["single_grasped_steps_per_s"] = n * args.steps / wall
    out["single_grasped_steps_per_cpu_s"] = n * args.steps / cpu
    grasp_all_vec(vec, s)
    wall_v, cpu_v = timed(run_vec, args.steps)
    out["vec_grasped_steps_per_s"] = n * args.steps / wall_v
    # Process CPU time: every worker thread's, so this is the cost per step, not the speed-up.
    out["vec_grasped_steps_per_cpu_s"] = n * args.steps / cpu_v
    out["grasped_speedup"] = out["vec_grasped_steps_per_s"] / out["single_grasped_steps_per_s"]

    for e in singles:
        e.reset(seed=0)
    vec.reset(seed=0)
    free = 20 * args.steps

    def hover_single(steps):
        for t in range(steps):
            for e in singles:
                e.step([0, 0, UP if t % 2 == 0 else DOWN])

    def hover_vec(steps):
        a = [np.tile([0, 0, UP], (n, 1)), np.tile([0, 0, DOWN], (n, 1))]
        for t in range(steps):
            vec.step(a[t % 2])

    wall, _ = timed(hover_single, free)
    out["single_free_steps_per_s"] = n * free / wall
    wall, _ = timed(hover_vec, free)
    out["vec_free_steps_per_s"] = n * free / wall
    out["load_average_1min"] = os.getloadavg()[0]
    print(json.dumps(out))


if __name__ == "__main__":
    main()
