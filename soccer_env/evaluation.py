"""The evaluation path: a pairing of two teams played and measured, and throughput.

    from soccer_env.evaluation import play_pairing
    r = play_pairing("cambada", "chase", matches=20, duration=180, team_size=5)
    r.figures()   # W-D-L, goal difference with its 95 % interval, per-team figures

Every caller that plays teams against each other for numbers (`benchmarks.tournament`,
`benchmarks.cambada`, `training.train.evaluate`) goes through `play_pairing`, and every
speed figure (`benchmarks.speed`, `benchmarks.cambada`, `training.train.raw_bench`)
through `throughput`. Matches themselves are `soccer_env.match.play_match`.

**Matches.** A pairing (A, B) plays ``matches`` matches of ``duration`` simulated seconds:
A is blue in ceil(matches / 2) of them and yellow in the rest. All matches of a pairing on
one side are fields of one `SoccerVectorEnv` played by `play_match` (split into batches of
at most ``fields`` fields, `batches`). Batch j (blue batches first) is played with seed
``seed + seed_step * j`` (``seed_step`` 1 by default: every batch its own seed); the fields
of a batch are distinct draws from that batch's env generator (kickoff team, placement
noise, both teams' randomness). The seeds depend only on a batch's place in the plan, not
on the teams (common random numbers across pairings). The batches are a plan (`plan_pairing` ->
`run_batch` per `BatchSpec` -> `combine` in plan order, `soccer_env.plan.run_plan`), played
here one after the other or, with ``ray``, as Ray tasks, with identical figures
(docs/cluster.md). Every figure of a team is from its
own perspective, whichever side it played.

**Figures** (`PairingResult.figures`; A's view unless per team; "per match" = mean over
the matches):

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
* ``coordination_role``: the same fraction, by one rule for every team that says which
  role each robot plays (``roles_now()`` -> `soccer_env.teams.TeamRoles`: CAMBADA, the
  role-level learned teams; `MatchRecorder`, `approaching`): a free-ball cycle succeeds
  when exactly one robot of the team is in a ball-approaching role (the Striker, a Passer
  without a pass under way, a Receiver, or CAMBADA's volley Replacer, catching a pass
  that left), with ``coordination_role_split`` the shares of one / two or more / none
  (`SPLIT`, summing to 1); the roles are those that drove each step, the free-ball cycle
  judged on the state after it (so, unlike ``coordination``, the cycle a restart's ball
  comes into play counts, with the set-piece roles still in place); None for teams
  without roles;
* ``coordination_kinematic``: the same fraction for every team, with "going for the ball"
  judged from motion alone (``criterion``, per team; default `RankedGoingForBall`: moving
  towards the ball and within 0.5 s of the team's best predicted time to it; the former
  `GoingForBall` on request), with ``coordination_kinematic_split``. A free-ball cycle is
  a control cycle in play with none of the team's robots holding the ball (CAMBADA's
  definition). It reads robots, not intentions (a Striker turning behind the ball may not
  count, a supporter racing it may);
* ``coordination_agreement`` (teams with roles): share of the free-ball cycles where the
  role-level and the kinematic figure both say "exactly one" or both "not exactly one",
  and ``coordination_confusion`` the shares by role-level class (outer key) and kinematic
  class (inner key); docs/experiments.md, "A coordination figure for every team";
* ``goals_by_origin``: the team's goals per match by the last restart before them
  (`ORIGINS`: ``own_throw_in`` = after a throw-in the team took, ``their_kickoff`` = after
  the other team's kickoff, ..., ``dropped_ball``); ``goals_deflected_per_match``: its goals
  last touched by the conceding team (own goals, and blocks or clearances pushed over the
  line).

Possession and the coordination figures are measured after every control step through
``play_match(on_step=...)`` (`MatchRecorder`, a few numpy operations over all fields).

**Throughput.** `throughput` times any step function (calls/s after a warm-up);
`random_actions` gives valid random actions for a vector env's controlled team (the "raw
env": no team policy), `team_actions` a TeamPolicy's actions on it, and `teams_vs_raw`
measures an env with two teams against the raw env of the same size in the same run.

This module belongs to the env package: it imports nothing from ``agents``, ``training``
or ``benchmarks`` (team names resolve through `soccer_env.teams.make_team`).
"""

