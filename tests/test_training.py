"""Training CLI and LearnedTeam: tiny runs, kill + resume, playing checkpoints, mismatches, config precedence."""

import csv
import dataclasses
import json
import os
import pathlib
import subprocess
import sys
import time

import numpy as np
import pytest
import torch
import yaml

import soccer_env
from soccer_env.teams import make_team
from agents.learned import LearnedTeam, PolicyMeta, load_meta, save_policy
from soccer_env.cli import main as cli_main
from soccer_env.match import play_match
from training import train as tr
from training.vec_env import SoccerSB3VecEnv

torch.set_num_threads(1)
ROOT = pathlib.Path(__file__).resolve().parents[1]
TINY = dict(num_fields=2, n_steps=32, batch_size=32, n_epochs=1, net_arch=[16], eval_matches=2, eval_duration=2.0,
            raw_bench_seconds=0.2, progress=False)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Two tiny runs: motion 1v1 (PPO) and role 2v2 (MaskablePPO, role_period 3)."""
    base = tmp_path_factory.mktemp("runs")
    motion = tr.make_config(tr.read_yaml(tr.config_path("motion_smoke")),
                            TINY | dict(name="motion", runs_dir=str(base), team_size=1, total_steps=256,
                                        checkpoint_every=128, eval_every=128, env={"duration": 4.0}))
    role = tr.make_config(tr.read_yaml(tr.config_path("role_vs_chase")),
                          TINY | dict(name="role", runs_dir=str(base), team_size=2, role_period=3, n_steps=16,
                                      total_steps=128, checkpoint_every=64, eval_every=0, env={"duration": 2.0},
                                      auto_prior=None))  # the 8 plain roles
    return {"motion": (tr.train(motion), base / "motion"), "role": (tr.train(role), base / "role")}


def test_tiny_run_writes_checkpoints_eval_csv_curves_and_speeds(runs):
    summary, run = runs["motion"]
    assert summary["steps"] == 256 and summary["algo"] == "ppo"
    state = json.loads((run / "checkpoints" / "state.json").read_text())
    assert state["step"] == 256 and (run / "checkpoints" / state["checkpoint"]).is_file()
    assert sorted(p.name for p in (run / "checkpoints").glob("step_*.zip")) == [
        "step_0000000128.zip", "step_0000000256.zip"]  # rollouts of 64 steps, a checkpoint every 128
    assert load_meta(run / "checkpoints" / "step_0000000128.zip").num_timesteps == 128
    ev = rows(run / "eval.csv")
    assert [int(r["step"]) for r in ev] == [0, 128, 256]
    assert all(int(r["wins"]) + int(r["draws"]) + int(r["losses"]) == int(r["matches"]) == 2 for r in ev)
    assert [int(r["step"]) for r in rows(run / "train.csv")] == [64, 128, 192, 256]
    for name in ("config.yaml", "model.zip", "model.json", "curves.png", "summary.json", "reference.json"):
        assert (run / name).is_file(), name
    assert list((run / "tb").glob("events.out.tfevents.*"))
    assert summary["raw_robot_steps_per_s"] > 0 and summary["collect_robot_steps_per_s"] > 0
    assert json.loads((run / "model.json").read_text())["team_size"] == [1, 1]
    role_summary, role_run = runs["role"]
    assert role_summary["algo"] == "maskable_ppo" and role_summary["steps"] == 128
    assert [int(r["step"]) for r in rows(role_run / "eval.csv")] == [0, 128]  # eval_every 0: start and end


def test_resume_after_kill_continues_the_step_count(tmp_path):
    cmd = [sys.executable, "-m", "training.train", "--config", "motion_smoke", "--runs-dir", str(tmp_path),
           "--name", "k", "--team-size", "1", "--num-fields", "2", "--n-steps", "32", "--batch-size", "32",
           "--n-epochs", "1", "--net-arch", "16", "--total-steps", "1000000", "--checkpoint-every", "128",
           "--eval-every", "0", "--eval-reference", "none", "--raw-bench-seconds", "0", "--no-progress",
           "--env", "duration=4"]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    state_file = tmp_path / "k" / "checkpoints" / "state.json"
    try:
        deadline = time.time() + 60
        while time.time() < deadline and proc.poll() is None:
            if state_file.exists() and json.loads(state_file.read_text())["step"] >= 128:
                break
            time.sleep(0.1)
        assert proc.poll() is None, proc.stderr.read().decode()[-2000:]
    finally:
        proc.kill()
        proc.wait()
    step = json.loads(state_file.read_text())["step"]
    assert step >= 128
    summary = tr.train(resume=tmp_path / "k", overrides={"total_steps": step + 128, "progress": False})
    assert summary["steps"] == step + 128 and summary["resumes"] == 1
    steps = [int(r["step"]) for r in rows(tmp_path / "k" / "train.csv")]
    assert steps == sorted(set(steps)) and steps[-1] == step + 128   # no restart at 0, no duplicate rows
    assert steps[steps.index(step) + 1] == step + 64                 # the first rollout after the resume
    with pytest.raises(tr.ConfigError, match="cannot change"):
        tr.train(resume=tmp_path / "k", overrides={"seed": 9})


def test_learned_team_plays_matches_at_both_levels(runs):
    motion, role = runs["motion"][1] / "model.zip", runs["role"][1] / "model.zip"
    r = play_match(f"learned:{motion}", "chase", team_size=1, duration=1.0, fields=2, seed=1)
    assert r.goals.shape == (2, 2)
    r = play_match("cambada", f"learned:{role}", team_size=2, duration=1.0, fields=2, seed=2)  # learner as yellow
    assert r.goals.shape == (2, 2)
    team = make_team(f"learned:{role}")
    assert isinstance(team, LearnedTeam) and team.masked and team.meta.role_period == 3
    env = soccer_env.parallel_env(team_size=2, opponent=f"learned:{role}", duration=0.4)
    env.reset(seed=0)
    while env.agents:
        env.step({a: env.action_space(a).sample() for a in env.agents})
    with pytest.raises(ValueError, match="learned:path"):
        make_team("learned:")


def _lockstep(level, **kw):
    """A policy playing blue in SoccerSB3VecEnv, and LearnedTeam playing the same matches
    through play_match: the observations and actions must agree step for step."""
    from sb3_contrib import MaskablePPO
    from stable_baselines3 import PPO

    opts = dict(team_size=2, opponent="chase", duration=0.6, action_level=level, **kw)
    venv = SoccerSB3VecEnv(num_fields=2, **opts)
    algo = "maskable_ppo" if level == "role" else "ppo"
    model = (MaskablePPO if level == "role" else PPO)("MlpPolicy", venv, n_steps=8, batch_size=32, seed=0, device="cpu")
    meta = PolicyMeta.from_vector_env(venv, algo, {k: v for k, v in opts.items() if k != "opponent"})
    team = LearnedTeam.from_model(model, meta)
    venv.seed(5)
    train_obs = [venv.reset()]
    while True:
        masks = {"action_masks": venv.action_masks()} if level == "role" else {}
        act, _ = model.predict(train_obs[-1], deterministic=True, **masks)
        obs, _, dones, _ = venv.step(act)
        if dones.any():
            break
        train_obs.append(obs)
    period = kw.get("role_period", 1)
    seen, calls = [], []
    predict = model.predict
    model.predict = lambda obs, **k: calls.append(len(obs)) or predict(obs, **k)
    play_match(team, "chase", team_size=2, duration=0.6, fields=2, seed=5,
               on_step=lambda env: seen.append(env.team_view(0).obs.reshape(4, -1)))
    assert calls == [4] * (15 // period)          # one batched call over 2 fields x 2 robots per decision
    play_obs = seen[period - 1::period]
    assert len(play_obs) >= len(train_obs) - 1 >= 2
    for a, b in zip(train_obs[1:], play_obs):
        np.testing.assert_array_equal(a, b)


def test_learned_team_sees_and_does_exactly_what_training_did():
    _lockstep("motion")
    _lockstep("role", role_period=3)
    _lockstep("role", role_period=3, role_auto=True, cambada={"protect_volley": True})


def test_mismatched_checkpoints_give_clear_errors(runs, tmp_path):
    motion = runs["motion"][1] / "model.zip"
    with pytest.raises(ValueError, match=r"trained for 1v1 .* this match is 2v2"):
        play_match(f"learned:{motion}", "chase", team_size=2, duration=0.2)
    with pytest.raises(ValueError, match=r"trained for 1v1 .* this match is 1v2"):
        play_match(f"learned:{motion}", "chase", team_size=(1, 2), duration=0.2)
    team = LearnedTeam(motion)
    with pytest.raises(ValueError, match="differs from the loaded policy in"):
        team.load(runs["role"][1] / "model.zip")
    # A model saved without metadata.
    bare = tmp_path / "bare.zip"
    team.model.save(bare)
    with pytest.raises(ValueError, match="no soccer_env metadata"):
        LearnedTeam(bare)
    # Metadata of another observation layout, or spaces that disagree with it.
    meta = load_meta(motion)
    old = PolicyMeta.from_dict(json.loads(meta.to_json()) | {"obs_version": 0})
    save_policy(team.model, tmp_path / "old.zip", old)
    with pytest.raises(ValueError, match="observation layout version 0"):
        LearnedTeam(tmp_path / "old.zip")
    wrong = PolicyMeta.from_dict(json.loads(meta.to_json()) | {"obs_dim": 46})
    with pytest.raises(ValueError, match="observation shape"):
        LearnedTeam.from_model(team.model, wrong)
    with pytest.raises(ValueError, match="metadata format"):
        PolicyMeta.from_dict(json.loads(meta.to_json()) | {"format": "other/9"})
    # A Discrete(8) role model whose metadata says role_auto (Discrete(9)).
    role = LearnedTeam(runs["role"][1] / "model.zip")
    auto = dataclasses.replace(role.meta, env_options=role.meta.env_options | {"role_auto": True})
    with pytest.raises(ValueError, match=r"wants Discrete\(9\) \(role_auto=True\)"):
        LearnedTeam.from_model(role.model, auto)


def test_auto_prior_starts_the_policy_close_to_cambada():
    from sb3_contrib import MaskablePPO

    venv = SoccerSB3VecEnv(num_fields=1, team_size=2, opponent="static", action_level="role", role_auto=True)
    model = MaskablePPO("MlpPolicy", venv, n_steps=8, batch_size=16, seed=0, device="cpu")
    obs = torch.as_tensor(venv.reset())
    before = model.policy.get_distribution(obs).distribution.probs[:, 8]
    tr.set_auto_prior(model, 0.8)
    after = model.policy.get_distribution(obs).distribution.probs[:, 8]
    assert np.allclose(before.detach(), 1 / 9, atol=0.02) and np.allclose(after.detach(), 0.8, atol=0.02)
    cfg = tr.make_config(tr.read_yaml(tr.config_path("role_5v5_vs_chase")))
    assert cfg.env["role_auto"] and cfg.env["cambada"] == {"protect_volley": True} and cfg.team_size == 5
    with pytest.raises(tr.ConfigError, match="auto_prior needs"):
        tr.make_config({"auto_prior": 0.5})
    with pytest.raises(tr.ConfigError, match="probability"):
        tr.make_config({"auto_prior": 1.0, "env": {"role_auto": True}})


def test_config_file_then_cli_flags_take_precedence(tmp_path):
    cfg_file = tmp_path / "mine.yaml"
    cfg_file.write_text(yaml.safe_dump({"action_level": "motion", "seed": 5, "n_steps": 32, "team_size": 2,
                                        "env": {"duration": 30.0, "reward": {"goal": 2.0}}}))
    cfg, over, _ = tr.parse_args(["--config", str(cfg_file), "--n-steps", "16", "--env", "reward.ball_progress=0.1",
                                  "--eval-reference", "none", "--net-arch", "32", "32"])
    assert cfg.n_steps == 16 and cfg.seed == 5 and cfg.team_size == 2               # flag > file > class default
    assert cfg.learning_rate == tr.TrainConfig.learning_rate and cfg.algo == "ppo"  # class default; derived
    assert cfg.env == {"duration": 30.0, "reward": {"goal": 2.0, "ball_progress": 0.1}}
    assert cfg.eval_reference is None and cfg.net_arch == [32, 32]
    assert cfg.name.startswith("mine__5__")
    default, _, _ = tr.parse_args([])                                                  # role_5v5_vs_chase.yaml
    assert (default.action_level, default.algo, default.opponent, default.team_size) == \
        ("role", "maskable_ppo", "chase", 5)
    assert tr.make_config(tr.read_yaml(tr.config_path("motion_smoke"))).action_level == "motion"
    with pytest.raises(tr.ConfigError, match="unknown option"):
        tr.make_config({"n_stepz": 3})
    with pytest.raises(tr.ConfigError, match="n_steps must be"):
        tr.make_config({}, {"n_steps": "many"})
    with pytest.raises(tr.ConfigError, match="maskable_ppo needs"):
        tr.make_config({"action_level": "motion", "algo": "maskable_ppo"})
    with pytest.raises(tr.ConfigError, match="top-level"):
        tr.make_config({"env": {"team_size": 4}})
    with pytest.raises(tr.ConfigError, match="eval_matches must be >= 4"):
        tr.make_config({"opponent": "mix:chase+cambada", "eval_matches": 3})
    with pytest.raises(tr.ConfigError, match="num_fields must be >= 2"):
        tr.make_config({"opponent": "mix:chase+cambada", "num_fields": 1})
    with pytest.raises(tr.ConfigError, match="env options"):
        tr.make_config({"env": {"durration": 4}})
    assert cli_main(["train", "--config", "no_such_config"]) == 2


def test_self_play_draws_opponents_from_a_pool_of_past_checkpoints(tmp_path):
    cfg = tr.make_config(tr.read_yaml(tr.config_path("motion_smoke")),
                         TINY | dict(name="self", runs_dir=str(tmp_path), team_size=1, opponent="self", pool_size=2,
                                     total_steps=256, checkpoint_every=64, eval_every=128, raw_bench_seconds=0.0,
                                     eval_reference=None, env={"duration": 2.0}))
    summary = tr.train(cfg)
    run = tmp_path / "self"
    state = json.loads((run / "checkpoints" / "state.json").read_text())
    assert state["pool"] == ["step_0000000192.zip", "step_0000000256.zip"]     # the pool_size most recent
    seen = [r["opponent"] for r in rows(run / "train.csv")]
    assert seen[0] == "self:step_0000000000.zip"                              # the untrained policy first
    assert all(s.startswith("self:step_") for s in seen)
    assert [r["opponent"] for r in rows(run / "eval.csv")][-1] == "self:step_0000000192.zip"  # the oldest
    assert summary["steps"] == 256


def test_shipped_policy_plays_and_rejects_other_sizes():
    import soccer_env
    from soccer_env.teams import make_team
    from agents.learned import shipped_policy

    assert shipped_policy().stat().st_size < 5_000_000  # a few MB at most
    r = soccer_env.play_match("shipped:role_3v3_vs_chase", "chase", team_size=3, duration=4.0, seed=0, fields=2)
    assert r.goals.shape == (2, 2)
    with pytest.raises(ValueError, match="5v5|team"):
        soccer_env.play_match(make_team("shipped"), "chase", team_size=3, duration=1.0, fields=1)
    with pytest.raises(ValueError, match="shipped"):
        shipped_policy("nope")
    # The 5v5 policy on top of CAMBADA: it rebuilds its role layer from its metadata and
    # delegates part of its decisions to CAMBADA ("auto").
    five = make_team("shipped")
    assert five.auto and five.meta.env_options["cambada"] == {"protect_volley": True}
    soccer_env.play_match(five, "chase", team_size=5, duration=4.0, seed=0, fields=2)
    assert five.layer.executor.params.setplays.protect_volley and len(five.decisions) == 9
    assert 0 < five.decisions[8] < five.decisions.sum()
