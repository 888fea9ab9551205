"""The opponent styles "keeper" and "zonal" (agents/styles, docs/styles.md): behaviour in
scripted situations, judged by positions and the referee's events; the kernels against
their numpy references."""

from __future__ import annotations

import numpy as np
import pytest

import soccer_env
from agents.styles import KeeperTeam, ZonalTeam
from agents.styles import common as C
from soccer_env.config import RobotSpec
from soccer_env.field import FieldSpec
from soccer_env.match import play_match
from soccer_env.scenario import place
from soccer_env.teams import TEAMS_BUILTIN, make_team
from soccer_env.vector import SoccerVectorEnv
from tests.conftest import assert_stays_in_half_at_kickoff

STYLES = ("keeper", "zonal")
HL = FieldSpec().half_length


def _env(style: str, team_size: int = 5, opponent: str = "static", fields: int = 1, **rules):
    env = SoccerVectorEnv(num_fields=fields, team_size=team_size, controlled="blue", opponent=opponent,
                          autoreset=False, rules=rules)
    env.reset(seed=0)
    team = make_team(style)
    team.reset(0, "blue", (team_size, team_size), fields)
    return env, team


def _play(env, team, steps, stop_on=(), poses=False):
    """Run ``steps`` cycles: blue's event totals on field 0 (and its robots' poses per step)."""
    total, track = {}, []
    n = team.n
    for _ in range(steps):
        _, _, _, _, info = env.step(team.act(env.team_view(0)))
        if poses:
            track.append(env.physics.robot_pose()[0, :n, :2].copy())
        for e, v in info["events"].items():
            total[e] = total.get(e, 0) + int(np.asarray(v)[0, 0])
        if any(total.get(e, 0) for e in stop_on):
            break
    return (total, np.array(track)) if poses else total


FAR_OPPONENTS = {"yellow_0": (10.5, 0.0, np.pi), "yellow_1": (8.0, 6.0, np.pi), "yellow_2": (8.0, -6.0, np.pi),
                 "yellow_3": (6.0, 6.5, np.pi), "yellow_4": (6.0, -6.5, np.pi)}
"""Static opponents (world frame, blue attacks +x) out of the way, in their own half."""


# ---------------------------------------------------------------------- names and front ends
def test_names_resolve_and_take_options():
    assert TEAMS_BUILTIN["keeper"].startswith("agents.styles") and TEAMS_BUILTIN["zonal"].startswith("agents.styles")
    assert isinstance(make_team("keeper"), KeeperTeam)
    assert isinstance(make_team("zonal"), ZonalTeam)
    team = make_team("keeper:shot_range=6,pass_range=2/9,sweeper_share=0.3")
    assert team.shot_range == 6.0 and team.pass_range == (2.0, 9.0) and team.sweeper_share == 0.3
    assert make_team("zonal:band=0,gap=2").gap == 2.0
    with pytest.raises(ValueError):
        make_team("zonal:gap")


def test_pettingzoo_opponent():
    for style in STYLES:
        env = soccer_env.parallel_env(opponent=style, team_size=3)
        obs, _ = env.reset(seed=1)
        for _ in range(30):
            obs, rewards, term, trunc, infos = env.step({a: env.action_space(a).sample() for a in env.agents})
        assert set(obs) == set(env.agents)


@pytest.mark.parametrize("style", STYLES)
def test_team_sizes_one_to_five_play(style):
    for n in range(1, 6):
        result = play_match(style, "chase", team_size=(n, 3), duration=4.0, seed=n, fields=2)
        assert result.goals.shape == (2, 2)
        env, team = _env(style, team_size=n, opponent="chase")
        for _ in range(20):
            a = team.act(env.team_view(0))
            assert a.shape == (1, n, 6) and np.isfinite(a).all() and (np.abs(a) <= 1.0).all()
            env.step(a)
        assert team.keeper == (0 if n >= 2 else -1)


@pytest.mark.parametrize("style", STYLES)
def test_same_seed_same_trajectory(style):
    def run():
        env, team = _env(style, opponent="chase", fields=2)
        for _ in range(150):
            env.step(team.act(env.team_view(0)))
        return env.physics.robot_pose().copy(), env.physics.ball_pos().copy()

    (p1, b1), (p2, b2) = run(), run()
    assert np.array_equal(p1, p2) and np.array_equal(b1, b2)


