"""What every layer reads in one control cycle, computed once after the world-model update.

All arrays have a leading field dimension B; positions are in the team frame (x towards
the goal attacked), metres.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from soccer_env.teams import TeamView
from agents.cambada.geometry import norm2
from agents.cambada.worldmodel import WorldModel
from soccer_env.referee import DROPPED_BALL, PLAY

GOAL_GUARD_RADIUS = 2.5
"""The goal attacked counts as unguarded with no opponent within this distance of its
centre, m (the empty-goal lob and the volley set play)."""


@dataclasses.dataclass
class Cycle:
    """One control cycle's shared inputs (see module doc)."""

    view: TeamView
    wm: WorldModel
    inbox: np.ndarray
    """(B, n, n, MSG_SIZE) the last packet robot i holds from teammate j."""
    age: np.ndarray
    """(B, n, n) age of that packet, s."""
    fresh: np.ndarray
    """(B, n, n) bool: that packet is younger than the world model's staleness."""
    field_player: np.ndarray
    """(n,) bool: not the goalkeeper."""
    obstacles: np.ndarray
    """(B, n, n + m, 2) the other robots as robot i knows them (teammates believed, opponents seen)."""
    obstacle_ok: np.ndarray
    """(B, n, n + m) bool: that obstacle is known (a robot is never its own obstacle)."""
    own_sp: np.ndarray
    """(B,) bool: our set piece (not open play, not a dropped ball)."""
    opp_sp: np.ndarray
    """(B,) bool: their set piece."""
    goal_open: np.ndarray
    """(B,) bool: no opponent within `GOAL_GUARD_RADIUS` of the centre of the goal attacked."""

    @classmethod
    def build(cls, view: TeamView, wm: WorldModel, inbox: np.ndarray, age: np.ndarray,
              field_player: np.ndarray) -> Cycle:
        B, n = view.pos.shape[:2]
        m = view.opp_pos.shape[1]
        others = ~np.eye(n, dtype=bool)[None]
        obstacles = np.concatenate([wm.mates, wm.opps], axis=2)
        obstacle_ok = np.concatenate([wm.mate_ok & others, np.ones((B, n, m), bool)], axis=2)
        setpiece = (view.phase != PLAY) & (view.phase != DROPPED_BALL)
        goal = np.array([view.field.half_length, 0.0])
        return cls(view, wm, inbox, age, age <= wm.staleness, field_player, obstacles, obstacle_ok,
                   setpiece & (view.restart_ours > 0), setpiece & (view.restart_ours < 0),
                   (norm2(view.opp_pos - goal) > GOAL_GUARD_RADIUS).all(1))

    @functools.cached_property
    def their_circle(self) -> np.ndarray:
        """(B, n, 2) the ball as believed at their set pieces (the centre Supporters and
        Barriers keep out of), far away otherwise."""
        ball = self.wm.ball
        return np.where(self.opp_sp[:, None, None], ball, np.full_like(ball, 1e6))

    @property
    def B(self) -> int:
        return self.view.pos.shape[0]

    @property
    def n(self) -> int:
        return self.view.pos.shape[1]

    @property
    def m(self) -> int:
        return self.view.opp_pos.shape[1]

    @property
    def k(self) -> int:
        """Number of field players."""
        return int(self.field_player.sum())
