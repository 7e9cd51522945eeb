"""The gymnasium Env contract of retractbench.make: types, shapes, dtypes, spaces, seeding,
terminated vs truncated, rendering, bad arguments, checkpoints."""

import copy
import pickle

import numpy as np
import pytest

import retractbench

DOWN = [0, 0, 1]


@pytest.fixture(scope="module")
def env():
    e = retractbench.make("Retraction-v0", backend="xpbd")
    yield e
    e.close()


def test_spaces(env):
    assert env.observation_space.shape == (12,)
    assert env.observation_space.dtype == np.float64
    assert env.action_space.shape == (3,)
    assert list(env.action_space.nvec) == [3, 3, 3]
    a = env.action_space.sample()
    assert env.action_space.contains(a)
    assert not env.action_space.contains(np.array([0, 3, 0]))
    assert not env.action_space.contains(np.array([0, 0]))
    assert env.observation_space.contains(env.observation_space.sample())


def test_reset_types_and_seeding(env):
    obs, info = env.reset(seed=3)
    assert isinstance(obs, np.ndarray) and obs.shape == (12,) and obs.dtype == np.float64
    assert env.observation_space.contains(obs)
    assert isinstance(info, dict) and info["steps"] == 0 and info["grasped"] is False
    again, _ = env.reset(seed=3)
    assert np.array_equal(obs, again)
    other, _ = env.reset(seed=4)
    assert not np.array_equal(obs, other)
    # Without a seed the stream continues: two unseeded resets differ, and replay from the seed.
    env.reset(seed=3)
    a, _ = env.reset()
    b, _ = env.reset()
    env.reset(seed=3)
    assert np.array_equal(env.reset()[0], a)
    assert not np.array_equal(a, b)
    # q and p_T are constant; the start lies in the training box (cm).
    assert np.allclose(obs[3:6], [1.5, 0, 2.6]) and np.allclose(obs[6:9], [-2.0, 0, 6.5])
    assert -3.0 <= obs[0] <= 5.0 and -3.0 <= obs[1] <= 3.0 and 4.5 <= obs[2] <= 6.0


def test_reset_start_option(env):
    obs, _ = env.reset(options={"start_mm": [20, 0, 50]})
    assert np.allclose(obs[0:3], [2.0, 0.0, 5.0])
    with pytest.raises(ValueError, match="start"):
        env.reset(options={"start_mm": [0, 0, 0]})  # the kidney's centre
    with pytest.raises(ValueError, match="start_mm"):
        env.reset(options={"start_mm": [1, 2]})
    with pytest.raises(ValueError, match="options"):
        env.reset(options={"begin": [1, 2, 3]})


def test_step_types_and_truncation():
    env = retractbench.make("Retraction-v0", backend="xpbd", max_episode_steps=5)
    env.reset(seed=0)
    for t in range(5):
        obs, reward, terminated, truncated, info = env.step(np.array([0, 0, 0]))
        assert obs.dtype == np.float64 and obs.shape == (12,)
        assert type(reward) is float and type(terminated) is bool and type(truncated) is bool
        assert -1.0 < reward < -0.5  # not grasped: eq. 2's approach branch
        assert terminated is False
        assert truncated is (t == 4)
        assert info["steps"] == t + 1
    with pytest.raises(RuntimeError, match="reset"):
        env.step([0, 0, 0])


def _expert_episode(env):
    env.reset(options={"start_mm": [20, 0, 50]})
    steps = 0
    while True:
        obs, reward, terminated, truncated, info = env.step(env.expert_action())
        steps += 1
        if terminated or truncated:
            return reward, terminated, truncated, info, steps
        assert "exposure" not in info  # not measured before success


def test_termination_on_success_with_exposure(env):
    reward, terminated, truncated, info, steps = _expert_episode(env)
    assert terminated and not truncated
    assert info["success"] and info["grasped_now"] is False
    assert type(info["exposure"]) is float and 0.0 < info["exposure"] <= 1.0
    assert info["tear"] in (True, False) and info["max_strain"] > 0
    assert -0.5 < reward <= 0  # grasped branch of eq. 2
    assert steps < 500