from __future__ import annotations

import copy
import dataclasses
import math
import pathlib
import time
from typing import Any, Callable, Union

import numpy as np

from soccer_env.match import play_match
from soccer_env.referee import DROPPED_BALL, EVENTS, KICKOFF, PHASES, PLAY
from soccer_env.teams import TeamPolicy, TeamRoles, make_team, team_roles

ORIGINS: tuple[str, ...] = tuple(f"{side}_{phase}" for phase in PHASES[1:DROPPED_BALL] for side in ("own", "their")) + (
    "dropped_ball",)
"""Where a goal came from: the last restart before it, taken by the scoring team ("own_...")
or by the other team ("their_..."), or a dropped ball (`MatchRecorder.goal_origin`)."""

TeamSpec = Union[str, TeamPolicy, Callable[[], TeamPolicy]]
"""A registered name (or ``"name:argument"``), a TeamPolicy object, or a factory."""


# ---------------------------------------------------------------------- statistics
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


# ---------------------------------------------------------------------- measuring a match
def _approach(pos: np.ndarray, vel: np.ndarray, ball: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(B, n) distance to the ball (m), velocity component towards it and speed (m/s) of robots
    at ``pos`` (B, n, 2) moving at ``vel`` (B, n, 2+), ball at ``ball`` (B, 2), one frame."""
    rel = ball[:, None, :] - pos
    dist = np.sqrt((rel**2).sum(-1))
    v = vel[..., :2]
    closing = (v * rel).sum(-1) / np.maximum(dist, 1e-9)
    speed = np.sqrt((v**2).sum(-1))
    return dist, closing, speed


@dataclasses.dataclass(frozen=True)
class GoingForBall:
    """Kinematic criterion for "this robot is going for the ball", for any team.

    A robot goes for the ball when it moves towards it: with a velocity component towards
    the ball of at least ``near_speed`` when its centre is within ``reach`` of the ball's
    (on the ball: pushing, dribbling up, turning onto it), or, from within ``radius``, at
    least ``speed`` with the velocity within ``cone`` of the ball direction (running at it).
    In the plane, on the state after a control step; the ball's own motion is ignored.

    Motion does not reveal intent when several robots move near the ball: the figure
    compares teams on one scale, it does not reproduce a team's own decision-level figure
    (how far the two agree for CAMBADA: docs/experiments.md, "Kinematic coordination").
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
        dist, closing, speed = _approach(pos, vel, ball)
        on_ball = (dist < self.reach) & (closing >= self.near_speed)
        aimed = closing >= math.cos(math.radians(self.cone)) * speed
        running = (dist < self.radius) & (closing >= self.speed) & aimed
        return on_ball | running


@dataclasses.dataclass(frozen=True)
class RankedGoingForBall:
    """Kinematic criterion with a time-to-ball gate: a robot goes for the ball when it
    moves towards it (on it: within ``reach`` with a velocity component towards the ball of
    at least ``near_speed``; or anywhere at least ``speed`` with the velocity within
    ``cone`` of the ball direction) **and** its predicted time to the ball is within
    ``delta`` of its team's best. Predicted time: distance / ``max_speed`` plus the time to
    accelerate (``accel``) from its velocity component towards the ball to ``max_speed``.

    Called per team (`MatchRecorder` does): the gate compares teammates. Tuned on CAMBADA
    vs CAMBADA and CAMBADA vs chase (seeds 100-102; docs/experiments.md, "A coordination
    figure for every team") to agree with CAMBADA's role-level figure and with chase's
    "every robot goes"; it agrees with both clearly better than `GoingForBall` on held-out
    seeds, and is the default criterion.
    """

    reach: float = 1.0
    """On the ball: centre distance below this, m."""
    near_speed: float = 0.1
    """Least velocity component towards the ball when on it, m/s."""
    speed: float = 0.3
    """Least velocity component towards the ball when running at it, m/s."""
    cone: float = 45.0
    """Largest angle between the velocity and the ball direction when running at it, degrees."""
    delta: float = 0.5
    """A robot counts only if its predicted time to the ball is at most this above the best of its team, s."""
    max_speed: float = 3.0
    """Top speed of the time prediction, m/s."""
    accel: float = 3.0
    """Acceleration of the time prediction, m/s^2."""

    def __post_init__(self) -> None:
        for name in ("reach", "max_speed", "accel"):
            if not getattr(self, name) > 0:
                raise ValueError(f"RankedGoingForBall.{name} must be > 0, got {getattr(self, name)}")
        if not self.delta >= 0:
            raise ValueError(f"RankedGoingForBall.delta must be >= 0 s, got {self.delta}")
        if not 0 < self.cone <= 180:
            raise ValueError(f"RankedGoingForBall.cone must be in (0, 180] degrees, got {self.cone}")

    def __call__(self, pos: np.ndarray, vel: np.ndarray, ball: np.ndarray) -> np.ndarray:
        """(B, n) bool for one team's robots, arguments as `GoingForBall`."""
        dist, closing, speed = _approach(pos, vel, ball)
        on_ball = (dist < self.reach) & (closing >= self.near_speed)
        running = (closing >= self.speed) & (closing >= math.cos(math.radians(self.cone)) * speed)
        t = dist / self.max_speed + np.maximum(self.max_speed - closing, 0.0) / self.accel
        first = t <= t.min(-1, keepdims=True) + self.delta
        return (on_ball | running) & first


Criterion = Union[GoingForBall, RankedGoingForBall, Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]]
"""A kinematic "going for the ball" criterion: (pos, vel, ball) of one team -> (B, n) bool."""