@pytest.mark.parametrize("style", STYLES)
def test_plays_under_sensing_and_a_lossy_radio(style):
    env = SoccerVectorEnv(num_fields=2, team_size=3, controlled="blue", opponent="chase", autoreset=False,
                          sensing={"fov": 120.0, "range": 8.0, "noise_per_m": 0.02, "occlusion": True},
                          radio={"quality": 0.6, "latency": 0.05})
    env.reset(seed=2)
    team = make_team(style)
    team.reset(0, "blue", (3, 3), 2)
    assert env.team_view(0).sensed
    for _ in range(100):
        a = team.act(env.team_view(0))
        assert np.isfinite(a).all()
        env.step(a)


# ---------------------------------------------------------------------- the goalkeeper
@pytest.mark.parametrize("style", STYLES)
def test_keeper_stays_in_its_goal_area_on_the_ball_goal_line(style):
    env, team = _env(style)
    fs = env.config.field
    for ball in ((-6.0, 4.0), (-4.0, -3.0), (-8.0, 0.5), (2.0, 6.0)):
        place(env, ball=ball, robots={"blue_0": (-10.5, 0.0, 0.0), **FAR_OPPONENTS})
        _, track = _play(env, team, 40, poses=True)
        keeper = track[:, 0]
        # In its goal area all the time ...
        assert (keeper[:, 0] > -HL - 0.05).all() and (keeper[:, 0] < -HL + fs.goal_area_depth).all()
        assert (np.abs(keeper[:, 1]) < fs.goal_area_width / 2).all()
        # ... and in the end on the line from the goal centre to the ball.
        rel_k, rel_b = keeper[-1] - (-HL, 0.0), np.array(ball) - (-HL, 0.0)
        assert abs(np.arctan2(rel_k[1], rel_k[0]) - np.arctan2(rel_b[1], rel_b[0])) < np.radians(12)


@pytest.mark.parametrize("style", STYLES)
def test_keeper_steps_onto_a_ball_rolling_at_the_goal(style):
    env, team = _env(style)
    for y0, y_goal in ((3.0, 0.6), (-2.5, -0.5)):
        start = np.array([-6.0, y0])
        v = np.array([-HL, y_goal]) - start
        place(env, ball=tuple(start), ball_vel=tuple(5.0 * v / np.linalg.norm(v)),
              robots={"blue_0": (-10.5, -y0 / 3, 0.0), "blue_1": (-2.0, 5.0, 0.0), "blue_2": (-2.0, -5.0, 0.0),
                      "blue_3": (0.0, 3.0, 0.0), "blue_4": (0.0, -3.0, 0.0), **FAR_OPPONENTS})
        events = {}
        for _ in range(50):
            _, _, _, _, info = env.step(team.act(env.team_view(0)))
            for e, c in info["events"].items():
                events[e] = events.get(e, 0) + int(c[0].sum())
        assert events.get("goal", 0) == 0 and events.get("goal_disallowed", 0) == 0
        assert env.physics.ball_pos()[0, 0] > -HL  # saved, not in the goal


@pytest.mark.parametrize("style", STYLES)
def test_keeper_clears_a_slow_ball_in_its_penalty_area(style):
    env, team = _env(style)
    fs = env.config.field
    place(env, ball=(-9.5, 1.5), ball_vel=(0.3, 0.0),
          robots={"blue_0": (-10.5, 0.0, 0.0), "blue_1": (-2.0, 5.0, 0.0), "blue_2": (-2.0, -5.0, 0.0),
                  "blue_3": (2.0, 3.0, 0.0), "blue_4": (2.0, -3.0, 0.0), **FAR_OPPONENTS})
    total = _play(env, team, 150, stop_on=("kick",))
    assert total.get("kick", 0) == 1
    assert env.referee.last_touch[0] == 0  # the keeper kicked it ...
    _play(env, team, 40)
    assert env.physics.ball_pos()[0, 0] > -HL + fs.penalty_area_depth  # ... out of the penalty area


