"""Tournaments between TeamPolicies: a round robin, or some teams against a list.

    python -m benchmarks.tournament chase static random [--matches 20] [--duration 180] [--json]
    soccer-env bench tournament cambada --vs chase random static [--team-size 3] [--out out/tournament]

Teams are anything `soccer_env.teams.make_team` accepts (registered names: ``cambada``,
``chase``, ``random``, ``static``, ``learned:path.zip``, ...) and, from Python, TeamPolicy
objects or factories (a class or a zero-argument callable returning a TeamPolicy).

**Matches.** Every pairing (A, B) plays ``matches`` matches of ``duration`` simulated
seconds: A is blue in ceil(matches / 2) of them and yellow in the rest. All matches of a
pairing on one side are fields of one `SoccerVectorEnv` played by `soccer_env.play_match`
(split into batches of at most ``fields`` fields). Batch j of a pairing (blue batches
first) is played with seed ``seed + j``; the fields of a batch are distinct draws from that
batch's env generator (kickoff team, placement noise, both teams' randomness). The seeds
are the same for every pairing (common random numbers). Every figure of a team is from
its own perspective, whichever side it played.

**Figures per pairing** (A's view unless per team; "per match" = mean over the matches):

* ``wins``/``draws``/``losses``: matches A scored more / as many / fewer goals than B;
* ``goal_difference``: mean of A's goals minus B's per match, with ``gd_ci95`` the 95 %
  interval of that mean (Student t with n - 1 degrees of freedom, `interval95`);
* per team: ``goals``, ``shots`` (kicks whose initial direction crosses the opponent goal
  line between the posts), ``kicks``, ``passes_completed`` (non-shot kicks next touched by
  a teammate), ``passes_intercepted`` (next touched by an opponent) and
  ``passes_attempted`` = kicks - shots (every non-shot kick; some end out of play or
  untouched), all per match; ``pass_completion`` = completed / attempted over all matches;
* ``possession``: fraction of in-play time (phase "play") the team has the ball: one of
  its robots holds it in the dribbler, or nobody holds it and the team touched it last;
  the two teams' fractions sum to at most 1 (the rest: nobody has touched it since the
  restart, or both teams hold it);
* ``ball_held``: fraction of in-play time one of the team's robots holds the ball
  (`Physics.holding`); ``last_touch``: fraction of in-play time the team touched the ball
  last (`Referee.last_touch_team`; the start of a touch counts, so an opponent brushing a
  held ball takes it over);
* ``coordination``: the team's own decision-level figure when it reports one (an attribute
  ``coordination_success``, as `agents.cambada.CambadaTeam`: fraction of free-ball cycles
  with exactly one robot in a ball-approaching role), summed over batches weighted by their
  free-ball cycles; None (n/a) for teams that do not report one;
* ``coordination_kinematic``: the same fraction for every team, with "going for the ball"
  judged from motion alone (`GoingForBall`): a free-ball cycle is a control cycle in play
  with none of the team's robots holding the ball (CAMBADA's definition), and it succeeds
  when exactly one robot of the team goes for the ball. It reads robots, not intentions:
  CAMBADA's supporters moving up with the ball count, a Striker turning behind the ball does
  not, so for CAMBADA it is far below its own figure (docs/results.md); use it to compare teams;
* ``goals_by_origin``: the team's goals per match by the last restart before them
  (`ORIGINS`: ``own_throw_in`` = after a throw-in the team took, ``their_kickoff`` = after
  the other team's kickoff, ..., ``dropped_ball``); ``goals_deflected_per_match``: its goals
  last touched by the conceding team (own goals, and blocks or clearances pushed over the
  line); the console's "where the goals came from" table shows the deflected share and the
  three largest origins.

Possession and the kinematic figure are measured after every control step through
``play_match(on_step=...)`` (`MatchRecorder`, a few numpy operations over all fields).

Outputs (`main`): a rich table on the console, ``--json`` (all figures, to stdout), and in
``--out`` (default ``out/tournament/``): ``tournament.json``, ``pairings.csv`` (one row per
pairing), ``matches.csv`` (one row per match) and ``tournament.png`` (goal difference with
its 95 % interval, and wins/draws/losses, per pairing).
"""

from __future__ import annotations

import argparse
import copy
import csv
import dataclasses
import itertools
import json
import math
import pathlib
import time
from typing import Any, Callable, Mapping, Sequence, Union

import numpy as np

from soccer_env.teams import TeamPolicy, make_team
from soccer_env.match import play_match
from soccer_env.referee import DROPPED_BALL, EVENTS, KICKOFF, PHASES, PLAY

ORIGINS: tuple[str, ...] = tuple(f"{side}_{phase}" for phase in PHASES[1:DROPPED_BALL] for side in ("own", "their")) + (
    "dropped_ball",)
"""Where a goal came from: the last restart before it, taken by the scoring team ("own_...")
or by the other team ("their_..."), or a dropped ball (`MatchRecorder.goal_origin`)."""

TeamSpec = Union[str, TeamPolicy, Callable[[], TeamPolicy]]
"""A registered name (or ``"name:argument"``), a TeamPolicy object, or a factory."""

# t quantiles (0.975) for 1..30 degrees of freedom.
_T975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
         2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042)


