"""Training and learned teams under the sensing and radio sections (partial observability)."""

import json
import pathlib
import warnings

import numpy as np
import pytest
import torch

from agents.learned import SHIPPED, LearnedTeam, PolicyMeta, load_meta
from soccer_env.match import play_match
from soccer_env.single import SingleRobotEnv
from training import train as tr
from training.vec_env import SoccerSB3VecEnv

torch.set_num_threads(1)
FLAGS = ["--num-fields", "2", "--n-steps", "16", "--batch-size", "32", "--n-epochs", "1", "--net-arch", "16",
         "--eval-every", "0", "--eval-matches", "2", "--eval-duration", "1", "--raw-bench-seconds", "0.1",
         "--no-progress"]
SENSED = {"fov": 120, "quality": 0.5}


def _train(argv):
    """`soccer-env train` on a command line; returns the run directory."""
    cfg, overrides, args = tr.parse_args(argv + FLAGS)
    summary = tr.train(cfg, overrides=overrides)
    return pathlib.Path(summary["run"]), summary


@pytest.fixture(scope="module")
def motion(tmp_path_factory):
    """Motion level 2v2 vs chase under sensing fov 120, radio quality 0.5 and a learned
    message of 2 values (both teams' sections; no reference evaluation, to stay small)."""
    base = tmp_path_factory.mktemp("sensing_runs")
    return _train(["--config", "motion_smoke", "--runs-dir", str(base), "--name", "motion", "--team-size", "2",
                   "--total-steps", "128", "--opponent", "chase", "--eval-reference", "none",
                   "--env", "duration=2", "--env", "sensing.fov=120", "--env", "radio.quality=0.5",
                   "--env", "radio.message_dims=2"])


def test_motion_run_under_sensing_radio_and_messages_records_the_sections(motion):
    run, summary = motion
    assert summary["steps"] == 128 and summary["action_level"] == "motion"
    meta = load_meta(run / "model.zip")
    assert meta.sensing["fov"] == 120.0 and meta.sensing["range"] == "inf"
    assert meta.radio["quality"] == 0.5 and meta.radio["message_dims"] == 2 and meta.message_dims == 2
    assert meta.opponent_sensing == meta.sensing and meta.opponent_radio == meta.radio  # both teams' section
    assert "age_ball" in meta.obs_features and "msg0_m1" in meta.obs_features
    assert json.loads((run / "model.json").read_text())["sensing"]["fov"] == 120.0
    team = LearnedTeam(run / "model.zip")
    assert team.model.action_space.shape == (8,)
    ev = [line.split(",") for line in (run / "eval.csv").read_text().splitlines()[1:]]
    assert [int(r[0]) for r in ev] == [0, 128] and all(int(r[3]) == 2 for r in ev)


def test_learned_team_plays_under_its_sections_and_refuses_another_layout(motion):
    run = motion[0]
    model = f"learned:{run / 'model.zip'}"
    sections = dict(sensing={"fov": 120}, radio={"quality": 0.5, "message_dims": 2})
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # same sections: no warning
        r = play_match(model, "chase", team_size=2, duration=0.4, fields=2, seed=1, **sections)
        assert r.goals.shape == (2, 2)
        r = play_match("chase", model, team_size=2, duration=0.4, fields=2, seed=1, **sections)  # as yellow
        assert r.goals.shape == (2, 2)
        # No sections given: the policy's side gets its own at full information (sections_needed).
        r = play_match(model, "chase", team_size=2, duration=0.2)
        assert r.goals.shape == (1, 2)
    from soccer_env.vector import SoccerVectorEnv

    env = SoccerVectorEnv(num_fields=1, team_size=2, opponent="chase")  # a raw env with the sections off
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"observation layout differs .* trained under sensing \{.*\"fov\": 120\.0.*"
                                         r"playing blue under sensing off, radio off"):
        team = LearnedTeam(run / "model.zip")
        team.reset(0, "blue", (2, 2), 1)
        team.act(env.team_view(0))
    with pytest.raises(ValueError, match="observation layout differs"):  # no learned message
        play_match(model, "chase", team_size=2, duration=0.2, sensing={"fov": 120}, radio={"quality": 0.5})


def test_learned_team_warns_once_under_other_section_parameters(motion):
    team = LearnedTeam(motion[0] / "model.zip")
    other = dict(sensing={"fov": 90}, radio={"quality": 0.5, "message_dims": 2})
    with pytest.warns(UserWarning, match=r"other sensing parameters than trained .*\"fov\": 120\.0.*\"fov\": 90\.0"):
        play_match(team, "chase", team_size=2, duration=0.2, fields=1, **other)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # once per team and sections
        play_match(team, "chase", team_size=2, duration=0.2, fields=1, **other)


