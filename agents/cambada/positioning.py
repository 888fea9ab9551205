"""Positioning assignment by the coach (docs/domain.md §3.7), batched over fields.

Inputs: positioning targets in priority order, the ball, the active field players (the
goalkeeper is excluded). The positioning closest to the ball goes first (its robot
usually becomes the Striker), then the others in the formation's order; each is given to
the closest free robot; assignment stops when no robot is free. `Coach` runs it
periodically for the team.
"""

from __future__ import annotations

import numpy as np

from agents.cambada.formation import Formation
from agents.cambada.geometry import norm2
from agents.cambada.kernels import greedy_assign
from agents.cambada.kernels_support import coach_rows
from soccer_env.field import FieldSpec


def priority_order(targets: np.ndarray, ball: np.ndarray) -> np.ndarray:
    """(B, k) positioning indices: the one closest to the ball, then the rest in order."""
    B, k = targets.shape[:2]
    first = np.argmin(norm2(targets - ball[:, None, :]), axis=1)
    order = np.tile(np.arange(k), (B, 1))
    rest = order[order != first[:, None]].reshape(B, k - 1) if k > 1 else np.zeros((B, 0), dtype=int)
    return np.concatenate([first[:, None], rest], axis=1)


def assign(targets: np.ndarray, robots: np.ndarray, active: np.ndarray, order: np.ndarray) -> np.ndarray:
    """Greedy assignment (see `assign_numpy`), compiled (`kernels.greedy_assign`), equal to
    `assign_numpy`."""
    out = np.empty(active.shape, np.int64)
    greedy_assign(targets, robots, active, order, out)
    return out


def assign_numpy(targets: np.ndarray, robots: np.ndarray, active: np.ndarray, order: np.ndarray) -> np.ndarray:
    """Greedy assignment.

    Args:
        targets: (B, k, 2) positioning targets, m.
        robots: (B, n, 2) robot positions, m.
        active: (B, n) bool, robots that take part (field players still playing).
        order: (B, k) positioning indices in descending priority.

    Returns:
        (B, n) positioning index of each robot, -1 for none.
    """
    B, n = robots.shape[:2]
    dist = norm2(robots[:, :, None, :] - targets[:, None, :, :])  # (B, n, k)
    out = np.full((B, n), -1)
    free = active.copy()
    rows = np.arange(B)
    for rank in range(order.shape[1]):
        pos = order[:, rank]
        d = np.where(free, dist[rows, :, pos], np.inf)
        who = np.argmin(d, axis=1)
        ok = np.isfinite(d[rows, who])
        out[rows[ok], who[ok]] = pos[ok]
        free[rows[ok], who[ok]] = False
    return out


class Coach:
    """The coach: every ``period`` s, per field, the formation's positionings (`formation`)
    assigned to the field players by `assign` in `priority_order`. ``positioning`` (B, n)
    is each robot's current positioning index (-1: none yet, or the goalkeeper)."""

    def __init__(self, formation: str, period: float) -> None:
        self.formation_name, self.period = formation, period

    def reset(self, B: int, n: int, field_player: np.ndarray) -> None:
        """New team of n robots on B fields; the formation is scaled at the first `update`."""
        self.field_player = field_player
        self.positioning = np.full((B, n), -1)
        self.clock = np.full(B, np.inf)  # s since the last assignment (inf: assign at once)
        self.formation: Formation | None = None
        self._table_of = None  # the formation `_table` was made for

    def reset_fields(self, fields: np.ndarray) -> None:
        self.positioning[fields] = -1
        self.clock[fields] = np.inf

    def load(self, field: FieldSpec) -> Formation:
        """The formation scaled to ``field`` (loaded once)."""
        if self.formation is None:
            self.formation = Formation(self.formation_name, field)
        if getattr(self, "_table_of", None) is not self.formation:  # (min(k, P), 11) for the kernels
            k = int(self.field_player.sum())
            self._table = self.formation.table(k) if k else np.zeros((0, 11))
            self._table_of = self.formation
        return self.formation

    def update(self, view, ball: np.ndarray) -> None:
        """Advance the clocks by the view's ``dt`` and assign the fields that are due, for the
        ball at ``ball`` (B, 2) (the team's estimate, `cycle.Cycle.team_ball`). The
        assignment compiled (`kernels_support.coach_rows`), equal to `update_numpy`.
        `CambadaTeam._perceive` runs the same kernel inside its one compiled call
        (`kernels_perceive.perceive_cycle`)."""
        coach_rows(self._table, ball, view.pos, self.field_player, self.clock, float(view.dt), float(self.period),
                   self.positioning)

    def update_numpy(self, view, ball: np.ndarray) -> None:
        """The numpy reference of `update`."""
        self.clock += view.dt
        due = self.clock >= self.period
        if not due.any():
            return
        k = int(self.field_player.sum())
        targets = self.formation.targets(ball, k)
        order = priority_order(targets, ball)
        active = np.broadcast_to(self.field_player, view.pos.shape[:2])
        new = assign(targets, view.pos, active, order)
        self.positioning = np.where(due[:, None], new, self.positioning)
        self.clock[due] = 0.0
