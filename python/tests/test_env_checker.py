"""What gymnasium's own checker, gymnasium.utils.env_checker.check_env (gymnasium 1.2.3), checks,
restated here so it runs without gymnasium (Debian 12 has no package, the CI no PyPI). Each test
names the checker function it mirrors (env_checker.py, passive_env_checker.py); the assertions
are the checker's own, plus its warnings turned into failures. docs/python.md lists them.
The vector environment has no gymnasium checker; its tests hold it to the same determinism and
to the info layout of gymnasium.vector.SyncVectorEnv."""

import copy
import inspect
import math

import numpy as np
import pytest

import retractbench

SEED = 123  # check_env's seed


# --- gymnasium's helpers, restated -------------------------------------------------------------

def data_equivalence(data_1, data_2, exact=False):
    """gymnasium.utils.env_checker.data_equivalence: equal types, dict keys, lengths, array
    shapes and dtypes; arrays by np.allclose (rtol = atol = 1e-5, NaN unequal) or exactly;
    anything else by ==, so a NaN never equals itself."""
    if type(data_1) is not type(data_2):
        return False
    if isinstance(data_1, dict):
        return data_1.keys() == data_2.keys() and all(
            data_equivalence(data_1[k], data_2[k], exact) for k in data_1.keys())
    if isinstance(data_1, (tuple, list)):
        return len(data_1) == len(data_2) and all(
            data_equivalence(a, b, exact) for a, b in zip(data_1, data_2))
    if isinstance(data_1, np.ndarray):
        if data_1.shape != data_2.shape or data_1.dtype != data_2.dtype:
            return False
        if data_1.dtype == object:
            return all(data_equivalence(a, b, exact) for a, b in zip(data_1, data_2))
        if exact:
            return bool(np.all(data_1 == data_2))
        return bool(np.allclose(data_1, data_2, rtol=1e-5, atol=1e-5))
    return bool(data_1 == data_2)


def box_contains(space, x):
    """gymnasium.spaces.Box.contains for an array: dtype castable ("safe"), shape, bounds."""
    return bool(isinstance(x, np.ndarray) and np.can_cast(x.dtype, space.dtype) and x.shape == space.shape
                and np.all(x >= space.low) and np.all(x <= space.high))


def multidiscrete_contains(space, x):
    """gymnasium.spaces.MultiDiscrete.contains (start 0)."""
    if isinstance(x, (list, tuple)):
        x = np.array(x)
    return bool(isinstance(x, np.ndarray) and x.shape == space.shape and np.can_cast(x.dtype, space.dtype)
                and np.all(0 <= x) and np.all(x < space.nvec))


def add_info(vector_infos, env_info, env_num, num_envs):
    """gymnasium.vector.VectorEnv._add_info: every key of a sub-environment's info becomes an
    array over the environments (zeros where a sub-environment lacks it) and a mask `_key`."""
    for key, value in env_info.items():
        if key not in vector_infos:
            if type(value) in (int, float, bool) or issubclass(type(value), np.number):
                array = np.zeros(num_envs, dtype=type(value))
            elif isinstance(value, np.ndarray):
                array = np.zeros((num_envs, *value.shape), dtype=value.dtype)
            else:
                array = np.full(num_envs, fill_value=None, dtype=object)
        else:
            array = vector_infos[key]
        array[env_num] = value
        mask = vector_infos.get(f"_{key}", np.zeros(num_envs, dtype=np.bool_))
        mask[env_num] = True
        vector_infos[key], vector_infos[f"_{key}"] = array, mask
    return vector_infos


def leaves(x):
    """Every scalar in a returned value (dicts, tuples, lists, arrays)."""
    if isinstance(x, dict):
        for v in x.values():
            yield from leaves(v)
    elif isinstance(x, (tuple, list)):
        for v in x:
            yield from leaves(v)
    elif isinstance(x, np.ndarray):
        yield from x.ravel().tolist()
    else:
        yield x


def assert_no_nan(*values):
    for v in leaves(values):
        assert not (isinstance(v, float) and not math.isfinite(v)), f"non-finite value {v!r} in {values!r}"


def test_data_equivalence_is_gymnasiums():
    # The semantics the checker's determinism asserts rest on, NaN included.
    nan = float("nan")
    assert not data_equivalence(nan, nan)
    assert not data_equivalence({"exposure": nan}, {"exposure": nan})
    assert not data_equivalence(np.array([nan]), np.array([nan]))
    assert not data_equivalence(np.array([nan]), np.array([nan]), exact=True)
    assert not data_equivalence(1, 1.0) and not data_equivalence(True, np.bool_(True))
    assert not data_equivalence(np.zeros(2), np.zeros(2, dtype=np.float32))
    assert not data_equivalence({"a": 1}, {"a": 1, "b": 2})
    assert data_equivalence({"a": 1.0, "b": np.ones(3)}, {"b": np.ones(3) + 1e-7, "a": 1.0})
    assert not data_equivalence(np.ones(3), np.ones(3) + 1e-7, exact=True)


