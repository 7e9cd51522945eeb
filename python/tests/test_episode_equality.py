"""Same start, same actions: the module's episode equals the C++ `episode` command's, bit for bit
where the command prints full precision (return, grasp point, exposure) and to the trace's 9
significant digits for every step's tip."""

import csv
import json

import numpy as np
import pytest

import retractbench
from conftest import run


def _branch(delta_mm):
    """A trace step's motion on one axis -> branch index (0: none, 1: -0.5 mm, 2: +0.5 mm)."""
    if abs(delta_mm) < 0.25:
        return 0
    assert abs(abs(delta_mm) - 0.5) < 1e-6, delta_mm  # an unclamped step
    return 2 if delta_mm > 0 else 1


@pytest.mark.parametrize("backend,policy,start", [
    ("xpbd", "expert", (20.0, 0.0, 50.0)),
    ("xpbd", "attachment", (-10.0, 10.0, 50.0)),
    ("simbody", "expert", (20.0, 0.0, 50.0)),
])
def test_module_equals_episode_command(exe, tmp_path, backend, policy, start):
    trace = tmp_path / "trace.csv"
    r = run([exe, "episode", "--backend", backend, "--policy", policy, "--start",
             ",".join(str(v) for v in start), "--trace", str(trace), "--json"])
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    rows = list(csv.DictReader(open(trace)))
    assert len(rows) == summary["steps"]

    env = retractbench.make("Retraction-v0", backend=backend)
    obs, _ = env.reset(options={"start_mm": list(start)})
    prev = np.array(start)
    ret = 0.0
    for i, row in enumerate(rows):
        tip = np.array([float(row["x_mm"]), float(row["y_mm"]), float(row["z_mm"])])
        action = [_branch(d) for d in tip - prev]
        if policy == "expert":
            assert list(env.expert_action()) == action  # the module's expert is the command's
        obs, reward, terminated, truncated, info = env.step(action)
        ret += reward  # summed in the command's order: the same doubles
        for k in range(3):
            assert f"{obs[k] * 10:.9g}" == f"{float(row[('x_mm', 'y_mm', 'z_mm')[k]]):.9g}"
        assert f"{reward:.9g}" == f"{float(row['reward']):.9g}"
        assert int(obs[11]) == int(row["grasped"])
        assert f"{info['max_strain']:.9g}" == f"{float(row['max_strain']):.9g}"
        assert (terminated or truncated) == (i == len(rows) - 1)
        prev = tip
    assert ret == summary["return"]
    assert info["success"] == summary["success"]
    assert terminated == summary["success"]
    if summary["success"]:
        assert info["exposure"] == summary["exposure"]
    assert info["steps"] == summary["steps"]