SPLIT: tuple[str, ...] = ("one", "two_or_more", "none")
"""How many robots of a team go for a free ball in a cycle: the classes of the coordination
splits and confusion matrices (index 0: exactly one, the success)."""


def approaching(roles: TeamRoles) -> np.ndarray:
    """(B, n) bool: robots in a ball-approaching role (the role-level criterion): the
    Striker, a Passer without a pass under way (it plays as the Striker), and a Receiver
    catching a pass that left (or a Replacer catching a set piece's pass, CAMBADA's live
    volley, when the names have ``"replacer"``)."""
    if not isinstance(roles, TeamRoles):
        raise TypeError(f"approaching needs a TeamRoles, got {type(roles).__name__}")
    r, names = np.asarray(roles.role), roles.names
    catcher = r == names.index("receiver")
    if "replacer" in names:
        catcher |= r == names.index("replacer")
    return ((r == names.index("striker")) | ((r == names.index("passer")) & ~np.asarray(roles.pass_under_way))
            | (catcher & np.asarray(roles.pass_in_flight)))


def split_class(going: np.ndarray) -> np.ndarray:
    """(B,) class in `SPLIT` of each field's cycle from (B, n) bool ``going``: 0 exactly
    one robot goes, 1 two or more, 2 none."""
    going = np.asarray(going)
    if going.ndim != 2 or going.dtype != bool:
        raise ValueError(f"going must be a (B, n) bool array, got {going.dtype} {going.shape}")
    k = going.sum(1)
    return np.where(k == 1, 0, np.where(k >= 2, 1, 2))


def split_counts(going: np.ndarray, free: np.ndarray) -> np.ndarray:
    """(B, 3) counts (0 or 1) of this cycle per field in the `SPLIT` classes, counted only
    on free-ball cycles (``free`` (B,) bool)."""
    cls = split_class(going)
    free = np.asarray(free)
    if free.shape != cls.shape or free.dtype != bool:
        raise ValueError(f"free must be a ({len(cls)},) bool array, got {free.dtype} {free.shape}")
    return (cls[:, None] == np.arange(len(SPLIT))[None, :]) & free[:, None]


