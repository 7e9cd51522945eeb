"""gymnasium.Env's bookkeeping for when gymnasium is absent: the attributes its checker reads
(metadata, render_mode, spec, unwrapped) and the np_random that reset(seed=...) seeds, made as
gymnasium.utils.seeding.np_random makes it (PCG64 of SeedSequence(seed)). With gymnasium
importable the environment subclasses gymnasium.Env instead (see retractbench.env)."""

import numpy as np


def _np_random(seed=None):
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))


class Env:
    metadata = {"render_modes": []}
    render_mode = None
    spec = None  # gymnasium.make's EnvSpec; None for an environment built directly
    _np_random = None

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._np_random = _np_random(seed)

    @property
    def np_random(self):
        """Unseeded until the first reset(seed=...): then from fresh OS entropy, as gymnasium's."""
        if self._np_random is None:
            self._np_random = _np_random()
        return self._np_random

    @property
    def unwrapped(self):
        return self
