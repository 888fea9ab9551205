"""The Goalie: bGoalieDefend on an arc before our goal, and clearing a slow ball out of our
penalty area. Team frame (x towards the goal attacked; our goal at x = -half_length), metres."""

from __future__ import annotations

import numpy as np

from agents.cambada import behaviours as bh
from agents.cambada.cycle import Cycle
from agents.cambada.geometry import norm2
from agents.cambada.kernels_support import goalie_clear_rows, goalie_rows, packed_params
from agents.cambada.roles import R
from agents.cambada.support import ball_heading
from soccer_env.config import RobotSpec
from soccer_env.referee import DROPPED_BALL, PLAY

SLOW_BALL = 1.0
"""A ball slower than this in our penalty area is cleared by the goalie, m/s."""


def goalie(c: Cycle, role: np.ndarray, keeper: int, robot: RobotSpec) -> bh.Command:
    """(B, n) Commands for the robots in the goalie role. Computed for the keeper's column
    ``keeper`` only (the other robots get a zero Command) unless a role override gives the
    goalie role to another robot too (then for all): bGoalieDefend, and a slow ball in our
    penalty area (the ball they believe, while in play or dropped) caught and kicked out
    towards the nearer side. Compiled (`kernels_support.goalie_rows`, and
    `kernels_support.goalie_clear_rows` when clearing), equal to `goalie_numpy`."""
    view, wm = c.view, c.wm
    shape = role.shape
    prm = packed_params(view.field, robot)
    vel, kick = np.empty(shape + (3,)), np.empty(shape)
    lob, dribble, clear = np.empty(shape, bool), np.empty(shape, bool), np.empty(shape, bool)
    if goalie_rows(role, keeper, view.pos, view.yaw, ball_heading(c), wm.ball, wm.ball_vel, view.phase, prm, vel, kick,
                   lob, dribble, clear):
        # The kick's heading to the clearing point (numpy's arctan2, as `behaviours.kick_at`).
        half = view.field.half_width
        away = np.zeros(view.pos.shape)
        away[..., 1] = np.where(wm.ball[..., 1] > 0, half * 0.6, -half * 0.6)
        goalie_clear_rows(clear, view.pos, view.yaw, wm.ball, wm.ball_vel, bh.heading_to(view.pos, away),
                          view.holding, c.obstacles, c.obstacle_ok, prm, vel, kick, dribble)
    return bh.Command(vel, kick, lob, dribble)


def goalie_numpy(c: Cycle, role: np.ndarray, keeper: int, robot: RobotSpec) -> bh.Command:
    """The numpy reference of `goalie`."""
    view, wm, fs = c.view, c.wm, c.view.field
    others = (role == R["goalie"]) & (np.arange(c.n) != keeper)[None]
    g = slice(keeper, keeper + 1) if keeper >= 0 and not others.any() else slice(None)
    pos, yaw, hold = view.pos[:, g], view.yaw[:, g], view.holding[:, g]
    obstacles, obstacle_ok = c.obstacles[:, g], c.obstacle_ok[:, g]
    ball, ball_vel = wm.ball[:, g], wm.ball_vel[:, g]
    defend = bh.goalie_defend(pos, yaw, ball, ball_vel, fs.half_length, fs.goal_width, robot)
    cmd = bh.Command.moving(defend)
    # Clear a slow ball in our penalty area towards the nearer side (our set pieces: the Toucher's).
    in_area = (ball[..., 0] < -fs.half_length + fs.penalty_area_depth) & (
        np.abs(ball[..., 1]) < fs.penalty_area_width / 2)
    slow = norm2(ball_vel) < SLOW_BALL
    live = (view.phase == PLAY) | (view.phase == DROPPED_BALL)
    clear = in_area & slow & live[:, None]
    if clear.any():
        away = np.broadcast_to(np.array([0.0, 0.0]), pos.shape).copy()
        away[..., 1] = np.where(ball[..., 1] > 0, fs.half_width * 0.6, -fs.half_width * 0.6)
        catch = bh.approach_and_catch(pos, yaw, ball, ball_vel, away, obstacles, obstacle_ok, robot)
        kick = bh.kick_at(pos, yaw, away, hold, np.ones(yaw.shape), obstacles, obstacle_ok, robot,
                          tolerance=np.radians(20))
        cmd = cmd.where(clear, catch.where(hold, kick))
    out = bh.Command.zeros(c.B, c.n)
    out.vel[:, g], out.kick[:, g], out.lob[:, g], out.dribble[:, g] = cmd.vel, cmd.kick, cmd.lob, cmd.dribble
    return out
