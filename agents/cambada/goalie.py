"""The Goalie: bGoalieDefend on an arc before our goal, and clearing a slow ball out of our
penalty area. Team frame (x towards the goal attacked; our goal at x = -half_length), metres."""

from __future__ import annotations

import numpy as np

from agents.cambada import behaviours as bh
from agents.cambada.cycle import Cycle
from agents.cambada.geometry import norm2
from agents.cambada.roles import R
from soccer_env.config import RobotSpec
from soccer_env.referee import DROPPED_BALL, PLAY

SLOW_BALL = 1.0
"""A ball slower than this in our penalty area is cleared by the goalie, m/s."""


def goalie(c: Cycle, role: np.ndarray, keeper: int, robot: RobotSpec) -> bh.Command:
    """(B, n) Commands for the robots in the goalie role. Computed for the keeper's column
    ``keeper`` only (the other robots get a zero Command) unless a role override gives the
    goalie role to another robot too (then for all)."""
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
