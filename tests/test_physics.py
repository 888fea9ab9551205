"""Physics sanity: speed and acceleration limits, kicker, dribbler, batch == single."""

import numpy as np

from soccer_env.config import BallSpec, RobotSpec
from soccer_env.field import FieldSpec
from soccer_env.physics import Physics

R = RobotSpec()


def make(num_fields=1, n=1):
    p = Physics(FieldSpec(), n, n, R, BallSpec(), 0.005, 8, num_fields=num_fields, nthread=1)
    pose = p.robot_pose()
    pose[:, :, :2] = np.array([[-8.0 + 2 * k, -5.0] for k in range(2 * n)])
    p.clear_ball(np.arange(num_fields), np.tile([[5.0, 5.0]], (num_fields, 1)))
    return p


def control(p, command=None, kick=None, lob=None, dribble=None):
    B, N = p.num_fields, p.num_robots
    command = np.zeros((B, N, 3)) if command is None else command
    z = np.zeros((B, N))
    return p.control(command, z if kick is None else kick, z.astype(bool) if lob is None else lob,
                     z.astype(bool) if dribble is None else dribble)


def test_full_speed_reaches_and_respects_limit():
    p = make()
    cmd = np.zeros((1, 2, 3))
    cmd[0, 0] = [10.0, 10.0, 0.0]  # asks for more than the limit, diagonally
    speeds = []
    for _ in range(60):
        control(p, cmd)
        p.step()
        speeds.append(np.hypot(*p.robot_vel()[0, 0, :2]))
    speeds = np.array(speeds)
    assert abs(speeds[-1] - R.max_speed) < 1e-3
    assert speeds.max() <= R.max_speed * (1 + 1e-6)
    # acceleration limit: after 0.4 s of a standing start at most a*t (plus one period of slack)
    assert speeds[9] <= R.max_accel * 0.44 + 1e-6


def test_turn_rate_limit():
    p = make()
    cmd = np.zeros((1, 2, 3))
    cmd[0, 0, 2] = 100.0
    for _ in range(40):
        control(p, cmd)
        p.step()
    assert abs(p.robot_vel()[0, 0, 2] - R.max_turn_rate) < 1e-2


def _ball_in_front(p, dist=0.27):
    pose = p.robot_pose()
    pose[0, 0] = (-8.0, 0.0, 0.0)
    p.clear_ball(np.array([0]), np.array([[-8.0 + dist, 0.0]]))


def test_full_power_flat_kick_speed_and_deceleration():
    p = make()
    _ball_in_front(p)
    kick = np.zeros((1, 2))
    kick[0, 0] = 1.0
    res = control(p, kick=kick)
    assert res.kicked[0, 0]
    speeds = []
    for _ in range(50):
        p.step()
        control(p)
        speeds.append(np.linalg.norm(p.ball_vel()[0]))
    speeds = np.array(speeds)
    assert abs(speeds[0] - R.flat_kick_speed) < 0.1
    assert p.ball_pos()[0, 2] < BallSpec().radius + 0.01  # stays on the floor
    decel = (speeds[0] - speeds[-1]) / (49 * 0.04)
    assert 0.2 < decel < 1.5  # rolling resistance, m/s^2
    assert speeds.max() < R.flat_kick_speed + 0.1  # never speeds up
    assert speeds[25] < speeds[5] - 0.2 and speeds[49] < speeds[25] - 0.2  # keeps slowing down


def test_lob_leaves_the_floor():
    p = make()
    _ball_in_front(p)
    kick = np.zeros((1, 2))
    kick[0, 0] = 1.0
    control(p, kick=kick, lob=np.array([[True, False]]))
    heights = []
    for _ in range(20):
        p.step()
        heights.append(p.ball_pos()[0, 2])
    assert max(heights) > 1.0


def test_no_kick_when_ball_is_not_in_front():
    p = make()
    pose = p.robot_pose()
    pose[0, 0] = (-8.0, 0.0, 0.0)
    p.clear_ball(np.array([0]), np.array([[-8.3, 0.0]]))  # behind
    kick = np.zeros((1, 2))
    kick[0, 0] = 1.0
    assert not control(p, kick=kick).kicked.any()
    p.clear_ball(np.array([0]), np.array([[-8.0 + 0.2, 0.25]]))  # beside, outside 25 degrees
    assert not control(p, kick=kick).kicked.any()


