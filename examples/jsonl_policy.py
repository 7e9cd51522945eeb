#!/usr/bin/env python3
"""A policy process for `retractbench eval --policy-cmd` (the JSON-lines protocol of
docs/python.md), in plain Python without the retractbench module:

    retractbench eval --policy-cmd "python3 examples/jsonl_policy.py" --out runs/xpbd-descend-seed0 --name descend

It descends until the gripper closes, then heads for the target p_T: the "attachment" policy
of docs/task.md, written against the observation alone (cm; index 11 is the gripper)."""

import json
import sys

HALF_STEP_CM = 0.025  # half of the 0.5 mm step: closer than this, an axis holds still


def act(obs):
    """Branch indices per axis: 0 = stay, 1 = -0.5 mm, 2 = +0.5 mm."""
    tip, target, grasped = obs[0:3], obs[6:9], obs[11] > 0.5
    if not grasped:
        return [0, 0, 1]  # down
    action = []
    for p, g in zip(tip, target):
        action.append(2 if g - p > HALF_STEP_CM else 1 if g - p < -HALF_STEP_CM else 0)
    return action


def main():
    for line in sys.stdin:
        msg = json.loads(line)
        if msg["type"] == "hello":
            if msg["protocol"] != 1:
                sys.exit(f"jsonl_policy: protocol {msg['protocol']} unsupported")
            continue
        if msg["type"] == "act":
            print(json.dumps({"action": act(msg["observation"])}), flush=True)


if __name__ == "__main__":
    main()
