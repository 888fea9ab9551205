"""The batched perception model: field of view, range, occlusion, noise, ages, seeding."""

import dataclasses

import numpy as np
import pytest

import soccer_env
from agents.cambada.worldmodel import Perception as WorldModelPerception
from soccer_env.perception import Perception, snapshot, visible
from soccer_env.sensing import SensingSpec


def _one(observer, yaw, targets):
    """Shapes for one field, one observer."""
    return np.array([[observer]], float), np.array([[yaw]], float), np.array([targets], float)


def test_field_of_view_front_and_back():
    p, yaw, q = _one((0, 0), 0.0, [(3, 0), (-3, 0), (1, 0.9), (0.1, 3)])  # ahead, behind, 42 deg, 88 deg
    assert visible(p, yaw, q, fov=360)[0, 0].tolist() == [True, True, True, True]
    assert visible(p, yaw, q, fov=180)[0, 0].tolist() == [True, False, True, True]
    assert visible(p, yaw, q, fov=90)[0, 0].tolist() == [True, False, True, False]
    assert visible(p, yaw, q, fov=60)[0, 0].tolist() == [True, False, False, False]
    # Turned around, the robot sees what was behind it.
    assert visible(p, np.array([[np.pi]]), q, fov=90)[0, 0].tolist() == [False, True, False, False]


def test_range():
    p, yaw, q = _one((1, 1), 0.3, [(2, 1), (7, 1)])
    assert visible(p, yaw, q, max_range=5.0)[0, 0].tolist() == [True, False]
    assert visible(p, yaw, q, max_range=np.inf)[0, 0].tolist() == [True, True]


def test_occlusion_hides_a_robot_behind_another():
    robots = np.array([[(0, 0), (2, 0), (4, 0.1), (4, 1.5)]], float)  # observer, blocker, hidden, clear
    p, yaw = robots[:, :1], np.zeros((1, 1))
    seen = visible(p, yaw, robots, occluders=robots)[0, 0]
    assert seen.tolist() == [True, True, False, True]  # the observer's own disc never occludes
    assert visible(p, yaw, robots)[0, 0].all()          # no occluders: all seen
    # A robot beyond the object does not hide it; a ball in front of the blocker is seen.
    ball = np.array([[(1.0, 0.0), (3.0, 0.0)]])
    assert visible(p, yaw, ball, occluders=robots)[0, 0].tolist() == [True, False]


def test_per_field_fov_matches_scalar_calls():
    rng = np.random.default_rng(0)
    B, n = 64, 3
    pos = rng.uniform(-5, 5, (B, n, 2))
    yaw = rng.uniform(-np.pi, np.pi, (B, n))
    targets = np.concatenate([rng.uniform(-5, 5, (B, 1, 2)), pos], axis=1)
    fovs = np.linspace(0, 360, B)
    batched = visible(pos, yaw, targets, fov=fovs, occluders=pos)
    for b in (0, 17, 40, 63):
        single = visible(pos[b:b + 1], yaw[b:b + 1], targets[b:b + 1], fov=fovs[b], occluders=pos[b:b + 1])
        assert np.array_equal(batched[b:b + 1], single)
    # Wider views see at least as much.
    seen = visible(np.repeat(pos[:1], B, 0), np.repeat(yaw[:1], B, 0), np.repeat(targets[:1], B, 0), fov=fovs)
    assert (np.diff(seen.sum((1, 2))) >= 0).all()


def test_large_static_batch_is_vectorised():
    rng = np.random.default_rng(1)
    B, n = 200 * 37, 3
    pos = rng.uniform(-9, 9, (B, n, 2))
    shot = snapshot(pos, rng.uniform(-3, 3, (B, n)), np.concatenate([rng.uniform(-9, 9, (B, 1, 2)), pos], 1),
                    SensingSpec(occlusion=True, noise_per_m=0.02), occluders=pos, rng=rng,
                    fov=np.repeat(np.linspace(0, 360, 37), 200))
    assert shot.seen.shape == (B, n, n + 1) and shot.pos.shape == (B, n, n + 1, 2)
    ball_seen = shot.seen[:, :, 0].reshape(37, 200 * n).mean(1)
    assert ball_seen[0] == 0.0 and ball_seen[-1] > 0.8 and ball_seen[18] == pytest.approx(0.5, abs=0.1)


