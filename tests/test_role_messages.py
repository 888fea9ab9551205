"""Learned messages at the role level: MultiDiscrete([K] + [L] * k) actions over the team radio."""

import dataclasses
import pathlib

import gymnasium
import numpy as np
import pytest
import torch

import soccer_env
from agents.learned import LearnedTeam, load_meta
from soccer_env.evaluation import random_actions
from soccer_env.match import play_match
from soccer_env.single import SingleRobotEnv
from soccer_env.vector import SoccerVectorEnv
from training import train as tr
from training.vec_env import SoccerSB3VecEnv

torch.set_num_threads(1)
CLEAN = {"message_dims": 2, "quality": 1.0, "latency": 0.0, "period": 0.0}
"""A radio that delivers every packet at once: the observed message is the one sent."""


def _msg_columns(env, team=0):
    """{(slot k, value j): column} of the ``msg{k}_m{j}`` observation columns."""
    names = env._obs_names[team]
    return {(int(n[3:n.index("_")]), int(n.split("_m")[1])): i for i, n in enumerate(names)
            if n.startswith("msg") and "_m" in n}


def test_role_level_action_space_is_multidiscrete():
    env = SoccerVectorEnv(num_fields=2, team_size=2, opponent="chase", action_level="role", radio={"message_dims": 2})
    assert env.single_action_space == gymnasium.spaces.MultiDiscrete([8, 3, 3])
    assert env.layer_action_space == gymnasium.spaces.Discrete(8)
    assert env.message_dims == 2 and env.message_levels == 3
    env = SoccerVectorEnv(num_fields=1, team_size=2, opponent="chase", action_level="role", role_auto=True,
                          radio={"message_dims": 3, "message_levels": 5})
    assert env.single_action_space == gymnasium.spaces.MultiDiscrete([9, 5, 5, 5])
    obs, info = env.reset(seed=0)
    assert info["action_mask"].shape == (1, 2, 9) and env.action_masks().shape == (1, 2, 9)
    # without messages nothing changes
    plain = SoccerVectorEnv(num_fields=1, team_size=2, opponent="chase", action_level="role", radio={})
    assert plain.single_action_space == gymnasium.spaces.Discrete(8) and plain.message_dims == 0


def test_the_space_samples_against_the_role_mask_alone():
    space = SoccerVectorEnv(num_fields=1, team_size=1, opponent="static", action_level="role",
                            radio={"message_dims": 2, "message_levels": 4}).single_action_space
    assert isinstance(space, gymnasium.spaces.MultiDiscrete)
    space.seed(0)
    mask = np.zeros(8, dtype=np.int8)
    mask[3] = 1
    draws = np.array([space.sample(mask=mask) for _ in range(50)])
    assert (draws[:, 0] == 3).all() and set(draws[:, 1:].ravel()) == {0, 1, 2, 3}
    assert space.contains(space.sample(mask=(mask, np.ones(4, np.int8), np.ones(4, np.int8))))
    with pytest.raises(ValueError, match="mask of"):
        space.sample(mask=np.ones(9, dtype=np.int8))


def test_metadata_from_before_message_levels_reads_the_default():
    from agents.learned import PolicyMeta

    meta = PolicyMeta(algo="maskable_ppo", action_level="role", team_size=(2, 2), role_period=5, obs_dim=3,
                      obs_features=("a", "b", "c"), control_period=0.04,
                      radio={"period": 0.1, "quality": 1.0, "latency": 0.0, "message_dims": 2, "max_age": 10.0})
    data = dataclasses.asdict(meta)
    again = PolicyMeta.from_dict(data)
    assert again.radio["message_levels"] == 3 and again.message_levels == 3 and again.message_dims == 2


def test_teammates_observe_the_mapped_levels():
    env = SoccerVectorEnv(num_fields=2, team_size=3, opponent="chase", action_level="role",
                          radio=dict(CLEAN, message_levels=5))
    env.reset(seed=0)
    cols = _msg_columns(env)
    a = np.zeros((2, 3, 3), dtype=np.int64)
    a[..., 1:] = [[0, 1], [2, 3], [4, 0]]  # robot i sends levels a[:, i, 1:]
    obs, *_ = env.step(a)
    values = -1.0 + 2.0 * a[0, :, 1:] / 4  # L = 5: levels 0..4 -> -1, -0.5, 0, 0.5, 1
    assert np.allclose(env.senses[0].message[0], values)
    mates = env.observer.mates[0] - env.observer.members[0][0]  # (n, n - 1) teammate of each slot
    for i in range(3):
        for k in range(2):
            got = [obs[0, i, cols[(k, j)]] for j in range(2)]
            assert np.allclose(got, values[mates[i, k]]), (i, k)
    assert sorted(set(np.round(obs[0][:, list(cols.values())].ravel(), 3))) == [-1.0, -0.5, 0.0, 0.5, 1.0]


