"""The pass protocol over the team radio (DOMAIN.md section 3).

Pass flags per robot (`FLAGS`): READY (receiver aligned and waiting), TRYING_TO_PASS
(passer aligning to its receiver), BALL_PASSED (kick made). The Passer sets
TRYING_TO_PASS with its receiver's index, aligns, waits for that receiver's READY, kicks,
sets BALL_PASSED and returns to its position. The Receiver, seeing a TRYING_TO_PASS aimed
at it, aligns to the passer, sets READY and, once BALL_PASSED, catches the ball. The pass
is aborted (all back to free play) when the ball leaves a ``corridor`` around the pass
line after the kick, when the passer has not kicked within ``align_time``, or when the
ball has been moving for ``flight_time`` without being caught.

A receiving spot is good when it is ``min_distance``-``max_distance`` from the ball, its
line from the ball passes opponents at ``clearance`` or more, and it lies further
towards the opponent goal than the passer (facing the goal).
"""

from __future__ import annotations

import numpy as np

from agents.cambada.geometry import norm2

from agents.cambada.behaviours import path_clear

NONE, READY, TRYING, PASSED = 0, 1, 2, 3
FLAGS = ("none", "ready", "trying_to_pass", "ball_passed")


class PassProtocol:
    """Pass flags, targets and clocks of every robot on B fields."""

    def __init__(self, num_fields: int, n: int, corridor: float = 1.0, align_time: float = 1.5,
                 flight_time: float = 9.0, min_distance: float = 2.0, max_distance: float = 7.0,
                 clearance: float = 1.0) -> None:
        self.corridor, self.align_time, self.flight_time = corridor, align_time, flight_time
        self.min_distance, self.max_distance, self.clearance = min_distance, max_distance, clearance
        self.flag = np.zeros((num_fields, n), dtype=np.int64)
        self.target = np.full((num_fields, n), -1)
        self.clock = np.zeros((num_fields, n))
        self.origin = np.zeros((num_fields, n, 2))

    def reset(self, fields: np.ndarray) -> None:
        self.flag[fields] = NONE
        self.target[fields] = -1
        self.clock[fields] = 0.0

    def choose_receiver(self, pos: np.ndarray, mates: np.ndarray, mate_ok: np.ndarray, opps: np.ndarray,
                        opp_ok: np.ndarray, eligible: np.ndarray) -> np.ndarray:
        """(B, n) best receiver index for each robot as a passer (-1: no good spot).

        ``mates`` (B, n, n, 2) as each robot believes; ``eligible`` (B, n) field players.
        """
        B, n = pos.shape[:2]
        a = np.broadcast_to(pos[:, :, None, :], mates.shape)
        d = norm2(mates - a)
        ahead = mates[..., 0] > a[..., 0] + 0.5
        ok = mate_ok & eligible[:, None, :] & ahead & (d >= self.min_distance) & (d <= self.max_distance)
        ok &= ~np.eye(n, dtype=bool)[None]
        if not ok.any():
            return np.full((B, n), -1)
        obs = np.broadcast_to(opps[:, :, None], (B, n, n) + opps.shape[2:])
        obs_ok = np.broadcast_to(opp_ok[:, :, None], (B, n, n, opps.shape[2]))
        clear = path_clear(a, mates, obs, obs_ok, self.clearance)
        score = np.where(ok & clear, mates[..., 0], -np.inf)
        best = np.argmax(score, axis=-1)
        good = np.isfinite(np.take_along_axis(score, best[..., None], -1)[..., 0])
        return np.where(good, best, -1)

    def incoming(self, inbox_flag: np.ndarray, inbox_target: np.ndarray, fresh: np.ndarray) -> np.ndarray:
        """(B, n) index of the teammate passing to each robot (-1 none), from the radio."""
        n = inbox_flag.shape[-1]
        me = np.arange(n)[None, :, None]
        aimed = fresh & ((inbox_flag == TRYING) | (inbox_flag == PASSED)) & (np.round(inbox_target) == me)
        who = np.argmax(aimed, axis=-1)
        return np.where(aimed.any(-1), who, -1)

    def kick_power(self, distance: np.ndarray, min_speed: float, max_speed: float, arrive: float = 1.5,
                   decel: float = 0.4) -> np.ndarray:
        """Kick power in (0, 1] so a flat pass over ``distance`` m arrives at about ``arrive`` m/s."""
        v0 = np.sqrt(arrive**2 + 2 * decel * distance) + 0.8
        return np.clip((v0 - min_speed) / (max_speed - min_speed), 0.02, 1.0)

    def off_corridor(self, ball: np.ndarray, receiver_pos: np.ndarray) -> np.ndarray:
        """(B, n) bool: for each passer, the ball (B, n, 2) left the corridor around the
        line from where it kicked (``origin``) to its receiver (B, n, 2)."""
        a, b = self.origin, receiver_pos
        ab = b - a
        L = np.maximum(norm2(ab), 1e-9)
        u = ab / L[..., None]
        rel = ball - a
        t = (rel * u).sum(-1)
        lateral = np.abs(rel[..., 0] * u[..., 1] - rel[..., 1] * u[..., 0])
        return (lateral > self.corridor) | (t < -self.corridor) | (t > L + 2 * self.corridor)
