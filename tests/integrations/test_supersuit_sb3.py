"""SuperSuit + Stable-Baselines3: the PettingZoo docs' recipe (pettingzoo_env_to_vec_env_v1 + concat_vec_envs_v1) + PPO."""

import numpy as np
import pytest

pytest.importorskip("supersuit")
pytest.importorskip("stable_baselines3")

from tests.integrations.conftest import run_example  # noqa: E402

pytestmark = pytest.mark.integrations


def test_ppo_learns_a_few_hundred_steps():
    ns = run_example("supersuit-sb3")
    env, model = ns["env"], ns["model"]
    assert env.num_envs == 4                       # 2 copies x 2 controlled robots
    assert model.num_timesteps >= 256


def test_robots_move_in_the_copied_envs():
    ns = run_example("supersuit-sb3")
    env = ns["env"]
    copies = [markov.par_env for markov in env.venv.vec_envs]   # SB3VecEnvWrapper -> ConcatVecEnv -> MarkovVectorEnv
    assert len(copies) == 2
    obs0 = env.reset()
    blue_xy = np.r_[0, 1, 8, 9]                                 # state(): blue_0 x, y, blue_1 x, y (world frame)
    before = [c.state()[blue_xy].copy() for c in copies]
    forward = np.tile(np.array([0.8, 0.3, 0.0, 0.0, 0.0, 0.0], np.float32), (env.num_envs, 1))
    for _ in range(25):                                         # 1 s of driving, within the 4 s episode
        obs, _, _, _ = env.step(forward)
    for i, (b, c) in enumerate(zip(before, copies)):
        moved = np.abs(c.state()[blue_xy] - b).max()
        assert moved > 0.05, f"copy {i}: blue robots moved {moved:.3f} m in 1 s of full-speed commands"
    assert np.abs(obs - obs0).max() > 0.01, "the observations returned by the vec env never change"
