"""N retraction environments stepped in C++ worker threads with the GIL released.

Autoreset is gymnasium 1.x's default "next-step" mode: when sub-environment i terminates or
truncates at step t, the next step() ignores its action, resets it and returns the reset
observation with reward 0 and terminated = truncated = False (infos["autoreset"][i] is True).
There is no final_observation in info: the last observation of an episode is the one returned
with terminated/truncated set (gymnasium 0.29's "same-step" mode is not offered)."""

import numpy as np

from . import _core
from . import spaces as _spaces
from .env import _check_options, _gym, ENV_ID

_Base = _gym.vector.VectorEnv if _gym is not None else object


def _autoreset_mode():
    if _gym is not None:
        try:
            from gymnasium.vector import AutoresetMode
            return AutoresetMode.NEXT_STEP
        except ImportError:
            pass
    return "next_step"


class RetractionVectorEnv(_Base):
    """reset(seed=None) -> (obs[N, 12], infos); step(actions[N, 3]) ->
    (obs, rewards, terminations, truncations, infos). infos is what gymnasium's SyncVectorEnv
    makes of the N single environments' infos: one array per key (grasped, grasped_now, slipped,
    tear, success, max_strain, steps, tip_mm) with its mask "_key" of the environments that have
    it; "exposure" only when some environment measured it (0.0 where "_exposure" is False); and
    "autoreset" (with "_autoreset", all True). reset(seed=s) seeds sub-environment i with s + i."""

    metadata = {"render_modes": [], "autoreset_mode": _autoreset_mode()}

    def __init__(self, num_envs=1, backend="xpbd", max_episode_steps=None, num_threads=0, scene="",
                 parameters="", measure_exposure=True):
        _check_options(backend, max_episode_steps)
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or not 1 <= num_envs <= 4096:
            raise ValueError(f"num_envs: expected an integer in 1..4096, got {num_envs!r}")
        if isinstance(num_threads, bool) or not isinstance(num_threads, (int, np.integer)) or not 0 <= num_threads <= 256:
            raise ValueError(f"num_threads: expected 0 (one per core) or 1..256, got {num_threads!r}")
        self.num_envs = int(num_envs)
        self.backend = backend
        self._core = _core.VecCore(backend, scene, parameters, max_episode_steps or 0, measure_exposure,
                                   self.num_envs, int(num_threads))
        self.num_threads = self._core.threads()
        probe = _core.EnvCore(backend, scene, parameters, max_episode_steps or 0, False)
        low, high = (np.array(b) for b in probe.observation_bounds())
        self.max_episode_steps = probe.max_episode_steps()
        del probe
        s = _gym.spaces if _gym is not None else _spaces
        self.single_observation_space = s.Box(low, high, dtype=np.float64)
        self.single_action_space = s.MultiDiscrete([3, 3, 3])
        self.observation_space = s.Box(np.tile(low, (self.num_envs, 1)), np.tile(high, (self.num_envs, 1)),
                                       dtype=np.float64)
        self.action_space = s.MultiDiscrete(np.full((self.num_envs, 3), 3))
        self._reset_called = False

    def reset(self, *, seed=None, options=None):
        """options: None, {} or {"start_mm": array (num_envs, 3)}, one start per environment."""
        starts = []
        if options is not None:
            if not isinstance(options, dict) or set(options) - {"start_mm"}:
                raise ValueError(f"options: expected None or {{'start_mm': array ({self.num_envs}, 3)}}")
        if options and "start_mm" in options:
            s = np.asarray(options["start_mm"], dtype=np.float64)
            if s.shape != (self.num_envs, 3) or not np.all(np.isfinite(s)):
                raise ValueError(f"options['start_mm']: expected shape ({self.num_envs}, 3), finite (mm), "
                                 f"got shape {s.shape}")
            starts = [tuple(row) for row in s.tolist()]
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer))
                                 or not 0 <= seed < 2**64 - self.num_envs):
            raise ValueError(f"seed: expected None or a non-negative integer, got {seed!r}")
        obs, info = self._core.reset(None if seed is None else int(seed), starts)
        self._reset_called = True
        return obs, info

    def step(self, actions):
        if not self._reset_called:
            raise RuntimeError("step() before reset(): call reset() first")
        a = np.asarray(actions)
        if a.shape != (self.num_envs, 3):
            raise ValueError(f"actions: expected shape ({self.num_envs}, 3) (branch indices per "
                             f"environment), got shape {a.shape}")
        if not np.issubdtype(a.dtype, np.integer):
            if not np.issubdtype(a.dtype, np.floating) or not np.all(a == np.round(a)):
                raise ValueError("actions: expected integers 0, 1 or 2")
        return self._core.step(a.astype(np.int64))

    def close(self, **kwargs):
        self._core = None


def make_vec(env_id=ENV_ID, num_envs=1, **kwargs):
    """retractbench.make_vec("Retraction-v0", num_envs=N, backend="xpbd", num_threads=0, ...)."""
    if env_id != ENV_ID:
        raise ValueError(f"unknown environment id {env_id!r} (expected {ENV_ID!r})")
    return RetractionVectorEnv(num_envs=num_envs, **kwargs)
