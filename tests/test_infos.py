"""Numeric infos (fixed keys, numpy arrays of fixed shape and dtype) and dict observations
of the PettingZoo and single-robot front ends."""

import numpy as np
import pytest
import torch

import soccer_env
from soccer_env.infos import EVENT_KEYS, INFO_KEYS, REWARD_KEYS, REWARD_TERMS
from soccer_env.single import SingleRobotEnv

WEIGHTS = {"goal": 1.0, "ball_progress": 0.5, "approach": 0.2, "possession": 0.1, "violation": 0.3}
CASES = [dict(team_size=2, opponent="chase"),
         dict(team_size=2, opponent="chase", reward={"ball_progress": 0.5}),
         dict(team_size=2, action_level="role", role_period=3, opponent="chase"),
         dict(team_size=(2, 3), controlled="both", reward=WEIGHTS),
         dict(team_size=2, controlled="both", action_level="role", role_auto=True, role_period=2)]


def _layout(info: dict) -> dict:
    return {k: (type(v), v.dtype, v.shape) for k, v in info.items()}


def _expected(role: bool, k: int | None = None) -> dict:
    out = {}
    for key in INFO_KEYS:
        if key.name == "action_mask":
            if role:
                out[key.name] = (np.ndarray, np.dtype(key.dtype), (k,))
            continue
        shape = {"()": (), "(2,)": (2,)}[key.shape]  # () are numpy scalars, the others arrays
        out[key.name] = (np.ndarray if shape else np.dtype(key.dtype).type, np.dtype(key.dtype), shape)
    return out


def _random_actions(env, rng):
    out = {}
    for a in env.agents:
        space = env.action_space(a)
        out[a] = int(rng.integers(space.n)) if hasattr(space, "n") else rng.uniform(-1, 1, 6).astype(np.float32)
    return out


@pytest.mark.parametrize("kwargs", CASES)
def test_numeric_infos_have_fixed_keys_dtypes_and_shapes_and_match_the_rich_form(kwargs):
    numeric = soccer_env.parallel_env(duration=2.0, **kwargs)
    rich = soccer_env.parallel_env(duration=2.0, info_format="rich", **kwargs)
    role = kwargs.get("action_level") == "role"
    k = numeric.action_space(numeric.possible_agents[0]).n if role else None
    want = _expected(role, k)
    _, infos = numeric.reset(seed=3)
    _, rinfos = rich.reset(seed=3)
    rng = np.random.default_rng(0)
    steps, seen = 0, set()
    while True:
        for a in numeric.possible_agents:
            info, r = infos[a], rinfos[a]
            assert _layout(info) == want, a
            for v in info.values():
                assert torch.as_tensor(v).shape == v.shape
            assert info["score"].tolist() == r["score"] and float(info["clock"]) == r["clock"]
            assert soccer_env.PHASES[int(info["phase"])] == r["phase"]
            events = {key: [0, 0] for key in EVENT_KEYS}
            for e in r["events"]:
                events["event_" + e["event"]][("blue", "yellow").index(e["team"])] = e["count"]
            assert {key: info[key].tolist() for key in EVENT_KEYS} == events
            for term, key in zip(REWARD_TERMS, REWARD_KEYS):
                assert float(info[key]) == r["reward_terms"].get(term, 0.0)
            seen |= {key for key in (*EVENT_KEYS, *REWARD_KEYS) if np.any(info[key])}
            if role:
                np.testing.assert_array_equal(info["action_mask"], r["action_mask"])
        if not numeric.agents:
            break
        acts = _random_actions(numeric, rng)
        _, rew, term, trunc, infos = numeric.step(acts)
        _, rrew, rterm, rtrunc, rinfos = rich.step(acts)
        assert rew == rrew and term == rterm and trunc == rtrunc
        steps += 1
    assert steps > 5 and "event_kickoff" in seen
    if "reward" in kwargs:
        assert any(key in seen for key in REWARD_KEYS[1:])  # a shaping term was reported


def test_numeric_single_robot_infos_match_the_rich_form():
    for kwargs in (dict(team_size=2, teammates="chase", opponent="chase", reward=WEIGHTS),
                   dict(team_size=3, opponent="chase", action_level="role", role_period=2, role_auto=True)):
        numeric = SingleRobotEnv(duration=1.5, **kwargs)
        rich = SingleRobotEnv(duration=1.5, info_format="rich", **kwargs)
        role = numeric.role_level
        want = _expected(role, numeric.action_space.n if role else None)
        (_, info), (_, r) = numeric.reset(seed=1), rich.reset(seed=1)
        done = False
        while True:
            assert _layout(info) == want
            assert info["score"].tolist() == r["score"] and float(info["clock"]) == r["clock"]
            assert soccer_env.PHASES[int(info["phase"])] == r["phase"]
            assert {e: info["event_" + e].tolist() for e in soccer_env.EVENTS} == r["events"]
            assert {t: float(info["reward_" + t]) for t in REWARD_TERMS} == \
                {t: r["reward_terms"].get(t, 0.0) for t in REWARD_TERMS}
            for v in info.values():
                torch.as_tensor(v)
            if role:
                np.testing.assert_array_equal(info["action_mask"], r["action_mask"])
            if done:
                break
            act = numeric.action_space.sample()
            _, rew, term, trunc, info = numeric.step(act)
            _, rrew, *_, r = rich.step(act)
            assert rew == rrew
            done = term or trunc