class MatchRecorder:
    """``on_step`` hook of `play_match`: per field and team, counts of control cycles.

    Arrays (B fields; team axis 0 blue, 1 yellow), all counted on the state after each step:
    ``in_play`` (B,) cycles in phase play; ``held`` (B, 2) of those with a robot of the team
    holding the ball; ``last_touch`` (B, 2) of those with the team the last to touch it;
    ``possession`` (B, 2) of those with the team holding it, or nobody holding it and the
    team the last to touch it;
    ``free`` (B, 2) free-ball cycles (in play, no robot of the team holding); ``one``
    (B, 2) free-ball cycles with exactly one robot of the team going for the ball
    (``criterion``); ``kin_split`` (B, 2, 3) the free-ball cycles by how many robots of
    the team go for the ball (`SPLIT`: one, two or more, none; ``kin_split[..., 0] == one``).

    Role level, for the teams of ``teams`` (blue, yellow) that expose their roles
    (``roles_now()`` returning a `soccer_env.teams.TeamRoles`, `team_roles`): ``has_roles``
    (2,) bool, the team gave roles; ``role_split`` (B, 2, 3) its free-ball cycles by how many
    of its robots are in a ball-approaching role (`approaching`); ``confusion`` (B, 2, 3, 3)
    those cycles by role-level class (rows) and kinematic class (columns). Zero for a team
    without roles. ``steps`` counts all cycles; ``callback(steps)`` (optional) is called
    every ``every`` steps with the steps since its last call (a progress bar).

    Goals: ``goal_origin`` (B, 2, len(`ORIGINS`)) counts each team's goals by the last restart
    before them (the opening kickoff included), ``deflected`` (B, 2) the goals whose last
    touch was by a robot of the conceding team (own goals and deflections, blocks pushed over
    the line).
    """

    def __init__(self, num_fields: int, criterion: Criterion | None = None,
                 callback: Callable[[int], None] | None = None, every: int = 25,
                 teams: tuple[Any, Any] | None = None) -> None:
        B = num_fields
        self.criterion = criterion or RankedGoingForBall()
        if teams is not None and len(teams) != 2:
            raise ValueError(f"teams must be (blue, yellow), got {len(teams)} teams")
        self.teams = tuple(teams) if teams is not None else (None, None)
        self.kin_split = np.zeros((B, 2, len(SPLIT)), dtype=np.int64)
        self.role_split = np.zeros((B, 2, len(SPLIT)), dtype=np.int64)
        self.confusion = np.zeros((B, 2, len(SPLIT), len(SPLIT)), dtype=np.int64)
        self.has_roles = np.zeros(2, dtype=bool)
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
            kin = split_counts(self.criterion(pose[:, rows, :2], vel[:, rows], ball[:, :2]), free)
            self.kin_split[:, t] += kin
            self.one[:, t] += kin[:, 0]
            roles = team_roles(self.teams[t])
            if roles is not None:
                rc = split_counts(approaching(roles), free)
                self.has_roles[t] = True
                self.role_split[:, t] += rc
                self.confusion[:, t] += rc[:, :, None] & kin[:, None, :]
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


# ---------------------------------------------------------------------- teams of a pairing
@dataclasses.dataclass
class Entrant:
    """A team of a pairing: its ``label`` and how to get a TeamPolicy for a batch."""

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


def _split(counts: np.ndarray) -> dict[str, float] | None:
    """`SPLIT` shares of (3,) cycle counts, None when there are none."""
    total = int(counts.sum())
    return {name: float(c / total) for name, c in zip(SPLIT, counts)} if total else None


