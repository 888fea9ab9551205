"""Time-to-ball prediction: who reaches the ball first (implicit coordination).

`TimeToBall` is the interface; `AnalyticTimeToBall` is the first, analytic model: turn to
face the ball at the robot's turn rate while accelerating at the linear limit towards it,
with the ball's motion taken into account by fixed-point iteration on the meeting time.
`LearnedTimeToBall` is the model learned offline from experience (docs/domain.md §4): a
small MLP on robot-relative features (`time_features`), trained by `training.time_model` on
simulated runs of the Striker's approach (`behaviours.approach_and_catch`) and shipped as
``data/time_to_ball.npz``; it is evaluated in pure numpy.

All models work in the team frame (x towards the goal attacked): positions in m, headings in
rad, velocities in m/s, times in s; any leading dimensions broadcast.
"""

from __future__ import annotations

import json
import pathlib
from typing import Protocol

import numpy as np

from agents.cambada.geometry import flat_rows, norm2
from agents.cambada.kernels import SEARCH_GROWTH, SEARCH_STEP, time_to_ball_rows

from soccer_env.config import RobotSpec


class TimeToBall(Protocol):
    def predict(self, pos: np.ndarray, yaw: np.ndarray, vel: np.ndarray, ball: np.ndarray,
                ball_vel: np.ndarray) -> np.ndarray:
        """Seconds for robots at ``pos`` (..., 2), heading ``yaw`` (...), velocity ``vel``
        (..., 2) to reach a ball at ``ball`` (..., 2) moving with ``ball_vel`` (..., 2)."""


class AnalyticTimeToBall:
    """Distance, heading and speed limits (see module doc). ``reach`` is the distance at
    which the robot has the ball (its mouth), m; turning to face the ball overlaps the run
    in part, so ``turn_weight`` of the turning time is added.

    For a moving ball the result is the *earliest* meeting: the smallest t at which the robot
    can be where the ball will be after t s, found by stepping t up to ``horizon`` s (steps of
    `kernels.SEARCH_STEP` + `kernels.SEARCH_GROWTH` t, interpolated linearly at the crossing).
    The fixed-point iteration alone (``horizon=0``, and beyond the horizon) may settle on a
    later meeting: for a ball rolling straight at a robot it chased the ball past the robot
    (0.56 s instead of 0.26 s for a ball 1.2 m away at 3 m/s), so a robot standing in an
    opponent's dribbling path lost the Striker role to a teammate running in from aside.
    """

    def __init__(self, robot: RobotSpec | None = None, reach: float = 0.3, iterations: int = 3,
                 ball_decel: float = 0.4, turn_weight: float = 0.5, horizon: float = 4.0) -> None:
        self.robot = robot or RobotSpec()
        self.reach, self.iterations, self.ball_decel = reach, iterations, ball_decel
        self.turn_weight, self.horizon = turn_weight, horizon

    def predict(self, pos: np.ndarray, yaw: np.ndarray, vel: np.ndarray, ball: np.ndarray,
                ball_vel: np.ndarray) -> np.ndarray:
        """See `TimeToBall.predict`; compiled (`kernels.time_to_ball_rows`), equal to
        `predict_numpy`."""
        r = self.robot
        lead = np.broadcast_shapes(np.shape(pos), np.shape(vel), np.shape(ball), np.shape(ball_vel))[:-1]

        def flat(x, tail):
            return flat_rows(x, lead, tail)

        out = np.empty(int(np.prod(lead)))
        time_to_ball_rows(flat(pos, (2,)), flat(yaw, ()), flat(vel, (2,)), flat(ball, (2,)), flat(ball_vel, (2,)),
                          float(r.max_speed), float(r.max_accel), float(r.max_turn_rate), float(self.reach),
                          int(self.iterations), float(self.ball_decel), float(self.turn_weight), float(self.horizon),
                          out)
        return out.reshape(lead)

    def packed(self) -> np.ndarray:
        """(8,) float64 the model for the fused kernels (`kernels_roles`): max speed m/s,
        max acceleration m/s^2, max turn rate rad/s, reach m, iterations, ball deceleration
        m/s^2, turn weight, horizon s (rebuilt when an attribute changed)."""
        r = self.robot
        key = (r.max_speed, r.max_accel, r.max_turn_rate, self.reach, self.iterations, self.ball_decel,
               self.turn_weight, self.horizon)
        if getattr(self, "_packed_key", None) != key:
            self._packed = np.array([float(k) for k in key])
            self._packed_key = key
        return self._packed

    def _needed(self, t: np.ndarray, pos, yaw, vel, ball, ball_vel) -> np.ndarray:
        """Seconds the robots need to reach where the ball will be after ``t`` s."""
        r = self.robot
        speed_b = norm2(ball_vel)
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
        return t_run + self.turn_weight * turn

    def predict_numpy(self, pos: np.ndarray, yaw: np.ndarray, vel: np.ndarray, ball: np.ndarray,
                      ball_vel: np.ndarray) -> np.ndarray:
        """The numpy reference of `predict`."""
        shape = np.broadcast_shapes(np.shape(pos), np.shape(vel), np.shape(ball), np.shape(ball_vel))
        pos, vel, ball, ball_vel = (np.broadcast_to(x, shape) for x in (pos, vel, ball, ball_vel))
        yaw = np.broadcast_to(yaw, shape[:-1])
        args = (pos, yaw, vel, ball, ball_vel)
        out = np.full(shape[:-1], np.nan)
        if self.horizon > 0:  # the earliest meeting (see the class doc)
            moving = norm2(ball_vel) > 0
            t = np.zeros(shape[:-1])
            f = self._needed(t, *args)
            out = np.where(moving & (f <= 0), 0.0, out)
            active = moving & (f > 0)
            while active.any():
                h = SEARCH_STEP + SEARCH_GROWTH * t
                g = self._needed(t + h, *args) - (t + h)
                hit = active & (g <= 0)
                out = np.where(hit, t + h * f / np.where(hit, f - g, 1.0), out)
                active &= ~hit
                t, f = np.where(active, t + h, t), np.where(active, g, f)
                active &= t < self.horizon
        t = np.zeros(shape[:-1])
        for _ in range(self.iterations):
            t = self._needed(t, *args)
        return np.where(np.isnan(out), t, out)


