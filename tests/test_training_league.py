"""League opponents and the CAMBADA-cloned start of a plain-role policy (training.imitation)."""

import csv
import json

import numpy as np
import pytest
import torch

from training import train as tr
from training.imitation import collect, fit

torch.set_num_threads(1)
TINY = dict(num_fields=3, n_steps=16, batch_size=48, n_epochs=1, net_arch=[32], eval_matches=2, eval_duration=2.0,
            raw_bench_seconds=0.0, progress=False, team_size=2, role_period=3, env={"duration": 4.0})


def test_cloned_policy_predicts_cambadas_roles_far_better_than_chance():
    opts = {"team_size": 3, "controlled": "blue", "opponent": "chase", "action_level": "role", "duration": 20.0,
            "reward": {"goal": 1.0, "ball_progress": 0.05}}
    data = collect(opts, num_fields=4, samples=3000, stride=1, seed=3, gamma_cycle=0.99)
    assert data["obs"].shape[0] == len(data["role"]) == len(data["ret"]) and data["obs"].shape[0] > 0
    assert data["mask"][np.arange(len(data["role"])), data["role"]].all()  # labels the mask allows
    assert data["obs"].shape[0] > 2000
    from sb3_contrib import MaskablePPO
    from training.vec_env import SoccerSB3VecEnv

    venv = SoccerSB3VecEnv(num_fields=1, **opts)
    model = MaskablePPO("MlpPolicy", venv, n_steps=16, batch_size=16, seed=0, device="cpu",
                        policy_kwargs={"net_arch": [64, 64]})
    fig = fit(model, data, epochs=15, batch_size=256, seed=0)
    # Most decisions have 2-3 allowed roles, so a policy that ignores the observation and picks
    # uniformly among them is right on well under half; the clone must use the observation.
    chance = float(np.mean(1.0 / data["mask"].sum(1)))
    assert fig["accuracy"] > chance + 0.2, (fig, chance)
    assert fig["value_error_rel"] < 1.0


def test_league_run_clones_then_plays_its_teams_and_its_own_pool(tmp_path):
    cfg = tr.make_config({}, TINY | dict(name="league", runs_dir=str(tmp_path), opponent="league:chase+static",
                                         total_steps=96, checkpoint_every=48, imitation_samples=300,
                                         imitation_epochs=2, imitation_anchor=2))
    assert cfg.evaluation_opponent == "chase"
    summary = tr.train(cfg)
    run = tmp_path / "league"
    fig = json.loads((run / "imitation.json").read_text())
    assert fig["samples"] >= 250 and 0.0 <= fig["accuracy"] <= 1.0 and summary["imitation"] == fig
    with open(run / "train.csv", newline="") as f:
        opponents = [r["opponent"] for r in csv.DictReader(f)]
    assert opponents and all(o.startswith("league:chase+static+self:step_") for o in opponents)
    with open(run / "train.csv", newline="") as f:
        anchor = [r["anchor_cross_entropy"] for r in csv.DictReader(f)]
    assert anchor[0] == "nan" and all(float(a) >= 0 for a in anchor[1:])  # after every PPO update
    assert (run / "imitation.npz").is_file()
    resumed = tr.train(resume=run, overrides={"total_steps": 144})  # anchors on the saved samples
    assert resumed["steps"] >= 144
    with open(run / "eval.csv", newline="") as f:
        assert {r["opponent"] for r in csv.DictReader(f)} == {"chase"}
    state = json.loads((run / "checkpoints" / "state.json").read_text())
    assert state["pool"][0] == "step_0000000000.zip"  # the cloned start is the pool's first member


@pytest.mark.parametrize("bad, message", [
    (dict(opponent="league:"), "a league needs its fixed teams"),
    (dict(opponent="league:chase+self"), "a league needs its fixed teams"),
    (dict(opponent="league:chase+static", num_fields=2), "num_fields must be >= 3"),
    (dict(imitation_samples=100, env={"role_auto": True}), "without role_auto"),
    (dict(imitation_samples=-1), "imitation_samples must be >= 0"),
])
def test_bad_league_and_imitation_options_are_rejected(bad, message):
    with pytest.raises(tr.ConfigError, match=message):
        tr.make_config({}, TINY | dict(name="bad") | bad)


def test_a_policy_trained_under_per_field_sensing_plays_anywhere_at_full_information(tmp_path):
    import warnings

    import soccer_env
    from agents.learned import LearnedTeam

    env = {"duration": 2.0,
           "sensing": {"blue": {"fov": {"per_field": [60, 180, 360]}, "noise_base": 0.05}, "yellow": {"fov": 360}},
           "radio": {"blue": {"quality": {"per_field": [0.0, 0.5, 1.0]}}, "yellow": {"quality": 1.0}}}
    cfg = tr.make_config({}, TINY | dict(name="sensed", runs_dir=str(tmp_path), opponent="chase", total_steps=48,
                                         eval_env={"sensing": {"blue": {"fov": 360, "noise_base": 0}},
                                                   "radio": {"blue": {"quality": 1.0}}}, env=env))
    tr.train(cfg)
    path = tmp_path / "sensed" / "model.zip"
    team = LearnedTeam(path)
    need = team.sections_needed
    assert need["sensing"]["fov"] == 360.0 and need["sensing"]["noise_base"] == 0.0
    assert need["radio"]["quality"] == 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # its own full-information sections: no warning either
        for blue, yellow in ((f"learned:{path}", "chase"), ("chase", f"learned:{path}")):
            r = soccer_env.play_match(blue, yellow, team_size=2, duration=1.0, fields=2)
            assert r.goals.shape == (2, 2)
        penv = soccer_env.parallel_env(team_size=2, opponent=f"learned:{path}")
        penv.reset(seed=0)
    # The caller's sections win: degraded sensing is played as given (same layout: a warning only).
    with pytest.warns(UserWarning, match="other sensing"):
        soccer_env.play_match(f"learned:{path}", "chase", team_size=2, duration=1.0, fields=2,
                              sensing={"blue": {"fov": 90}, "yellow": None}, radio={"blue": {"quality": 0.5}})
