"""The observation table matches the vectors; frames and mirror symmetry hold."""

import numpy as np
import pytest

import soccer_env
from soccer_env.observation import observation_features, state_features
from soccer_env.scenario import place


@pytest.mark.parametrize("sizes", [(1, 1), (3, 3), (5, 5), (2, 4)])
def test_table_matches_space(sizes):
    env = soccer_env.parallel_env(team_size=sizes, controlled="both")
    cfg = env.config
    for team, (n, m) in (("blue", sizes), ("yellow", sizes[::-1])):
        feats = observation_features(cfg.field, cfg.rules, n, m)
        space = env.observation_space(f"{team}_0")
        assert space.shape == (len(feats),)
        np.testing.assert_array_equal(space.low, np.float32([f.low for f in feats]))
        np.testing.assert_array_equal(space.high, np.float32([f.high for f in feats]))
        assert len({f.name for f in feats}) == len(feats)
    st = state_features(cfg.field, cfg.rules, *sizes)
    assert env.state_space.shape == (len(st),)


def _named(env, agent, obs):
    t = 0 if agent.startswith("blue") else 1
    feats = env.vec.observer.features[t]
    return {f.name: float(v) for f, v in zip(feats, obs[agent])}


def test_features_mean_what_the_table_says():
    env = soccer_env.parallel_env(team_size=2, controlled="both")
    env.reset(seed=0)
    vec = env.vec
    place(vec, ball=(2.0, -1.0), ball_vel=(1.0, 0.5), robots={
        "blue_0": (1.0, -1.0, 0.0), "blue_1": (-4.0, 3.0, np.pi / 2),
        "yellow_0": (5.0, 2.0, np.pi), "yellow_1": (8.0, -3.0, 0.5)}, last_touch="yellow_1")
    vec.referee.score[0] = (2, 1)
    obs = vec._observe()[0]
    o = {a: obs[i] for i, a in enumerate(vec.agents)}
    b0, y0 = _named(env, "blue_0", o), _named(env, "yellow_0", o)
    # Blue: world frame. Ball 1 m straight ahead of blue_0, in its zone? 1 m is too far.
    assert b0["self_x"] == 1.0 and b0["self_y"] == -1.0 and b0["self_cos_yaw"] == 1.0
    assert b0["ball_x"] == 2.0 and b0["ball_vy"] == pytest.approx(0.5)
    assert b0["ball_fwd"] == pytest.approx(1.0) and b0["ball_left"] == pytest.approx(0.0, abs=1e-6)
    assert b0["ball_dist"] == pytest.approx(1.0) and b0["ball_in_zone"] == 0.0
    assert b0["mate0_x"] == -4.0 and b0["opp1_x"] == 8.0
    assert b0["goals_for"] == 2 and b0["goals_against"] == 1 and b0["last_touch_ours"] == -1
    # Yellow: frame turned by pi. yellow_0 at world (5, 2) facing -x is at (-5, -2) facing +x.
    assert y0["self_x"] == -5.0 and y0["self_y"] == -2.0 and y0["self_cos_yaw"] == pytest.approx(1.0)
    assert y0["ball_x"] == -2.0 and y0["ball_y"] == 1.0 and y0["ball_vx"] == pytest.approx(-1.0)
    assert y0["ball_fwd"] == pytest.approx(3.0)  # the ball is 3 m ahead of it
    assert y0["goals_for"] == 1 and y0["goals_against"] == 2 and y0["last_touch_ours"] == 1
    assert y0["phase_play"] == 1.0 and y0["time_left"] == pytest.approx(env.config.rules.duration)


def test_mirror_symmetry():
    """A situation and its mirror image give the mirrored robots identical observations."""
    env = soccer_env.parallel_env(team_size=2, controlled="both")
    env.reset(seed=0)
    vec = env.vec
    poses = {"blue_0": (-3.0, 1.0, 0.3), "blue_1": (2.0, -2.0, 2.0),
             "yellow_0": (4.0, 0.5, -1.0), "yellow_1": (-6.0, 3.0, 1.0)}
    place(vec, ball=(1.0, 2.0), ball_vel=(0.5, -0.2), robots=poses)
    obs = vec._observe()[0]
    mirrored = {}
    for name, (x, y, yaw) in poses.items():
        other = name.replace("blue", "tmp").replace("yellow", "blue").replace("tmp", "yellow")
        mirrored[other] = (-x, -y, yaw + np.pi)
    place(vec, ball=(-1.0, -2.0), ball_vel=(-0.5, 0.2), robots=mirrored)
    obs_m = vec._observe()[0]
    for i in range(2):
        np.testing.assert_allclose(obs[i], obs_m[2 + i], atol=1e-5)  # blue_i then == yellow_i mirrored
        np.testing.assert_allclose(obs[2 + i], obs_m[i], atol=1e-5)


def test_state_is_world_frame():
    env = soccer_env.parallel_env(team_size=1, controlled="both")
    env.reset(seed=0)
    place(env.vec, ball=(3.0, -2.0), robots={"yellow_0": (4.0, 1.0, np.pi)})
    st = dict(zip([f.name for f in env.vec.observer.state_layout], env.state()))
    assert st["ball_x"] == 3.0 and st["ball_y"] == -2.0
    assert st["yellow_0_x"] == 4.0 and st["yellow_0_cos_yaw"] == pytest.approx(-1.0)
