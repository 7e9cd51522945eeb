"""retractbench: the soft-tissue retraction task of Pore et al. (ISMR 2021) for Python agents.

    import retractbench
    env = retractbench.make("Retraction-v0", backend="xpbd")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

make_vec() steps N environments in C++ threads; evaluate() scores a policy on the suite's
49-start grid and writes a run folder for `retractbench report`. With gymnasium installed,
"Retraction-v0" is registered (gymnasium.make works) and the spaces are gymnasium's.
See docs/python.md."""

from ._core import backend_names
from .env import ENV_ID, RetractionEnv, action_from, make
from .evaluation import evaluate
from .spaces import Box, MultiDiscrete
from .vector import RetractionVectorEnv, make_vec

__all__ = ["ENV_ID", "RetractionEnv", "RetractionVectorEnv", "Box", "MultiDiscrete", "make", "make_vec",
           "evaluate", "backend_names", "action_from"]

try:
    import gymnasium as _gym
except ImportError:
    _gym = None
if _gym is not None and ENV_ID not in _gym.registry:
    _gym.register(id=ENV_ID, entry_point="retractbench.env:RetractionEnv")