# --- make(): check_env's checks ---------------------------------------------------------------

@pytest.fixture(scope="module")
def env():
    e = retractbench.make("Retraction-v0", backend="xpbd")
    yield e
    e.close()


def test_check_observation_and_action_space(env):
    # passive_env_checker.check_observation_space / _check_box_observation_space and
    # env_checker.check_space_limit: shapes of low and high, and none of the warnings
    # (equal bounds, low above high, an infinite bound).
    space = env.observation_space
    assert space.shape == (12,) and space.dtype == np.float64
    assert space.low.shape == space.shape and space.high.shape == space.shape
    assert not np.any(space.low == space.high), f"equal bounds at {np.flatnonzero(space.low == space.high)}"
    assert not np.any(space.high < space.low)
    assert np.all(np.isfinite(space.low)) and np.all(np.isfinite(space.high))
    # check_action_space for MultiDiscrete: shape is nvec's, every nvec > 0.
    assert env.action_space.shape == env.action_space.nvec.shape == (3,)
    assert np.all(env.action_space.nvec > 0)


def test_check_seed_and_return_info_deprecation(env):
    # check_seed_deprecation, check_reset_return_info_deprecation.
    assert not callable(getattr(env, "seed", None))
    assert "return_info" not in inspect.signature(env.reset).parameters


def test_check_reset_return_type_and_passive_reset(env):
    # check_reset_return_type, env_reset_passive_checker / check_obs.
    params = inspect.signature(env.reset).parameters
    assert "seed" in params and params["seed"].default is None and "options" in params
    result = env.reset()
    assert isinstance(result, tuple) and len(result) == 2
    obs, info = result
    assert isinstance(obs, np.ndarray) and obs.dtype == env.observation_space.dtype
    assert box_contains(env.observation_space, obs)
    assert isinstance(info, dict)
    assert_no_nan(obs, info)


def test_check_reset_seed_determinism(env):
    # check_reset_seed_determinism with env.spec.nondeterministic False (gymnasium.make's).
    obs_1, info_1 = env.reset(seed=SEED)
    assert box_contains(env.observation_space, obs_1)
    assert env.unwrapped._np_random is not None  # reset called super().reset(seed=seed)
    rng_1 = copy.deepcopy(env.unwrapped._np_random)
    obs_2, info_2 = env.reset()
    obs_3, info_3 = env.reset(seed=SEED)
    rng_3 = copy.deepcopy(env.unwrapped._np_random)
    obs_4, info_4 = env.reset()
    for o in (obs_2, obs_3, obs_4):
        assert box_contains(env.observation_space, o)
    assert data_equivalence(obs_1, obs_3, exact=True)
    assert data_equivalence(obs_2, obs_4, exact=True)
    assert rng_1.bit_generator.state == rng_3.bit_generator.state
    obs_5, _ = env.reset(seed=456)
    assert box_contains(env.observation_space, obs_5)
    assert env.unwrapped._np_random.bit_generator.state != rng_1.bit_generator.state
    # Not asserted by check_env, but the same rule: reset infos are equivalent too.
    assert data_equivalence(info_1, info_3, exact=True) and data_equivalence(info_2, info_4, exact=True)


def test_check_reset_options(env):
    # check_reset_options: reset(options={}) is accepted.
    obs, info = env.reset(options={})
    assert box_contains(env.observation_space, obs) and isinstance(info, dict)


def test_passive_step_checker(env):
    # env_step_passive_checker / check_obs: a 5-tuple; bool flags; a finite float reward.
    env.reset()
    result = env.step(env.action_space.sample())
    assert isinstance(result, tuple) and len(result) == 5
    obs, reward, terminated, truncated, info = result
    assert isinstance(obs, np.ndarray) and obs.dtype == env.observation_space.dtype
    assert box_contains(env.observation_space, obs)
    assert isinstance(terminated, (bool, np.bool_)) and isinstance(truncated, (bool, np.bool_))
    assert np.issubdtype(type(reward), np.floating) and math.isfinite(reward)
    assert isinstance(info, dict)
    assert_no_nan(result)


def test_check_step_determinism(env):
    # check_step_determinism: the action space seeded, one step after reset(seed) twice.
    env.action_space.seed(SEED)
    action = env.action_space.sample()
    assert multidiscrete_contains(env.action_space, action)
    env.action_space.seed(SEED)
    assert data_equivalence(env.action_space.sample(), action, exact=True)  # the seed decides

    env.reset(seed=SEED)
    obs_0, rew_0, term_0, trunc_0, info_0 = env.step(action)
    orig_rng = env.unwrapped._np_random
    assert orig_rng is not None
    seeded_rng = copy.deepcopy(orig_rng)
    env.reset(seed=SEED)
    obs_1, rew_1, term_1, trunc_1, info_1 = env.step(action)
    assert orig_rng.bit_generator.state == seeded_rng.bit_generator.state
    assert data_equivalence(obs_0, obs_1, exact=True)
    assert data_equivalence(rew_0, rew_1, exact=True)
    assert data_equivalence(term_0, term_1, exact=True)
    assert trunc_0 is False and trunc_1 is False
    assert data_equivalence(info_0, info_1), \
        "Deterministic step info are not equivalent for the same seed and action"
    assert data_equivalence(info_0, info_1, exact=True)