# ---------------------------------------------------------------------- coordination
def test_zonal_only_the_zone_owner_goes_for_the_ball():
    # 5v5: field players 1..4 own the front-left, back-left, back-right and front-right zones
    # (the band at x = -0.15 half lengths). The ball lies in the front-right zone, robot 4's;
    # robot 3 (back right) stands nearer to it but holds its shape.
    env, team = _env("zonal")
    ball = (3.0, -4.0)
    place(env, ball=ball, robots={"blue_0": (-10.5, 0.0, 0.0), "blue_1": (-1.0, 3.0, 0.0), "blue_2": (-6.0, 3.0, 0.0),
                                  "blue_3": (1.5, -2.5, 0.0), "blue_4": (6.0, 1.0, np.pi), **FAR_OPPONENTS})
    _, track = _play(env, team, 60, poses=True)
    d = np.linalg.norm(track - np.array(ball), axis=-1)   # (T, n)
    assert d[:, 4].min() < 0.6                              # the owner got to it
    assert d[:, 3].min() > 1.0                              # the nearer non-owner did not
    assert (team.role == C.CHASER).sum() <= 1


def test_keeper_style_nearest_goes_one_sweeper_stays_back():
    env, team = _env("keeper")
    ball = (1.0, 2.0)
    place(env, ball=ball, robots={"blue_0": (-10.5, 0.0, 0.0), "blue_1": (0.0, 1.5, 0.0), "blue_2": (-5.0, 0.0, 0.0),
                                  "blue_3": (-2.0, -4.0, 0.0), "blue_4": (-2.0, 5.0, 0.0), **FAR_OPPONENTS})
    _, track = _play(env, team, 30, poses=True)
    d = np.linalg.norm(track - np.array(ball), axis=-1)
    assert d[:, 1].min() < 0.6                                           # the nearest went
    assert (d[-1, 2:] > 1.5).all()                                       # nobody else
    behind = track[-1, 1:, 0] < ball[0] - 1.5
    assert behind.sum() >= 1                                             # someone stayed back


# ---------------------------------------------------------------------- rules
@pytest.mark.parametrize("style", STYLES)
def test_keeps_the_set_piece_distance_at_their_free_kick(style):
    env, team = _env(style)
    for ball in ((-4.0, 1.0), (-8.2, -2.0), (3.0, 5.0)):
        # Everyone starts outside the circle but near it, facing the ball.
        robots = {f"blue_{k}": (ball[0] - 3.3 * np.cos(a), ball[1] - 3.3 * np.sin(a), a)
                  for k, a in zip(range(1, 5), (0.0, 0.8, -0.8, 1.6))}
        place(env, ball=ball, phase="free_kick", restart_team="yellow", robots={"blue_0": (-10.5, 0.0, 0.0), **robots})
        total = _play(env, team, 150)  # the static opponent never takes it: after 7 s a dropped ball
        assert total.get("setpiece_violation", 0) == 0


@pytest.mark.parametrize("style", STYLES)
def test_stays_in_its_half_at_kickoff(style):
    assert_stays_in_half_at_kickoff(lambda kicking: _env(style, kickoff_team=kicking))


@pytest.mark.parametrize("style", STYLES)
def test_set_piece_taker_passes_to_a_mate_and_does_not_touch_again(style):
    env, team = _env(style)
    for ball, phase, near in (((2.0, 1.0), "free_kick", (0.0, 0.8)), ((-3.0, -6.75), "throw_in", (-5.0, -5.4)),
                              ((-10.25, 1.95), "goal_kick", (-8.0, 3.0))):
        place(env, ball=ball, phase=phase, restart_team="blue",
              robots={"blue_0": (-10.5, 0.0, 0.0), "blue_1": (*near, 0.0),
                      "blue_2": (0.0, 3.0, 0.0), "blue_3": (-4.0, -2.0, 0.0), "blue_4": (-6.0, 2.0, 0.0),
                      **FAR_OPPONENTS})
        total = {}
        for _ in range(250):  # until a second robot of ours touched the ball
            _, _, _, _, info = env.step(team.act(env.team_view(0)))
            for e, v in info["events"].items():
                total[e] = total.get(e, 0) + int(v[0, 0])
            if env.referee.touched[0, :5].sum() >= 2 or total.get("double_touch") or total.get("dropped_ball"):
                break
        assert total.get("double_touch", 0) == 0 and total.get("dropped_ball", 0) == 0
        assert total.get("kick", 0) >= 1                      # taken by a kick, not a push ...
        assert env.referee.touched[0, :5].sum() == 2          # ... and a teammate had the ball next