def test_motion_run_with_sections_for_the_learner_only_against_cambada(tmp_path):
    run, summary = _train(["--config", "motion_smoke", "--runs-dir", str(tmp_path), "--name", "blue", "--team-size",
                           "1", "--total-steps", "64", "--opponent", "cambada", "--eval-reference", "none",
                           "--env", "duration=1", "--env", "sensing.blue.fov=120",
                           "--env", "radio.blue.quality=0.5"])
    meta = load_meta(run / "model.zip")
    assert meta.sensing["fov"] == 120.0 and meta.radio["quality"] == 0.5
    assert meta.opponent_sensing is None and meta.opponent_radio is None
    # As yellow the learner keeps its own sections: the yellow team's.
    r = play_match("cambada", f"learned:{run / 'model.zip'}", team_size=1, duration=0.4, seed=0,
                   sensing={"yellow": {"fov": 120}}, radio={"yellow": {"quality": 0.5}})
    assert r.goals.shape == (1, 2)
    assert tr.side_options(tr.make_config(None, {"env": {"sensing": {"blue": {"fov": 120}}}}), False)["sensing"] == {
        "blue": None, "yellow": load_meta(run / "model.zip").sensing}


def test_role_run_under_radio(tmp_path):
    """The role level under the radio section (sensing at the role level needs CAMBADA's
    migration to the env's sensing: its role layer reads the true state)."""
    run, summary = _train(["--config", "role_vs_chase", "--runs-dir", str(tmp_path), "--name", "role", "--team-size",
                           "2", "--role-period", "3", "--total-steps", "64", "--auto-prior", "none",
                           "--env", "duration=1", "--env", "radio.quality=0.5"])
    assert summary["algo"] == "maskable_ppo"
    meta = load_meta(run / "model.zip")
    assert meta.sensing is None and meta.radio["quality"] == 0.5 and "msg0_intention" in meta.obs_features
    r = play_match(f"learned:{run / 'model.zip'}", "chase", team_size=2, duration=0.4, radio={"quality": 0.5})
    assert r.goals.shape == (1, 2)
    # No sections given: its radio at full quality is filled in (LearnedTeam.sections_needed).
    assert LearnedTeam(run / "model.zip").sections_needed == {"sensing": None, "radio": dict(meta.radio) | {
        "quality": 1.0, "latency": 0.0}}
    play_match(f"learned:{run / 'model.zip'}", "chase", team_size=2, duration=0.2)
    with pytest.raises(ValueError, match="trained under sensing off, radio"):  # another layout given: refused
        play_match(f"learned:{run / 'model.zip'}", "chase", team_size=2, duration=0.2, sensing={"fov": 120})


def test_adapters_take_message_values():
    venv = SoccerSB3VecEnv(num_fields=2, team_size=2, opponent="chase", duration=0.2, radio={"message_dims": 3})
    assert venv.action_space.shape == (9,)
    venv.reset()
    venv.step(np.zeros((4, 9), dtype=np.float32))
    with pytest.raises(ValueError, match=r"\(num_envs, 9\) .*6 motion values, then 3 message values"):
        venv.step(np.zeros((4, 6), dtype=np.float32))
    env = SingleRobotEnv(team_size=2, teammates="chase", opponent="chase", radio={"message_dims": 2}, duration=0.2)
    assert env.action_space.shape == (8,)
    env.reset(seed=0)
    action = np.r_[np.zeros(6), 0.5, -0.25]
    env.step(action)
    np.testing.assert_array_equal(env.vec.senses[0].message[0], [[0.0, 0.0], [0.5, -0.25]])  # the mate sends zeros
    with pytest.raises(ValueError, match=r"shape \(8,\)"):
        env.step(np.zeros(6))


def test_shipped_policies_still_load_and_play_with_the_sections_off():
    for path in sorted(SHIPPED.glob("role_*.zip")):  # written before the sections existed
        meta = load_meta(path)
        assert meta.sensing is meta.radio is None and meta.message_dims == 0
        raw = json.loads(path.with_suffix(".json").read_text())
        assert "sensing" not in raw  # written before the sections existed
        assert PolicyMeta.from_dict(raw) == meta
    n = load_meta(SHIPPED / "role_3v3_vs_chase.zip").team_size[0]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = play_match("shipped:role_3v3_vs_chase", "chase", team_size=n, duration=0.6, fields=1)
    assert r.goals.shape == (1, 2)


def test_coordination_5v5_records_the_sensing_and_radio_it_was_trained_under():
    meta = load_meta(SHIPPED / "coordination_5v5.zip")
    fov, quality = meta.sensing["fov"]["per_field"], meta.radio["quality"]["per_field"]
    assert sorted(set(fov)) == [60.0, 120.0, 180.0, 270.0, 360.0] and sorted(set(quality)) == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert meta.action_level == "role" and meta.team_size == (5, 5) and not meta.env_options.get("role_auto")  # plain roles