def t975(df: int) -> float:
    """The 0.975 quantile of Student's t with ``df`` >= 1 degrees of freedom (table to 30,
    then the Cornish-Fisher expansion about the normal quantile, error < 1e-4)."""
    if df < 1:
        raise ValueError(f"degrees of freedom must be >= 1, got {df}")
    if df <= len(_T975):
        return _T975[df - 1]
    z = 1.959964
    return (z + (z**3 + z) / (4 * df) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * df**2)
            + (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / (384 * df**3))


def interval95(x: np.ndarray) -> tuple[float, float, float]:
    """Mean of ``x`` and the 95 % confidence interval of the mean: mean ± t(n-1) s / sqrt(n)
    with s the sample standard deviation (the interval is the mean itself for n < 2)."""
    x = np.asarray(x, dtype=float)
    n = len(x)
    if n == 0:
        raise ValueError("interval95 needs at least one value")
    m = float(np.mean(x))
    if n < 2:
        return m, m, m
    h = t975(n - 1) * float(np.std(x, ddof=1)) / math.sqrt(n)
    return m, m - h, m + h


@dataclasses.dataclass(frozen=True)
class GoingForBall:
    """Kinematic criterion for "this robot is going for the ball", for any team.

    A robot goes for the ball when it moves towards it: with a velocity component towards
    the ball of at least ``near_speed`` when its centre is within ``reach`` of the ball's
    (on the ball: pushing, dribbling up, turning onto it), or, from within ``radius``, at
    least ``speed`` with the velocity within ``cone`` of the ball direction (running at it).
    In the plane, on the state after a control step; the ball's own motion is ignored.

    Measured against CAMBADA's role-level `approaching` (`agents.cambada.CambadaTeam`), the
    "exactly one robot" verdicts agree in 27 % (5v5 vs chase), 37 % (3v3 vs chase), 44 %
    (CAMBADA vs CAMBADA 5v5) and 29 % (2v2 vs chase) of its free-ball cycles. Variants
    tried (0.5-1.5 m/s, cones 30-180 deg, no radius, velocity relative to the ball, no speed
    condition on the ball) agreed at most about 10 points more, and only by counting a
    robot that stands at the ball: a static robot that chase pushes into the ball then
    "went for it" in 45 % of the cycles (about 1 % with ``near_speed``). Motion does not
    reveal intent when several robots move near the ball; the figure compares teams on one
    scale, it does not reproduce a team's own.
    """

    reach: float = 0.5
    """On the ball: centre distance below this, m."""
    near_speed: float = 0.1
    """Least velocity component towards the ball when on it, m/s."""
    radius: float = 4.0
    """Running at the ball counts only this close to it, m."""
    speed: float = 1.0
    """Least velocity component towards the ball when running at it, m/s."""
    cone: float = 30.0
    """Largest angle between the velocity and the ball direction when running at it, degrees."""

    def __call__(self, pos: np.ndarray, vel: np.ndarray, ball: np.ndarray) -> np.ndarray:
        """(B, n) bool from robot positions ``pos`` (B, n, 2) m, velocities ``vel``
        (B, n, 2 or more; vx, vy first) m/s and the ball position ``ball`` (B, 2) m, all
        in one frame."""
        rel = ball[:, None, :] - pos
        dist = np.sqrt((rel**2).sum(-1))
        v = vel[..., :2]
        closing = (v * rel).sum(-1) / np.maximum(dist, 1e-9)
        speed = np.sqrt((v**2).sum(-1))
        on_ball = (dist < self.reach) & (closing >= self.near_speed)
        aimed = closing >= math.cos(math.radians(self.cone)) * speed
        running = (dist < self.radius) & (closing >= self.speed) & aimed
        return on_ball | running


