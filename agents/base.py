"""The TeamPolicy protocol every team implements, and the view a team acts on.

A TeamPolicy drives one team on all B fields of a `SoccerVectorEnv` at once:

    policy.reset(seed, team="blue", sizes=(5, 5), num_fields=B)   # once per env reset
    actions = policy.act(view)                                    # every control step

``act`` returns motion actions, float array (B, n, 6), in the same normalised units as
the env's motion action space (see `soccer_env.actions`): robot-frame velocity
(vx, vy, omega) in [-1, 1] of the limits, kick power, lob flag, dribbler flag.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Callable, Protocol, runtime_checkable

import numpy as np


@dataclasses.dataclass
class TeamView:
    """What a team may know on every field, in its own attacking frame (x towards the
    goal it attacks). Arrays have a leading field dimension B; n own robots, m opponents.

    The structured arrays are the same information as the observation vectors (full
    state of the field); perception wrappers give less.
    """

    team: str
    """"blue" or "yellow"."""
    obs: Callable[[], np.ndarray]
    """Call for the (B, n, obs_dim) float32 observation vectors (built on demand)."""
    pos: np.ndarray
    """(B, n, 2) own robots' positions, m."""
    yaw: np.ndarray
    """(B, n) own robots' headings, rad."""
    vel: np.ndarray
    """(B, n, 3) own robots' velocities (vx, vy in m/s, omega in rad/s)."""
    holding: np.ndarray
    """(B, n) bool, robot holds the ball."""
    opp_pos: np.ndarray
    """(B, m, 2) opponents' positions, m."""
    opp_yaw: np.ndarray
    """(B, m) opponents' headings, rad."""
    ball_pos: np.ndarray
    """(B, 3) ball position, m."""
    ball_vel: np.ndarray
    """(B, 3) ball velocity, m/s."""
    phase: np.ndarray
    """(B,) int, index into `soccer_env.referee.PHASES`."""
    restart_ours: np.ndarray
    """(B,) +1 our set piece, -1 theirs, 0 none."""
    episode_start: np.ndarray
    """(B,) bool, the field's episode has just (re)started: clear per-field memory."""
    field: Any
    """The `FieldSpec`."""
    dt: float
    """Control period, s."""


@runtime_checkable
class TeamPolicy(Protocol):
    """A team: resets once per env reset and acts for all robots on all fields."""

    def reset(self, seed: int | None, team: str, sizes: tuple[int, int], num_fields: int) -> None:
        """Prepare to play ``team`` with ``sizes`` = (own, opponent) robots on ``num_fields``."""

    def act(self, view: TeamView) -> np.ndarray:
        """Return (B, n, 6) motion actions for the team's robots."""


_REGISTRY: dict[str, Callable[[], TeamPolicy]] = {}


def register_team(name: str, factory: Callable[[], TeamPolicy]) -> None:
    """Make ``factory`` available as ``opponent=name`` and in ``play_match``."""
    _REGISTRY[name] = factory


def make_team(spec: str | TeamPolicy) -> TeamPolicy:
    """A TeamPolicy from a registered name ("random", "chase", "static", ...) or as given."""
    if isinstance(spec, str):
        import agents.simple  # noqa: F401  (registers the built-in teams)

        if spec not in _REGISTRY:
            raise ValueError(f"unknown team {spec!r}; known: {sorted(_REGISTRY)}")
        return _REGISTRY[spec]()
    if not isinstance(spec, TeamPolicy):
        raise TypeError(f"a team must be a name or have reset() and act(view), got {type(spec).__name__}")
    return spec