def test_exposure_only_when_measured(env):
    _, info = env.reset(seed=1)
    assert "exposure" not in info
    _, _, _, _, info = env.step([0, 0, 0])
    assert "exposure" not in info and not info["success"]
    # Without the renderer a success has no exposure either (no NaN placeholder).
    _, terminated, _, info, _ = _expert_episode(retractbench.make(backend="xpbd", measure_exposure=False))
    assert terminated and info["success"] and "exposure" not in info


def test_render(env):
    env.reset(options={"start_mm": [20, 0, 50]})
    img = env.render()
    assert img.shape == (256, 256, 3) and img.dtype == np.uint8
    assert img.std() > 10  # a scene, not a blank buffer


def test_bad_arguments():
    with pytest.raises(ValueError, match="unknown backend 'mujoco'"):
        retractbench.make("Retraction-v0", backend="mujoco")
    with pytest.raises(ValueError, match="unknown environment id"):
        retractbench.make("Retraction-v1")
    with pytest.raises(ValueError, match="max_episode_steps"):
        retractbench.make(backend="xpbd", max_episode_steps=0)
    env = retractbench.make(backend="xpbd")
    with pytest.raises(RuntimeError, match="before reset"):
        env.step([0, 0, 0])
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(3,\).*got shape \(2,\)"):
        env.step([0, 0])
    with pytest.raises(ValueError, match=r"shape \(3,\).*got shape \(1, 3\)"):
        env.step([[0, 0, 0]])
    with pytest.raises(ValueError, match=r"\{0, 1, 2\}"):
        env.step([0, 3, 0])
    with pytest.raises(ValueError, match=r"\{0, 1, 2\}"):
        env.step([-1, 0, 0])
    with pytest.raises(ValueError, match="integers"):
        env.step([0.5, 0, 0])
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=-1)
    with pytest.raises(ValueError, match="render_mode"):
        retractbench.make(backend="xpbd", render_mode="human")


def _grasped_env():
    env = retractbench.make(backend="xpbd")
    env.reset(options={"start_mm": [-15, 0, 50]})
    while True:
        _, _, _, _, info = env.step(DOWN)
        if info["grasped"]:
            break
    for _ in range(5):
        env.step([2, 0, 2])
    return env


def _rollout(env, n):
    out = []
    for _ in range(n):
        obs, reward, terminated, truncated, info = env.step([1, 0, 2])
        out.append((obs.tobytes(), reward, terminated, truncated, info["max_strain"]))
        if terminated or truncated:
            break
    return out


def test_pickle_and_state_resume_bit_for_bit():
    env = _grasped_env()
    state = env.get_state()
    blob = pickle.dumps(env)
    clone = pickle.loads(blob)
    deep = copy.deepcopy(env)
    expected = _rollout(env, 20)
    assert _rollout(clone, 20) == expected
    assert _rollout(deep, 20) == expected
    # set_state on another environment of the same options, after it did something else.
    other = retractbench.make(backend="xpbd")
    other.reset(seed=9)
    other.step([0, 0, 0])
    other.set_state(state)
    assert _rollout(other, 20) == expected
    # The start sampler's stream is part of the state.
    env.reset(seed=5)
    s = env.get_state()
    after = env.reset()[0]
    other.set_state(s)
    assert np.array_equal(other.reset()[0], after)


def test_set_state_refuses_other_options_and_garbage():
    env = retractbench.make(backend="xpbd", max_episode_steps=10)
    env.reset(seed=0)
    other = retractbench.make(backend="xpbd")
    with pytest.raises(ValueError, match="other options"):
        other.set_state(env.get_state())
    with pytest.raises(ValueError, match="get_state"):
        other.set_state("{}")


def test_simbody_runs():
    env = retractbench.make(backend="simbody", max_episode_steps=3)
    obs, _ = env.reset(seed=0)
    for _ in range(3):
        obs, _, terminated, truncated, _ = env.step([0, 0, 1])
    assert truncated and not terminated and env.observation_space.contains(obs)