class MatchRecorder:
    """``on_step`` hook of `play_match`: per field and team, counts of control cycles.

    Arrays (B fields; team axis 0 blue, 1 yellow), all counted on the state after each step:
    ``in_play`` (B,) cycles in phase play; ``held`` (B, 2) of those with a robot of the team
    holding the ball; ``last_touch`` (B, 2) of those with the team the last to touch it;
    ``possession`` (B, 2) of those with the team holding it, or nobody holding it and the
    team the last to touch it;
    ``free`` (B, 2) free-ball cycles (in play, no robot of the team holding); ``one``
    (B, 2) free-ball cycles with exactly one robot of the team going for the ball
    (``criterion``). ``steps`` counts all cycles; ``callback(steps)`` (optional) is called
    every ``every`` steps with the steps since its last call (a progress bar).

    Goals: ``goal_origin`` (B, 2, len(`ORIGINS`)) counts each team's goals by the last restart
    before them (the opening kickoff included), ``deflected`` (B, 2) the goals whose last
    touch was by a robot of the conceding team (own goals and deflections, blocks pushed over
    the line).
    """

    def __init__(self, num_fields: int, criterion: GoingForBall | None = None,
                 callback: Callable[[int], None] | None = None, every: int = 25) -> None:
        B = num_fields
        self.criterion = criterion or GoingForBall()
        self.in_play = np.zeros(B, dtype=np.int64)
        self.held = np.zeros((B, 2), dtype=np.int64)
        self.last_touch = np.zeros((B, 2), dtype=np.int64)
        self.possession = np.zeros((B, 2), dtype=np.int64)
        self.free = np.zeros((B, 2), dtype=np.int64)
        self.one = np.zeros((B, 2), dtype=np.int64)
        self.goal_origin = np.zeros((B, 2, len(ORIGINS)), dtype=np.int64)
        self.deflected = np.zeros((B, 2), dtype=np.int64)
        self._origin_phase = np.full(B, KICKOFF)
        self._origin_team = np.full(B, -1)
        self._score = np.zeros((B, 2), dtype=np.int64)
        self.steps = 0
        self.control_period = float("nan")
        """Seconds per control cycle, read from the env at the first step."""
        self.callback, self.every, self._reported = callback, every, 0

    def __call__(self, env: Any) -> None:
        phys, ref = env.physics, env.referee
        if self.steps == 0:
            self.control_period = float(env.config.control_period)
            self._origin_team[:] = ref.restart_team  # the opening kickoff's
        self._count_goals(ref)
        play = ref.phase == PLAY
        self.in_play += play
        pose, vel, ball = phys.robot_pose(), phys.robot_vel(), phys.ball_pos()
        going = self.criterion(pose[..., :2], vel, ball[:, :2])
        last = ref.last_touch_team
        nb = env.sizes[0]
        teams = (slice(0, nb), slice(nb, None))
        holds = [phys.holding[:, rows].any(1) for rows in teams]
        nobody = ~(holds[0] | holds[1])
        for t, rows in enumerate(teams):
            held = holds[t]
            free = play & ~held
            self.held[:, t] += play & held
            self.last_touch[:, t] += play & (last == t)
            self.possession[:, t] += play & ((held & ~holds[1 - t]) | (nobody & (last == t)))
            self.free[:, t] += free
            self.one[:, t] += free & (going[:, rows].sum(1) == 1)
        self.steps += 1
        if self.callback is not None and self.steps - self._reported >= self.every:
            self.callback(self.steps - self._reported)
            self._reported = self.steps

    def _count_goals(self, ref: Any) -> None:
        """Attribute this step's goals to the restart before them, then note this step's restarts."""
        scored = ref.score - self._score
        if np.count_nonzero(scored):
            f, t = np.nonzero(scored)
            phase, team = self._origin_phase[f], self._origin_team[f]
            col = np.where(phase == DROPPED_BALL, len(ORIGINS) - 1, 2 * (phase - KICKOFF) + (team != t))
            np.add.at(self.goal_origin, (f, t, col), scored[f, t])
            np.add.at(self.deflected, (f, t), scored[f, t] * (ref.last_touch_team[f] == 1 - t))
            self._score = ref.score.copy()
        if ref.restarted.any():
            self._origin_phase = np.where(ref.restarted, ref.phase, self._origin_phase)
            self._origin_team = np.where(ref.restarted, ref.restart_team, self._origin_team)

    def flush(self) -> None:
        """Report the steps not yet passed to ``callback``."""
        if self.callback is not None and self.steps > self._reported:
            self.callback(self.steps - self._reported)
            self._reported = self.steps


@dataclasses.dataclass
class Entrant:
    """A team of a tournament: its ``label`` and how to get a TeamPolicy for a batch."""

    label: str
    spec: TeamSpec

    def make(self) -> TeamPolicy:
        """A TeamPolicy for one batch: a fresh one from a name or factory, else the object."""
        if isinstance(self.spec, str):
            return make_team(self.spec)
        if isinstance(self.spec, type) or (callable(self.spec) and not isinstance(self.spec, TeamPolicy)):
            team = self.spec()
            if not isinstance(team, TeamPolicy):
                raise TypeError(f"team factory {self.label!r} returned {type(team).__name__}, not a TeamPolicy")
            return team
        return make_team(self.spec)


def _short(spec: str) -> str:
    """A table label for a name spec: ``"name:argument"`` keeps the argument's last two
    path parts (``learned:runs/x/model.zip`` -> ``learned:x/model.zip``)."""
    name, sep, arg = spec.partition(":")
    if not sep or "/" not in arg:
        return spec
    return f"{name}:{'/'.join(pathlib.PurePath(arg).parts[-2:])}"


def entrant(spec: TeamSpec | Entrant, label: str | None = None) -> Entrant:
    """Check ``spec`` (a bad name raises ValueError naming the known teams, a non-team
    TypeError) and label it: the name (shortened, `_short`), a class's or factory's
    ``__name__``, or the object's class name. A string ``"label=spec"`` sets the label."""
    if isinstance(spec, Entrant):
        return spec
    if isinstance(spec, str):
        given, sep, rest = spec.partition("=")
        if sep and ":" not in given and label is None:
            label, spec = given, rest
        make_team(spec)  # raises for an unknown name or an unloadable argument
        return Entrant(label or _short(spec), spec)
    if isinstance(spec, type) or (callable(spec) and not isinstance(spec, TeamPolicy)):
        return Entrant(label or getattr(spec, "__name__", type(spec).__name__), spec)
    make_team(spec)  # TypeError for something without reset() and act()
    return Entrant(label or type(spec).__name__, spec)


def entrants(teams: Sequence[TeamSpec] | Mapping[str, TeamSpec]) -> list[Entrant]:
    """Entrants from a list of specs or a mapping label -> spec; repeated labels get
    ``#2``, ``#3``, ... appended."""
    items = list(teams.items()) if isinstance(teams, Mapping) else [(None, s) for s in teams]
    out: list[Entrant] = []
    seen: dict[str, int] = {}
    for label, spec in items:
        e = entrant(spec, label)
        seen[e.label] = seen.get(e.label, 0) + 1
        if seen[e.label] > 1:
            e = Entrant(f"{e.label}#{seen[e.label]}", e.spec)
        out.append(e)
    return out


