"""The env's TeamView fast paths give exactly what the plain sources give: the true state
computed at once (`vector._TruthView`, `kernels.team_truth`), the full perception built from
it, and the compiled ``restart_ours`` / ``last_touch`` (both teams, in play and at restarts)."""

import numpy as np

import soccer_env
from soccer_env.partial import full_perception
from soccer_env.teams import TeamView
from tests.conftest import same as _same


def test_fast_view_equals_plain_sources():
    env = soccer_env.vector_env(num_fields=3, team_size=3, opponent="chase")
    env.reset(seed=1)
    rng = np.random.default_rng(0)
    restarts = 0
    for step in range(150):
        env.step(rng.uniform(-1, 1, (3, 3, 6)))
        restarts += int((env.referee.restart_team >= 0).sum())
        for t in (0, 1):
            fast = env.team_view(t)
            plain = TeamView(fast.team, fast.num_fields, fast.n, fast.m, fast.field, fast.dt, env._view_sources[t])
            for name in ("pos", "yaw", "vel", "opp_pos", "opp_yaw", "ball_pos", "ball_vel", "restart_ours",
                         "last_touch"):
                _same(getattr(fast, name), getattr(plain, name))
            T = env._truth(t)
            ref = full_perception(T["pos"](), T["yaw"](), T["vel"]()[..., :2], T["ball_pos"](), T["ball_vel"](),
                                  T["opp_pos"]())
            got = fast.perception
            for name in ("pos", "yaw", "vel", "ball", "ball_vel", "sees_ball", "mates", "mate_yaw", "mate_vel",
                         "sees_mate", "opps", "sees_opp"):
                assert np.array_equal(getattr(got, name), getattr(ref, name)), name
            assert not got.mates.flags.writeable and not got.sees_ball.flags.writeable
    assert restarts > 0


def test_sensed_view_keeps_the_plain_path():
    env = soccer_env.vector_env(num_fields=2, team_size=2, opponent="chase", sensing={"fov": 120.0})
    env.reset(seed=0)
    view = env.team_view(0)
    assert type(view) is TeamView and view.sensed


def test_view_arrays_are_contiguous_snapshots_with_and_without_sensing():
    """Own and opponent state on every view is a new C-contiguous array (the layout the
    compiled teams are compiled for, so a sensed team does not compile them a second time),
    not a view of the physics state: it keeps its values after the env steps on."""
    for options in ({}, {"sensing": {"fov": 120.0}}):
        env = soccer_env.vector_env(num_fields=3, team_size=3, opponent="chase", **options)
        env.reset(seed=2)
        rng = np.random.default_rng(1)
        env.step(rng.uniform(-1, 1, (3, 3, 6)))
        for t in (0, 1):
            T = env._truth(t)
            before = {name: T[name]() for name in T}
            for name, value in before.items():
                assert value.flags.c_contiguous and value.flags.owndata, (options, t, name)
            kept = {name: value.copy() for name, value in before.items()}
            env.step(rng.uniform(-1, 1, (3, 3, 6)))
            moved = False
            for name, value in before.items():
                assert np.array_equal(value, kept[name]), (options, t, name)
                moved |= not np.array_equal(value, T[name]())
            assert moved  # the state did change
        view = env.team_view(0)
        read = 0
        for name in ("obs", "pos", "yaw", "vel", "holding", "opp_pos", "opp_yaw", "ball_pos", "ball_vel", "phase",
                     "restart_ours", "last_touch", "episode_start"):
            try:
                value = getattr(view, name)
            except AttributeError:  # the true state under sensing
                assert options and name in ("opp_pos", "opp_yaw", "ball_pos", "ball_vel"), name
                continue
            assert value.flags.c_contiguous, (options, name)
            read += 1
        assert read == (9 if options else 13)