def test_bad_actions_name_the_agent_and_field():
    env = SoccerVectorEnv(num_fields=2, team_size=2, opponent="chase", action_level="role", radio={"message_dims": 2})
    env.reset(seed=0)
    good = np.zeros((2, 2, 3), dtype=np.int64)
    env.step(good)
    bad = good.copy()
    bad[1, 1, 2] = 3
    with pytest.raises(ValueError, match=r"message level 1 of agent 'blue_1' on field 1 must be in \[0, 3\)"):
        env.step(bad)
    bad = good.copy()
    bad[0, 1, 1] = -1
    with pytest.raises(ValueError, match=r"message level 0 of agent 'blue_1' on field 0"):
        env.step(bad)
    bad = good.astype(np.float64)
    bad[1, 0, 1] = 0.5
    with pytest.raises(ValueError, match=r"message level 0 of agent 'blue_0' on field 1 is not an integer"):
        env.step(bad)
    bad = good.copy()
    bad[0, 0, 0] = 8
    with pytest.raises(ValueError, match=r"role action of agent 'blue_0' on field 0 must be in \[0, 8\)"):
        env.step(bad)
    with pytest.raises(ValueError, match=r"1 \+ radio.message_dims"):
        env.step(np.zeros((2, 2), dtype=np.int64))


def test_random_actions_are_valid_multidiscrete_actions():
    env = SoccerVectorEnv(num_fields=3, team_size=2, opponent="chase", action_level="role", role_auto=True,
                          radio={"message_dims": 2, "message_levels": 4})
    env.reset(seed=0)
    draw = random_actions(env, seed=1)
    for _ in range(5):
        mask = env.action_masks()
        a = draw()
        assert a.shape == (3, 2, 3) and np.issubdtype(a.dtype, np.integer)
        assert np.take_along_axis(mask, a[..., :1], axis=-1).all()
        assert ((a[..., 1:] >= 0) & (a[..., 1:] < 4)).all()
        env.step(a)


def test_sb3_masks_cover_the_multidiscrete_space():
    venv = SoccerSB3VecEnv(num_fields=2, team_size=2, opponent="chase", action_level="role",
                           radio={"message_dims": 2, "message_levels": 3})
    venv.reset()
    assert venv.action_space == gymnasium.spaces.MultiDiscrete([8, 3, 3])
    masks = venv.action_masks()
    assert masks.shape == (4, 8 + 2 * 3) and masks.dtype == bool
    assert (masks[:, :8] == venv.venv.action_masks().reshape(4, 8)).all() and masks[:, 8:].all()
    assert len(venv.env_method("action_masks")) == 4
    obs, rew, done, infos = venv.step(np.array([venv.action_space.sample() for _ in range(4)]))
    assert obs.shape[0] == 4
    with pytest.raises(ValueError, match=r"\(num_envs, 1 \+ message_dims\)"):
        venv.step(np.zeros(4, dtype=np.int64))


def test_pettingzoo_api_at_the_role_level_with_messages():
    from pettingzoo.test import parallel_api_test

    env = soccer_env.parallel_env(team_size=2, opponent="chase", action_level="role", duration=2.0,
                                  radio={"message_dims": 2})
    assert env.action_space("blue_0") == gymnasium.spaces.MultiDiscrete([8, 3, 3])
    parallel_api_test(env, num_cycles=30)
    obs, infos = env.reset(seed=0)
    assert infos["blue_0"]["action_mask"].shape == (8,)
    with pytest.raises(ValueError, match=r"action of agent 'blue_0' must have shape \(3,\)"):
        env.step({"blue_0": 1, "blue_1": 1})
    with pytest.raises(ValueError, match=r"message level 1 of agent 'blue_1'"):
        env.step({"blue_0": np.array([1, 0, 0]), "blue_1": np.array([1, 0, 3])})
    d = soccer_env.parallel_env(team_size=2, opponent="chase", action_level="role", radio={"message_dims": 1},
                                observation_format="dict")
    obs, _ = d.reset(seed=0)
    assert obs["blue_0"]["action_mask"].shape == (8,)
    assert d.observation_space("blue_0")["action_mask"].shape == (8,)


def test_single_robot_env_sends_the_learner_message():
    env = SingleRobotEnv(team_size=2, teammates="chase", opponent="chase", action_level="role", radio=CLEAN)
    assert env.action_space == gymnasium.spaces.MultiDiscrete([8, 3, 3])
    assert env.action_masks().shape == (14,)
    obs, info = env.reset(seed=0)
    assert info["action_mask"].shape == (8,)
    obs, *_ = env.step(np.array([1, 2, 0]))
    cols = _msg_columns(env.vec)
    mate = env.vec.observer.team(0)[0, 0]  # robot 0 sees the learner (robot 1)
    assert np.allclose([mate[cols[(0, 0)]], mate[cols[(0, 1)]]], [1.0, -1.0])
    assert np.allclose(env.vec.senses[0].message[0, 0], 0.0)  # the scripted teammate sends zeros
    with pytest.raises(ValueError, match="message level 0 of 'blue_1'"):
        env.step(np.array([1, 3, 0]))