DEFAULT_MODEL = pathlib.Path(__file__).parent / "data" / "time_to_ball.npz"
"""The shipped learned model (see `training.time_model`)."""

BLOCK = 2**19
"""Largest rows x fan-in x fan-out of one matrix product in `LearnedTimeToBall.predict`."""

FEATURES = ("distance", "cos_heading", "sin_heading", "robot_v_along", "robot_v_across", "ball_v_along",
            "ball_v_across", "cos_goal", "sin_goal", "ball_speed")
"""Names of the `time_features` columns."""


def time_features(pos: np.ndarray, yaw: np.ndarray, vel: np.ndarray, ball: np.ndarray, ball_vel: np.ndarray,
                  goal: np.ndarray) -> np.ndarray:
    """Robot-relative features of an approach, (..., len(FEATURES)) float64.

    The reference frame is the ball frame of the robot: x along robot -> ball, y 90 degrees
    anticlockwise from it. Mirroring a situation about that axis mirrors the approach (the
    field's shape aside), so every lateral quantity is multiplied by the sign of the goal's
    lateral side and ``sin_goal`` is >= 0.

    Args:
        pos: (..., 2) robot centres, m (team frame).
        yaw: (...) robot headings, rad (team frame).
        vel: (..., 2) robot velocities, m/s (team frame).
        ball: (..., 2) ball centres, m.
        ball_vel: (..., 2) ball velocities, m/s.
        goal: (2,) or (..., 2) the point the approach lines up with (the opponent goal), m.

    Columns (`FEATURES`): robot-ball distance (m); cos and sin of the robot's heading in the
    ball frame (1 = facing the ball); robot velocity along and across the robot -> ball line
    (m/s, + towards the ball); ball velocity along and across it (m/s, + away from the robot);
    cos and sin of the angle from robot -> ball to ball -> goal (cos 1 = the robot is already
    behind the ball, no detour); ball speed (m/s).
    """
    pos, yaw, vel, ball, ball_vel = np.broadcast_arrays(pos, yaw[..., None], vel, ball, ball_vel)
    yaw = yaw[..., 0]
    rel = ball - pos
    d = np.hypot(rel[..., 0], rel[..., 1])
    # Direction robot -> ball (the heading when the robot sits on the ball).
    near = d < 1e-9
    ex = np.where(near, np.cos(yaw), rel[..., 0] / np.where(near, 1.0, d))
    ey = np.where(near, np.sin(yaw), rel[..., 1] / np.where(near, 1.0, d))
    g = np.asarray(goal, float) - ball
    gn = np.maximum(np.hypot(g[..., 0], g[..., 1]), 1e-9)
    cos_goal = (g[..., 0] * ex + g[..., 1] * ey) / gn
    sin_goal = (-g[..., 0] * ey + g[..., 1] * ex) / gn
    side = np.where(sin_goal < 0, -1.0, 1.0)
    c, s = np.cos(yaw), np.sin(yaw)
    out = np.empty(d.shape + (len(FEATURES),))
    out[..., 0] = d
    out[..., 1] = c * ex + s * ey
    out[..., 2] = side * (-c * ey + s * ex)
    out[..., 3] = vel[..., 0] * ex + vel[..., 1] * ey
    out[..., 4] = side * (-vel[..., 0] * ey + vel[..., 1] * ex)
    out[..., 5] = ball_vel[..., 0] * ex + ball_vel[..., 1] * ey
    out[..., 6] = side * (-ball_vel[..., 0] * ey + ball_vel[..., 1] * ex)
    out[..., 7] = cos_goal
    out[..., 8] = np.abs(sin_goal)
    out[..., 9] = np.hypot(ball_vel[..., 0], ball_vel[..., 1])
    return out


