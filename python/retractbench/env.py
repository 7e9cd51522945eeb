"""The retraction task as a gymnasium environment (Pore et al., ISMR 2021; docs/python.md)."""

import copy

import numpy as np

from . import _core
from . import base as _base
from . import spaces as _spaces

try:  # optional: with gymnasium the spaces and the base class are gymnasium's own
    import gymnasium as _gym
except ImportError:  # pragma: no cover - exercised where gymnasium is absent (Debian 12)
    _gym = None

ENV_ID = "Retraction-v0"
_Base = _gym.Env if _gym is not None else _base.Env


def _space_module():
    return _gym.spaces if _gym is not None else _spaces


def _check_options(backend, max_episode_steps):
    if not isinstance(backend, str):
        raise ValueError(f"backend: expected a string, one of {_core.backend_names()}, got {backend!r}")
    if backend not in _core.backend_names():
        raise ValueError(f"backend: unknown backend {backend!r} (expected one of "
                         f"{', '.join(_core.backend_names())})")
    if max_episode_steps is not None and (not isinstance(max_episode_steps, (int, np.integer))
                                          or isinstance(max_episode_steps, bool)
                                          or not 1 <= max_episode_steps <= 1000000):
        raise ValueError(f"max_episode_steps: expected an integer in 1..1000000 or None, "
                         f"got {max_episode_steps!r}")


def action_from(action, what="action"):
    """Checks an action: 3 integer branch indices in {0, 1, 2}; returns them as a tuple."""
    a = np.asarray(action)
    if a.shape != (3,):
        raise ValueError(f"{what}: expected shape (3,) (branch indices for x, y, z), got shape {a.shape}")
    if not (np.issubdtype(a.dtype, np.integer) or np.issubdtype(a.dtype, np.bool_)):
        if not np.issubdtype(a.dtype, np.floating) or not np.all(a == np.round(a)):
            raise ValueError(f"{what}: expected integers 0, 1 or 2, got {action!r}")
    if np.any(a < 0) or np.any(a > 2):
        raise ValueError(f"{what}: expected each of the 3 branch indices in {{0, 1, 2}} "
                         f"(0: no motion, 1: -0.5 mm, 2: +0.5 mm), got {a.tolist()}")
    return int(a[0]), int(a[1]), int(a[2])


def _info(d):
    d = dict(d)
    d["tip_mm"] = np.asarray(d["tip_mm"], dtype=np.float64)
    return d


class RetractionEnv(_Base):
    """gymnasium.Env contract: reset(seed=None, options=None) -> (obs, info);
    step(action) -> (obs, reward, terminated, truncated, info).

    Observation: 12 float64 (cm; gripper 0/1), the paper's state. Action: MultiDiscrete([3, 3, 3]),
    per axis 0 = stay, 1 = -0.5 mm, 2 = +0.5 mm. terminated: success (grasped and within 2 mm of
    the target); truncated: max_episode_steps reached. info: grasped, grasped_now, slipped, tear,
    success, max_strain, steps, tip_mm, and exposure (TE) only at a success where it was measured.
    reset options: {"start_mm": [x, y, z]} starts there instead of a sampled training start.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, backend="xpbd", max_episode_steps=None, render_mode=None, scene="",
                 parameters="", measure_exposure=True):
        _check_options(backend, max_episode_steps)
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        self._kwargs = dict(backend=backend, max_episode_steps=max_episode_steps, render_mode=render_mode,
                            scene=scene, parameters=parameters, measure_exposure=measure_exposure)
        self.backend = backend
        self.render_mode = render_mode
        self._core = _core.EnvCore(backend, scene, parameters, max_episode_steps or 0, measure_exposure)
        self.max_episode_steps = self._core.max_episode_steps()
        low, high = self._core.observation_bounds()
        s = _space_module()
        self.observation_space = s.Box(np.array(low), np.array(high), dtype=np.float64)
        self.action_space = s.MultiDiscrete([3, 3, 3])
        self._reset_called = False

    def reset(self, *, seed=None, options=None):
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer))
                                 or not 0 <= seed < 2**64):
            raise ValueError(f"seed: expected None or an integer in [0, 2**64), got {seed!r}")
        start = None
        if options is not None:
            if not isinstance(options, dict) or set(options) - {"start_mm"}:
                raise ValueError(f"options: expected None or {{'start_mm': [x, y, z]}}, got {options!r}")
            if "start_mm" in options:
                start = np.asarray(options["start_mm"], dtype=np.float64)
                if start.shape != (3,) or not np.all(np.isfinite(start)):
                    raise ValueError(f"options['start_mm']: expected 3 finite numbers (mm), "
                                     f"got {options['start_mm']!r}")
                start = tuple(float(v) for v in start)
        # gymnasium's bookkeeping (np_random, which its checker inspects; its seeding takes a
        # Python int only); the start sampler is in C++.
        super().reset(seed=None if seed is None else int(seed))
        obs, info = self._core.reset(None if seed is None else int(seed), start)
        self._reset_called = True
        return obs, _info(info)

    def step(self, action):
        a = action_from(action)
        obs, reward, terminated, truncated, info = self._core.step(*a)
        return obs, float(reward), bool(terminated), bool(truncated), _info(info)

    def render(self):
        """The scene camera's image with the tool: uint8 RGB, shape (256, 256, 3)."""
        return self._core.render()

    def expert_action(self):
        """The scripted expert's action in the current state (branch indices), e.g. to label
        states for behaviour cloning."""
        return np.asarray(self._core.expert_action(), dtype=np.int64)

    def close(self):
        self._core = None

    # Checkpointing: the state is the episode's start and actions (replayed on restore) plus
    # the start sampler's state.
    def get_state(self):
        return self._core.get_state()

    def set_state(self, state):
        if not isinstance(state, str):
            raise ValueError("set_state: expected the string get_state() returned")
        self._core.set_state(state)

    def __getstate__(self):
        return {"kwargs": self._kwargs, "state": self._core.get_state()}

    def __setstate__(self, d):
        self.__init__(**d["kwargs"])
        self._core.set_state(d["state"])
        self._reset_called = True

    def __deepcopy__(self, memo):
        other = RetractionEnv.__new__(RetractionEnv)
        other.__setstate__(copy.deepcopy(self.__getstate__(), memo))
        return other


def make(env_id=ENV_ID, **kwargs):
    """retractbench.make("Retraction-v0", backend="xpbd", max_episode_steps=None,
    render_mode=None)."""
    if env_id != ENV_ID:
        raise ValueError(f"unknown environment id {env_id!r} (expected {ENV_ID!r})")
    return RetractionEnv(**kwargs)
