"""Positioning assignment by the coach (DOMAIN.md section 3), batched over fields.

Inputs: positioning targets in priority order, the ball, the active field players (the
goalkeeper is excluded). The positioning closest to the ball goes first (its robot
usually becomes the Striker), then the others in the formation's order; each is given to
the closest free robot; assignment stops when no robot is free.
"""

from __future__ import annotations

import numpy as np

from agents.cambada.geometry import norm2


def priority_order(targets: np.ndarray, ball: np.ndarray) -> np.ndarray:
    """(B, k) positioning indices: the one closest to the ball, then the rest in order."""
    B, k = targets.shape[:2]
    first = np.argmin(norm2(targets - ball[:, None, :]), axis=1)
    order = np.tile(np.arange(k), (B, 1))
    rest = order[order != first[:, None]].reshape(B, k - 1) if k > 1 else np.zeros((B, 0), dtype=int)
    return np.concatenate([first[:, None], rest], axis=1)


def assign(targets: np.ndarray, robots: np.ndarray, active: np.ndarray, order: np.ndarray) -> np.ndarray:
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
