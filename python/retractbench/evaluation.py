"""evaluate(): an outside policy over the suite's start grid, written as a run folder that
`retractbench report` shows beside PPO and GAIL (docs/python.md)."""

import json

import numpy as np

from . import _core
from .env import _check_options, action_from


def evaluate(policy, out, backend="xpbd", name="external", grid=None, episode_steps=None, seed=0,
             train_steps=0, scene="", details=None):
    """Runs `policy(observation) -> action` (observation: float64[12]; action: 3 branch indices
    in {0, 1, 2}) once from every start of the evaluation grid (the paper's 7x7 = 49 starts by
    default) with the suite's own evaluation (tumour exposure measured by the renderer at success)
    and writes the run folder `out` (manifest.json, config.yaml, episodes.csv, updates.csv,
    evaluation-<backend>.json). Returns the evaluation as a dict (ate, success_rate, per_start...).

    grid: "NXxNY" (e.g. "2x2" for a quick check; a report then needs --grid NXxNY);
    episode_steps: episode limit (default: the scene's 2500); train_steps: environment steps the
    policy trained for (recorded in the manifest); details: a JSON-serialisable dict recorded as
    the manifest's "external" object."""
    _check_options(backend, episode_steps)
    if not callable(policy):
        raise ValueError(f"policy: expected a callable observation -> action, got {policy!r}")
    if grid is not None and not isinstance(grid, str):
        raise ValueError(f"grid: expected None or 'NXxNY', got {grid!r}")
    extra = {"source": "python"}
    if details is not None:
        if not isinstance(details, dict):
            raise ValueError("details: expected a dict")
        extra.update(details)

    def act(obs):
        # Checked here for a clear message; the C++ side checks the values again.
        return [float(v) for v in action_from(policy(obs), "policy's action")]

    j = _core.evaluate(act, str(out), name, backend, grid or "", episode_steps or 0, int(seed),
                       int(train_steps), str(scene), json.dumps(extra))
    return json.loads(j)
