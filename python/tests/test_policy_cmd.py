"""`retractbench eval --policy-cmd`: the JSON-lines protocol end to end, the run folder it
writes, `report` reading it beside PPO and GAIL, and every way a policy process can misbehave
(a clear exit-2 error, no hang, no output folder)."""

import json
import os
import sys

import pytest

from conftest import run, SOURCE_DIR

POLICY = f"{sys.executable} {SOURCE_DIR / 'examples' / 'jsonl_policy.py'}"
FAST = ["--grid", "3x3", "--episode-steps", "80"]


def _script(tmp_path, body):
    p = tmp_path / "policy.py"
    p.write_text("import json, sys, time\n" + body)
    return f"{sys.executable} {p}"


def test_policy_cmd_writes_a_run_folder(exe, tmp_path):
    out = tmp_path / "runs" / "xpbd-descend-seed0"
    r = run([exe, "eval", "--policy-cmd", POLICY, "--out", str(out), "--name", "descend",
             "--train-steps", "123", "--json"] + FAST)
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    assert j["backend"] == "xpbd" and j["starts"] == 9 and len(j["per_start"]) == 9
    assert sorted(os.listdir(out)) == ["config.yaml", "episodes.csv", "evaluation-xpbd.json",
                                       "manifest.json", "updates.csv"]
    m = json.loads((out / "manifest.json").read_text())
    assert m["algo"] == "descend" and m["task"] == "retraction" and m["finished"] is True
    assert m["steps"] == 123 and m["max_episode_steps"] == 80
    assert m["external"] == {"command": POLICY, "protocol": 1}
    assert json.loads((out / "evaluation-xpbd.json").read_text()) == j
    # The descending policy grasps from the grid's centre (10, 0) mm, above the tumour.
    assert j["per_start"][4]["start_mm"][:2] == pytest.approx([10.0, 0.0]) and j["per_start"][4]["grasped"]
    assert all(1 <= s["steps"] <= 80 for s in j["per_start"])
    # A second backend adds its evaluation to the same folder (the transfer matrix).
    r = run([exe, "eval", "--policy-cmd", POLICY, "--out", str(out), "--name", "descend",
             "--backend", "simbody", "--json"] + FAST)
    assert r.returncode == 0, r.stderr
    assert (out / "evaluation-simbody.json").exists()
    # A folder of another run is refused.
    r = run([exe, "eval", "--policy-cmd", POLICY, "--out", str(out), "--name", "other"] + FAST)
    assert r.returncode == 2 and "holds another run" in r.stderr


def test_report_shows_external_beside_ppo_and_gail(exe, tmp_path, source_dir):
    runs = tmp_path / "runs"
    # A test tool (tests/support/), not part of the package: CTest passes its path.
    fake = os.environ.get("RETRACTBENCH_MAKE_FAKE_RUNS",
                          os.path.join(os.path.dirname(os.path.dirname(exe)), "tests", "support", "make_fake_runs"))
    r = run([fake, str(runs), "--steps", "20000", "--seeds", "1", "--no-frames"])
    assert r.returncode == 0, r.stderr
    r = run([exe, "eval", "--policy-cmd", POLICY, "--out", str(runs / "xpbd-descend-seed0"),
             "--name", "descend", "--episode-steps", "30"], timeout=300)
    assert r.returncode == 0, r.stderr
    report = tmp_path / "report"
    r = run([exe, "report", str(runs), "--out", str(report), "--no-render", "--resamples", "200", "--json"],
            timeout=300)
    assert r.returncode == 0, r.stderr
    ate = (report / "tables" / "ate.csv").read_text()
    rows = [line.split(",") for line in ate.splitlines()[1:]]
    algos = {(row[0], row[1]) for row in rows}
    assert {("xpbd", "ppo"), ("xpbd", "gail"), ("xpbd", "descend")} <= algos, ate
    assert (report / "figures" / "exposure_heatmap-xpbd-descend.csv").exists()