# ---------------------------------------------------------------------- a pairing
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
    kin_split: np.ndarray
    """(M, 2, 3) free-ball cycles by robots going for the ball, kinematic (`SPLIT`)."""
    role_split: np.ndarray
    """(M, 2, 3) free-ball cycles by robots in a ball-approaching role (`SPLIT`; zero without roles)."""
    confusion: np.ndarray
    """(M, 2, 3, 3) free-ball cycles by role-level (rows) and kinematic (columns) class."""
    has_roles: np.ndarray
    """(2,) bool: A / B exposed their roles (`soccer_env.teams.TeamRoles`) in some batch."""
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
            "coordination_kinematic_split": _split(self.kin_split[:, k].sum(0)),
            **self.role_figures(k),
            "free_ball_cycles": free,
            "goals_by_origin": {name: float(v) for name, v in zip(ORIGINS, self.goal_origin[:, k].mean(0))},
            "goals_deflected_per_match": float(self.deflected[:, k].mean()),
            "events_per_match": {name: float(v.mean()) for name, v in ev.items()},
        }

    def role_figures(self, k: int) -> dict[str, Any]:
        """Team k's role-level coordination figures (all None for a team without roles):
        ``coordination_role`` (share of its free-ball cycles with exactly one robot in a
        ball-approaching role), ``coordination_role_split`` (`SPLIT` shares, summing to 1),
        ``coordination_agreement`` (share of those cycles where the role-level and the
        kinematic figure both say "exactly one" or both "not exactly one") and
        ``coordination_confusion`` (role-level class -> kinematic class -> share of the cycles)."""
        counts = self.role_split[:, k].sum(0)
        total = int(counts.sum())
        if not self.has_roles[k] or total == 0:
            return {"coordination_role": None, "coordination_role_split": None, "coordination_agreement": None,
                    "coordination_confusion": None, "role_free_ball_cycles": total}
        conf = self.confusion[:, k].sum(0)
        return {"coordination_role": float(counts[0] / total), "coordination_role_split": _split(counts),
                "coordination_agreement": float((conf[0, 0] + conf[1:, 1:].sum()) / total),
                "coordination_confusion": {r: {c: float(conf[i, j] / total) for j, c in enumerate(SPLIT)}
                                           for i, r in enumerate(SPLIT)},
                "role_free_ball_cycles": total}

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
                for j, name in enumerate(SPLIT[1:], 1):
                    row[f"{name}_going_cycles_{side}"] = int(self.kin_split[i, k, j])
                for j, name in enumerate(SPLIT):
                    row[f"role_{name}_cycles_{side}"] = int(self.role_split[i, k, j]) if self.has_roles[k] else ""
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


def team_sizes(team_size: int | tuple[int, int]) -> tuple[int, int]:
    """(A's, B's) robots from one size for both or a pair."""
    return (team_size, team_size) if isinstance(team_size, (int, np.integer)) else (int(team_size[0]),
                                                                                   int(team_size[1]))


def _by_colour(options: dict[str, Any], a_blue: bool) -> dict[str, Any]:
    """``options`` with per-team sections given for A and B (``{"a": .., "b": ..}``) put on
    the colours A and B play in this batch."""
    out = dict(options)
    for key in ("sensing", "radio"):
        sec = out.get(key)
        if isinstance(sec, dict) and sec and set(sec) <= {"a", "b"}:
            out[key] = {"blue": sec.get("a" if a_blue else "b"), "yellow": sec.get("b" if a_blue else "a")}
    return out


@dataclasses.dataclass(frozen=True)
class BatchSpec:
    """One batch of a pairing, a task of a plan (`soccer_env.plan`): everything
    `run_batch` needs, its seed included (fixed by the batch's place in the pairing)."""

    a: Entrant
    b: Entrant
    a_blue: bool
    """A plays blue in this batch."""
    count: int
    """Matches (fields) in the batch."""
    batch_seed: int
    team_size: tuple[int, int]
    """Robots of A and of B."""
    duration: float
    nthread: int
    criterion: Criterion | None
    options: dict[str, Any]
    """Env options with per-team sections for A and B (``{"a": .., "b": ..}``)."""


def plan_pairing(a: TeamSpec | Entrant, b: TeamSpec | Entrant, matches: int = 20, duration: float = 180.0,
                 team_size: int | tuple[int, int] = 5, fields: int = 32, seed: int = 0, nthread: int = 0,
                 criterion: Criterion | None = None, seed_step: int = 1, **options: Any) -> list[BatchSpec]:
    """The batches of `play_pairing` (same arguments) as task specs, in plan order:
    batch j (blue batches first, `batches`) seeded ``seed + seed_step * j``."""
    a, b = entrant(a), entrant(b)
    for key in ("sensing", "radio"):
        sec = options.get(key)
        if isinstance(sec, dict) and set(sec) & {"blue", "yellow"}:
            raise ValueError(f"play_pairing swaps sides: give {key} for both teams or as {{'a': ..., 'b': ...}} "
                             f"(A's and B's), not by colour {sorted(sec)}")
    sizes = team_sizes(team_size)
    return [BatchSpec(a, b, a_blue, count, seed + seed_step * j, sizes, duration, nthread, criterion, dict(options))
            for j, (a_blue, count) in enumerate(batches(matches, fields))]


