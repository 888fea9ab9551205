"""Reward is the weighted sum of its logged terms; terms mean what they say."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import soccer_env
from soccer_env.scenario import place

WEIGHTS = {"goal": 1.0, "ball_progress": 0.5, "approach": 0.2, "possession": 0.1, "violation": 0.3}


def test_reward_is_sum_of_weighted_terms():
    env = soccer_env.vector_env(num_fields=3, team_size=2, controlled="both", reward=WEIGHTS)
    env.reset(seed=0)
    rng = np.random.default_rng(1)
    seen = set()
    for _ in range(300):
        _, rew, _, _, info = env.step(rng.uniform(-1, 1, (3, 4, 6)))
        terms = info["reward_terms"]
        assert set(terms) == set(WEIGHTS)
        total = sum(WEIGHTS[k] * v for k, v in terms.items())
        np.testing.assert_allclose(rew, total, rtol=1e-5, atol=1e-6)
        seen |= {k for k, v in terms.items() if np.any(v != 0)}
    assert {"ball_progress", "approach", "possession"} <= seen


def test_ball_progress_is_zero_sum_between_teams():
    env = soccer_env.vector_env(num_fields=1, team_size=1, controlled="both", reward={"ball_progress": 1.0})
    env.reset(seed=0)
    place(env, ball=(0.0, 3.0), ball_vel=(2.0, 0.0), robots={"blue_0": (-5, -5, 0), "yellow_0": (5, -5, 0)})
    _, rew, _, _, info = env.step(np.zeros((1, 2, 6)))
    prog = info["reward_terms"]["ball_progress"][0]
    assert prog[0] > 0.05 and prog[1] == -prog[0]


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(allow_nan=False, allow_infinity=False, width=32), min_size=6, max_size=6))
def test_any_finite_action_keeps_observations_in_space(action):
    env = soccer_env.parallel_env(team_size=1, opponent="random")
    obs, _ = env.reset(seed=0)
    for _ in range(5):
        obs, *_ = env.step({"blue_0": np.array(action)})
    assert env.observation_space("blue_0").contains(obs["blue_0"])