def test_layers_without_a_discrete_space_refuse_messages(monkeypatch):
    import soccer_env.teams as teams

    class _BoxLayer:
        period = 1
        action_space = gymnasium.spaces.Box(-1, 1, (2,))

        def reset(self, *a): ...
        def check(self, actions, agents): return actions
        def decide(self, actions): ...
        def act(self, view): return np.zeros((view.num_fields, view.n, 6))
        def action_mask(self, view): return None

    monkeypatch.setattr(teams, "_LAYERS", dict(teams._LAYERS))
    teams.register_action_layer("boxy", lambda cfg: _BoxLayer())
    with pytest.raises(ValueError, match=r"radio.message_dims=1 needs the motion level or an action layer with a "
                                         r"Discrete action space"):
        SoccerVectorEnv(num_fields=1, team_size=1, opponent="static", action_level="boxy", radio={"message_dims": 1})


FLAGS = ["--num-fields", "2", "--n-steps", "16", "--batch-size", "32", "--n-epochs", "1", "--net-arch", "16",
         "--eval-every", "0", "--eval-matches", "2", "--eval-duration", "1", "--raw-bench-seconds", "0.1",
         "--eval-reference", "none", "--no-progress"]


def _train(argv):
    cfg, overrides, args = tr.parse_args(argv)
    summary = tr.train(cfg, overrides=overrides)
    return pathlib.Path(summary["run"]), summary


@pytest.fixture(scope="module")
def role_run(tmp_path_factory):
    """MaskablePPO at the role level (role_auto, auto_prior) with 2 message values, tiny."""
    base = tmp_path_factory.mktemp("role_msg_runs")
    return _train(["--config", "role_vs_chase", "--runs-dir", str(base), "--name", "rolemsg", "--team-size", "2",
                   "--total-steps", "64", "--env", "duration=2", "--env", "radio.quality=0.5",
                   "--env", "radio.message_dims=2"] + FLAGS)


def test_maskable_ppo_trains_with_messages_and_the_learned_team_sends_them(role_run):
    run, summary = role_run
    assert summary["action_level"] == "role" and summary["steps"] >= 64
    meta = load_meta(run / "model.zip")
    assert meta.message_dims == 2 and meta.message_levels == 3
    team = LearnedTeam(run / "model.zip")
    assert team.model.action_space == gymnasium.spaces.MultiDiscrete([9, 3, 3])
    sent, heard = [], []

    def on_step(env):
        sent.append(env.senses[0].message.copy())
        obs = env.observer.team(0)
        cols = _msg_columns(env)
        heard.append(obs[:, 0, [cols[(0, 0)], cols[(0, 1)]]].copy())  # robot 0 hears robot 1

    with pytest.warns(UserWarning, match="other radio parameters than trained"):  # a clean radio here
        r = play_match(team, "chase", team_size=2, duration=1.0, fields=2, seed=0, on_step=on_step, radio=CLEAN)
    assert r.goals.shape == (2, 2)
    sent, heard = np.array(sent), np.array(heard)
    assert set(np.round(sent.ravel(), 6)) <= {-1.0, 0.0, 1.0}
    assert np.allclose(sent[-1], team._message)  # the env broadcast what the team chose
    assert np.allclose(heard, sent[:, :, 1])     # and robot 0 heard robot 1's every step
    assert team.layer.decisions.sum() > 0
    # as the uncontrolled team of a role-level env with messages it plays too
    env = SoccerVectorEnv(num_fields=1, team_size=2, opponent=team, action_level="role", duration=0.4,
                          radio={"message_dims": 2, "quality": 0.5})
    env.reset(seed=0)
    draw = random_actions(env, seed=0)
    for _ in range(3):
        env.step(draw())
    assert np.allclose(env.senses[1].message[0], team._message[0])


@pytest.mark.expensive
def test_the_documented_train_command_runs(tmp_path):
    """The brief's command: 4096 steps on 4 fields with evaluation (~25 s)."""
    run, summary = _train(["--config", "role_vs_chase", "--num-fields", "4", "--n-steps", "64", "--batch-size", "256",
                           "--total-steps", "4096", "--eval-matches", "2", "--eval-duration", "10",
                           "--env", "radio.quality=0.5", "--env", "radio.message_dims=2",
                           "--runs-dir", str(tmp_path), "--no-progress"])
    team = LearnedTeam(run / "model.zip")
    r = play_match(team, "chase", team_size=3, duration=1.0, seed=0, radio={"message_dims": 2, "quality": 0.5})
    assert r.goals.shape == (1, 2)