def run_batch(spec: BatchSpec, progress: Callable[[int], None] | None = None) -> dict[str, Any]:
    """Play one batch (`BatchSpec`): its per-match arrays from A's and B's view, the teams'
    own coordination counts (``own``), ``control_period`` and ``wall_time``."""
    t0 = time.perf_counter()
    na, nb = spec.team_size
    a_blue, count = spec.a_blue, spec.count
    team_a, team_b = spec.a.make(), spec.b.make()
    if team_b is team_a:  # one object on both sides: each side needs its own state
        team_b = copy.deepcopy(team_a)
    blue, yellow = (team_a, team_b) if a_blue else (team_b, team_a)
    rec = MatchRecorder(count, spec.criterion, progress, teams=(blue, yellow))
    r = play_match(blue, yellow, team_size=(na, nb) if a_blue else (nb, na), duration=spec.duration,
                   seed=spec.batch_seed, fields=count, nthread=spec.nthread, on_step=rec,
                   **_by_colour(spec.options, a_blue))
    rec.flush()
    order = [0, 1] if a_blue else [1, 0]   # env team index of A, of B
    return {"a_blue": np.full(count, a_blue), "batch_seed": np.full(count, spec.batch_seed),
            "field": np.arange(count), "goals": r.goals[:, order],
            "events": {name: v[:, order] for name, v in r.events.items()},
            "in_play": rec.in_play, "held": rec.held[:, order], "last_touch": rec.last_touch[:, order],
            "possession": rec.possession[:, order],
            "free": rec.free[:, order], "one": rec.one[:, order], "kin_split": rec.kin_split[:, order],
            "role_split": rec.role_split[:, order], "confusion": rec.confusion[:, order],
            "has_roles": rec.has_roles[order],
            "goal_origin": rec.goal_origin[:, order], "deflected": rec.deflected[:, order],
            "own": [_own_coordination(team, int(rec.free[:, order[k]].sum())) for k, team in
                    enumerate((team_a, team_b))],
            "control_period": rec.control_period, "wall_time": time.perf_counter() - t0}


def combine(specs: list[BatchSpec], parts: list[dict[str, Any]], wall_time: float | None = None) -> PairingResult:
    """The `PairingResult` of a pairing from its batches' specs and `run_batch` results in
    plan order (``wall_time`` None: the sum of the batches' own)."""
    spec = specs[0]
    own: list[list[float] | None] = [None, None]
    for part in parts:
        for k, got in enumerate(part["own"]):
            if got is not None:
                own[k] = [got[0], got[1]] if own[k] is None else [own[k][0] + got[0], own[k][1] + got[1]]

    def cat(key: str) -> np.ndarray:
        return np.concatenate([p[key] for p in parts])

    if any("kin_split" not in p for p in parts):
        raise ValueError("a batch result lacks the coordination splits (kept by an older version in a store?): "
                         "delete the store's task files and play the pairing again")

    return PairingResult(
        teams=(spec.a.label, spec.b.label), team_size=spec.team_size, duration=spec.duration,
        control_period=float(parts[-1]["control_period"]),
        a_blue=cat("a_blue"), batch_seed=cat("batch_seed"), field=cat("field"), goals=cat("goals"),
        events={name: np.concatenate([p["events"][name] for p in parts]) for name in EVENTS},
        in_play=cat("in_play"), held=cat("held"), last_touch=cat("last_touch"),
        possession=cat("possession"), free=cat("free"), one=cat("one"), kin_split=cat("kin_split"),
        role_split=cat("role_split"), confusion=cat("confusion"),
        has_roles=np.any([p["has_roles"] for p in parts], axis=0), goal_origin=cat("goal_origin"),
        deflected=cat("deflected"), own_coordination=own,
        wall_time=sum(p["wall_time"] for p in parts) if wall_time is None else wall_time)


def check_portable(specs: list[BatchSpec]) -> None:
    """Raise TypeError when a batch's team cannot be sent to another process: on Ray
    (``--ray``) teams are given by name (``"chase"``, ``"learned:path.zip"``; the path must
    exist on every machine) or as a class / picklable factory, not as TeamPolicy objects."""
    for spec in specs:
        for e in (spec.a, spec.b):
            if not isinstance(e.spec, str) and isinstance(e.spec, TeamPolicy) and not isinstance(e.spec, type):
                raise TypeError(f"team {e.label!r} is a TeamPolicy object; on Ray give teams by name "
                                f"(e.g. 'chase', 'learned:path.zip') or as a class or factory")


