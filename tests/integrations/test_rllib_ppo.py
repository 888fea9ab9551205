"""training/rllib_ppo.py: a tiny run (one iteration, sampling in the driver) writes its outputs."""

import csv
import json
import math

import pytest

pytest.importorskip("ray.rllib")

from training import rllib_ppo  # noqa: E402

pytestmark = pytest.mark.integrations


def test_one_iteration_writes_curve_and_summary(tmp_path):
    out = tmp_path / "run"
    summary = rllib_ppo.main([
        "--out", str(out), "--iterations", "1", "--env-runners", "0", "--num-envs-per-runner", "1",
        "--num-cpus", "1", "--duration", "2", "--batch-robot-steps", "200", "--minibatch-size", "100",
        "--num-epochs", "1", "--hidden", "16",
    ])
    with (out / "curve.csv").open(newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 1
    row = rows[0]
    assert int(row["env_steps"]) >= 100                      # 200 robot steps / 2 robots
    assert int(row["robot_steps"]) == 2 * int(row["env_steps"])
    for key in ("ep_return_mean", "reward_per_robot_step", "wall_s"):  # 2 s episodes = 50 steps: two finished
        assert math.isfinite(float(row[key])), key
    on_disk = json.loads((out / "summary.json").read_text())
    assert on_disk == json.loads(json.dumps(summary))
    assert on_disk["controlled_robots"] == 2 and on_disk["iterations"] == 1
    for key in ("env_steps_per_s", "robot_steps_per_s"):
        assert math.isfinite(on_disk[key]) and on_disk[key] > 0, key


def test_policy_mapping_is_shared():
    assert {rllib_ppo.map_to_shared(a) for a in ("blue_0", "blue_1", "blue_4")} == {rllib_ppo.POLICY}
