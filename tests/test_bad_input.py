"""Bad input gets clear errors naming the agent; out-of-range values are clipped."""

import numpy as np
import pytest

import soccer_env


@pytest.fixture
def env():
    e = soccer_env.parallel_env(team_size=2, opponent="static")
    e.reset(seed=0)
    return e


def zeros(env):
    return {a: np.zeros(6) for a in env.agents}


def test_nan_action_names_agent(env):
    acts = zeros(env)
    acts["blue_1"] = np.array([0, np.nan, 0, 0, 0, 0])
    with pytest.raises(ValueError, match="blue_1.*not finite"):
        env.step(acts)


def test_wrong_shape_names_agent(env):
    acts = zeros(env)
    acts["blue_0"] = np.zeros(5)
    with pytest.raises(ValueError, match="blue_0.*shape"):
        env.step(acts)


def test_unknown_agent(env):
    acts = zeros(env)
    acts["red_3"] = np.zeros(6)
    with pytest.raises(KeyError, match="red_3"):
        env.step(acts)


def test_missing_agent(env):
    acts = zeros(env)
    del acts["blue_1"]
    with pytest.raises(KeyError, match="blue_1"):
        env.step(acts)


def test_step_after_end():
    env = soccer_env.parallel_env(team_size=1, duration=0.2, opponent="static")
    env.reset(seed=0)
    for _ in range(5):
        _, _, _, trunc, _ = env.step(zeros(env))
    assert all(trunc.values()) and env.agents == []
    with pytest.raises(RuntimeError, match="reset"):
        env.step({"blue_0": np.zeros(6)})


def test_out_of_range_is_clipped():
    def final(action):
        env = soccer_env.parallel_env(team_size=1, opponent="static")
        env.reset(seed=0)
        for _ in range(30):
            env.step({"blue_0": np.array(action, dtype=float)})
        return env.state()

    big = final([50.0, 25.0, 9.0, -3, -7, -1])
    assert np.array_equal(big, final([1.0, 1.0, 1.0, -1, -1, -1]))
    assert not np.array_equal(big, final([1.0, 0.5, 1.0, -1, -1, -1]))


def test_vector_env_errors():
    env = soccer_env.vector_env(num_fields=2, team_size=2)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros((2, 2, 6)))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros((2, 3, 6)))
    bad = np.zeros((2, 2, 6))
    bad[1, 1, 2] = np.inf
    with pytest.raises(ValueError, match="blue_1.*field 1"):
        env.step(bad)