def _own_coordination(team: TeamPolicy, free_cycles: int) -> tuple[float, float] | None:
    """(successful cycles, free-ball cycles) a team reports of itself after a batch, or None."""
    value = getattr(team, "coordination_success", None)
    if value is None:
        return None
    stats = getattr(team, "stats", None)
    if isinstance(stats, dict) and "free_ball_cycles" in stats and "one_striker_cycles" in stats:
        return float(stats["one_striker_cycles"]), float(stats["free_ball_cycles"])
    value = float(value)
    return (0.0, 0.0) if math.isnan(value) else (value * free_cycles, float(free_cycles))


@dataclasses.dataclass
class PairingResult:
    """All matches of one pairing, per match from the two teams' perspectives.

    Arrays have one row per match (M); a team axis of 2 is (A, B) = (``teams[0]``,
    ``teams[1]``) whichever side each played.
    """

    teams: tuple[str, str]
    team_size: tuple[int, int]
    """Robots of A and of B."""
    duration: float
    """Simulated seconds per match."""
    control_period: float
    """Seconds per control cycle (converts cycle counts to time)."""
    a_blue: np.ndarray
    """(M,) bool: A played blue."""
    batch_seed: np.ndarray
    """(M,) the seed of the match's batch (`play_match` seed)."""
    field: np.ndarray
    """(M,) the match's field index in its batch."""
    goals: np.ndarray
    """(M, 2) goals of A and B."""
    events: dict[str, np.ndarray]
    """Event name -> (M, 2) counts of A and B (`soccer_env.referee.EVENTS`)."""
    in_play: np.ndarray
    """(M,) cycles in play."""
    held: np.ndarray
    """(M, 2) in-play cycles with the ball held by a robot of A / of B."""
    last_touch: np.ndarray
    """(M, 2) in-play cycles with A / B the last to touch the ball."""
    possession: np.ndarray
    """(M, 2) in-play cycles with A / B having the ball (holding it, or nobody holding and last touch)."""
    free: np.ndarray
    """(M, 2) free-ball cycles of A / B (in play, not held by the team)."""
    one: np.ndarray
    """(M, 2) free-ball cycles with exactly one robot of the team going for the ball (kinematic)."""
    goal_origin: np.ndarray
    """(M, 2, len(ORIGINS)) goals of A / B by the restart before them (`MatchRecorder`)."""
    deflected: np.ndarray
    """(M, 2) goals of A / B last touched by the conceding team."""
    own_coordination: list[list[float] | None]
    """Per team [successful, free-ball] cycles it reported of itself over all batches, or None."""
    wall_time: float
    """Seconds of wall time for the pairing."""

    @property
    def goal_difference(self) -> np.ndarray:
        """(M,) A's goals minus B's."""
        return self.goals[:, 0] - self.goals[:, 1]

    def team_figures(self, k: int) -> dict[str, Any]:
        """Figures of team k (0: A, 1: B) from its own perspective (see module doc)."""
        ev = {name: v[:, k] for name, v in self.events.items()}
        attempted = ev["kick"] - ev["shot"]
        play = max(int(self.in_play.sum()), 1)
        free = int(self.free[:, k].sum())
        own = self.own_coordination[k]
        return {
            "team": self.teams[k],
            "goals_per_match": float(self.goals[:, k].mean()),
            "goals_against_per_match": float(self.goals[:, 1 - k].mean()),
            "shots_per_match": float(ev["shot"].mean()),
            "kicks_per_match": float(ev["kick"].mean()),
            "passes_completed_per_match": float(ev["pass_completed"].mean()),
            "passes_intercepted_per_match": float(ev["pass_intercepted"].mean()),
            "passes_attempted_per_match": float(attempted.mean()),
            "pass_completion": float(ev["pass_completed"].sum() / attempted.sum()) if attempted.sum() else None,
            "possession": float(self.possession[:, k].sum() / play),
            "ball_held": float(self.held[:, k].sum() / play),
            "last_touch": float(self.last_touch[:, k].sum() / play),
            "coordination": (own[0] / own[1]) if own is not None and own[1] > 0 else None,
            "coordination_kinematic": float(self.one[:, k].sum() / free) if free else None,
            "free_ball_cycles": free,
            "goals_by_origin": {name: float(v) for name, v in zip(ORIGINS, self.goal_origin[:, k].mean(0))},
            "goals_deflected_per_match": float(self.deflected[:, k].mean()),
            "events_per_match": {name: float(v.mean()) for name, v in ev.items()},
        }

    def figures(self) -> dict[str, Any]:
        """All figures of the pairing as plain JSON types (see module doc)."""
        gd = self.goal_difference
        mean, lo, hi = interval95(gd)
        blue = self.a_blue

        def record(sel: np.ndarray) -> dict[str, Any]:
            g = gd[sel]
            return {"matches": int(sel.sum()), "wins": int((g > 0).sum()), "draws": int((g == 0).sum()),
                    "losses": int((g < 0).sum()), "goal_difference": float(g.mean()) if len(g) else None}

        return {
            "teams": list(self.teams), "team_size": list(self.team_size), "matches": len(gd),
            "duration": self.duration, "wins": int((gd > 0).sum()), "draws": int((gd == 0).sum()),
            "losses": int((gd < 0).sum()), "win_rate": float((gd > 0).mean()), "goal_difference": mean,
            "gd_ci95": [lo, hi], "in_play_fraction": float(self.in_play.mean() * self.control_period / self.duration),
            "a_as_blue": record(blue), "a_as_yellow": record(~blue),
            "a": self.team_figures(0), "b": self.team_figures(1), "wall_time_s": self.wall_time,
        }

    def match_rows(self) -> list[dict[str, Any]]:
        """One flat dict per match (A's and B's counts), for ``matches.csv``."""
        rows = []
        dt = self.control_period
        for i in range(len(self.goals)):
            row = {"a": self.teams[0], "b": self.teams[1], "a_side": "blue" if self.a_blue[i] else "yellow",
                   "batch_seed": int(self.batch_seed[i]), "field": int(self.field[i]),
                   "goals_a": int(self.goals[i, 0]), "goals_b": int(self.goals[i, 1]),
                   "in_play_s": round(float(self.in_play[i] * dt), 3)}
            for k, side in enumerate("ab"):
                row[f"held_s_{side}"] = round(float(self.held[i, k] * dt), 3)
                row[f"last_touch_s_{side}"] = round(float(self.last_touch[i, k] * dt), 3)
                row[f"possession_s_{side}"] = round(float(self.possession[i, k] * dt), 3)
                row[f"free_cycles_{side}"] = int(self.free[i, k])
                row[f"one_going_cycles_{side}"] = int(self.one[i, k])
            for name in EVENTS:
                row[f"{name}_a"], row[f"{name}_b"] = int(self.events[name][i, 0]), int(self.events[name][i, 1])
            rows.append(row)
        return rows