def test_noise_std_grows_with_distance():
    B = 4000
    sensor = SensingSpec(noise_base=0.02, noise_per_m=0.03)
    p = np.zeros((B, 1, 2))
    q = np.broadcast_to(np.array([(1.0, 0.0), (5.0, 0.0), (10.0, 0.0)]), (B, 3, 2))
    shot = snapshot(p, np.zeros((B, 1)), q, sensor, rng=np.random.default_rng(3))
    err = shot.pos[:, 0] - q                     # (B, 3, 2)
    std = err.std(axis=(0, 2))
    want = 0.02 + 0.03 * np.array([1.0, 5.0, 10.0])
    assert np.allclose(std, want, rtol=4 / np.sqrt(2 * 2 * B))  # 4 sigma of a std estimate
    assert np.abs(err.mean(axis=(0, 2))).max() < 4 * want.max() / np.sqrt(2 * B)
    assert std[0] < std[1] < std[2]


def test_bad_sensor_arguments():
    for kwargs in (dict(fov=-1), dict(fov=361), dict(fov=np.nan), dict(range=-0.5), dict(noise_base=-0.1),
                   dict(noise_per_m=-1), dict(occluder_radius=0)):
        with pytest.raises(ValueError):
            SensingSpec(**kwargs)
    p, yaw, q = _one((0, 0), 0.0, [(1, 0)])
    with pytest.raises(ValueError, match="fov"):
        visible(p, yaw, q, fov=400)
    with pytest.raises(ValueError, match="rng"):
        snapshot(p, yaw, q, SensingSpec(noise_base=0.1))


def test_perception_is_shared_with_the_world_model():
    assert WorldModelPerception is Perception


def _view():
    env = soccer_env.vector_env(num_fields=2, team_size=3, opponent="random")
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(10):
        env.step(rng.uniform(-1, 1, (2, 3, 6)))
    return env


def _sensed_view(**sensing):
    env = soccer_env.vector_env(num_fields=2, team_size=3, opponent="random", sensing=sensing)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(10):
        env.step(rng.uniform(-1, 1, (2, 3, 6)))
    return env


def test_all_round_sensing_perceives_what_full_information_gives():
    full = _view().team_view(0).perception  # the env's, full information without the sensing section
    mine = _sensed_view(fov=360.0).team_view(0).perception
    for f in dataclasses.fields(Perception):
        a = getattr(full, f.name)
        if a is not None:
            assert np.array_equal(np.asarray(a), np.asarray(getattr(mine, f.name))), f.name
    assert (mine.ball_age == 0).all() and (mine.mate_age == 0).all() and (mine.opp_age == 0).all()


def test_limited_sensing_perception():
    env = _sensed_view(fov=90.0, noise_per_m=0.05)
    view = env.team_view(0)
    seen = view.perception
    B, n, m = 2, 3, 3
    assert seen.mates.shape == (B, n, n, 2) and seen.opps.shape == (B, n, m, 2) and seen.sees_ball.shape == (B, n)
    assert seen.sees_mate[:, np.eye(n, dtype=bool)].all()                       # a robot knows itself
    assert np.array_equal(seen.mates[:, np.eye(n, dtype=bool)], view.pos)
    ball = view.true("ball_pos")[:, None, :2]
    rel = ball - view.pos
    bearing = np.arctan2(rel[..., 1], rel[..., 0]) - view.yaw
    ahead = np.cos(bearing) >= np.cos(np.radians(45))
    assert np.array_equal(seen.sees_ball, ahead)
    assert (seen.ball_age[ahead] == 0).all() and (seen.ball_age[~ahead] > 0).all()
    err = np.linalg.norm(seen.ball - ball, axis=-1)
    assert (err[ahead] > 0).all() and (err[ahead] < 1.0).all()                   # noisy but close
