"""CAMBADA under the MSL rules (docs/rules.md): scripted situations, judged by the
referee's events and the robots' positions."""

import numpy as np

from agents.cambada import CambadaTeam
from soccer_env.referee import KICKOFF, PLAY
from soccer_env.scenario import place
from soccer_env.vector import SoccerVectorEnv
from tests.conftest import assert_stays_in_half_at_kickoff


def _env(team_size=3, **rules):
    env = SoccerVectorEnv(num_fields=1, team_size=team_size, controlled="blue", opponent="static", autoreset=False,
                          rules=rules)
    env.reset(seed=0)
    team = CambadaTeam()
    team.reset(0, "blue", (team_size, team_size), 1)
    return env, team


def _play(env, team, steps, stop_on=()):
    """Run ``steps`` cycles; per-event totals of the blue team, and the blue robots' poses."""
    total, poses = {}, []
    for _ in range(steps):
        _, _, _, _, info = env.step(team.act(env.team_view(0)))
        poses.append(env.physics.robot_pose()[0, :team.n, :2].copy())
        for e, v in info["events"].items():
            total[e] = total.get(e, 0) + int(np.asarray(v)[0, 0])
        if any(total.get(e, 0) for e in stop_on):
            break
    return total, np.array(poses)


def test_cambada_stays_in_its_half_at_kickoff():
    assert_stays_in_half_at_kickoff(lambda kicking: _env(team_size=5, kickoff_team=kicking))


def test_cambada_passes_before_shooting_when_one_touch_would_not_count():
    # blue_1 holds the ball 5 m before an empty goal; nobody else has touched it since the
    # restart: a shot would be disallowed, so it passes to blue_2 first (or dribbles on).
    env, team = _env()
    place(env, robots={"blue_0": (-10.5, 0.0, 0.0), "blue_1": (5.0, 0.0, 0.0), "blue_2": (4.0, 3.5, 0.0),
                       "yellow_0": (-3.0, -6.0, 0.0), "yellow_1": (-4.0, -6.0, 0.0), "yellow_2": (-5.0, -6.0, 0.0)},
          ball=(5.27, 0.0), touched=("blue_1",))
    total, _ = _play(env, team, 200, stop_on=("goal", "goal_disallowed"))
    assert total.get("goal_disallowed", 0) == 0
    assert total.get("pass_completed", 0) >= 1  # the second touch: a goal would count now
    assert env.referee.phase[0] != PLAY or env.referee.touched[0, :3].sum() >= 2


def test_cambada_shoots_at_once_when_the_goal_would_count():
    env, team = _env()
    place(env, robots={"blue_0": (-10.5, 0.0, 0.0), "blue_1": (5.0, 0.0, 0.0), "blue_2": (4.0, 3.5, 0.0),
                       "yellow_0": (-3.0, -6.0, 0.0), "yellow_1": (-4.0, -6.0, 0.0), "yellow_2": (-5.0, -6.0, 0.0)},
          ball=(5.27, 0.0), touched=("blue_1", "blue_2"))
    total, _ = _play(env, team, 60, stop_on=("goal",))
    assert total.get("goal", 0) == 1 and total.get("pass_completed", 0) == 0


def test_cambada_releases_before_the_dribble_limit():
    # blue_1 holds the ball deep in its own half with the goal far away and no one to pass
    # to (its teammate stands behind it): it dribbles, but never 3 m in one contact.
    env, team = _env(team_size=2)
    place(env, robots={"blue_0": (-10.5, 0.0, 0.0), "blue_1": (-7.0, 0.0, 0.0),
                       "yellow_0": (10.5, 6.0, 0.0), "yellow_1": (9.0, -6.0, 0.0)},
          ball=(-6.73, 0.0), touched=("blue_1",))
    total, poses = _play(env, team, 200)
    assert total.get("dribble_limit", 0) == 0
    assert poses[-1, 1, 0] > -7.0 + 3.0  # it still made ground with the ball


def test_cambada_field_robots_keep_out_of_the_goal_areas():
    # A loose ball in each goal area: the field robots go round it, the keeper may enter its own.
    for ball in ((-10.6, 0.5), (10.6, -0.5)):
        env, team = _env()
        place(env, robots={"blue_0": (-10.5, 0.0, 0.0), "blue_1": (ball[0] * 0.7, 2.0, 0.0),
                           "blue_2": (ball[0] * 0.7, -2.0, 0.0),
                           "yellow_0": (0.0, 6.0, 0.0), "yellow_1": (1.0, 6.0, 0.0), "yellow_2": (2.0, 6.0, 0.0)},
              ball=ball)
        total, poses = _play(env, team, 120)
        assert total.get("goal_area", 0) == 0
        field = poses[:, 1:]
        in_ga = (np.abs(field[..., 0]) > 11.0 - 0.75) & (np.abs(field[..., 1]) < 3.9 / 2)
        assert not in_ga.any()


def test_cambada_keeps_one_field_robot_in_each_penalty_area():
    # The ball in their penalty area, three attackers round it: only one goes in.
    env, team = _env(team_size=4)
    place(env, robots={"blue_0": (-10.5, 0.0, 0.0), "blue_1": (7.5, 1.0, 0.0), "blue_2": (7.5, -1.0, 0.0),
                       "blue_3": (7.0, 0.0, 0.0), "yellow_0": (0.0, 6.0, 0.0), "yellow_1": (1.0, 6.0, 0.0),
                       "yellow_2": (2.0, 6.0, 0.0), "yellow_3": (3.0, 6.0, 0.0)},
          ball=(9.5, 1.5), ball_vel=(0.0, 0.0))
    total, poses = _play(env, team, 200)
    assert total.get("penalty_area", 0) == 0
    in_pa = (poses[:, 1:, 0] > 11.0 - 2.25) & (np.abs(poses[:, 1:, 1]) < 6.9 / 2)
    assert in_pa.sum(1).max() <= 1


def test_cambada_set_piece_taker_kicks_rather_than_carries():
    # Our free kick in midfield: the Toucher plays it without a double touch.
    env, team = _env()
    place(env, robots={"blue_0": (-10.5, 0.0, 0.0), "blue_1": (-2.0, 1.0, 0.0), "blue_2": (-4.0, -3.0, 0.0),
                       "yellow_0": (10.5, 0.0, 0.0), "yellow_1": (6.0, -5.0, 0.0), "yellow_2": (6.0, 5.0, 0.0)},
          ball=(0.0, -1.0), phase="free_kick", restart_team="blue")
    total, _ = _play(env, team, 200)
    assert total.get("double_touch", 0) == 0 and total.get("kick", 0) >= 1


def test_cambada_under_lenient_rules_still_shoots_alone():
    env, team = _env(goal_touches=0, dribble_limit=0.0, area_rules=False, kickoff_positions=False,
                     double_touch_carry=False)
    place(env, robots={"blue_0": (-10.5, 0.0, 0.0), "blue_1": (5.0, 0.0, 0.0), "blue_2": (4.0, 3.5, 0.0),
                       "yellow_0": (-3.0, -6.0, 0.0), "yellow_1": (-4.0, -6.0, 0.0), "yellow_2": (-5.0, -6.0, 0.0)},
          ball=(5.27, 0.0), touched=("blue_1",))
    total, _ = _play(env, team, 60, stop_on=("goal",))
    assert total.get("goal", 0) == 1 and total.get("pass_completed", 0) == 0
    assert env.referee.phase[0] == KICKOFF or env.referee.phase[0] == PLAY