def batches(matches: int, fields: int) -> list[tuple[bool, int]]:
    """The batches of a pairing: (A plays blue, fields), blue ones first; A is blue in
    ceil(matches / 2) matches, each side split into batches of at most ``fields``."""
    if matches < 1 or fields < 1:
        raise ValueError(f"matches and fields must be >= 1, got {matches}, {fields}")
    out = []
    for a_blue, count in ((True, (matches + 1) // 2), (False, matches // 2)):
        while count > 0:
            out.append((a_blue, min(fields, count)))
            count -= out[-1][1]
    return out


def _sizes(team_size: int | tuple[int, int]) -> tuple[int, int]:
    return (team_size, team_size) if isinstance(team_size, (int, np.integer)) else (int(team_size[0]),
                                                                                   int(team_size[1]))


def play_pairing(a: TeamSpec | Entrant, b: TeamSpec | Entrant, matches: int = 20, duration: float = 180.0,
                 team_size: int | tuple[int, int] = 5, fields: int = 32, seed: int = 0, nthread: int = 0,
                 criterion: GoingForBall | None = None, progress: Callable[[int], None] | None = None,
                 **options: Any) -> PairingResult:
    """Play ``matches`` matches of A against B, A blue in ceil(matches / 2) of them.

    Args:
        a, b: teams (names, TeamPolicy objects, factories or `Entrant`).
        matches: matches in the pairing.
        duration: simulated seconds per match.
        team_size: robots per side, or (A's, B's).
        fields: largest number of matches played at once (fields of one env).
        seed: batch j is played with ``seed + j``.
        nthread: physics threads (0: all cores).
        criterion: "going for the ball" for the kinematic coordination (default `GoingForBall()`).
        progress: called with a number of control steps just played (a progress bar).
        **options: further env options for `play_match` (rules, field, robot, ...).
    """
    a, b = entrant(a), entrant(b)
    na, nb = _sizes(team_size)
    parts: list[dict[str, Any]] = []
    own: list[list[float] | None] = [None, None]
    control_period = None
    t0 = time.perf_counter()
    for j, (a_blue, count) in enumerate(batches(matches, fields)):
        team_a, team_b = a.make(), b.make()
        if team_b is team_a:  # one object on both sides: each side needs its own state
            team_b = copy.deepcopy(team_a)
        blue, yellow = (team_a, team_b) if a_blue else (team_b, team_a)
        rec = MatchRecorder(count, criterion, progress)
        r = play_match(blue, yellow, team_size=(na, nb) if a_blue else (nb, na), duration=duration,
                       seed=seed + j, fields=count, nthread=nthread, on_step=rec, **options)
        rec.flush()
        control_period = rec.control_period
        order = [0, 1] if a_blue else [1, 0]   # env team index of A, of B
        parts.append({"a_blue": np.full(count, a_blue), "batch_seed": np.full(count, seed + j),
                      "field": np.arange(count), "goals": r.goals[:, order],
                      "events": {name: v[:, order] for name, v in r.events.items()},
                      "in_play": rec.in_play, "held": rec.held[:, order], "last_touch": rec.last_touch[:, order],
                      "possession": rec.possession[:, order],
                      "free": rec.free[:, order], "one": rec.one[:, order],
                      "goal_origin": rec.goal_origin[:, order], "deflected": rec.deflected[:, order]})
        for k, team in enumerate((team_a, team_b)):
            got = _own_coordination(team, int(rec.free[:, order[k]].sum()))
            if got is not None:
                own[k] = [got[0], got[1]] if own[k] is None else [own[k][0] + got[0], own[k][1] + got[1]]

    def cat(key: str) -> np.ndarray:
        return np.concatenate([p[key] for p in parts])

    return PairingResult(
        teams=(a.label, b.label), team_size=(na, nb), duration=duration, control_period=float(control_period),
        a_blue=cat("a_blue"), batch_seed=cat("batch_seed"), field=cat("field"), goals=cat("goals"),
        events={name: np.concatenate([p["events"][name] for p in parts]) for name in EVENTS},
        in_play=cat("in_play"), held=cat("held"), last_touch=cat("last_touch"),
        possession=cat("possession"), free=cat("free"), one=cat("one"), goal_origin=cat("goal_origin"),
        deflected=cat("deflected"),
        own_coordination=own, wall_time=time.perf_counter() - t0)


def schedule(teams: Sequence[Entrant], opponents: Sequence[Entrant] | None = None) -> list[tuple[Entrant, Entrant]]:
    """Pairings: every unordered pair of ``teams`` (round robin), or with ``opponents``
    every team against every opponent (a team never meets its own label)."""
    if opponents is None:
        if len(teams) < 2:
            raise ValueError("a round robin needs at least two teams (or give opponents)")
        return list(itertools.combinations(teams, 2))
    pairs = [(t, o) for t in teams for o in opponents if t.label != o.label]
    if not pairs:
        raise ValueError("no pairings: every opponent has the team's label")
    return pairs


@dataclasses.dataclass
class TournamentResult:
    """Pairing results and the standings of a tournament."""

    pairings: list[PairingResult]
    config: dict[str, Any]
    wall_time: float
    """Seconds of wall time for the whole tournament."""

    def standings(self) -> list[dict[str, Any]]:
        """Per team over all its pairings: matches, W/D/L, points (3 a win, 1 a draw), goals
        for and against, mean goal difference per match; sorted by points, then goal difference."""
        table: dict[str, dict[str, Any]] = {}
        for p in self.pairings:
            for k in (0, 1):
                gd = p.goal_difference * (1 if k == 0 else -1)
                row = table.setdefault(p.teams[k], {"team": p.teams[k], "matches": 0, "wins": 0, "draws": 0,
                                                    "losses": 0, "goals_for": 0, "goals_against": 0})
                row["matches"] += len(gd)
                row["wins"] += int((gd > 0).sum())
                row["draws"] += int((gd == 0).sum())
                row["losses"] += int((gd < 0).sum())
                row["goals_for"] += int(p.goals[:, k].sum())
                row["goals_against"] += int(p.goals[:, 1 - k].sum())
        rows = list(table.values())
        for row in rows:
            row["points"] = 3 * row["wins"] + row["draws"]
            row["goal_difference_per_match"] = (row["goals_for"] - row["goals_against"]) / row["matches"]
        return sorted(rows, key=lambda r: (-r["points"], -r["goal_difference_per_match"], r["team"]))

    def to_dict(self) -> dict[str, Any]:
        """Everything as plain JSON types."""
        return {"config": self.config, "wall_time_s": self.wall_time,
                "pairings": [p.figures() for p in self.pairings], "standings": self.standings()}

    def write(self, out: str | pathlib.Path, plot: bool = True) -> dict[str, pathlib.Path]:
        """Write ``tournament.json``, ``pairings.csv``, ``matches.csv`` and (``plot``)
        ``tournament.png`` into ``out``; returns name -> path."""
        out = pathlib.Path(out)
        out.mkdir(parents=True, exist_ok=True)
        paths = {"json": out / "tournament.json", "pairings_csv": out / "pairings.csv",
                 "matches_csv": out / "matches.csv"}
        data = self.to_dict()
        paths["json"].write_text(json.dumps(data, indent=2))
        _write_csv(paths["pairings_csv"], [_flat_pairing(f) for f in data["pairings"]])
        _write_csv(paths["matches_csv"], [row for p in self.pairings for row in p.match_rows()])
        if plot:
            paths["plot"] = out / "tournament.png"
            plot_tournament(data["pairings"], paths["plot"])
        return paths


def _flat_pairing(f: dict[str, Any]) -> dict[str, Any]:
    """One CSV row of a pairing's figures (nested per-team figures prefixed a_ / b_)."""
    row = {"a": f["teams"][0], "b": f["teams"][1], "size_a": f["team_size"][0], "size_b": f["team_size"][1],
           "matches": f["matches"], "duration_s": f["duration"], "wins": f["wins"], "draws": f["draws"],
           "losses": f["losses"], "win_rate": f["win_rate"], "goal_difference": f["goal_difference"],
           "gd_ci95_lo": f["gd_ci95"][0], "gd_ci95_hi": f["gd_ci95"][1], "in_play_fraction": f["in_play_fraction"],
           "a_as_blue_wdl": "{wins}-{draws}-{losses}".format(**f["a_as_blue"]),
           "a_as_yellow_wdl": "{wins}-{draws}-{losses}".format(**f["a_as_yellow"])}
    for side in "ab":
        for key, value in f[side].items():
            if key == "goals_by_origin":
                row.update({f"{side}_goals_after_{name}": v for name, v in value.items()})
            elif key not in ("team", "events_per_match"):
                row[f"{side}_{key}"] = "" if value is None else value
    row["wall_time_s"] = f["wall_time_s"]
    return row


def _write_csv(path: pathlib.Path, rows: list[dict[str, Any]]) -> None:
    with path.open("w", newline="") as fh:
        if not rows:
            return
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def plot_tournament(pairings: list[dict[str, Any]], path: str | pathlib.Path) -> None:
    """Two panels per pairing (``figures()`` dicts): A's mean goal difference with its 95 %
    interval as error bars, and A's wins/draws/losses as a stacked fraction of matches."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = [f"{f['teams'][0]} vs {f['teams'][1]}" for f in pairings]
    y = np.arange(len(pairings))
    gd = np.array([f["goal_difference"] for f in pairings])
    lo = np.array([f["gd_ci95"][0] for f in pairings])
    hi = np.array([f["gd_ci95"][1] for f in pairings])
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 1.2 + 0.45 * len(pairings)), sharey=True)
    ax1.barh(y, gd, xerr=np.stack([gd - lo, hi - gd]), color=np.where(gd >= 0, "tab:blue", "tab:red"), capsize=3)
    ax1.axvline(0.0, color="k", lw=0.8)
    ax1.set_yticks(y, labels)
    ax1.invert_yaxis()
    ax1.set_xlabel("goal difference per match (first team's view), 95 % CI")
    left = np.zeros(len(pairings))
    for key, colour in (("wins", "tab:green"), ("draws", "tab:gray"), ("losses", "tab:red")):
        frac = np.array([f[key] / f["matches"] for f in pairings])
        ax2.barh(y, frac, left=left, color=colour, label=key)
        for i, f in enumerate(pairings):
            if f[key]:
                ax2.text(left[i] + frac[i] / 2, y[i], str(f[key]), ha="center", va="center", fontsize=8, color="w")
        left += frac
    ax2.set_xlim(0, 1)
    ax2.set_xlabel("fraction of matches (first team's wins / draws / losses)")
    ax2.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=3, fontsize=8, frameon=False)
    fig.suptitle(f"{pairings[0]['matches']} matches of {pairings[0]['duration']:.0f} s per pairing, sides swapped"
                 if pairings else "tournament")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


Teams = Union[Sequence[TeamSpec], Mapping[str, TeamSpec]]
"""A list of team specs, or a mapping label -> spec."""


def tournament(teams: Teams, opponents: Teams | None = None, matches: int = 20, duration: float = 180.0,
               team_size: int | tuple[int, int] = 5, fields: int = 32, seed: int = 0, nthread: int = 0,
               criterion: GoingForBall | None = None, progress: Callable[[str, int], None] | None = None,
               **options: Any) -> TournamentResult:
    """A round robin over ``teams``, or every team of ``teams`` against every one of
    ``opponents``; see `play_pairing` for the arguments (``team_size`` a pair: robots of
    the first and of the second team of every pairing). ``progress(pairing_label, steps)``
    is called as control steps are played. Team specs are all checked before any match."""
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be None or a callable(pairing_label, steps), got {progress!r}")
    ts = entrants(teams)
    os_ = entrants(opponents) if opponents is not None else None
    pairs = schedule(ts, os_)
    config = {"teams": [t.label for t in ts], "opponents": None if os_ is None else [o.label for o in os_],
              "specs": {e.label: e.spec if isinstance(e.spec, str) else repr(e.spec) for e in ts + (os_ or [])},
              "matches": matches, "duration": duration, "team_size": list(_sizes(team_size)), "fields": fields,
              "seed": seed, "criterion": dataclasses.asdict(criterion or GoingForBall()),
              "options": {k: repr(v) for k, v in options.items()}}
    t0 = time.perf_counter()
    results = []
    for a, b in pairs:
        label = f"{a.label} vs {b.label}"
        cb = None if progress is None else (lambda steps, label=label: progress(label, steps))
        results.append(play_pairing(a, b, matches=matches, duration=duration, team_size=team_size, fields=fields,
                                    seed=seed, nthread=nthread, criterion=criterion, progress=cb, **options))
    return TournamentResult(results, config, time.perf_counter() - t0)


def total_steps(pairings: int, matches: int, fields: int, duration: float, control_period: float = 0.04) -> int:
    """Control steps a tournament plays (batches x steps per match), for a progress bar."""
    return pairings * len(batches(matches, fields)) * int(round(duration / control_period))


def _pct(x: float | None) -> str:
    return "n/a" if x is None else f"{100 * x:.0f}%"


def _share(x: float, team: dict[str, Any]) -> str:
    return _pct(x / team["goals_per_match"] if team["goals_per_match"] else None)


def _origins(team: dict[str, Any], top: int = 3) -> str:
    """The ``top`` restarts most goals of ``team`` came after, with their shares."""
    ranked = sorted(team["goals_by_origin"].items(), key=lambda kv: -kv[1])[:top]
    return ", ".join(f"{name.replace('_', ' ')} {_share(v, team)}" for name, v in ranked if v > 0) or "-"


def print_tables(result: TournamentResult, console: Any = None) -> None:
    """Rich tables: the pairings (first team's view), every team's figures per pairing and,
    for more than two teams, the standings."""
    from rich.console import Console
    from rich.table import Table

    console = console or Console()
    data = result.to_dict()
    cfg = data["config"]
    size = cfg["team_size"]
    table = Table(title=f"{cfg['matches']} matches of {cfg['duration']:.0f} s per pairing, {size[0]}v{size[1]}, "
                        "sides swapped (first team's view)")
    table.add_column("pairing", no_wrap=True)
    for col in ("W-D-L", "goal diff [95% CI]", "goals", "as blue", "as yellow", "time"):
        table.add_column(col, justify="right", no_wrap=True)
    for f in data["pairings"]:
        lo, hi = f["gd_ci95"]
        table.add_row(f"{f['teams'][0]} vs {f['teams'][1]}", f"{f['wins']}-{f['draws']}-{f['losses']}",
                      f"{f['goal_difference']:+.2f} [{lo:+.2f}, {hi:+.2f}]",
                      f"{f['a']['goals_per_match']:.2f}-{f['b']['goals_per_match']:.2f}",
                      "{wins}-{draws}-{losses}".format(**f["a_as_blue"]),
                      "{wins}-{draws}-{losses}".format(**f["a_as_yellow"]), f"{f['wall_time_s']:.1f} s")
    console.print(table)
    teams = Table(title="per team and pairing, own view, per match (poss.: has the ball, held: in the dribbler, "
                        "share of in-play time; coord.: one robot going for a free ball, own figure / kinematic)")
    for col in ("team", "vs"):
        teams.add_column(col, no_wrap=True)
    for col in ("goals", "shots", "passes ok/tried", "poss.", "held", "coord. own", "coord. kin."):
        teams.add_column(col, justify="right", no_wrap=True)
    for f in data["pairings"]:
        for me, them in (("a", "b"), ("b", "a")):
            t = f[me]
            teams.add_row(t["team"], f[them]["team"], f"{t['goals_per_match']:.2f}", f"{t['shots_per_match']:.1f}",
                          f"{t['passes_completed_per_match']:.1f}/{t['passes_attempted_per_match']:.1f}",
                          _pct(t["possession"]), _pct(t["ball_held"]), _pct(t["coordination"]),
                          _pct(t["coordination_kinematic"]))
    console.print(teams)
    goals = Table(title="where the goals came from (share of the team's goals: last touched by the conceding "
                        "team; the restarts they followed)")
    for col in ("team", "vs", "goals", "deflected in", "mostly after"):
        goals.add_column(col, no_wrap=col in ("team", "vs"), justify="right" if col in ("goals", "deflected in") else "left")
    for f in data["pairings"]:
        for me, them in (("a", "b"), ("b", "a")):
            t = f[me]
            goals.add_row(t["team"], f[them]["team"], f"{t['goals_per_match']:.2f}",
                          _share(t["goals_deflected_per_match"], t), _origins(t))
    console.print(goals)
    standings = data["standings"]
    if len(standings) > 2:
        st = Table(title="standings (3 points a win, 1 a draw)")
        for col in ("team", "matches", "W-D-L", "points", "goals", "goal diff / match"):
            st.add_column(col, justify="right")
        for r in standings:
            st.add_row(r["team"], str(r["matches"]), f"{r['wins']}-{r['draws']}-{r['losses']}", str(r["points"]),
                       f"{r['goals_for']}-{r['goals_against']}", f"{r['goal_difference_per_match']:+.2f}")
        console.print(st)
    console.print(f"wall time {data['wall_time_s']:.1f} s")


def main(argv: list[str] | None = None) -> int:
    """Command line (see the module doc and ``--help``)."""
    parser = argparse.ArgumentParser(prog="soccer-env bench tournament", description=__doc__.split("\n")[0])
    parser.add_argument("teams", nargs="+", help="team specs (cambada, chase, random, static, learned:path.zip, "
                                                 "...), optionally as LABEL=SPEC")
    parser.add_argument("--vs", nargs="+", metavar="TEAM", help="play every team against each of these instead "
                                                                "of a round robin")
    parser.add_argument("--matches", type=int, default=20, help="matches per pairing (sides swapped in half)")
    parser.add_argument("--duration", type=float, default=180.0, help="simulated seconds per match")
    parser.add_argument("--team-size", type=int, default=5, help="robots per side")
    parser.add_argument("--fields", type=int, default=32, help="largest number of matches played at once")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=0, help="physics threads (0: all cores)")
    parser.add_argument("--out", default="out/tournament", help="directory for json, csv and png")
    parser.add_argument("--json", action="store_true", help="print all figures as JSON instead of tables")
    parser.add_argument("--no-plot", action="store_true")
    parser.add_argument("--quick", action="store_true", help="4 matches of 30 s per pairing")
    args = parser.parse_args(argv)
    if args.quick:
        args.matches, args.duration = 4, 30.0
    from rich.console import Console
    from rich.progress import Progress

    try:
        ts = entrants(args.teams)
        os_ = entrants(args.vs) if args.vs else None
        n_pairs = len(schedule(ts, os_))
    except (ValueError, TypeError) as err:
        parser.exit(2, f"soccer-env bench tournament: error: {err}\n")
    with Progress(console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task("tournament", total=total_steps(n_pairs, args.matches, args.fields, args.duration))

        def advance(label: str, steps: int) -> None:
            bar.update(task, advance=steps, description=label)

        try:
            result = tournament(ts, os_, matches=args.matches, duration=args.duration, team_size=args.team_size,
                                fields=args.fields, seed=args.seed, nthread=args.threads, progress=advance)
        except ValueError as err:  # e.g. a learned team trained for other team sizes
            parser.exit(2, f"soccer-env bench tournament: error: {err}\n")
    paths = result.write(args.out, plot=not args.no_plot)
    if args.json:
        print(json.dumps(result.to_dict(), indent=2))
        return 0
    console = Console()
    if not console.is_terminal:  # logs and pipes: room for the tables
        console = Console(width=120)
    print_tables(result, console)
    console.print("written: " + ", ".join(str(p) for p in paths.values()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
