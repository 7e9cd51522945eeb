"""make_vec: N environments in C++ threads equal N single environments step for step, and
autoreset in gymnasium 1.x's next-step mode."""

import numpy as np
import pytest

import retractbench


def test_vector_matches_single_envs_and_next_step_autoreset():
    n, limit = 3, 4
    vec = retractbench.make_vec("Retraction-v0", num_envs=n, backend="xpbd", max_episode_steps=limit,
                                num_threads=2)
    assert vec.num_envs == n and vec.num_threads == 2
    assert vec.single_observation_space.shape == (12,)
    assert vec.observation_space.shape == (n, 12) and vec.action_space.shape == (n, 3)
    singles = [retractbench.make(backend="xpbd", max_episode_steps=limit) for _ in range(n)]

    obs, info = vec.reset(seed=7)
    assert obs.shape == (n, 12) and obs.dtype == np.float64
    for i, e in enumerate(singles):
        assert np.array_equal(obs[i], e.reset(seed=7 + i)[0])

    rng = np.random.default_rng(0)
    for t in range(limit):
        actions = rng.integers(0, 3, size=(n, 3))
        obs, rewards, term, trunc, info = vec.step(actions)
        assert rewards.shape == (n,) and term.dtype == np.bool_ and trunc.dtype == np.bool_
        for i, e in enumerate(singles):
            o, r, te, tr, _ = e.step(actions[i])
            assert np.array_equal(obs[i], o) and rewards[i] == r and term[i] == te and trunc[i] == tr
        assert not info["autoreset"].any()
    assert trunc.all() and not term.any()

    # Next step: every environment resets (actions ignored), reward 0, no termination flags,
    # the reset observation of each one's continued start stream.
    obs, rewards, term, trunc, info = vec.step(np.full((n, 3), 2))
    assert info["autoreset"].all()
    assert np.all(rewards == 0) and not term.any() and not trunc.any()
    assert np.all(info["steps"] == 0)
    for i, e in enumerate(singles):
        assert np.array_equal(obs[i], e.reset()[0])
    # And the episode after that steps normally again.
    obs, rewards, term, trunc, info = vec.step(np.zeros((n, 3), dtype=np.int64))
    assert not info["autoreset"].any() and np.all(info["steps"] == 1)


def test_vector_bad_arguments():
    with pytest.raises(ValueError, match="num_envs"):
        retractbench.make_vec(num_envs=0)
    with pytest.raises(ValueError, match="unknown backend"):
        retractbench.make_vec(num_envs=2, backend="physx")
    vec = retractbench.make_vec(num_envs=2, backend="xpbd", max_episode_steps=3)
    with pytest.raises(RuntimeError, match="reset"):
        vec.step(np.zeros((2, 3), dtype=np.int64))
    vec.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(2, 3\)"):
        vec.step(np.zeros((3,), dtype=np.int64))
    with pytest.raises(ValueError, match=r"actions\[1\]\[2\]"):
        vec.step(np.array([[0, 0, 0], [0, 0, 5]]))
    # A rejected step moved nothing: the next valid step is step 1.
    _, _, _, _, info = vec.step(np.zeros((2, 3), dtype=np.int64))
    assert np.all(info["steps"] == 1)


def test_vector_success_measures_exposure_in_worker_threads():
    # The expert's episode from (20, 0, 50) mm, recorded on a single environment, replayed on two
    # vector environments: same termination step and the same TE, rendered in the worker threads.
    single = retractbench.make(backend="xpbd")
    single.reset(options={"start_mm": [20, 0, 50]})
    actions = []
    while True:
        a = single.expert_action()
        actions.append(a)
        _, _, terminated, truncated, info = single.step(a)
        if terminated or truncated:
            break
    assert terminated and 0 < info["exposure"] <= 1
    vec = retractbench.make_vec(num_envs=2, backend="xpbd", num_threads=2)
    vec.reset(options={"start_mm": [[20, 0, 50], [20, 0, 50]]})
    for t, a in enumerate(actions):
        _, _, term, trunc, vinfo = vec.step(np.stack([a, a]))
        assert term.all() == (t == len(actions) - 1)
    assert term.all() and np.all(vinfo["exposure"] == info["exposure"]) and vinfo["success"].all()
    assert vinfo["_exposure"].all()