def play_pairing(a: TeamSpec | Entrant, b: TeamSpec | Entrant, matches: int = 20, duration: float = 180.0,
                 team_size: int | tuple[int, int] = 5, fields: int = 32, seed: int = 0, nthread: int = 0,
                 criterion: Criterion | None = None, progress: Callable[[int], None] | None = None,
                 seed_step: int = 1, ray: str | None = None, store: str | pathlib.Path | None = None,
                 on_task: Callable[[int, int], None] | None = None, **options: Any) -> PairingResult:
    """Play ``matches`` matches of A against B, A blue in ceil(matches / 2) of them.

    Args:
        a, b: teams (names, TeamPolicy objects, factories or `Entrant`).
        matches: matches in the pairing.
        duration: simulated seconds per match.
        team_size: robots per side, or (A's, B's).
        fields: largest number of matches played at once (fields of one env).
        seed: batch j (blue batches first, `batches`) is played with ``seed + seed_step * j``.
        nthread: physics threads (0: all cores).
        criterion: "going for the ball" for the kinematic coordination, called per team
            (default `RankedGoingForBall()`; `GoingForBall()` is the former one).
        progress: called with a number of control steps just played (a progress bar; in
            this process only, not with ``ray``).
        seed_step: see ``seed``; 0 plays every batch with ``seed`` (the blue and the yellow
            batch of a pairing of at most ``fields`` matches a side then start alike).
        ray: None plays the batches here one after the other; ``"local"`` or a cluster
            address plays them as Ray tasks (`soccer_env.plan.run_plan`; teams by name or
            class, `check_portable`), with the same figures.
        store: a directory keeping finished batches (resume, `soccer_env.plan`).
        on_task: called with (batches done, total) as batches finish.
        **options: further env options for `play_match` (rules, field, robot, ...). The
            ``sensing`` and ``radio`` sections (docs/sensing.md) apply to both teams, or per
            team as ``{"a": {...}, "b": {...}}`` (A's and B's, whichever colour they play).
    """
    from soccer_env.plan import run_plan

    specs = plan_pairing(a, b, matches, duration, team_size, fields, seed, nthread, criterion, seed_step, **options)
    if ray is not None:
        check_portable(specs)
    t0 = time.perf_counter()
    fn = run_batch if progress is None or ray is not None else (lambda s: run_batch(s, progress))
    parts = run_plan(specs, fn, ray=ray, store=store, progress=on_task)
    return combine(specs, parts, time.perf_counter() - t0)


# ---------------------------------------------------------------------- throughput
def throughput(step_fn: Callable[[], Any], seconds: float = 5.0, warmup: int = 5) -> float:
    """Calls per second of ``step_fn``: ``warmup`` calls untimed (first calls compile and
    allocate), then calls until at least ``seconds`` have passed (at least one call).

    Raises:
        TypeError: ``step_fn`` is not callable. ValueError: ``seconds`` not a positive
        finite number, or ``warmup`` not an int >= 0.
    """
    if not callable(step_fn):
        raise TypeError(f"step_fn must be callable, got {type(step_fn).__name__}")
    if isinstance(seconds, bool) or not isinstance(seconds, (int, float)) or not 0 < seconds < math.inf:
        raise ValueError(f"seconds must be a positive finite number, got {seconds!r}")
    if isinstance(warmup, bool) or not isinstance(warmup, (int, np.integer)) or warmup < 0:
        raise ValueError(f"warmup must be an int >= 0, got {warmup!r}")
    for _ in range(warmup):
        step_fn()
    n, start = 0, time.perf_counter()
    while True:
        step_fn()
        n += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return n / elapsed


