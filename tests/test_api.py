"""PettingZoo conformance, determinism and cached spaces."""

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

import soccer_env

CASES = {
    "1v1": dict(team_size=1),
    "3v3": dict(team_size=3),
    "5v5": dict(team_size=5),
    "selfplay_5v5": dict(team_size=5, controlled="both"),
    "asymmetric_2v4": dict(team_size=(2, 4)),
    "asymmetric_selfplay_3v1": dict(team_size=(3, 1), controlled="both"),
    "yellow_vs_random": dict(team_size=2, controlled="yellow", opponent="random"),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_parallel_api(name):
    env = soccer_env.parallel_env(**CASES[name])
    parallel_api_test(env, num_cycles=1000)


def test_parallel_api_with_episode_ends():
    env = soccer_env.parallel_env(team_size=2, duration=4.0, opponent="random")
    parallel_api_test(env, num_cycles=300)


def _trajectory(seed, steps=500, **options):
    env = soccer_env.parallel_env(**options)
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(123)
    out = []
    for _ in range(steps):
        if not env.agents:
            obs, _ = env.reset()
        acts = {a: rng.uniform(-1, 1, 6) for a in env.agents}
        obs, rew, term, trunc, info = env.step(acts)
        out.append(np.concatenate([obs[a] for a in sorted(obs)] + [env.state()]))
    return np.array(out)


def test_same_seed_same_trajectory():
    a = _trajectory(7, team_size=5, opponent="random")
    b = _trajectory(7, team_size=5, opponent="random")
    assert np.array_equal(a, b)
    c = _trajectory(8, team_size=5, opponent="random")
    assert not np.array_equal(a, c)


def test_same_seed_same_trajectory_chase_vector():
    def roll(seed):
        env = soccer_env.vector_env(num_fields=3, team_size=3, opponent="chase", duration=6.0)
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(5)
        seq = []
        for _ in range(500):  # crosses two autoresets
            obs, *_ = env.step(rng.uniform(-1, 1, (3, 3, 6)))
            seq.append(obs.copy())
        return np.array(seq)

    assert np.array_equal(roll(1), roll(1))


@pytest.mark.parametrize("opts", [dict(opponent="chase"), dict(opponent="static", action_level="role")])
def test_reset_with_a_seed_after_play_replays_a_fresh_env(opts):
    """Nothing of an earlier match leaks into a new one: reset(seed) after some play gives
    the trajectory of a fresh env (the last touch used to survive the reset)."""
    def roll(pre):
        env = soccer_env.vector_env(num_fields=4, team_size=3, **opts)
        act = (lambda r: r.integers(0, 8, (4, 3))) if env.action_layers else (lambda r: r.uniform(-1, 1, (4, 3, 6)))
        if pre:
            env.reset(seed=0)
            warm = np.random.default_rng(9)
            for _ in range(pre):
                env.step(act(warm))
        seq = [env.reset(seed=3)[0]]
        rng = np.random.default_rng(1)
        for _ in range(40):
            seq.append(env.step(act(rng))[0])
        return np.array(seq)

    assert np.array_equal(roll(0), roll(37))


def test_spaces_are_cached_and_contain_observations():
    env = soccer_env.parallel_env(team_size=3, controlled="both")
    obs, _ = env.reset(seed=0)
    for a in env.possible_agents:
        assert env.observation_space(a) is env.observation_space(a)
        assert env.action_space(a) is env.action_space(a)
        assert env.observation_space(a).contains(obs[a])
    assert env.state_space.contains(env.state())


def test_factory_rejects_unknown_options():
    with pytest.raises(TypeError, match="unknown option"):
        soccer_env.parallel_env(team_sise=3)
    with pytest.raises(ValueError, match="team_size"):
        soccer_env.parallel_env(team_size=6)
    with pytest.raises(ValueError, match="controlled"):
        soccer_env.parallel_env(controlled="red")
    with pytest.raises(ValueError, match="multiple"):
        soccer_env.parallel_env(control_period=0.041)
    with pytest.raises(ValueError, match="unknown team"):
        soccer_env.parallel_env(opponent="brazil")


def test_legacy_and_custom_fields():
    env = soccer_env.parallel_env(team_size=2, field="legacy")
    assert env.config.field.length == 18.0
    env.reset(seed=0)
    env = soccer_env.parallel_env(team_size=2, field={"length": 12.0, "width": 8.0, "penalty_area_width": 4.0,
                                                      "goal_area_width": 2.5})
    obs, _ = env.reset(seed=0)
    assert env.observation_space("blue_0").contains(obs["blue_0"])


def test_api_doc_tables_are_current():
    from soccer_env.docs import API_DOC, render

    text = API_DOC.read_text()
    assert render(text) == text, "docs/api.md tables are stale: run python -m soccer_env.docs --write"
