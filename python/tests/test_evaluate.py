"""retractbench.evaluate(): a Python callable over the grid, written with the suite's own
evaluation writer; the same numbers as `eval --policy-cmd` with the same policy."""

import json

import numpy as np
import pytest

import retractbench
from conftest import run, SOURCE_DIR
import jsonl_policy


def test_evaluate_equals_policy_cmd(exe, tmp_path):
    out = tmp_path / "xpbd-descend-seed0"
    e = retractbench.evaluate(jsonl_policy.act, out, backend="xpbd", name="descend", grid="2x2",
                              episode_steps=40, train_steps=10)
    assert e["starts"] == 4 and e["backend"] == "xpbd"
    m = json.loads((out / "manifest.json").read_text())
    assert m["algo"] == "descend" and m["steps"] == 10 and m["external"] == {"source": "python"}
    cmd_out = tmp_path / "cmd"
    import sys
    r = run([exe, "eval", "--policy-cmd", f"{sys.executable} {SOURCE_DIR / 'examples' / 'jsonl_policy.py'}",
             "--out", str(cmd_out), "--name", "descend", "--grid", "2x2", "--episode-steps", "40", "--json"])
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    e.pop("run_dir"), j.pop("run_dir")
    assert e == j


def test_evaluate_bad_policies_write_nothing(tmp_path):
    out = tmp_path / "xpbd-bad-seed0"
    with pytest.raises(ValueError, match=r"policy's action: expected shape \(3,\)"):
        retractbench.evaluate(lambda obs: [0, 0], out, grid="1x1", episode_steps=3)
    with pytest.raises(ValueError, match=r"\{0, 1, 2\}"):
        retractbench.evaluate(lambda obs: np.array([0, 0, 7]), out, grid="1x1", episode_steps=3)

    def crash(obs):
        raise ZeroDivisionError("agent bug")
    with pytest.raises(ZeroDivisionError, match="agent bug"):
        retractbench.evaluate(crash, out, grid="1x1", episode_steps=3)
    with pytest.raises(ValueError, match="name"):
        retractbench.evaluate(jsonl_policy.act, out, name="gail", grid="1x1", episode_steps=3)
    with pytest.raises(ValueError, match="unknown backend"):
        retractbench.evaluate(jsonl_policy.act, out, backend="nope")
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_evaluate_full_grid_default(tmp_path):
    # The real grid is the scene's 49 starts; a short episode keeps this quick.
    e = retractbench.evaluate(lambda obs: [0, 0, 0], tmp_path / "r", episode_steps=2)
    assert e["starts"] == 49 and e["success_rate"] == 0 and e["ate"] == 0
    assert [s["start_mm"][:2] for s in e["per_start"][:2]] == [[-25.0, -30.0], [pytest.approx(-25 + 70 / 6), -30.0]]
