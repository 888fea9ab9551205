"""What every layer reads in one control cycle, computed once after the world-model update.

All arrays have a leading field dimension B; positions are in the team frame (x towards
the goal attacked), metres.

**The ball and the opponents.** No layer reads the true state (`TeamView.ball_pos`,
``ball_vel``, ``opp_pos``: under the env's sensing section they raise); they read the
estimates here, built from the team's perception (`TeamView.perception`) and world model:

* per robot, where a robot decides for itself (the Striker's aim and shot, its empty-goal
  lob, the set-piece circle it keeps out of): ``ball`` its own sighting while it sees the
  ball, else its world model's integrated belief (`WorldModel.ball`); ``opps`` its world
  model's opponents (`WorldModel.opps`, the last sighting of each), ``opp_known`` whether
  it has seen them yet; ``goal_open_own`` from those;
* per team, where the computation is the team's (the coach's formation targets, set-piece
  detection and calls, the Barrier spots, the guards, the open spot): ``team_ball`` the
  own sighting of the robot that perceives the ball best (the smallest age since it last
  saw the ball, ties to the robot nearest to the ball it sees), ``team_opps`` per opponent
  the freshest sighting among the team's robots (ties to the lowest robot index),
  ``team_opp_known`` whether any robot has seen it; ``goal_open`` from those. This models
  CAMBADA's coach on the base station, which hears every robot's perception; the model
  assumes it hears them at once and without loss (the radio section applies to the
  robot-to-robot packets only).

An opponent nobody has seen yet stands at `FAR` in these estimates (it is near nothing).
Without the sensing section every robot perceives everything exactly, so every estimate
is the true state (bit for bit). With ``coordination.full_information`` every estimate is
the true state (`TeamView.true`) even under sensing: the oracle of before partial
observability.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from soccer_env.perception import Perception
from soccer_env.teams import TeamView
from agents.cambada.geometry import norm2
from agents.cambada import kernels_perceive as kp
from agents.cambada.kernels import cycle_estimates
from agents.cambada.worldmodel import WorldModel
from soccer_env.referee import DROPPED_BALL, KICKOFF, PLAY

GOAL_GUARD_RADIUS = 2.5
"""The goal attacked counts as unguarded with no opponent within this distance of its
centre, m (the empty-goal lob and the volley set play)."""
FAR = 1e6
"""Where an opponent not yet seen stands in the estimates, m."""
KICKOFF_MARGIN = 0.3
"""Until our or their kickoff is in play (``rules.kickoff_positions``) no robot heads past
x = -this (team frame, m): the halfway line with a margin (the kickoff taker excepted, see
`setplay.KICKOFF_TAKER_LINE`)."""
DRIBBLE_MARGIN = 0.6
"""A robot whose carry (``view.carried``) comes within this of ``rules.dribble_limit``
(plus its braking distance at `DRIBBLE_BRAKING`) lets the ball go (pass, shot or
release), m."""
DRIBBLE_BRAKING = 3.0
"""Deceleration assumed for the braking distance in the dribble-limit margin, m/s^2 (the
robot's limit is 4; contact with the ball and opponents slows it less)."""
AREA_MARGIN = 0.3
"""Field robots keep their centres this far outside the areas they may not be in, m."""
_NO_AGE = np.zeros((1, 1, 1))
"""Stand-in for a perception's absent ``ball_age`` / ``opp_age`` (`kernels.cycle_estimates`)."""
AREA_STAY = 8.0
"""Longest stay of a robot in a penalty area before it leaves (the rules allow
``rules.penalty_area_time``, 10 s), s."""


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
    """(B,) bool: no opponent within `GOAL_GUARD_RADIUS` of the centre of the goal attacked
    (team estimate)."""
    ball: np.ndarray
    """(B, n, 2) the ball as robot i estimates it (module doc)."""
    opps: np.ndarray
    """(B, n, m, 2) the opponents as robot i estimates them (`FAR`: not seen yet)."""
    opp_known: np.ndarray
    """(B, n, m) bool: robot i has seen that opponent."""
    goal_open_own: np.ndarray
    """(B, n) bool: `goal_open` in robot i's own estimate."""
    team_ball: np.ndarray
    """(B, 2) the team's ball estimate (module doc)."""
    team_ball_vel: np.ndarray
    """(B, 2) its velocity, m/s."""
    team_opps: np.ndarray
    """(B, m, 2) the team's opponent estimates (`FAR`: not seen yet)."""
    team_opp_known: np.ndarray
    """(B, m) bool: some robot has seen that opponent."""

    @classmethod
    def build(cls, view: TeamView, wm: WorldModel, seen: Perception, inbox: np.ndarray, age: np.ndarray,
              field_player: np.ndarray, full_information: bool = False, numpy: bool = False) -> Cycle:
        """This cycle's inputs; the estimates compiled (`_build_compiled`) unless
        ``full_information`` or ``numpy`` (the numpy reference, `_estimates`)."""
        B, n, m = view.num_fields, view.n, view.m
        if full_information:
            truth_ball, truth_vel = view.true("ball_pos")[:, :2], view.true("ball_vel")[:, :2]
            truth_opps = view.true("opp_pos")
            ball = np.broadcast_to(truth_ball[:, None], (B, n, 2))
            opps = np.broadcast_to(truth_opps[:, None], (B, n, m, 2))
            opp_known = np.ones((B, n, m), bool)
            team_ball, team_vel, team_opps = truth_ball, truth_vel, truth_opps
            team_known = np.ones((B, m), bool)
        elif not numpy:
            return cls._build_compiled(view, wm, seen, inbox, age, field_player)
        else:
            ball, opps, opp_known, team_ball, team_vel, team_opps, team_known = _estimates(view, wm, seen)
        others = ~np.eye(n, dtype=bool)[None]
        obstacles = np.concatenate([wm.mates, wm.opps], axis=2)
        obstacle_ok = np.concatenate([wm.mate_ok & others, opp_known], axis=2)
        setpiece = (view.phase != PLAY) & (view.phase != DROPPED_BALL)
        goal = np.array([view.field.half_length, 0.0])
        return cls(view, wm, inbox, age, age <= wm.staleness, field_player, obstacles, obstacle_ok,
                   setpiece & (view.restart_ours > 0), setpiece & (view.restart_ours < 0),
                   (norm2(team_opps - goal) > GOAL_GUARD_RADIUS).all(1), ball, opps, opp_known,
                   (norm2(opps - goal) > GOAL_GUARD_RADIUS).all(2), team_ball, team_vel, team_opps, team_known)

    @classmethod
    def from_buffers(cls, view: TeamView, wm: WorldModel, inbox: np.ndarray, age: np.ndarray,
                     buffers: CycleBuffers) -> Cycle:
        """This cycle's inputs as `kernels_perceive.perceive_cycle` left them in ``buffers``
        (the estimates, obstacles, goal checks, set pieces and the cached properties
        `goal_counts`, `near_dribble_limit`, `kickoff_line`, `their_circle`, equal to `build`
        and those properties), without the dataclass' per-field checks."""
        c = cls.__new__(cls)
        d = c.__dict__
        d.update(buffers.fields)
        d["view"], d["wm"], d["inbox"], d["age"] = view, wm, inbox, age
        return c

    @classmethod
    def _build_compiled(cls, view: TeamView, wm: WorldModel, seen: Perception, inbox: np.ndarray, age: np.ndarray,
                        field_player: np.ndarray) -> Cycle:
        """`build` without full information, its estimates, obstacles and goal checks by the
        compiled `kernels.cycle_estimates` (equal to `_estimates` and the numpy of `build`)."""
        B, n, m = view.num_fields, view.n, view.m
        pos = view.pos
        ball, opps = np.empty((B, n, 2)), np.empty((B, n, m, 2))
        opp_known, goal_open_own = np.empty((B, n, m), bool), np.empty((B, n), bool)
        team_ball, team_vel = np.empty((B, 2)), np.empty((B, 2))
        team_opps, team_known = np.empty((B, m, 2)), np.empty((B, m), bool)
        obstacles, obstacle_ok = np.empty((B, n, n + m, 2)), np.empty((B, n, n + m), bool)
        goal_open, own_sp, opp_sp = np.empty(B, bool), np.empty(B, bool), np.empty(B, bool)
        fresh = np.empty(age.shape, bool)
        has_ball_age, has_opp_age = seen.ball_age is not None, seen.opp_age is not None
        cycle_estimates(pos, seen.sees_ball, seen.ball, seen.ball_vel, seen.ball_age if has_ball_age else _NO_AGE[0],
                        has_ball_age, seen.sees_opp, seen.opps, seen.opp_age if has_opp_age else _NO_AGE,
                        has_opp_age, wm.ball, wm.opps, wm.mates, wm.mate_ok, FAR, float(view.field.half_length),
                        GOAL_GUARD_RADIUS, ball, opps, opp_known, team_ball, team_vel, team_opps, team_known,
                        obstacles, obstacle_ok, goal_open, goal_open_own, age, float(wm.staleness), view.phase,
                        view.restart_ours, PLAY, DROPPED_BALL, fresh, own_sp, opp_sp)
        return cls(view, wm, inbox, age, fresh, field_player, obstacles, obstacle_ok, own_sp, opp_sp, goal_open, ball,
                   opps, opp_known, goal_open_own, team_ball, team_vel, team_opps, team_known)

    @functools.cached_property
    def their_circle(self) -> np.ndarray:
        """(B, n, 2) the ball as believed at their set pieces (the centre Supporters and
        Barriers keep out of), far away otherwise."""
        ball = self.wm.ball
        return np.where(self.opp_sp[:, None, None], ball, np.full_like(ball, 1e6))

    @property
    def rules(self):
        """The `soccer_env.config.RulesSpec` in force (``view.rules``), None when the view
        does not say (then CAMBADA plays as before the MSL rules)."""
        return getattr(self.view, "rules", None)

    @functools.cached_property
    def goal_counts(self) -> np.ndarray:
        """(B, n) bool: a goal robot i scored now would count (``rules.goal_touches``): at
        least min(goal_touches, n) own robots touched the ball since the last restart,
        robot i counted as one (it touches the ball to shoot). All True without the rule."""
        r = self.rules
        need = 0 if r is None else min(r.goal_touches, self.n)
        if need <= 1:
            return np.ones((self.B, self.n), bool)
        touched = np.asarray(self.view.touched, bool)
        count = touched.sum(1, keepdims=True) + ~touched
        return count >= need

    @functools.cached_property
    def near_dribble_limit(self) -> np.ndarray:
        """(B, n) bool: robot i's carry (``view.carried``, m) is within `DRIBBLE_MARGIN` of
        ``rules.dribble_limit`` plus its braking distance (speed^2 / (2 `DRIBBLE_BRAKING`));
        all False without the limit."""
        r = self.rules
        if r is None or r.dribble_limit <= 0:
            return np.zeros((self.B, self.n), bool)
        brake = norm2(self.view.vel[..., :2]) ** 2 / (2 * DRIBBLE_BRAKING)
        return np.asarray(self.view.carried) > r.dribble_limit - DRIBBLE_MARGIN - brake

    @functools.cached_property
    def kickoff_line(self) -> np.ndarray:
        """(B,) bool: a kickoff not yet in play with ``rules.kickoff_positions`` (every robot
        stays in its own half)."""
        r = self.rules
        if r is None or not r.kickoff_positions:
            return np.zeros(self.B, bool)
        return self.view.phase == KICKOFF

    @property
    def B(self) -> int:
        return self.view.pos.shape[0]

    @property
    def n(self) -> int:
        return self.view.pos.shape[1]

    @property
    def m(self) -> int:
        return self.view.m

    @property
    def k(self) -> int:
        """Number of field players."""
        return int(self.field_player.sum())


class CycleBuffers:
    """The arrays `kernels_perceive.perceive_cycle` / ``perceive_full`` write, allocated once
    per `CambadaTeam.reset` for B fields, n robots and m opponents, with the team's
    ``field_player`` (n,) bool: two flat buffers, ``fbuf`` float64 and ``bbuf`` bool, and the
    arrays of `kernels_perceive.FLOAT_BUFFERS` and ``BOOL_BUFFERS`` as views of them (shapes by
    `kernels_perceive.buffer_shapes`, dtypes and units as the `Cycle` fields and the world
    model's arrays they become; grouped where the kernel takes one array for several:
    ``balls`` (4, B, n, 2) rows ``kernels_perceive.V_*``, ``robot_flags`` (4, B, n) rows
    ``R_*``, ``flags`` (5, B) rows ``F_*``, ``team_vecs`` (2, B, 2) the team's ball and its
    velocity). ``fields`` holds the `Cycle` fields and cached properties as views of them
    (`Cycle.from_buffers`). Every call of the kernel rewrites them: a `Cycle` is valid until
    the team's next act."""

    def __init__(self, B: int, n: int, m: int, field_player: np.ndarray) -> None:
        self.B, self.n, self.m, self.field_player = B, n, m, field_player
        self.foffs, self.boffs = kp.buffer_offsets(B, n, m)
        self.fbuf = np.zeros(int(self.foffs[-1]))
        self.bbuf = np.zeros(int(self.boffs[-1]), bool)
        self._views()
        self.sees_ball[...], self.sees_mate[...], self.sees_opp[...] = True, True, True

    _STATE = ("B", "n", "m", "field_player", "foffs", "boffs", "fbuf", "bbuf")

    def __getstate__(self) -> dict:
        """Pickle (and deep-copy) support: the flat buffers without the views of them (a copy
        would make the views independent arrays); `__setstate__` makes them again."""
        return {k: self.__dict__[k] for k in self._STATE}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._views()

    def _views(self) -> None:
        """The named views of the flat buffers, and ``fields``."""
        shapes = kp.buffer_shapes(self.B, self.n, self.m)
        for buf, offs, names in ((self.fbuf, self.foffs, kp.FLOAT_BUFFERS), (self.bbuf, self.boffs, kp.BOOL_BUFFERS)):
            for k, name in enumerate(names):
                setattr(self, name, buf[offs[k]:offs[k + 1]].reshape(shapes[name]))
        self.wm_ball, self.wm_ball_vel = self.balls[kp.V_WM_BALL], self.balls[kp.V_WM_BALL_VEL]
        self.ball_known = self.robot_flags[kp.R_BALL_KNOWN]
        self.exact = self.flags[kp.F_EXACT]
        f, r = self.flags, self.robot_flags
        self.fields = {
            "field_player": self.field_player, "fresh": self.fresh, "obstacles": self.obstacles,
            "obstacle_ok": self.obstacle_ok, "own_sp": f[kp.F_OWN_SP], "opp_sp": f[kp.F_OPP_SP],
            "goal_open": f[kp.F_GOAL_OPEN], "ball": self.balls[kp.V_BALL], "opps": self.opps,
            "opp_known": self.opp_known, "goal_open_own": r[kp.R_GOAL_OPEN_OWN], "team_ball": self.team_vecs[0],
            "team_ball_vel": self.team_vecs[1], "team_opps": self.team_opps, "team_opp_known": self.team_known,
            "goal_counts": r[kp.R_GOAL_COUNTS], "near_dribble_limit": r[kp.R_NEAR_DRIBBLE],
            "kickoff_line": f[kp.F_KICKOFF_LINE], "their_circle": self.balls[kp.V_CIRCLE]}


def _estimates(view: TeamView, wm: WorldModel, seen: Perception) -> tuple[np.ndarray, ...]:
    """The per-robot and team estimates of the ball and the opponents (module doc), from
    the perception ``seen`` and the world model (after its update)."""
    B, n, m = view.num_fields, view.n, view.m
    ball = np.where(seen.sees_ball[..., None], seen.ball, wm.ball)
    ball_age = np.where(seen.sees_ball, 0.0, np.inf) if seen.ball_age is None else seen.ball_age
    opp_age = np.where(seen.sees_opp, 0.0, np.inf) if seen.opp_age is None else seen.opp_age
    opp_known = np.isfinite(opp_age) | seen.sees_opp
    opps = np.where(opp_known[..., None], wm.opps, FAR)
    # The team's ball: the freshest own sighting, ties to the robot nearest to its ball.
    fresh = ball_age == ball_age.min(1, keepdims=True)
    best = np.argmin(np.where(fresh, norm2(seen.ball - view.pos), np.inf), axis=1)
    rows = np.arange(B)
    team_ball, team_vel = seen.ball[rows, best], seen.ball_vel[rows, best]
    # The team's opponents: per opponent the freshest sighting.
    who = np.argmin(opp_age, axis=1)                                    # (B, m)
    team_opps = seen.opps[rows[:, None], who, np.arange(m)[None, :]]
    team_known = opp_known.any(1)
    team_opps = np.where(team_known[..., None], team_opps, FAR)
    return ball, opps, opp_known, team_ball, team_vel, team_opps, team_known