@pytest.mark.parametrize("body,message", [
    ("sys.exit(3)\n", "exited with status 3"),
    ("sys.stdin.readline(); sys.stdin.readline()\nprint(json.dumps({'action': [0, 0, 1]}), flush=True)\n"
     "sys.stdin.readline(); raise SystemExit('boom')\n", "exited with status 1"),
    ("sys.stdin.readline(); sys.stdin.readline(); print('hello there', flush=True); time.sleep(60)\n",
     'expected one line {"action": [i, j, k]}'),
    ("sys.stdin.readline(); sys.stdin.readline(); print('[0, 0, 1]', flush=True); time.sleep(60)\n",
     'expected one line {"action": [i, j, k]}'),
    ("sys.stdin.readline(); sys.stdin.readline(); print(json.dumps({'action': [0, 1]}), flush=True)\n"
     "time.sleep(60)\n", "expected 3 branch indices"),
    ("sys.stdin.readline(); sys.stdin.readline(); print(json.dumps({'action': [0, 1, 3]}), flush=True)\n"
     "time.sleep(60)\n", "expected 0, 1 or 2"),
    ("sys.stdin.readline(); sys.stdin.readline(); print(json.dumps({'action': [0, 0.5, 1]}), flush=True)\n"
     "time.sleep(60)\n", "expected 0, 1 or 2"),
    ("sys.stdin.readline(); sys.stdin.readline(); sys.stdout.write('{\"action\": [0,'); sys.stdout.flush()\n"
     "time.sleep(60)\n", "no reply within 1 s"),
    ("time.sleep(60)\n", "no reply within 1 s"),
])
def test_misbehaving_policy_fails_cleanly(exe, tmp_path, body, message):
    out = tmp_path / "runs" / "xpbd-bad-seed0"
    r = run([exe, "eval", "--policy-cmd", _script(tmp_path, body), "--out", str(out), "--name", "bad",
             "--policy-timeout", "1"] + FAST, timeout=60)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "retractbench: error: policy command" in r.stderr and message in r.stderr, r.stderr
    assert "episode 0, step" in r.stderr
    assert not out.exists()
    assert os.listdir(tmp_path / "runs") == [] if (tmp_path / "runs").exists() else True


def test_policy_that_exits_nonzero_after_the_evaluation_fails(exe, tmp_path):
    body = ("for line in sys.stdin:\n"
            "    m = json.loads(line)\n"
            "    if m['type'] == 'act': print(json.dumps({'action': [0, 0, 0]}), flush=True)\n"
            "sys.exit(4)\n")
    out = tmp_path / "xpbd-late-seed0"
    r = run([exe, "eval", "--policy-cmd", _script(tmp_path, body), "--out", str(out), "--name", "late",
             "--grid", "1x1", "--episode-steps", "3"])
    assert r.returncode == 2 and "exited with status 4 after the evaluation" in r.stderr, r.stderr
    assert not out.exists()


@pytest.mark.parametrize("args,message", [
    (["--name", "bad/name"], "name: expected 1..64 characters of [a-z0-9_-]"),
    (["--name", "ppo"], "the suite's own algorithm"),
    (["--grid", "0x3"], "--grid: expected NXxNY"),
    (["--backend", "mujoco"], "mujoco"),
    (["--policy-timeout", "0"], "--policy-timeout"),
])
def test_bad_options(exe, tmp_path, args, message):
    out = tmp_path / "x"
    grid = [] if "--grid" in args else ["--grid", "1x1"]
    r = run([exe, "eval", "--policy-cmd", POLICY, "--out", str(out), "--episode-steps", "3"] + grid + args)
    assert r.returncode == 2 and message in r.stderr, r.stderr
    assert not out.exists()


def test_policy_cmd_needs_out_and_excludes_run(exe, tmp_path):
    r = run([exe, "eval", "--policy-cmd", POLICY])
    assert r.returncode == 2 and "--out" in r.stderr
    r = run([exe, "eval", "--policy-cmd", POLICY, "--run", str(tmp_path), "--out", str(tmp_path / "y")])
    assert r.returncode != 0 and "excludes" in r.stderr