def test_held_ball_stays_through_a_turn():
    p = make()
    _ball_in_front(p, 0.30)
    dribble = np.array([[True, False]])
    cmd = np.zeros((1, 2, 3))
    cmd[0, 0] = [1.5, 0.0, 9.0]  # forward while turning as fast as allowed with the ball
    errors = []
    for _ in range(75):  # 3 s: more than a full turn
        res = control(p, cmd, dribble=dribble)
        p.step()
        x, y, yaw = p.robot_pose()[0, 0]
        mouth = np.array([x + R.mouth_distance * np.cos(yaw), y + R.mouth_distance * np.sin(yaw)])
        errors.append(np.linalg.norm(p.ball_pos()[0, :2] - mouth))
    assert res.holding[0, 0]
    assert abs(p.robot_pose()[0, 0, 2]) > 2 * np.pi * 0.9 * 1.2  # turned more than a full circle
    assert max(errors[5:]) < 0.03


def test_batch_matches_single_mjdata():
    single, batch = make(1, 2), make(3, 2)
    rng = np.random.default_rng(0)
    for _ in range(50):
        cmd = rng.uniform(-3, 3, (1, 4, 3))
        control(single, cmd)
        control(batch, np.repeat(cmd, 3, axis=0))
        single.step()
        batch.step()
    assert np.array_equal(np.repeat(single.qpos, 3, axis=0), batch.qpos)


def test_state_views_are_live():
    p = make(2)
    assert np.shares_memory(p.robot_pose(), p.qpos)
    assert np.shares_memory(p.robot_vel(), p.qvel)
    assert np.shares_memory(p.ball_pos(), p.qpos)


def test_ball_fight_nobody_holds():
    p = make()
    pose = p.robot_pose()
    pose[0, 0] = (-8.0, 0.0, 0.0)
    pose[0, 1] = (-8.0 + 0.6, 0.0, np.pi)  # facing each other, the ball between the mouths
    p.clear_ball(np.array([0]), np.array([[-7.7, 0.0]]))
    dribble = np.array([[True, True]])
    for _ in range(5):
        res = control(p, dribble=dribble)
        p.step()
    assert not res.holding.any()
    # The rival leaves: the remaining dribbler takes the ball.
    pose[0, 0] = (-8.0, 0.0, 0.0)
    pose[0, 1] = (5.0, 5.0, 0.0)
    p.clear_ball(np.array([0]), np.array([[-7.72, 0.0]]))
    res = control(p, dribble=dribble)
    assert res.holding[0].tolist() == [True, False]


def _holds_numpy(held, dribble, kicked, in_zone, fwd, side, dist):
    """The dribbler's rule in numpy (as `Physics.control` had it): the reference of
    `kernels.hold_update`."""
    mouth_err = np.hypot(fwd - R.mouth_distance, side)
    fight = ((in_zone & dribble & ~kicked).sum(axis=1) >= 2)[:, None]
    keep = held & dribble & ~kicked & (mouth_err < R.hold_break_distance) & ~fight
    want = dribble & in_zone & ~kicked & ~keep.any(axis=1, keepdims=True) & ~fight
    first = np.argmin(np.where(want, dist, np.inf), axis=1)
    rows = np.flatnonzero(want.any(axis=1))
    keep[rows, first[rows]] = True
    return keep


def test_hold_update_is_the_dribbler_rule_on_random_states():
    from soccer_env import kernels

    rng = np.random.default_rng(3)
    seen = {"fight": 0, "kept": 0, "new": 0}
    for _ in range(400):
        B, N = rng.integers(1, 6), rng.integers(2, 11)
        held = np.zeros((B, N), bool)
        held[np.arange(B), rng.integers(0, N, B)] = rng.random(B) < 0.6
        dribble, kicked, in_zone = rng.random((B, N)) < 0.6, rng.random((B, N)) < 0.1, rng.random((B, N)) < 0.4
        fwd = R.mouth_distance + rng.normal(0, R.hold_break_distance, (B, N))
        side = rng.normal(0, R.hold_break_distance, (B, N))
        dist = rng.uniform(0.1, 0.5, (B, N))
        out = np.empty_like(held)
        changed = kernels.hold_update(held, dribble, kicked, in_zone, fwd, side, R.mouth_distance,
                                      R.hold_break_distance, out)
        ref = _holds_numpy(held, dribble, kicked, in_zone, fwd, side, dist)
        assert np.array_equal(out, ref) and changed == (not np.array_equal(ref, held))
        seen["fight"] += int(((in_zone & dribble & ~kicked).sum(1) >= 2).sum())
        seen["kept"] += int((out & held).sum())
        seen["new"] += int((out & ~held).sum())
    assert min(seen.values()) > 10, seen  # every branch met
