"""Time-to-ball prediction: who reaches the ball first (implicit coordination).

`TimeToBall` is the interface; `AnalyticTimeToBall` is the first, analytic model: turn to
face the ball at the robot's turn rate while accelerating at the linear limit towards it,
with the ball's motion taken into account by fixed-point iteration on the meeting time.
A learned model (the comms issue) replaces it behind the same interface.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from agents.cambada.geometry import norm2

from soccer_env.config import RobotSpec


class TimeToBall(Protocol):
    def predict(self, pos: np.ndarray, yaw: np.ndarray, vel: np.ndarray, ball: np.ndarray,
                ball_vel: np.ndarray) -> np.ndarray:
        """Seconds for robots at ``pos`` (..., 2), heading ``yaw`` (...), velocity ``vel``
        (..., 2) to reach a ball at ``ball`` (..., 2) moving with ``ball_vel`` (..., 2)."""


class AnalyticTimeToBall:
    """Distance, heading and speed limits (see module doc). ``reach`` is the distance at
    which the robot has the ball (its mouth), m; turning to face the ball overlaps the run
    in part, so ``turn_weight`` of the turning time is added."""

    def __init__(self, robot: RobotSpec | None = None, reach: float = 0.3, iterations: int = 3,
                 ball_decel: float = 0.4, turn_weight: float = 0.5) -> None:
        self.robot = robot or RobotSpec()
        self.reach, self.iterations, self.ball_decel = reach, iterations, ball_decel
        self.turn_weight = turn_weight

    def predict(self, pos: np.ndarray, yaw: np.ndarray, vel: np.ndarray, ball: np.ndarray,
                ball_vel: np.ndarray) -> np.ndarray:
        r = self.robot
        t = np.zeros(pos.shape[:-1])
        speed_b = norm2(ball_vel)
        for _ in range(self.iterations):
            # Where the (decelerating) ball will be after t seconds.
            stop = speed_b / self.ball_decel
            tt = np.minimum(t, stop)
            travel = speed_b * tt - 0.5 * self.ball_decel * tt**2
            direction = ball_vel / np.maximum(speed_b, 1e-9)[..., None]
            meet = ball + direction * travel[..., None]
            rel = meet - pos
            d = np.maximum(norm2(rel) - self.reach, 0.0)
            unit = rel / np.maximum(norm2(rel), 1e-9)[..., None]
            v0 = np.clip((vel * unit).sum(-1), -r.max_speed, r.max_speed)  # current speed towards it
            # Accelerate from v0 to max speed, then cruise.
            t_acc = (r.max_speed - v0) / r.max_accel
            d_acc = (r.max_speed**2 - v0**2) / (2 * r.max_accel)
            t_run = np.where(d > d_acc, t_acc + (d - d_acc) / r.max_speed,
                             (-v0 + np.sqrt(np.maximum(v0**2 + 2 * r.max_accel * d, 0.0))) / r.max_accel)
            heading = np.arctan2(rel[..., 1], rel[..., 0])
            turn = np.abs((heading - yaw + np.pi) % (2 * np.pi) - np.pi) / r.max_turn_rate
            t = t_run + self.turn_weight * turn
        return t