def test_step_determinism_over_a_whole_episode_with_exposure():
    # check_env steps once; the same rule over the expert's episode to success (exposure is
    # measured at the last step) and over a truncated one, with no NaN anywhere.
    def episode(start, expert, limit=None):
        e = retractbench.make(backend="xpbd", max_episode_steps=limit)
        out = [e.reset(options={"start_mm": start})]
        while True:
            out.append(e.step(e.expert_action() if expert else [0, 0, 1]))
            if out[-1][2] or out[-1][3]:
                return out

    first = episode([20, 0, 50], True)
    assert first[-1][2] and 0 < first[-1][4]["exposure"] <= 1
    assert data_equivalence(first, episode([20, 0, 50], True), exact=True)
    assert all("exposure" not in r[-1] for r in first[:-1])  # only once measured
    truncated = episode([-10, 10, 50], False, limit=30)
    assert truncated[-1][3] and all("exposure" not in r[-1] for r in truncated)
    assert_no_nan(first, truncated)


def test_render_modes_in_metadata_and_close():
    # check_env's render part (env_render_passive_checker, _check_render_return) for every mode
    # in metadata["render_modes"], and close() twice.
    modes = retractbench.RetractionEnv.metadata["render_modes"]
    assert isinstance(modes, (list, tuple)) and modes and all(isinstance(m, str) for m in modes)
    fps = retractbench.RetractionEnv.metadata.get("render_fps")
    assert fps is not None and np.issubdtype(type(fps), np.number) and fps > 0
    assert list(modes) == ["rgb_array"]  # what _check_render_return checks below
    for mode in modes:
        e = retractbench.make(backend="xpbd", render_mode=mode)
        assert e.render_mode == mode
        e.reset()
        frame = e.render()
        assert isinstance(frame, np.ndarray) and frame.dtype == np.uint8
        assert frame.ndim == 3 and frame.shape[2] == 3
        e.close()
        e.close()


# --- make_vec(): the same determinism, gymnasium's vector info layout -------------------------

def test_vector_determinism_and_sync_vector_env_info_layout():
    n = 2
    vec = retractbench.make_vec(num_envs=n, backend="xpbd", num_threads=2)
    singles = [retractbench.make(backend="xpbd") for _ in range(n)]
    starts = [[20, 0, 50], [-10, 10, 50]]

    # Environment 0 follows the expert to success (exposure measured), environment 1 holds
    # still; then one more step autoresets environment 0 (next-step mode).
    probe = retractbench.make(backend="xpbd")
    probe.reset(options={"start_mm": starts[0]})
    actions = []
    while True:
        actions.append(np.stack([probe.expert_action(), np.zeros(3, dtype=np.int64)]))
        if probe.step(actions[-1][0])[2]:
            break
    actions.append(np.zeros((n, 3), dtype=np.int64))

    def expected_infos(infos):
        out = {}
        for i, info in enumerate(infos):
            add_info(out, info, i, n)
        return out

    def run():
        obs, infos = vec.reset(seed=SEED, options={"start_mm": np.array(starts)})
        rets = [(obs, infos)]
        single = [e.reset(seed=SEED + i, options={"start_mm": s}) for i, (e, s) in enumerate(zip(singles, starts))]
        assert data_equivalence(infos, expected_infos([r[1] for r in single]), exact=True)
        done = [False] * n
        for a in actions:
            r = vec.step(a)
            rets.append(r)
            step = [e.reset() if done[i] else e.step(a[i]) for i, e in enumerate(singles)]
            for i, s in enumerate(step):
                assert data_equivalence(r[0][i], s[0], exact=True)
            want = expected_infos([s[-1] for s in step])
            assert data_equivalence({k: v for k, v in r[4].items() if "autoreset" not in k}, want, exact=True)
            assert data_equivalence(r[4]["autoreset"], np.array(done), exact=True)
            assert data_equivalence(r[4]["_autoreset"], np.ones(n, dtype=np.bool_), exact=True)
            done = [len(s) == 5 and (s[2] or s[3]) for s in step]
        return rets

    first = run()
    infos = [r[-1] for r in first]
    assert all("exposure" not in i and "_exposure" not in i for i in infos[:-2])
    assert data_equivalence(infos[-2]["_exposure"], np.array([True, False]), exact=True)
    assert 0 < infos[-2]["exposure"][0] <= 1 and infos[-2]["exposure"][1] == 0.0
    assert infos[-1]["autoreset"].tolist() == [True, False] and "exposure" not in infos[-1]
    assert data_equivalence(first, run(), exact=True)
    assert_no_nan(first)