class LearnedTimeToBall:
    """Time to the ball learned from simulated approaches (see module doc).

    A multilayer perceptron (tanh hidden layers, softplus output, so times are > 0) on the
    standardised `time_features`, loaded from an ``.npz`` written by `training.time_model`
    (default: the shipped `DEFAULT_MODEL`). It predicts the time until the Striker's approach,
    coming from behind the ball with respect to the opponent goal, holds the ball with its
    dribbler, s. The goal point is the one the model was trained with (``goal``, team frame,
    m) unless given.
    """

    def __init__(self, path: str | pathlib.Path | None = None, goal: np.ndarray | None = None) -> None:
        self.path = pathlib.Path(path) if path is not None else DEFAULT_MODEL
        with np.load(self.path, allow_pickle=False) as z:
            layers = int(z["layers"])
            self.weights = [np.ascontiguousarray(z[f"w{i}"], dtype=np.float64) for i in range(layers)]
            self.biases = [np.ascontiguousarray(z[f"b{i}"], dtype=np.float64) for i in range(layers)]
            self.mean = np.asarray(z["mean"], np.float64)
            self.std = np.asarray(z["std"], np.float64)
            self.goal = np.asarray(z["goal"], np.float64) if goal is None else np.asarray(goal, np.float64)
            self.info = json.loads(str(z["meta"])) if "meta" in z else {}
        if self.weights[0].shape[0] != len(FEATURES):
            raise ValueError(f"{self.path}: the model takes {self.weights[0].shape[0]} features, "
                             f"time_features gives {len(FEATURES)}")
        # Fold the standardisation into the first layer: (x - m) / s @ W + b = x @ W' + b'.
        self._w0 = self.weights[0] / self.std[:, None]
        self._b0 = self.biases[0] - (self.mean / self.std) @ self.weights[0]
        # Rows per block: small matrix products stay single-threaded in OpenBLAS (a threaded
        # small product on a loaded machine can take 100 times longer).
        self._rows = max(64, BLOCK // max(w.shape[0] * w.shape[1] for w in self.weights))

    def predict(self, pos: np.ndarray, yaw: np.ndarray, vel: np.ndarray, ball: np.ndarray,
                ball_vel: np.ndarray) -> np.ndarray:
        """Seconds for robots at ``pos`` (..., 2), heading ``yaw`` (...), velocity ``vel``
        (..., 2) to hold a ball at ``ball`` (..., 2) moving with ``ball_vel`` (..., 2); team
        frame, leading dimensions broadcast."""
        x = time_features(pos, yaw, vel, ball, ball_vel, self.goal)
        lead = x.shape[:-1]
        x = x.reshape(-1, x.shape[-1])
        out = np.empty(len(x))
        for i in range(0, len(x), self._rows):
            out[i:i + self._rows] = self._forward(x[i:i + self._rows])
        return out.reshape(lead)

    def _forward(self, x: np.ndarray) -> np.ndarray:
        h = np.tanh(x @ self._w0 + self._b0)
        for w, b in zip(self.weights[1:-1], self.biases[1:-1]):
            h = np.tanh(h @ w + b)
        z = h @ self.weights[-1][:, 0] + self.biases[-1][0]
        return np.logaddexp(z, 0.0)  # softplus