@pytest.mark.parametrize("style", STYLES)
def test_passes_before_a_goal_that_would_not_count(style):
    # blue_1 has the ball 6 m before an empty goal (the opponents stand far away in our
    # half); nobody else has touched it since the restart: it passes before the goal.
    env, team = _env(style)
    place(env, robots={"blue_0": (-10.5, 0.0, 0.0), "blue_1": (5.0, 0.0, 0.0), "blue_2": (3.0, 3.5, 0.0),
                       "blue_3": (3.0, -3.5, 0.0), "blue_4": (-3.0, 0.0, 0.0), "yellow_0": (-3.0, -6.0, 0.0),
                       "yellow_1": (-4.0, -6.0, 0.0), "yellow_2": (-5.0, -6.0, 0.0), "yellow_3": (-6.0, -6.0, 0.0),
                       "yellow_4": (-7.0, -6.0, 0.0)},
          ball=(5.3, 0.0), touched=("blue_1",))
    total = _play(env, team, 300, stop_on=("goal", "goal_disallowed"))
    assert total.get("goal_disallowed", 0) == 0
    assert total.get("goal", 0) == 1  # after the second touch


@pytest.mark.parametrize("style", STYLES)
def test_few_infractions_against_chase(style):
    # Four 30 s matches; at most one infraction a match on average (chase commits dozens). One
    # seeded match is too brittle a sample: a MuJoCo build's contacts can shift it by one.
    result = play_match(style, "chase", team_size=5, duration=30.0, seed=4, fields=4)
    ours = sum(int(result.events[e][:, 0].sum()) for e in ("setpiece_violation", "double_touch", "goal_area",
                                                           "penalty_area", "kickoff_position"))
    theirs = sum(int(result.events[e][:, 1].sum()) for e in ("setpiece_violation", "double_touch", "goal_area",
                                                             "penalty_area", "kickoff_position"))
    assert ours <= 4 < theirs


# ---------------------------------------------------------------------- kernels
def test_kernels_equal_their_numpy_references():
    rng = np.random.default_rng(7)
    rb = RobotSpec()
    a, b = rng.uniform(-8, 8, (50, 2)), rng.uniform(-8, 8, (50, 2))
    pts, ok = rng.uniform(-8, 8, (50, 6, 2)), rng.random((50, 6)) < 0.7
    np.testing.assert_allclose(C.segment_clearance(a, b, pts, ok), C.segment_clearance_numpy(a, b, pts, ok))
    pos, yaw, target = rng.uniform(-8, 8, (20, 3, 2)), rng.uniform(-4, 4, (20, 3)), rng.uniform(-8, 8, (20, 3, 2))
    face, speed = rng.uniform(-4, 4, (20, 3)), rng.uniform(0.1, 1.0, (20, 3))
    np.testing.assert_allclose(C.drive(pos, yaw, target, face, rb, max_speed=speed, brake=3.0),
                               C.drive_numpy(pos, yaw, target, face, rb, max_speed=speed, brake=3.0), atol=1e-12)
    team = KeeperTeam()
    team.reset(0, "blue", (5, 5), 4)
    team.fs = FieldSpec()
    p = rng.uniform(-12, 12, (40, 3, 2))
    np.testing.assert_allclose(team.outside_areas(p), team.outside_areas_numpy(p))
    opps, opp_ok = rng.uniform(-11, 11, (40, 5, 2)), rng.random((40, 5)) < 0.8
    src = rng.uniform(-11, 11, (40, 2))
    for got, want in zip(team.shot_choice(src, opps, opp_ok), team.shot_choice_numpy(src, opps, opp_ok)):
        np.testing.assert_allclose(got, want)
    mates, me = rng.uniform(-11, 11, (40, 5, 2)), rng.integers(0, 5, 40)
    for got, want in zip(team.pass_valid(src, mates, opps, opp_ok, me),
                         team.pass_valid_numpy(src, mates, opps, opp_ok, me)):
        np.testing.assert_allclose(got, want)
    pic = C.Picture(ball=rng.uniform(-8, 8, (40, 2)), ball_vel=rng.uniform(-4, 4, (40, 2)),
                    ball_known=np.ones(40, bool),
                    mates=rng.uniform(-10, 10, (40, 5, 2)), opps=opps, opp_ok=opp_ok, holding=np.zeros((40, 5), bool),
                    phase=np.zeros(40, int), own_sp=np.zeros(40, bool), opp_sp=np.zeros(40, bool),
                    last_touch=np.full(40, -1), observer=None)
    for got, want in zip(team.reach(pic), team.reach_numpy(pic)):
        np.testing.assert_allclose(got, want, atol=1e-12)