def random_actions(env: Any, seed: int | np.random.Generator = 0, pool: int = 0) -> Callable[[], np.ndarray]:
    """A function giving valid random actions (B, A, ...) for the controlled robots of the
    `SoccerVectorEnv` ``env`` on every call: at the motion level uniform in [-1, 1] (with
    ``pool`` > 0 cycling through that many arrays drawn up front, so drawing costs nothing
    in a measurement), at a discrete action level (the role level) a uniformly random
    available action per robot (drawn against the env's current action masks); with
    ``radio.message_dims = k`` there (MultiDiscrete) (B, A, 1 + k): that action, then k
    message levels drawn uniformly."""
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    B, A = env.num_fields, len(env.agents)
    if env.action_layers:
        n = int(env.layer_action_space.n)
        k = env.message_dims

        def discrete() -> np.ndarray:
            mask = env.action_masks()
            weights = rng.random((B, A, n))
            chosen = np.argmax(weights if mask is None else weights * mask, axis=-1)
            if not k:
                return chosen
            levels = rng.integers(0, env.message_levels, (B, A, k))
            return np.concatenate([chosen[..., None], levels], axis=-1)

        return discrete
    dim = int(env.single_action_space.shape[-1])  # 6 motion values (+ radio.message_dims message values)
    if pool > 0:
        drawn = rng.uniform(-1.0, 1.0, (pool, B, A, dim))
        i = [0]

        def pooled() -> np.ndarray:
            i[0] += 1
            return drawn[i[0] % pool]

        return pooled
    return lambda: rng.uniform(-1.0, 1.0, (B, A, dim))


def team_actions(env: Any, team: TeamPolicy | str, seed: int = 1) -> Callable[[], np.ndarray]:
    """A function giving ``team``'s motion actions for blue on ``env`` (a `SoccerVectorEnv`
    controlling blue at the motion level) on every call; resets the team with ``seed``."""
    team = make_team(team)
    team.reset(seed, "blue", env.sizes, env.num_fields)
    return lambda: team.act(env.team_view(0))


def env_throughput(env: Any, act: Callable[[], Any], seconds: float = 5.0, warmup: int = 5) -> float:
    """Field-steps per second of ``env.step(act())`` (`throughput` x fields)."""
    return throughput(lambda: env.step(act()), seconds, warmup) * env.num_fields


def teams_vs_raw(blue: TeamPolicy | str, yellow: TeamPolicy | str, fields: int = 64, team_size: int = 5,
                 nthread: int = 0, seconds: float = 5.0, warmup: int = 10, seed: int = 0, rounds: int = 3,
                 **options: Any) -> dict[str, Any]:
    """An env of ``fields`` fields with ``blue`` and ``yellow`` playing, against the raw env
    of the same size (random motion actions for blue, a static yellow: no team policy), in
    field-steps/s: ``rounds`` rounds alternating between the two (``seconds`` in all per
    side), the median of each side's rounds, so that both sides see the same machine load.

    Returns {"fields", "threads", "team_steps_per_s", "raw_steps_per_s", "ratio", "rounds"}
    (``rounds``: the per-round ratios).
    """
    from soccer_env.vector import SoccerVectorEnv

    if rounds < 1:
        raise ValueError(f"rounds must be >= 1, got {rounds}")
    env = SoccerVectorEnv(num_fields=fields, nthread=nthread, team_size=team_size, opponent=make_team(yellow),
                          **options)
    raw_env = SoccerVectorEnv(num_fields=fields, nthread=nthread, team_size=team_size, opponent="static", **options)
    env.reset(seed=seed)
    raw_env.reset(seed=seed)
    acts = {"team": team_actions(env, blue, seed + 1), "raw": random_actions(raw_env, seed, pool=16)}
    envs = {"team": env, "raw": raw_env}
    rates: dict[str, list[float]] = {"team": [], "raw": []}
    for _ in range(rounds):
        for name, e in envs.items():
            rates[name].append(env_throughput(e, acts[name], seconds / rounds, warmup))
    team, raw = float(np.median(rates["team"])), float(np.median(rates["raw"]))
    return {"fields": fields, "threads": nthread, "team_steps_per_s": team, "raw_steps_per_s": raw,
            "ratio": team / raw, "rounds": [t / r for t, r in zip(rates["team"], rates["raw"])]}


__all__ = ["ORIGINS", "TeamSpec", "t975", "interval95", "GoingForBall", "RankedGoingForBall", "Criterion", "SPLIT", "approaching", "split_class",
           "split_counts", "MatchRecorder", "Entrant", "entrant",
           "PairingResult", "batches", "team_sizes", "BatchSpec", "plan_pairing", "run_batch", "combine",
           "check_portable", "play_pairing", "throughput", "random_actions",
           "team_actions", "env_throughput", "teams_vs_raw"]