def test_info_format_and_observation_format_are_checked():
    with pytest.raises(ValueError, match="info_format"):
        soccer_env.parallel_env(info_format="dict")
    with pytest.raises(ValueError, match="observation_format"):
        soccer_env.parallel_env(action_level="role", observation_format="tuple")
    with pytest.raises(ValueError, match="needs action_level='role'"):
        soccer_env.parallel_env(observation_format="dict")
    with pytest.raises(ValueError, match="needs action_level='role'"):
        SingleRobotEnv(observation_format="dict")
    with pytest.raises(ValueError, match="info_format"):
        SingleRobotEnv(info_format="flat")


@pytest.mark.parametrize("kwargs", [dict(team_size=2), dict(team_size=(1, 2), controlled="both", role_auto=True)])
def test_dict_observations_hold_the_vector_and_the_info_mask(kwargs):
    env = soccer_env.parallel_env(action_level="role", observation_format="dict", duration=1.0, opponent="chase",
                                  **kwargs)
    box = soccer_env.parallel_env(action_level="role", duration=1.0, opponent="chase", **kwargs)
    for a in env.possible_agents:
        space = env.observation_space(a)
        assert space is env.observation_space(a) and set(space.spaces) == {"observation", "action_mask"}
        assert space["observation"] == box.observation_space(a)
        assert space["action_mask"].dtype == np.int8 and space["action_mask"].shape == (env.action_space(a).n,)
    obs, infos = env.reset(seed=2)
    bobs, _ = box.reset(seed=2)
    rng = np.random.default_rng(1)
    while True:
        for a in env.possible_agents:
            assert set(obs[a]) == {"observation", "action_mask"}
            assert env.observation_space(a).contains(obs[a])
            np.testing.assert_array_equal(obs[a]["observation"], bobs[a])
            np.testing.assert_array_equal(obs[a]["action_mask"], infos[a]["action_mask"])
            assert obs[a]["action_mask"].dtype == np.int8
        if not env.agents:
            break
        acts = _random_actions(env, rng)
        obs, _, _, _, infos = env.step(acts)
        bobs, *_ = box.step(acts)


def test_parallel_api_test_passes_with_dict_observations_and_numeric_infos():
    from pettingzoo.test import parallel_api_test

    parallel_api_test(soccer_env.parallel_env(team_size=2, action_level="role", observation_format="dict",
                                              duration=1.0, opponent="static"), num_cycles=30)
    parallel_api_test(soccer_env.parallel_env(team_size=2, duration=0.6, opponent="chase"), num_cycles=30)
    parallel_api_test(soccer_env.parallel_env(team_size=1, info_format="rich", duration=0.4), num_cycles=20)


def test_single_robot_env_dict_observations_pass_the_checkers():
    import warnings

    from gymnasium.utils.env_checker import check_env

    env = SingleRobotEnv(team_size=2, action_level="role", observation_format="dict", duration=0.6)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*render modes.*")
        check_env(env)
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs) and set(obs) == {"observation", "action_mask"}
    np.testing.assert_array_equal(obs["action_mask"], info["action_mask"])
    np.testing.assert_array_equal(obs["action_mask"], env.action_masks().astype(np.int8))
    obs, _, _, _, info = env.step(int(np.flatnonzero(info["action_mask"])[0]))
    np.testing.assert_array_equal(obs["action_mask"], info["action_mask"])


def test_dict_observations_under_the_radio_section():
    """The radio columns are in the dict observation's vector (its space's bounds too)."""
    plain = soccer_env.parallel_env(team_size=2, action_level="role", observation_format="dict")
    env = soccer_env.parallel_env(team_size=2, action_level="role", observation_format="dict",
                                  radio={"quality": 0.5, "latency": 0.04})
    obs, infos = env.reset(seed=0)
    for _ in range(5):
        for a in env.possible_agents:
            assert env.observation_space(a).contains(obs[a])
            np.testing.assert_array_equal(obs[a]["action_mask"], infos[a]["action_mask"])
        obs, _, _, _, infos = env.step({a: int(np.flatnonzero(infos[a]["action_mask"])[0]) for a in env.agents})
    extra = env.observation_space("blue_0")["observation"].shape[0] - plain.observation_space("blue_0")["observation"].shape[0]
    assert extra == 9                                                   # one teammate's packet
