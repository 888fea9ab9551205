"""Simple batched teams: random motion, chase-ball ("kiddie soccer") and static.

All act in the team's attacking frame on all fields at once (no loop over fields).
"""

from __future__ import annotations

import numpy as np

from soccer_env.teams import TeamView

ACT_DIM = 6


class RandomTeam:
    """Uniform random motion actions in [-1, 1] (seeded by ``reset``)."""

    def __init__(self) -> None:
        self._rng = np.random.default_rng()
        self._n = 0

    def reset(self, seed: int | None, team: str, sizes: tuple[int, int], num_fields: int) -> None:
        self._rng = np.random.default_rng(seed)
        self._n = sizes[0]

    def act(self, view: TeamView) -> np.ndarray:
        return self._rng.uniform(-1.0, 1.0, (view.num_fields, view.n, ACT_DIM))


class StaticTeam:
    """Robots stand still, dribbler off."""

    def reset(self, seed: int | None, team: str, sizes: tuple[int, int], num_fields: int) -> None:
        pass

    def act(self, view: TeamView) -> np.ndarray:
        return np.zeros((view.num_fields, view.n, ACT_DIM))


class ChaseTeam:
    """Kiddie soccer: every robot runs at the ball, gets behind it and kicks at the goal.

    A robot heads for a point ``behind`` metres behind the ball on the goal-ball line
    when it is not yet behind the ball, else straight for the ball, turning to face the
    goal near the ball, dribbler on. Once it holds the ball it dribbles towards the goal
    and shoots at full power when the goal mouth lies within its heading's tolerance
    (at most ``aim`` rad, tighter with distance) and it is closer than ``shot_range``.
    """

    def __init__(self, behind: float = 0.45, aim: float = 0.25, turn_gain: float = 4.0,
                 shot_range: float = 8.0) -> None:
        self.behind, self.aim, self.turn_gain, self.shot_range = behind, aim, turn_gain, shot_range

    def reset(self, seed: int | None, team: str, sizes: tuple[int, int], num_fields: int) -> None:
        pass

    def act(self, view: TeamView) -> np.ndarray:
        goal = np.array([view.field.half_length, 0.0])
        pos, yaw = view.pos, view.yaw
        # Each robot chases the ball it perceives itself (the true ball with full information).
        ball = view.perception.ball if view.sensed else view.ball_pos[:, None, :2]
        to_goal = goal - ball
        to_goal /= np.maximum(np.linalg.norm(to_goal, axis=-1, keepdims=True), 1e-6)
        rel = ball - pos
        dist = np.linalg.norm(rel, axis=-1)
        holding = view.holding
        # Behind the ball when the robot lies on the far side of the ball from the goal.
        behind = (rel * to_goal).sum(-1) > 0.5 * dist
        approach = ball - self.behind * to_goal
        target = np.where((behind | (dist < 0.5))[..., None], ball, approach)
        target = np.where(holding[..., None], goal, target)
        move = target - pos
        mdist = np.linalg.norm(move, axis=-1, keepdims=True)
        v_world = move / np.maximum(mdist, 1e-6) * np.minimum(1.0, mdist / 0.6 + 0.3)
        c, s = np.cos(yaw), np.sin(yaw)
        vx = c * v_world[..., 0] + s * v_world[..., 1]
        vy = -s * v_world[..., 0] + c * v_world[..., 1]
        gdir = goal - pos
        goal_dist = np.linalg.norm(gdir, axis=-1)
        face = np.where((dist < 1.0)[..., None], gdir, rel)
        want = np.arctan2(face[..., 1], face[..., 0])
        err = (want - yaw + np.pi) % (2 * np.pi) - np.pi
        omega = np.clip(self.turn_gain * err / 9.4, -1.0, 1.0)
        goal_err = (np.arctan2(gdir[..., 1], gdir[..., 0]) - yaw + np.pi) % (2 * np.pi) - np.pi
        tolerance = np.minimum(self.aim, np.arctan2(0.6 * view.field.goal_width / 2, goal_dist))
        kick = (dist < 0.42) & (np.abs(goal_err) < tolerance) & (goal_dist < self.shot_range)
        out = np.empty(yaw.shape + (ACT_DIM,))
        out[..., 0] = vx
        out[..., 1] = vy
        out[..., 2] = omega
        out[..., 3] = np.where(kick, 1.0, -1.0)
        out[..., 4] = -1.0
        out[..., 5] = np.where(dist < 1.0, 1.0, -1.0)
        return out


