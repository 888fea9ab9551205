"""Matches between two TeamPolicies from research code: `play_match`."""

from __future__ import annotations

import dataclasses
from typing import Any, Callable

import numpy as np

from soccer_env.actions import ACT_DIM
from soccer_env.referee import EVENTS
from soccer_env.teams import TeamPolicy, fill_sections, make_team
from soccer_env.vector import SoccerVectorEnv


@dataclasses.dataclass
class MatchResult:
    """Outcome of ``fields`` parallel matches."""

    goals: np.ndarray
    """(fields, 2) int goals of blue, yellow."""
    events: dict[str, np.ndarray]
    """Event name -> (fields, 2) int counts for blue, yellow (see `soccer_env.referee.EVENTS`)."""
    duration: float
    """Simulated seconds per match."""

    @property
    def goal_difference(self) -> np.ndarray:
        """(fields,) blue goals minus yellow goals."""
        return self.goals[:, 0] - self.goals[:, 1]

    def summary(self) -> dict[str, Any]:
        """Totals over fields: wins/draws/losses (blue's view) and event sums."""
        gd = self.goal_difference
        return {"fields": len(gd), "blue_wins": int((gd > 0).sum()), "draws": int((gd == 0).sum()),
                "yellow_wins": int((gd < 0).sum()), "goals": self.goals.sum(0).tolist(),
                "events": {k: v.sum(0).tolist() for k, v in self.events.items()}}


def play_match(blue: str | TeamPolicy, yellow: str | TeamPolicy, team_size: int | tuple[int, int] = 5,
               duration: float = 180.0, seed: int = 0, fields: int = 1, nthread: int = 0,
               on_step: Callable[[SoccerVectorEnv], None] | None = None, team_seed: int | None = None,
               **options: Any) -> MatchResult:
    """Play ``fields`` matches of ``blue`` against ``yellow`` at once.

    Args:
        blue, yellow: TeamPolicy objects or registered names ("random", "chase", "static").
        team_size: robots per side, or (blue, yellow).
        duration: simulated seconds per match.
        seed: fixes placements, physics and both teams' randomness.
        fields: number of matches played in parallel on a `SoccerVectorEnv`.
        nthread: physics threads (0: all cores).
        on_step: called with the env after every step (e.g. to grab video frames).
        team_seed: seed of the blue team's reset (default ``seed + 1_000_003``; the yellow
            team is reset by the env from its generator).
        **options: further `EnvConfig` options (field, rules, robot, sensing, radio, ...). With
            ``radio.message_dims = k`` for blue a team may return (B, n, 6 + k) actions (its
            learned messages) or (B, n, 6) (messages of zeros).

    Returns:
        MatchResult with ``goals`` (fields, 2) and ``events`` name -> (fields, 2).
    """
    blue_team = make_team(blue)
    options = fill_sections(options, "blue", blue_team)  # a team's own sections where none are given
    env = SoccerVectorEnv(num_fields=fields, nthread=nthread, autoreset=False, team_size=team_size,
                          controlled="blue", opponent=make_team(yellow), duration=duration, **options)
    env.reset(seed=seed)
    blue_team.reset(seed + 1_000_003 if team_seed is None else team_seed, "blue", env.sizes, fields)
    totals = {name: np.zeros((fields, 2), dtype=np.int64) for name in EVENTS}
    for i, counts in enumerate(env.referee.events):  # the opening kickoff
        totals[EVENTS[i]] += counts
    k = env.message_dims
    while True:
        actions = blue_team.act(env.team_view(0))
        if k:  # a team without learned messages sends zeros (radio.message_dims values)
            actions = np.asarray(actions, dtype=np.float64)
            if actions.shape[-1:] == (ACT_DIM,):
                actions = np.concatenate([actions, np.zeros(actions.shape[:-1] + (k,))], axis=-1)
        _, _, term, trunc, info = env.step(actions)
        for name, counts in info["events"].items():
            totals[name] += counts
        if on_step is not None:
            on_step(env)
        if (term | trunc).all():
            break
        if (term | trunc).any():
            raise RuntimeError("fields ended at different times; play_match needs end_on_goal=False")
    return MatchResult(goals=env.referee.score.copy(), events=totals, duration=duration)
