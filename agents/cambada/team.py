"""The CAMBADA team as a TeamPolicy over any number of fields.

Layers per control cycle (docs/domain.md §3), all numpy over fields (loops only over
the <= 5 robots where it reads better):

1. perception -> world model (`worldmodel`): each robot's own belief from what it
   perceives (``view.perception``: the env's sensing section, full information without
   it), fused with the teammates' radio reports (``view.radio.channel("cambada", ...)``: the
   env's radio section, lossless and immediate without it); the cycle's shared inputs
   (`cycle.Cycle`), among them the per-robot and team estimates of the ball and the
   opponents every decision reads (never the true state, unless
   ``coordination.full_information``);
2. coach (`positioning.Coach`), every ``coach_period`` s: positionings of the formation
   (`formation`) assigned to the field players;
3. roles (`roles`), every cycle, locally: Striker by implicit coordination on predicted
   times to the ball (`prediction`, `coordination`), Passer/Receiver from the pass protocol
   (`passing`), Toucher/Replacer at our set pieces (`setplay.SetPlay`) and Barrier at
   theirs (`support`); all of it (the set-play state machine's update included) one
   compiled call, `kernels_rolephase.roles_phase` (`CambadaTeam._assign_roles`);
4. behaviours -> motion actions: `striker`, `support` (Supporter, Barrier), `goalie`,
   `passing` (Passer, Receiver), `setplay` (Toucher, Replacer).

Tunables are a `params.CambadaParams`; runtime objects (robot spec, time-to-ball model)
are keywords. Perception and radio are the env's (its ``sensing`` and ``radio`` sections).

``act(view, roles=...)`` accepts a (B, n) array of role indices (`ROLES`; -1 keeps
CAMBADA's own choice): this is the hook through which a learned policy replaces exactly
the coordination layer while perception, world model and behaviours stay CAMBADA's.

``stats`` counts decision cycles for the coordination-success figure: cycles in play with
the ball free (nobody holding it), and those with exactly one robot going for the ball
(``approaching``: the Striker, a Passer without a pass under way, a Receiver catching a
pass that left, or the Replacer of a live volley).
"""

from __future__ import annotations

import numpy as np

from agents.cambada import behaviours as bh
from agents.cambada import kernels_behave as kb
from agents.cambada.coordination import knowledge
from agents.cambada import kernels_perceive as kp
from agents.cambada.cycle import (AREA_MARGIN, AREA_STAY, DRIBBLE_MARGIN, FAR, GOAL_GUARD_RADIUS, KICKOFF_MARGIN, Cycle,
                                  CycleBuffers)
from agents.cambada.geometry import norm2
from agents.cambada.goalie import goalie
from agents.cambada.kernels import area_boxes, behave_masks, finish_cycle, keep_out_boxes, obey_rules_rows
from agents.cambada.kernels_perceive import message_rows, perceive_cycle, perceive_full
from agents.cambada.kernels_roles import (STRATEGY_CODE, had_role_rows, striker_roles_rows, times_belief,
                                          times_explicit, times_implicit)
from agents.cambada.kernels_striker import P_DRIBBLE_ON, P_FLAT_KICK, P_MIN_KICK, P_NEED_TOUCHES
from agents.cambada.kernels_support import goalie_clear_rows, packed_params
from agents.cambada.params import CambadaParams
from agents.cambada.kernels_rolephase import (NEED_CALL, NEED_TIMES, TIMES_ASK, TIMES_GIVEN, TIMES_PREDICT,
                                              TIMES_SAME, roles_phase)
from agents.cambada.passing import NONE, TRYING, PassProtocol, pass_roles, pass_roles_numpy, passer, receiver
from agents.cambada.positioning import Coach
from agents.cambada.prediction import AnalyticTimeToBall, TimeToBall
from agents.cambada.roles import R, ROLES, believed_fastest
from agents.cambada.setplay import KICKOFF_TAKER_LINE, TOUCHER_PREFERENCE, SetPlay
from agents.cambada.setplays import BARRIER_DISTANCE, respect_their_circle
from agents.cambada.striker import Striker, shot_aim
from agents.cambada.support import (_NO_GUARDS, _formation_table, _guard_array, barrier, barrier_roles,
                                    barrier_roles_numpy, supporter)
from agents.cambada.worldmodel import _BALL_COLUMNS, MSG, MSG_SIZE, WorldModel
from soccer_env.config import RobotSpec
from soccer_env.partial import FullPerception
from soccer_env.referee import DROPPED_BALL, KICKOFF, PLAY
from soccer_env.teams import TeamRoles, TeamView


_COL_ROLE, _COL_FLAG, _COL_TARGET = MSG["role"], MSG["pass_flag"], MSG["pass_target"]
"""The radio packet's columns `kernels_rolephase.roles_phase` reads."""
_SP_TIMES_ARG = 23
"""The position of ``sp_times`` (then ``times_mode``) among `kernels_rolephase.roles_phase`'s arguments."""
_IMPLICIT_BELIEF = STRATEGY_CODE["implicit+belief"]
_NO_AREAS = np.zeros(2, np.int64)
_NO_BOXES = np.zeros((4, 2, 2))
"""Stand-ins for the allowed counts and box corners of `kernels.obey_rules_rows` without area rules."""
_NO_AGE = np.zeros((1, 1, 1))
_NO_AGE2 = _NO_AGE[0]
_NO_TOUCH = np.zeros((1, 1), bool)
_NO_PRM = np.zeros(8)
"""Stand-ins for the arrays `kernels_perceive.perceive_cycle` does not read: a perception's absent
ages, ``touched`` / ``carried`` without their rules, the time model without the analytic one
(also `kernels_rolephase.roles_phase`'s where it predicts none)."""

_IDS = np.zeros(kb.ID_SIZE, np.int64)
(_IDS[kb.ID_GOALIE], _IDS[kb.ID_STRIKER], _IDS[kb.ID_SUPPORTER], _IDS[kb.ID_PASSER], _IDS[kb.ID_RECEIVER],
 _IDS[kb.ID_TOUCHER], _IDS[kb.ID_REPLACER], _IDS[kb.ID_BARRIER]) = (
    R["goalie"], R["striker"], R["supporter"], R["passer"], R["receiver"], R["toucher"], R["replacer"], R["barrier"])
_IDS[kb.ID_NONE], _IDS[kb.ID_TRYING], _IDS[kb.ID_PLAY] = NONE, TRYING, PLAY
_IDS.flags.writeable = False
"""The role ids and constants of `kernels_behave` (its ``ID_*`` layout)."""


class _BehaveBuffers:
    """The scratch arrays of the fused `CambadaTeam._behave` for B fields of n robots (made
    at reset; the shapes stay until the next): role masks, the shot aim, the heading vectors,
    the Command, the Supporters', Barrier's, Goalie's and Striker's outputs, the filtered
    velocities and the calls' state (`kernels_behave`)."""

    def __init__(self, B: int, n: int) -> None:
        self.shape = (B, n)
        self.V, self.K = np.empty((kb.V_SIZE, B, n, 3)), np.empty((kb.K_SIZE, B, n))
        self.Bo = np.zeros((kb.B_SIZE, B, n), bool)
        self.masks, self.anyof = self.Bo[:7], np.empty(8, bool)
        self.aim, self.D = np.empty((B, n, 2)), np.empty((2, 2, B, n))
        self.cmd_vel, self.sup, self.bar, self.g_vel, self.s_vel, self.out_vel = (
            self.V[k] for k in (kb.V_CMD, kb.V_SUP, kb.V_BAR, kb.V_GOALIE, kb.V_STRIKER, kb.V_OUT))
        self.cmd_kick, self.g_kick, self.s_kick = (self.K[k] for k in (kb.K_CMD, kb.K_GOALIE, kb.K_STRIKER))
        self.cmd_lob, self.cmd_dribble, self.g_lob, self.g_dribble, self.g_clear, self.was, self.no_catching = (
            self.Bo[k] for k in (kb.B_LOB, kb.B_DRIBBLE, kb.B_G_LOB, kb.B_G_DRIBBLE, kb.B_G_CLEAR, kb.B_WAS,
                                 kb.B_NO_CATCH))  # no_catching: never written
        self.s_outb, self.s_info = np.empty((3, B, n), bool), np.empty((7, B, n), np.int64)
        self.P, self.CI = np.empty((5, 3 * B * n)), np.empty(B * n, np.int64)
        self.no_angles = np.empty(0)
        self.live = np.empty(B, bool)
        self.state = np.zeros(kb.S_SIZE, np.int64)
        self.Dy, self.Dx, self.H = self.D[0], self.D[1], np.empty((2, B, n))
        self.key = self.params = None  # `CambadaTeam._behave_params`

    def __reduce__(self):
        """Pickled (and deep-copied) as fresh buffers of the same shape: everything in them is
        rewritten every cycle, and the named arrays must stay views of the packed ones."""
        return (_BehaveBuffers, self.shape)


def _rows_alike(x: np.ndarray) -> bool:
    """``x`` (B, n, ...) is the same, bit for bit, for every n (a broadcast along axis 1, or equal bytes)."""
    if x.shape[1] <= 1 or x.strides[1] == 0:
        return True
    flat = np.ascontiguousarray(x).view(np.uint8).reshape(x.shape[0], x.shape[1], -1)
    return bool((flat == flat[:, :1]).all())


def _kickoff_box(c: Cycle, role: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) (B, n, 2) team-frame box each robot keeps out of until a kickoff is in play:
    the opponents' half beyond x = -`cycle.KICKOFF_MARGIN` (the Toucher's line
    `setplay.KICKOFF_TAKER_LINE`); far away on fields without a kickoff line."""
    line = np.where(role == R["toucher"], KICKOFF_TAKER_LINE, -KICKOFF_MARGIN)
    lo = np.stack([line, np.full(line.shape, -1e3)], -1)
    lo = np.where(c.kickoff_line[:, None, None], lo, 1e4)
    return lo, np.full(lo.shape, 1e4)


def _area_corners(fs) -> np.ndarray:
    """(4, 2, 2) [lo, hi] corners (m, team frame) of the boxes `cycle.AREA_MARGIN` outside our
    goal area, our penalty area, their goal area and their penalty area, in that order
    (reaching 3 m behind the goal lines)."""
    m, hl = AREA_MARGIN, fs.half_length
    corners = []
    for side in (-1.0, 1.0):
        for depth, width in ((fs.goal_area_depth, fs.goal_area_width), (fs.penalty_area_depth, fs.penalty_area_width)):
            lo, hi = [hl - depth - m, -width / 2 - m], [hl + 3.0, width / 2 + m]
            if side < 0:  # our end: mirrored in x
                lo, hi = [-hi[0], lo[1]], [-lo[0], hi[1]]
            corners.append([lo, hi])
    return np.array(corners, float)


class CambadaTeam:
    """CAMBADA's coordination as a batched TeamPolicy (see module doc).

    Args:
        params: the tunables (`CambadaParams`, a dict for `CambadaParams.from_dict`, or a
            ``"key=value,..."`` string for `CambadaParams.parse`, the ``"cambada:..."`` team
            spec: ``make_team("cambada:strategy=explicit")``; None: the defaults).
        robot: the robots' `RobotSpec` (limits used by behaviours and prediction).
        predictor: a `TimeToBall` model for the Striker choice (default: the analytic one,
            `prediction.AnalyticTimeToBall`; the Toucher choice always uses the analytic one).
        radio_channel: name of the team's radio channel (``view.radio.channel``); two
            CambadaTeams acting on the same team's views share one radio unless their names
            differ (a twin that replays a team's decisions needs its own).

    What the robots perceive and their radio are the env's ``sensing`` and ``radio``
    sections (`soccer_env.sensing`); the former ``sensor=`` and ``perception_seed=``
    keywords raise TypeError.
    """

    def __init__(self, params: CambadaParams | dict | str | None = None, *, robot: RobotSpec | None = None,
                 predictor: TimeToBall | None = None, radio_channel: str = "cambada", **removed) -> None:
        if removed:
            raise TypeError(f"CambadaTeam got unexpected keyword(s) {sorted(removed)}: a CambadaTeam perceives and "
                            "talks through the env's sections now; give sensing={'fov': ..., 'noise_base': ...} and "
                            "radio={'quality': ...} to the env (soccer_env.vector_env, play_match, EnvConfig)")
        self.radio_channel = radio_channel
        if isinstance(params, str):
            params = CambadaParams.parse(params)
        self.params = params if isinstance(params, CambadaParams) else CambadaParams.from_dict(params)
        p = self.params
        self.robot = robot or RobotSpec()
        analytic = AnalyticTimeToBall(self.robot)
        self.predictor = predictor or analytic
        self.coach = Coach(p.formation, p.coordination.coach_period)
        self.striker = Striker(p.striker, self.robot)
        self.setplay = SetPlay(p.setplays, self.robot, analytic)

    # ------------------------------------------------------------------ TeamPolicy
    def reset(self, seed: int | None, team: str, sizes: tuple[int, int], num_fields: int) -> None:
        n, m = sizes
        B = num_fields
        self.n, self.m, self.B = n, m, B
        self.goalie = 0 if n >= 2 else -1
        self.field_player = np.arange(n) != self.goalie
        self.radio = None  # the env's channel, fetched every act (the env makes new ones at every reset)
        self.wm = WorldModel(B, n, m, goalie=self.goalie if self.goalie >= 0 else None)
        self.passes = PassProtocol(B, n)
        self.coach.reset(B, n, self.field_player)
        self.striker.reset(B, n)
        self.setplay.reset(B, n, int(self.field_player.sum()))
        self.role = np.full((B, n), R["supporter"])   # last cycle's roles
        self._believed = np.full((B, n), -1)          # the teammate each robot believed fastest
        self._announced = np.full((B, n), np.inf)     # each robot's last announced time to the ball, s
        self.pa_clock = np.zeros((B, n))             # s each robot has been in a penalty area
        self.now = 0.0
        self._pass_under_way = self._catching = None  # set by act (roles_now)
        self._setup_fused_perception(B, n, m)
        self._role_buffers(B, n)
        self._bf = _BehaveBuffers(B, n)               # the fused _behave's scratch
        self.stats = {"cycles": 0, "free_ball_cycles": 0, "one_striker_cycles": 0, "passes_tried": 0}

    def act(self, view: TeamView, roles: np.ndarray | None = None) -> np.ndarray:
        self.coach.load(view.field)
        self.radio = view.radio.channel(self.radio_channel, MSG_SIZE)
        start = view.episode_start
        if np.count_nonzero(start):  # (start.any(), without its Python wrapper)
            self._reset_fields(np.flatnonzero(start))
        c, times, known = self._perceive(view)
        self.cycle = c  # this cycle's shared inputs and estimates (inspection, tests)
        role = self._assign_roles(c, times, known, roles)
        actions = self._behave(c, role)
        self.role = role
        self._broadcast(role, times, known)
        self.now += view.dt
        return actions

    def __getstate__(self) -> dict:
        """Pickle (and deep-copy) support: everything but the last cycle's inputs (``cycle``,
        which holds the env's TeamView)."""
        return {k: v for k, v in self.__dict__.items() if k != "cycle"}

    def __setstate__(self, state: dict) -> None:
        """Unpickling: a team pickled after a reset but before the fused phases existed gets
        their buffers here (`_setup_fused_perception`, `_role_buffers`, `_BehaveBuffers`)."""
        self.__dict__.update(state)
        if "B" in state:
            if "_pb" not in state:
                self._setup_fused_perception(self.B, self.n, self.m)
            if "_no_overrides" not in state:
                self._role_buffers(self.B, self.n)
            if "_bf" not in state:
                self._bf = _BehaveBuffers(self.B, self.n)

    def roles_now(self) -> TeamRoles | None:
        """This cycle's roles (`soccer_env.teams.TeamRoles`, for the role-level coordination
        figure of `soccer_env.evaluation.MatchRecorder`): each robot's role, the Passers
        with a pass under way and the Receivers catching a pass that left (and the Replacer
        of a live volley); `soccer_env.evaluation.approaching` of it is ``approaching``.
        None before the first act."""
        if getattr(self, "_catching", None) is None:
            return None
        return TeamRoles(self.role, ROLES, self._pass_under_way, self._catching)

    @property
    def coordination_success(self) -> float:
        """Fraction of free-ball cycles with exactly one robot going for the ball (nan before any)."""
        f = self.stats["free_ball_cycles"]
        return self.stats["one_striker_cycles"] / f if f else float("nan")

    # ------------------------------------------------------------------ perception, world model
    def _reset_fields(self, fields: np.ndarray) -> None:
        """New episodes on ``fields``."""
        self.radio.reset(fields)
        self.passes.reset(fields)
        self.coach.reset_fields(fields)
        self.striker.reset_fields(fields)
        self.setplay.reset_fields(fields)
        self.role[fields] = R["supporter"]
        self._believed[fields] = -1
        self._announced[fields] = np.inf
        self.pa_clock[fields] = 0.0

    def _setup_fused_perception(self, B: int, n: int, m: int) -> None:
        """The buffers and constants of the compiled perception (`_perceive`), once per reset;
        None where it does not apply (8 or more robots: the ball integration is numpy's;
        ``full_information``: the truth)."""
        self._pb = self._seen_ball = None
        if n >= 8 or self.params.coordination.full_information:
            return
        wm = self.wm
        self._pb = pb = CycleBuffers(B, n, m, self.field_player)
        wm.mates, wm.mate_yaw, wm.mate_vel, wm.mate_ok = pb.mates, pb.mate_yaw, pb.mate_vel, pb.mate_ok
        self._pconsts = np.zeros(kp.C_SIZE)
        self._piconsts = i = np.zeros(kp.I_SIZE, np.int64)
        i[kp.I_PLAY], i[kp.I_DROPPED], i[kp.I_KICKOFF] = PLAY, DROPPED_BALL, KICKOFF
        self._pcols = np.array([MSG[k] for k in ("x", "y", "yaw", "vx", "vy", "time_to_ball")] + list(_BALL_COLUMNS),
                               np.int64)
        self._msg_cols = np.array(list(MSG.values()), np.int64)
        self._msg = np.zeros((B, n, MSG_SIZE))
        self._own_time = np.zeros((B, n))
        self._pkey = None  # what ``_pconsts`` / ``_piconsts`` were set for (`_perceive_consts`)

    def _perceive_consts(self, view: TeamView, rules) -> None:
        """Set the compiled perception's constants from the view (field, rules, control
        period), the world model and the coach, where one of them changed."""
        wm, coach = self.wm, self.coach
        key = (view.field, rules, view.dt, wm.staleness, wm.fake_ball_distance, wm.report_std, wm.goalie, coach.period)
        if key == self._pkey:
            return
        fs = view.field
        c, i = self._pconsts, self._piconsts
        c[kp.C_STALENESS], c[kp.C_FAKE], c[kp.C_FAR] = float(wm.staleness), float(wm.fake_ball_distance), FAR
        c[kp.C_REPORT_VAR], c[kp.C_GUARD] = wm.report_std**2, GOAL_GUARD_RADIUS
        c[kp.C_GOAL_X], c[kp.C_DT], c[kp.C_PERIOD] = float(fs.half_length), float(view.dt), float(coach.period)
        i[kp.I_GOALIE] = -1 if wm.goalie is None else int(wm.goalie)
        i[kp.I_NEED] = 0 if rules is None else min(rules.goal_touches, self.n)
        i[kp.I_DRIBBLE] = rules is not None and rules.dribble_limit > 0
        c[kp.C_DRIBBLE_LINE] = rules.dribble_limit - DRIBBLE_MARGIN if i[kp.I_DRIBBLE] else 0.0
        i[kp.I_KICKOFF_RULE] = rules is not None and bool(rules.kickoff_positions)
        self._pkey = key

    def _perceive(self, view: TeamView) -> tuple[Cycle, np.ndarray, np.ndarray]:
        """Radio in, perception (``view.perception``), world-model update (its sighting noise
        the sensing section's, per field), the cycle's shared inputs and cached properties,
        the times to the ball each robot knows (B, observer, teammate) s and which it knows
        (`_times`), and the coach's assignment: one compiled call
        (`kernels_perceive.perceive_full` for a full perception not read yet, from its
        sources; else `kernels_perceive.perceive_cycle`) into the buffers of this reset
        (`cycle.CycleBuffers`), equal to
        `_perceive_reference`, which runs instead for 8 or more robots, with
        ``full_information``, and where a method the kernel stands for is replaced (in a
        subclass or patched: `_times`, `Coach.update`, `Cycle.build`, `WorldModel.update`,
        `WorldModel._integrate_ball`, `_FUSED_PARTS`); the times of a predictor other than the
        analytic one are `_times_numpy`'s."""
        pb = self._pb
        if pb is None or (type(self)._times, type(self.coach).update, Cycle.__dict__["build"], type(self.wm).update,
                          type(self.wm)._integrate_ball) != _FUSED_PARTS:
            c, _, times, known = self._perceive_reference(view)
            self._seen_ball = None  # `_broadcast` by its reference
            return c, times, known
        inbox, age = self.radio.receive(self.now)
        seen = view.perception
        wm = self.wm
        noise = np.asarray(view.sensing_noise, dtype=float)
        if noise.shape != (self.B, 2):
            wm.set_sight_noise(noise)  # raises the reference's ValueError, or takes one (base, per_m) pair
            noise = wm.sight_noise
        wm.pos, wm.yaw, wm.vel = seen.pos, seen.yaw, seen.vel
        wm.seen, wm._age = seen, age
        # The world model's state the kernel updates in place (another path may have replaced it).
        if wm.ball is not pb.wm_ball:
            pb.wm_ball[...] = wm.ball
            wm.ball = pb.wm_ball
        if wm.ball_vel is not pb.wm_ball_vel:
            pb.wm_ball_vel[...] = wm.ball_vel
            wm.ball_vel = pb.wm_ball_vel
        if wm.opps is not pb.wm_opps:
            pb.wm_opps[...] = wm.opps
            wm.opps = pb.wm_opps
        rules = getattr(view, "rules", None)
        self._perceive_consts(view, rules)
        ic = self._piconsts
        analytic = type(self.predictor) is AnalyticTimeToBall
        ic[kp.I_STRATEGY] = STRATEGY_CODE[self.params.coordination.strategy] if analytic else -1
        ball_age, mate_age, opp_age = seen.ball_age, seen.mate_age, seen.opp_age
        ic[kp.I_HAS_BALL_AGE], ic[kp.I_HAS_MATE_AGE], ic[kp.I_HAS_OPP_AGE] = \
            ball_age is not None, mate_age is not None, opp_age is not None
        coach = self.coach
        touched = view.touched if ic[kp.I_NEED] > 1 else _NO_TOUCH
        carried = view.carried if ic[kp.I_DRIBBLE] else _NO_AGE2
        prm = self.predictor.packed() if analytic else _NO_PRM
        if type(seen) is FullPerception and seen.untouched:  # its per-observer arrays spread by the kernel
            pos, yaw, vel, t_ball, t_ball_vel, t_opps = seen.sources
            self._seen_ball = (pb.seen_ball, pb.seen_ball_vel, pb.sees_ball)  # what `_broadcast` sends
            wm._all_exact = perceive_full(
                pos, yaw, vel, t_ball, t_ball_vel, t_opps, inbox, age, noise, view.phase, view.restart_ours, touched,
                carried, view.vel, view.pos, self._pconsts, ic, self._pcols, prm, self._announced, self.field_player,
                coach._table, coach.clock, coach.positioning, pb.fbuf, pb.foffs, pb.bbuf, pb.boffs)
        else:
            self._seen_ball = (seen.ball, seen.ball_vel, seen.sees_ball)
            wm._all_exact = perceive_cycle(
                seen.pos, seen.yaw, seen.vel, seen.sees_ball, seen.ball, seen.ball_vel,
                _NO_AGE2 if ball_age is None else ball_age, seen.mates, seen.mate_yaw, seen.mate_vel, seen.sees_mate,
                _NO_AGE if mate_age is None else mate_age, seen.sees_opp, seen.opps,
                _NO_AGE if opp_age is None else opp_age, inbox, age, noise, view.phase, view.restart_ours, touched,
                carried, view.vel, view.pos, self._pconsts, ic, self._pcols, prm, self._announced, self.field_player,
                coach._table, coach.clock, coach.positioning, pb.fbuf, pb.foffs, pb.bbuf, pb.boffs)
        wm.sight_noise, wm._exact, wm.ball_known = pb.sight_noise, pb.exact, pb.ball_known
        wm.mates, wm.mate_yaw, wm.mate_vel, wm.mate_ok = pb.mates, pb.mate_yaw, pb.mate_vel, pb.mate_ok
        c = Cycle.from_buffers(view, wm, inbox, age, pb)
        if not analytic:
            return c, *self._times_numpy(c, seen)
        return c, pb.times, pb.known

    def _perceive_reference(self, view: TeamView) -> tuple[Cycle, object, np.ndarray, np.ndarray]:
        """The reference of `_perceive`: the cycle (its cached properties computed), the
        perception, the times and which are known; numpy and smaller compiled calls."""
        inbox, age = self.radio.receive(self.now)
        seen = view.perception
        self.wm.update(seen, inbox, age, sight_noise=view.sensing_noise)
        c = Cycle.build(view, self.wm, seen, inbox, age, self.field_player,
                        self.params.coordination.full_information)
        times, known = self._times(c, seen)
        self.coach.update(view, c.team_ball)
        c.goal_counts, c.near_dribble_limit, c.kickoff_line, c.their_circle  # noqa: B018 (computed now, as the kernel)
        return c, seen, times, known

    def _broadcast(self, role: np.ndarray, times: np.ndarray, known: np.ndarray) -> None:
        """Radio out: every robot's state, role, pass flag and own time to the ball (the
        messages by the compiled `kernels_perceive.message_rows` into a buffer the radio
        copies, equal to `WorldModel.message`; `_broadcast_reference` without it)."""
        if self._seen_ball is None:  # `_perceive` took its reference path
            return self._broadcast_reference(role, times, known)
        self.last_times, self.last_known = times, known
        if not self.radio.due(self.now):  # nothing sent this cycle: no message to build
            return
        wm, passes = self.wm, self.passes
        ball, ball_vel, sees_ball = self._seen_ball  # the perception's, as `_perceive` read it
        message_rows(wm.pos, wm.yaw, wm.vel, ball, ball_vel, sees_ball, role, passes.flag, passes.target, times,
                     self._msg_cols, self._own_time, self._msg)
        if self.radio.send(self.now, self._msg):
            self._announced = self._own_time.copy()

    def _broadcast_reference(self, role: np.ndarray, times: np.ndarray, known: np.ndarray) -> None:
        """The reference of `_broadcast` (`WorldModel.message`)."""
        self.last_times, self.last_known = times, known
        if not self.radio.due(self.now):  # nothing sent this cycle: no message to build
            return
        own_time = np.diagonal(times, axis1=1, axis2=2)
        if self.radio.send(self.now, self.wm.message(role, self.passes.flag, self.passes.target, own_time)):
            self._announced = own_time.copy()

    # ------------------------------------------------------------------ roles
    def _times(self, c: Cycle, seen) -> tuple[np.ndarray, np.ndarray]:
        """(B, observer, teammate) times to the ball, s, and which of them the observer
        knows, by the coordination strategy (`coordination.knowledge`). With the analytic
        model one compiled call per strategy (`kernels_roles.times_belief`,
        `kernels_roles.times_implicit`, `kernels_roles.times_explicit`), equal to
        `_times_numpy`; another model's by `_times_numpy`."""
        if type(self.predictor) is not AnalyticTimeToBall:
            return self._times_numpy(c, seen)
        wm, B, n, strategy = c.wm, self.B, self.n, self.params.coordination.strategy
        prm = self.predictor.packed()
        times, known = np.empty((B, n, n)), np.empty((B, n, n), bool)
        if strategy == "implicit+belief":
            times_belief(wm.mates, wm.mate_yaw, wm.mate_vel, wm.mate_ok, wm.ball, wm.ball_vel, prm, times, known)
        elif strategy == "implicit":
            times_implicit(wm.pos, wm.yaw, wm.vel, wm.ball, wm.ball_vel, seen.mates, seen.mate_yaw, seen.mate_vel,
                           seen.sees_mate, prm, times, known)
        else:
            times_explicit(wm.pos, wm.yaw, wm.vel, wm.ball, wm.ball_vel, self._announced,
                           c.inbox[..., MSG["time_to_ball"]], c.fresh, prm, times, known)
        return times, known

    def _times_numpy(self, c: Cycle, seen) -> tuple[np.ndarray, np.ndarray]:
        """The numpy reference of `_times` (any `TimeToBall` model)."""
        wm, n, strategy = c.wm, self.n, self.params.coordination.strategy
        ball, bvel = wm.ball[:, :, None, :], wm.ball_vel[:, :, None, :]
        if strategy == "implicit+belief":  # the fused world model is exactly that
            times = self._observed_times(wm.mates, wm.mate_yaw, wm.mate_vel, ball, bvel)
            return times, wm.mate_ok | np.eye(n, dtype=bool)[None]
        own = self.predictor.predict(wm.pos, wm.yaw, wm.vel, wm.ball, wm.ball_vel)
        if strategy == "implicit":
            perceived = self._observed_times(seen.mates, seen.mate_yaw, seen.mate_vel, ball, bvel)
            return knowledge("implicit", own, perceived=perceived, sees=seen.sees_mate)
        # Announced times only: a robot compares its own last announcement with the teammates'
        # (all sent in the same radio period), so with a lossless radio all decide alike.
        mine = np.where(np.isfinite(self._announced), self._announced, own)
        return knowledge("explicit", mine, announced=c.inbox[..., MSG["time_to_ball"]], heard=c.fresh)

    def _observed_times(self, mates: np.ndarray, yaw: np.ndarray, vel: np.ndarray, ball: np.ndarray,
                        ball_vel: np.ndarray) -> np.ndarray:
        """(B, observer, teammate) `TimeToBall.predict` of ``mates`` (B, n, n, 2), ``yaw``
        (B, n, n), ``vel`` (B, n, n, 2) for ``ball`` / ``ball_vel`` (B, n, 1, 2). Where every
        observer's inputs are bit for bit the same (full, exact perception: one truth), the
        analytic model's times (row by row) are predicted once per field and repeated (the
        same numbers)."""
        if isinstance(self.predictor, AnalyticTimeToBall) and all(
                _rows_alike(x) for x in (mates, yaw, vel, ball, ball_vel)):
            once = self.predictor.predict(mates[:, :1], yaw[:, :1], vel[:, :1], ball[:, :1], ball_vel[:, :1])
            return np.repeat(once, mates.shape[1], axis=1)
        return self.predictor.predict(mates, yaw, vel, ball, ball_vel)

    def _assign_roles(self, c: Cycle, times: np.ndarray, known: np.ndarray,
                      roles: np.ndarray | None = None) -> np.ndarray:
        """(B, n) every robot's role this cycle, decided by itself from its own belief, with
        the overrides ``roles`` (B, n) of ``act`` (-1: keep; `_apply_overrides`) if given.
        Also sets ``_incoming`` (B, n) the teammate passing to each robot (-1 none) and
        ``_barrier_spot`` (B, n, 2) m each robot's Barrier spot (its position where it has
        none, and on a cycle without any set piece of theirs).

        One compiled call (`kernels_rolephase.roles_phase`) on most cycles; two, with numpy
        between, on a cycle that calls a set piece of ours (`SetPlay._called`), or whose
        Toucher choice needs its own times from a time model other than the analytic one.
        Equal to `_assign_roles_reference` and then `_apply_overrides`; that composed path is
        taken instead while one of the steps it fuses is not the stock one (a subclass or a
        patched method or function: `_STOCK_ROLES`)."""
        sp = self.setplay
        if (type(sp).update, type(sp).assign_roles, type(sp).override_roles, type(self)._striker_roles,
                type(self)._had_role, type(self)._apply_overrides, pass_roles, barrier_roles) != _STOCK_ROLES:
            role = self._assign_roles_reference(c, times, known)
            return role if roles is None else self._apply_overrides(role, roles)
        ov = self._no_overrides
        late = None
        if roles is not None:
            r = np.asarray(roles)
            if r.shape == ov.shape and r.dtype.kind == "i":  # np.where with int64: int64 roles
                ov = np.ascontiguousarray(r, np.int64)
            else:  # anything np.where takes (broadcast, other dtypes): after the kernel, as the reference
                late = roles
        view, wm = c.view, c.wm
        par = self._role_params(c)
        if self.predictor is sp.time_model and par[1] == _IMPLICIT_BELIEF:
            mode, tprm = TIMES_SAME, _NO_PRM
        elif type(sp.time_model) is AnalyticTimeToBall:
            mode, tprm = TIMES_PREDICT, sp.time_model.packed()
        else:
            mode, tprm = TIMES_ASK, _NO_PRM
        role = np.empty(ov.shape, np.int64)  # new every cycle: the last cycle's stays ``self.role``
        args = (0, view.phase, view.restart_ours, c.own_sp, c.opp_sp, par[0], view.pos, c.team_ball, c.team_ball_vel,
                c.team_opps, c.inbox, c.fresh, _COL_ROLE, _COL_FLAG, _COL_TARGET, wm.mates, wm.mate_ok, wm.mate_yaw,
                wm.mate_vel, wm.ball, wm.ball_vel, times, known, self._sp_times, mode, tprm, self.field_player,
                par[1], par[2], self.goalie, self.role, self._believed, self.passes.flag, par[3], par[4],
                TOUCHER_PREFERENCE, sp.prev_phase, sp.prev_ours, sp.blocked, sp.block_clock, sp.sp_clock, sp.clearing,
                sp.volley_sp, sp.volley_robot, sp.volley_clock, sp.open_spot, sp.volley_spot, sp.replacer_spot,
                sp.alone, sp._started, ov, par[5], role, self._incoming_out, self._eligible_out,
                self._barrier_spot_out)
        need, live = roles_phase(*args)
        if need:  # numpy between two calls (see the kernel's module doc)
            if need & NEED_CALL:
                sp._called(c, np.flatnonzero(sp._started))
            sp_times = self._sp_times
            if need & NEED_TIMES:
                mode, sp_times = TIMES_GIVEN, sp.time_model.predict(wm.mates, wm.mate_yaw, wm.mate_vel,
                                                                    wm.ball[:, :, None, :], wm.ball_vel[:, :, None, :])
            need, live = roles_phase(1, *args[1:_SP_TIMES_ARG], sp_times, mode, *args[_SP_TIMES_ARG + 2:])
        sp._live_any = live > 0
        self._incoming, self._barrier_spot = self._incoming_out, self._barrier_spot_out
        return role if late is None else self._apply_overrides(role, late)

    def _role_buffers(self, B: int, n: int) -> None:
        """The role phase's outputs and stand-ins, made once per `reset` (the shapes stay):
        ``_incoming_out`` (B, n) and ``_barrier_spot_out`` (B, n, 2) m (``_incoming`` and
        ``_barrier_spot`` after every fused call; their own arrays, never the reference's
        nor a view's), ``_eligible_out`` (B, n, n) (`_eligible`), ``_sp_times`` (B, n, n) s
        (the Toucher choice's times where they are not the coordination's), and
        ``_no_overrides`` (B, n) all -1 (no role override)."""
        self._incoming_out = self._incoming = np.full((B, n), -1, np.int64)
        self._barrier_spot_out = self._barrier_spot = np.zeros((B, n, 2))
        self._eligible_out = np.zeros((B, n, n), bool)
        self._sp_times = np.zeros((B, n, n))
        self._no_overrides = np.full((B, n), -1, np.int64)
        self._role_key = None

    def _role_params(self, c: Cycle) -> tuple:
        """`kernels_rolephase.roles_phase`'s parameters for this cycle's field, rules, control
        period and tunables: (kickoff_positions, strategy code, hysteresis s, `SetPlay`'s
        update parameters, `kernels_support.packed_params`, protect_volley), kept while the
        objects stay the same."""
        view = c.view
        rules, co, sp = getattr(view, "rules", None), self.params.coordination, self.params.setplays
        key = self._role_key
        if (key is not None and key[0] is view.field and key[1] is rules and key[2] == view.dt and key[3] is co
                and key[4] is sp):  # the tunables are frozen
            return self._role_par
        self._role_key = (view.field, rules, view.dt, co, sp)
        self._role_par = (bool(rules is not None and rules.kickoff_positions), STRATEGY_CODE[co.strategy],
                          float(co.hysteresis), self.setplay._update_params(c), packed_params(view.field, None),
                          bool(sp.protect_volley))
        return self._role_par

    def _assign_roles_reference(self, c: Cycle, times: np.ndarray, known: np.ndarray,
                                numpy: bool = False) -> np.ndarray:
        """The reference of `_assign_roles` (before the overrides): its steps one Python call
        each, compiled (or with ``numpy`` their numpy references: `SetPlay.update_numpy`,
        `_striker_roles_numpy`, `passing.pass_roles_numpy`, `SetPlay.assign_roles_numpy`,
        `_had_role_numpy`, `support.barrier_roles_numpy`); sets ``_incoming`` and
        ``_barrier_spot``."""
        sp = self.setplay
        if numpy:
            sp.update_numpy(c, self.role)
            role, eligible = self._striker_roles_numpy(c, times, known)
            role, self._incoming = pass_roles_numpy(self.passes, role, c.inbox, c.fresh)
        else:
            sp.update(c, self.role)
            role, eligible = self._striker_roles(c, times, known)
            role, self._incoming = pass_roles(self.passes, role, c.inbox, c.fresh)
        if c.own_sp.any():
            analytic = self.predictor is sp.time_model
            same = analytic and self.params.coordination.strategy == "implicit+belief"
            args = (c, role, times if same else None, eligible)
            role = (sp.assign_roles_numpy(*args, self._had_role_numpy(R["toucher"], c)) if numpy
                    else sp.assign_roles(*args, self._had_role(R["toucher"], c)))
        role, self._barrier_spot = (barrier_roles_numpy if numpy else barrier_roles)(c, role)
        if self.goalie >= 0:
            role[:, self.goalie] = R["goalie"]
        return sp.override_roles(role)

    def _striker_roles(self, c: Cycle, times: np.ndarray, known: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(B, n) roles, Striker for the robots that believe themselves fastest, Supporter
        for the rest, and (B, n, n) eligible (`_eligible`), as `_striker_roles_numpy`, in one
        compiled call (`kernels_roles.striker_roles_rows`; ``_believed`` updated in place)."""
        B, n = self.B, self.n
        role, eligible = np.empty((B, n), np.int64), np.empty((B, n, n), bool)
        striker_roles_rows(STRATEGY_CODE[self.params.coordination.strategy], times, known, self.field_player,
                           self.setplay.blocked, self.role, c.inbox[..., MSG["role"]], c.fresh,
                           float(self.params.coordination.hysteresis), self._believed, role, eligible)
        return role, eligible

    def _striker_roles_numpy(self, c: Cycle, times: np.ndarray, known: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The numpy reference of `_striker_roles` (it replaces ``_believed``).

        Striker for the robots that believe themselves fastest, Supporter for the
        rest. Hysteresis credit for the last Striker: its role as heard over the radio, or
        under pure implicit coordination (no radio) the teammate the robot believed fastest;
        implicit+belief takes the heard role where a fresh report exists and the robot's own
        belief of the last cycle where none does (so a silent radio leaves it the implicit
        hysteresis, not none)."""
        n, co = self.n, self.params.coordination
        eligible = self._eligible(known)
        mine = self._believed[..., None] == np.arange(n)[None, None, :]
        if co.strategy == "implicit":
            last = mine
        else:
            last = self._had_role_numpy(R["striker"], c)
            if co.strategy == "implicit+belief":
                last = np.where(c.fresh | np.eye(n, dtype=bool)[None], last, mine)
        self._believed = believed_fastest(times, eligible, last, co.hysteresis)
        role = np.full((self.B, n), R["supporter"])
        role[self._believed == np.arange(n)[None, :]] = R["striker"]
        return role, eligible

    def _eligible(self, known: np.ndarray) -> np.ndarray:
        """(B, n, n) teammate j may take the ball in robot i's belief: known, a field
        player, and not the Toucher barred by the double-touch rule."""
        ok = known & self.field_player[None, None, :]
        blocked = (self.setplay.blocked[:, None, None] == np.arange(self.n)[None, None, :])
        return ok & ~blocked

    def _had_role(self, role_id: int, c: Cycle) -> np.ndarray:
        """(B, n, n): robot i believes teammate j had ``role_id`` last cycle (its own role for
        itself, the last fresh radio report for the others). Compiled
        (`kernels_roles.had_role_rows`), equal to `_had_role_numpy`."""
        out = np.empty((self.B, self.n, self.n), bool)
        had_role_rows(int(role_id), self.role, c.inbox[..., MSG["role"]], c.fresh, out)
        return out

    def _had_role_numpy(self, role_id: int, c: Cycle) -> np.ndarray:
        """The numpy reference of `_had_role`."""
        heard = c.fresh & (np.round(c.inbox[..., MSG["role"]]) == role_id)
        return np.where(np.eye(self.n, dtype=bool)[None], (self.role == role_id)[:, :, None], heard)

    def _apply_overrides(self, role: np.ndarray, roles: np.ndarray) -> np.ndarray:
        """The given ``roles`` (B, n) (-1: keep) replace CAMBADA's; with ``protect_volley``
        not on a field whose volley is live."""
        keep = self.setplay.volley_live[:, None] & self.params.setplays.protect_volley
        return np.where((roles >= 0) & ~keep, roles, role)

    # ------------------------------------------------------------------ behaviours
    def _behave(self, c: Cycle, role: np.ndarray) -> np.ndarray:
        """Every robot's Command for its role, the last filters and the cycle's bookkeeping:
        returns the (B, n, 6) motion actions and sets ``approaching``, ``_pass_under_way``,
        ``_catching`` and the ``stats`` as `_finish_reference` (and the pass protocol, the
        Striker's commitment and ``pa_clock`` as `_behave_reference` with `_last_filters`).
        Two compiled calls (`kernels_behave.behave_prep`, ``behave_main``) with numpy's
        arctan2 of the headings to the ball and the aim between them; a third
        (`kernels_behave.behave_tail`) after numpy's arctan2 when the Goalie clears or the
        Striker kicks (`_behave_headings`). The Passer, the Receiver and the set piece's
        Toucher and Replacer run as in the reference on the cycles that have them, then
        `kernels_behave.filters_finish`; a tie in the area boxes takes numpy's boxes
        (`_tie_filters`). Equal to `_behave_reference` followed by `_finish_reference`, bit
        for bit."""
        view, wm, passes = c.view, c.wm, self.passes
        B, n = role.shape
        bf = self._bf
        fs, rules = view.field, c.rules
        key = bf.key
        if key is None or key[0] is not fs or key[1] is not rules or key[2] != view.dt or key[3] is not passes \
                or key[4] is not self.coach.formation:
            self._behave_params(bf, c, fs, rules, view.dt)
        goal, prm, kprm, table, guards, fprm, areas, keeper, allowed, geometry, touches, dribble = bf.params
        pos, yaw, vel, hold = view.pos, view.yaw, view.vel, view.holding
        masks, anyof, aim, state = bf.masks, bf.anyof, bf.aim, bf.state
        kb.behave_prep(role, self._incoming, passes.flag, _IDS, goal, c.opps, pos, wm.ball, masks, anyof, aim, bf.D)
        np.arctan2(bf.Dy, bf.Dx, out=bf.H)  # the headings to the believed ball and to the aim, rad
        touched, carried = hold, bf.s_kick  # stand-ins the Striker does not read
        if (touches or dribble) and anyof[3]:
            if touches:
                touched = np.asarray(view.touched, bool)
            if dribble:
                carried = view.carried
        approaching, under_way = np.empty((B, n), bool), np.empty((B, n), bool)
        in_flight, actions = np.empty((B, n), bool), np.empty((B, n, 6))
        catching = bf.no_catching
        kb.behave_main(anyof, _IDS, role, self.role, pos, yaw, vel, bf.H, wm.ball, wm.ball_vel, c.team_ball,
                       c.team_opps, c.obstacles, c.obstacle_ok, self.coach.positioning, c.field_player, c.opp_sp,
                       view.phase, table, guards, prm, self._barrier_spot, self.goalie, hold, self.striker.behaviour,
                       aim, c.opps, c.opp_known, wm.mates, wm.mate_ok, wm.opps, touched, c.goal_open_own, carried,
                       passes.flag, kprm, bf.V, bf.K, bf.Bo, bf.s_outb, bf.s_info, bf.P, bf.CI, passes.target,
                       passes.clock, areas, fprm, c.kickoff_line, self.pa_clock, keeper, c.own_sp, allowed, geometry,
                       c.ball, self.setplay.volley_robot, bf.live, approaching, under_way, in_flight, actions, state)
        if not state[kb.S_TAILED]:  # numpy's arctan2 for the Goalie's clearing or the Striker's rows, then the tail
            self._behave_headings(c, bf, prm, kprm, areas, fprm, keeper, allowed, geometry, role, catching, approaching,
                                  under_way, in_flight, actions)
        st = state.tolist()
        started = st[kb.S_STARTED]
        status = st[kb.S_STATUS]
        if status != kb.DONE:
            cmd = bh.Command(bf.cmd_vel, bf.cmd_kick, bf.cmd_lob, bf.cmd_dribble)
            if status == kb.REST:  # the roles whose commands run as in `_behave_reference`
                if anyof[4] or anyof[7] or started:
                    cmd = passer(c, passes, self.robot, masks[4], cmd)
                if anyof[5]:
                    rec, catching = receiver(c, passes, self.robot, self._incoming, aim, mask=masks[5])
                    cmd = cmd.where(masks[5], rec)
                if anyof[6]:
                    cmd = self.setplay.command(c, role, cmd)
                kb.filters_finish(areas, _IDS, fprm, role, pos, cmd.vel, yaw, vel, c.kickoff_line, self.pa_clock,
                                  keeper, c.team_ball, c.own_sp, allowed, geometry, c.opp_sp, c.ball, passes.flag,
                                  catching, self.setplay.volley_robot, view.phase, hold, cmd.kick, cmd.lob,
                                  cmd.dribble, bf.out_vel, bf.live, approaching, under_way, in_flight, actions, state)
            if state[kb.S_STATUS] == kb.TIE:  # numpy's area boxes (`_last_filters`), then the end of the cycle
                out = self._tie_filters(c, cmd.vel, role, bool(state[kb.S_KICKOFF]), bool(state[kb.S_CIRCLE]),
                                        bf.out_vel)
                free, one = finish_cycle(role, passes.flag, catching, self.setplay.volley_live, view.phase, hold, out,
                                         cmd.kick, cmd.lob, cmd.dribble, R["striker"], R["passer"], R["receiver"],
                                         R["replacer"], NONE, PLAY, approaching, under_way, in_flight, actions)
                state[kb.S_FREE], state[kb.S_ONE] = free, one
            st = state.tolist()
        self.approaching, self._pass_under_way, self._catching = approaching, under_way, in_flight
        stats = self.stats
        stats["passes_tried"] += started
        stats["cycles"] += B
        stats["free_ball_cycles"] += st[kb.S_FREE]
        stats["one_striker_cycles"] += st[kb.S_ONE]
        return actions

    def _behave_headings(self, c: Cycle, bf: _BehaveBuffers, prm: np.ndarray, kprm: np.ndarray, areas: bool,
                         fprm: np.ndarray, keeper: int, allowed: np.ndarray, geometry: np.ndarray, role: np.ndarray,
                         catching: np.ndarray, approaching: np.ndarray, under_way: np.ndarray, in_flight: np.ndarray,
                         actions: np.ndarray) -> None:
        """`_behave` on the cycles where `kernels_behave.behave_main` stopped for numpy's
        arctan2: the Goalie's clearing (the heading to its clearing point, `goalie.goalie`,
        then `kernels_support.goalie_clear_rows` and its Command copied in) and the Striker's
        kick and move headings (`striker.Striker.command`), then `kernels_behave.behave_tail`."""
        view, wm, passes, state = c.view, c.wm, self.passes, bf.state
        pos, yaw, hold = view.pos, view.yaw, view.holding
        if state[kb.S_CLEAR]:
            half = view.field.half_width
            away = np.zeros(pos.shape)
            away[..., 1] = np.where(wm.ball[..., 1] > 0, half * 0.6, -half * 0.6)
            goalie_clear_rows(bf.g_clear, pos, yaw, wm.ball, wm.ball_vel, bh.heading_to(pos, away), hold, c.obstacles,
                              c.obstacle_ok, prm, bf.g_vel, bf.g_kick, bf.g_dribble)
            bh.Command(bf.cmd_vel, bf.cmd_kick, bf.cmd_lob, bf.cmd_dribble).update(
                bf.masks[2], bh.Command(bf.g_vel, bf.g_kick, bf.g_lob, bf.g_dribble))
        ang = face_clear = bf.no_angles
        R_ = state[kb.S_R]
        if R_:
            P = bf.P
            ang = face_clear = np.arctan2(P[0, :R_], P[1, :R_])
            Rc = state[kb.S_RC]
            if Rc:  # the clearances: the heading that sends the ball there with the robot's motion
                spd = kprm[P_MIN_KICK] + 0.8 * (kprm[P_FLAT_KICK] - kprm[P_MIN_KICK])
                out = ang[bf.CI[:Rc]]
                face_clear = np.arctan2(np.sin(out) * spd - P[2, :Rc], np.cos(out) * spd - P[3, :Rc])
        kb.behave_tail(bf.anyof, bf.masks[3], pos, yaw, hold, bf.aim, wm.ball, c.obstacles, c.obstacle_ok, ang,
                       face_clear, bf.s_info, bf.P, kprm, bf.s_vel, bf.s_kick, bf.s_outb, bf.cmd_vel, bf.cmd_kick,
                       bf.cmd_lob, bf.cmd_dribble, passes.target, passes.clock, areas, _IDS, fprm, role, view.vel,
                       c.kickoff_line, self.pa_clock, keeper, c.team_ball, c.own_sp, allowed, geometry, c.opp_sp,
                       c.ball, passes.flag, catching, self.setplay.volley_robot, view.phase, bf.out_vel, bf.live,
                       approaching, under_way, in_flight, actions, state)

    def _behave_params(self, bf: _BehaveBuffers, c: Cycle, fs, rules, dt: float) -> None:
        """``bf.params`` of the fused `_behave` for the field ``fs``, the ``rules`` (None: no
        rules), the control period ``dt`` s, the pass protocol and the formation, kept on
        ``bf`` while those stay the same objects: the goal (x, width) m, the parameter vectors
        of `kernels_support` (`kernels_support.packed_params`), `kernels_striker`
        (`Striker._params`) and the last filters (``F_*``), the formation table and guard
        distances of the Supporters, and the area rules' switch, keeper, allowed counts and
        box corners (`_area_geometry_for`), and whether the Striker reads ``view.touched``
        (``rules.goal_touches`` > 1) and ``view.carried`` (a dribble limit)."""
        rb, passes, sp = self.robot, self.passes, self.params.support
        areas = bool(rules is not None and rules.area_rules)
        if areas:
            self._area_geometry_for(c, rules)
        f = np.zeros(kb.F_SIZE)
        f[kb.F_TAKER_LINE], f[kb.F_HALF_LINE], f[kb.F_DT] = KICKOFF_TAKER_LINE, -KICKOFF_MARGIN, dt
        f[kb.F_PA_X], f[kb.F_PA_Y] = fs.half_length - fs.penalty_area_depth, fs.penalty_area_width / 2
        f[kb.F_STAY], f[kb.F_APPROACH], f[kb.F_V_MAX], f[kb.F_ACCEL] = AREA_STAY, 2.0, rb.max_speed, rb.max_accel
        f[kb.F_RADIUS] = BARRIER_DISTANCE
        bf.params = (np.array([float(fs.half_length), float(fs.goal_width)]), packed_params(fs, rb),
                     self.striker._params(fs, passes, rules, self.n),
                     _formation_table(self.coach.formation, self.field_player),
                     _guard_array(sp.guard_distances) if sp.guards else _NO_GUARDS, f, areas,
                     rules.goalkeeper if areas else -1, self._area_allowed if areas else _NO_AREAS,
                     self._area_geometry if areas else _NO_BOXES)
        kprm = bf.params[2]
        bf.params += (bool(kprm[P_NEED_TOUCHES] > 1), bool(kprm[P_DRIBBLE_ON]))  # the Striker reads touched, carried
        bf.key = (fs, rules, dt, passes, self.coach.formation)

    def _behave_reference(self, c: Cycle, role: np.ndarray) -> tuple[bh.Command, np.ndarray]:
        """Every robot's Command for its role, and (B, n) bool the Receivers catching a pass:
        the reference of `_behave` (with `_finish_reference` after it), one call per
        behaviour."""
        rb, passes = self.robot, self.passes
        aim = shot_aim(c)
        B, n = self.B, self.n
        masks, anyof = np.empty((7, B, n), bool), np.empty(8, bool)
        behave_masks(role, self._incoming, passes.flag, R["goalie"], R["striker"], R["supporter"], R["passer"],
                     R["receiver"], R["toucher"], R["replacer"], R["barrier"], NONE, masks, anyof)
        support, barriers, goalies, striking, passers, receiving, set_piece = masks
        # The Command starts as zeros (no kick, no lob, dribbler off); each role's rows are
        # copied in (into these arrays, owned here) until the Passer takes over.
        cmd = bh.Command.zeros(B, n)
        sup = supporter(c, self.params.support, rb, self.coach.formation, self.coach.positioning, role, support)
        np.copyto(cmd.vel, sup, where=support[..., None])
        if anyof[1]:
            np.copyto(cmd.vel, barrier(c, rb, self._barrier_spot, barriers), where=barriers[..., None])
        if anyof[2]:
            cmd.update(goalies, goalie(c, role, self.goalie, rb))
        # A Passer with no pass under way plays as the Striker (it may start one).
        started = False
        if anyof[3]:
            hit, start, to = self.striker.command(c, passes, aim, striking, self.role == R["striker"])
            if start.any():  # the protocol takes over from the next cycle (role Passer)
                passes.start(start, to)
                self.stats["passes_tried"] += int(start.sum())
                started = True
            cmd.update(striking, hit)
        if anyof[4] or anyof[7] or started:  # a Passer, or a pass under way (also one started now)
            cmd = passer(c, passes, rb, passers, cmd)
        catching = np.zeros((B, n), bool)
        if anyof[5]:
            rec, catching = receiver(c, passes, rb, self._incoming, aim, mask=receiving)
            cmd = cmd.where(receiving, rec)
        if anyof[6]:
            cmd = self.setplay.command(c, role, cmd)
        # Last: the rules' boxes, then their set piece's circle (it goes before the areas).
        cmd.vel = self._last_filters(c, cmd.vel, role, circle=bool(c.opp_sp.any()))
        return cmd, catching

    def _obey_rules(self, c: Cycle, vel: np.ndarray, role: np.ndarray) -> np.ndarray:
        """(B, n, 3) ``vel`` kept out of where the rules in force (`Cycle.rules`) forbid a
        robot to be, as last filters (`behaviours.respect_box`): its own half until a kickoff
        is in play (x <= -`cycle.KICKOFF_MARGIN`, the kickoff taker to
        `setplay.KICKOFF_TAKER_LINE`), and with ``area_rules`` the areas (`_area_boxes`),
        advancing ``pa_clock`` (`_area_clock`). Unchanged without rules or with these rules
        off. `_last_filters` without the circle."""
        return self._last_filters(c, vel, role, circle=False)

    def _last_filters(self, c: Cycle, vel: np.ndarray, role: np.ndarray, circle: bool) -> np.ndarray:
        """`_obey_rules`, then with ``circle`` their set piece's circle
        (`_keep_out_of_circle`), in one compiled call (`kernels.obey_rules_rows`); on a tie
        in distance to the ball the area boxes are numpy's (`_area_box_arrays`) and the
        circle `_keep_out_of_circle`."""
        r = c.rules
        areas = r is not None and r.area_rules
        kickoff = bool(c.kickoff_line.any())
        if not (areas or kickoff or circle):
            return vel
        view, rb = c.view, self.robot
        fs = view.field
        actual = view.vel[..., :2]
        if areas:
            self._area_geometry_for(c, r)
        out = np.empty(vel.shape)
        tie = obey_rules_rows(view.pos, vel, view.yaw, actual, role, R["toucher"], kickoff, c.kickoff_line,
                              KICKOFF_TAKER_LINE, -KICKOFF_MARGIN, areas, self.pa_clock, view.dt,
                              fs.half_length - fs.penalty_area_depth, fs.penalty_area_width / 2,
                              r.goalkeeper if areas else -1, c.team_ball, c.own_sp, AREA_STAY,
                              self._area_allowed if areas else _NO_AREAS, self._area_geometry if areas else _NO_BOXES,
                              2.0, rb.max_speed, rb.max_accel, circle, c.opp_sp, c.ball, BARRIER_DISTANCE, out)
        if not tie:
            return out
        return self._tie_filters(c, vel, role, kickoff, circle, out)

    def _tie_filters(self, c: Cycle, vel: np.ndarray, role: np.ndarray, kickoff: bool, circle: bool,
                     out: np.ndarray) -> np.ndarray:
        """`_last_filters` after `kernels.obey_rules_rows` found two robots exactly as far
        from the ball (area rules on; ``pa_clock`` already advanced): the boxes by
        `kernels.keep_out_boxes` into ``out`` (B, n, 3) with numpy's area boxes
        (`_area_box_arrays`), then with ``circle`` `_keep_out_of_circle`."""
        view, rb, r = c.view, self.robot, c.rules
        actual = view.vel[..., :2]
        exempt = c.own_sp[:, None] & (role == R["toucher"])
        cos_yaw, sin_yaw = np.cos(view.yaw), np.sin(view.yaw)
        los, his = [], []
        if kickoff:
            lo, hi = _kickoff_box(c, role)
            los.append(lo[None])
            his.append(hi[None])
        lo, hi = self._area_box_arrays(c, r, exempt=exempt)
        los.append(lo)
        his.append(hi)
        keep_out_boxes(view.pos, vel, cos_yaw, sin_yaw, actual, np.concatenate(los), np.concatenate(his), 2.0,
                       rb.max_speed, rb.max_accel, out)
        return self._keep_out_of_circle(c, out) if circle else out

    def _area_geometry_for(self, c: Cycle, r) -> None:
        """Cache the area boxes' corners (`_area_corners`) and the allowed counts per field
        geometry and rules."""
        fs, n = c.view.field, c.n
        key = (fs, r.goalkeeper, r.penalty_area_defenders, r.penalty_area_attackers)
        if getattr(self, "_area_key", None) != key:
            self._area_geometry = _area_corners(fs)
            self._area_allowed = np.array([r.penalty_area_defenders, r.penalty_area_attackers], np.int64)
            self._area_keeper = np.arange(n) != r.goalkeeper
            self._area_key = key

    def _obey_rules_numpy(self, c: Cycle, vel: np.ndarray, role: np.ndarray) -> np.ndarray:
        """The numpy reference of `_obey_rules` (`behaviours.respect_box` per box inside
        `behaviours.in_world`), for the tests; it does not advance ``pa_clock``."""
        r = c.rules
        view = c.view
        boxes = []
        if c.kickoff_line.any():
            boxes.append(_kickoff_box(c, role))
        if r is not None and r.area_rules:
            boxes += self._area_boxes(c, r, exempt=c.own_sp[:, None] & (role == R["toucher"]))
        if not boxes:
            return vel
        actual = view.vel[..., :2]

        def keep_out(world):
            for lo, hi in boxes:
                world = bh.respect_box(view.pos, world, lo, hi, self.robot, actual)
            return world

        return bh.in_world(vel, view.yaw, keep_out)

    def _area_clock(self, c: Cycle, r) -> None:
        """Advance ``pa_clock`` (B, n): s each robot's centre has been in a penalty area
        without a break (the keeper ``r.goalkeeper`` in its own not counted). The numpy
        reference of the clock `kernels.obey_rules_rows` advances in `_last_filters`."""
        fs, pos = c.view.field, c.view.pos
        in_pa = (np.abs(pos[..., 0]) > fs.half_length - fs.penalty_area_depth) & (
            np.abs(pos[..., 1]) < fs.penalty_area_width / 2)
        keeper = (np.arange(c.n) == r.goalkeeper)[None] & (pos[..., 0] < 0)
        self.pa_clock = np.where(in_pa & ~keeper, self.pa_clock + c.view.dt, 0.0)

    def _area_box_arrays(self, c: Cycle, r, exempt: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """`_area_boxes` as (4, B, n, 2) lo and hi arrays, m (team frame), by the compiled
        `kernels.area_boxes` (the box corners cached per field geometry), or from
        `_area_boxes` itself when two robots are exactly as far from the ball (numpy's
        argsort breaks such ties its own way)."""
        B, n = c.B, c.n
        self._area_geometry_for(c, r)
        field = self._area_keeper[None] & ~exempt
        lo, hi = np.empty((4, B, n, 2)), np.empty((4, B, n, 2))
        if area_boxes(c.view.pos, c.team_ball, field, self.pa_clock < AREA_STAY, self._area_allowed,
                      self._area_geometry, lo, hi):  # a tie in distance to the ball: numpy's order
            boxes = self._area_boxes(c, r, exempt)
            lo, hi = np.stack([b[0] for b in boxes]), np.stack([b[1] for b in boxes])
        return lo, hi

    def _area_boxes(self, c: Cycle, r, exempt: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
        """[(lo, hi)] (B, n, 2) boxes each robot keeps out of, `cycle.AREA_MARGIN` outside
        the areas: both goal areas for the field robots (all but ``r.goalkeeper``); a penalty
        area for all but one robot of it (own: the field robot nearest the team's ball, theirs:
        likewise; counted as allowed ``penalty_area_defenders`` / ``penalty_area_attackers``),
        and for a robot that has been in it `cycle.AREA_STAY` s. A box that does not apply to
        a robot (or to the ``exempt`` (B, n) ones, our set piece's Toucher) lies far away."""
        n = c.n
        field = (np.arange(n) != r.goalkeeper)[None] & ~exempt
        d_ball = norm2(c.view.pos - c.team_ball[:, None])
        fresh = self.pa_clock < AREA_STAY
        corners = _area_corners(c.view.field)
        boxes = []
        for k, side in enumerate((-1.0, 1.0)):
            allowed = r.penalty_area_attackers if side > 0 else r.penalty_area_defenders
            # The nearest ``allowed`` field robots to the ball may be in this penalty area.
            rank = np.argsort(np.argsort(np.where(field & fresh, d_ball, np.inf), 1), 1)
            free = (rank < allowed) & field & fresh
            for (lo, hi), who in ((corners[2 * k], field), (corners[2 * k + 1], field & ~free)):
                box_lo = np.where(who[..., None], lo, 1e4)
                box_hi = np.where(who[..., None], hi, 1e4 + 1.0)
                boxes.append((box_lo, box_hi))
        return boxes

    def _keep_out_of_circle(self, c: Cycle, vel: np.ndarray) -> np.ndarray:
        """(B, n, 3) ``vel`` with `setplays.respect_their_circle` on their set pieces' fields."""
        f = np.flatnonzero(c.opp_sp)
        view = c.view
        out = vel.copy()
        out[f] = respect_their_circle(view.pos[f], view.yaw[f], vel[f], view.vel[f, :, :2], c.ball[f], self.robot)
        return out

    def _finish_reference(self, view: TeamView, role: np.ndarray, cmd: bh.Command,
                          catching: np.ndarray) -> np.ndarray:
        """The reference of the end of `_behave`, after `_behave_reference`: the cycle's
        bookkeeping and actions in one compiled pass (`kernels.finish_cycle`):
        ``approaching`` (B, n) (the Striker, a Passer without a pass under way, a Receiver
        catching a pass that left, the Replacer of a live volley), ``_pass_under_way``,
        ``_catching`` (a pass in flight to the robot: a catching Receiver, or that Replacer:
        the set piece's pass), the ``stats`` counts (free-ball cycles: in play, nobody holding
        the ball; those with exactly one robot approaching); returns the (B, n, 6) motion
        actions of ``cmd`` (`behaviours.Command.to_actions`)."""
        B, n = role.shape
        self.approaching, self._pass_under_way = np.empty((B, n), bool), np.empty((B, n), bool)
        self._catching, actions = np.empty((B, n), bool), np.empty((B, n, 6))
        free, one = finish_cycle(role, self.passes.flag, catching, self.setplay.volley_live, view.phase, view.holding,
                                 cmd.vel, cmd.kick, cmd.lob, cmd.dribble, R["striker"], R["passer"], R["receiver"],
                                 R["replacer"], NONE, PLAY, self.approaching, self._pass_under_way, self._catching,
                                 actions)
        self.stats["cycles"] += B
        self.stats["free_ball_cycles"] += free
        self.stats["one_striker_cycles"] += one
        return actions


_FUSED_PARTS = (CambadaTeam._times, Coach.update, Cycle.__dict__["build"], WorldModel.update,
                WorldModel._integrate_ball)
"""The methods `CambadaTeam._perceive`'s compiled call stands for, as defined here."""
_STOCK_ROLES = (SetPlay.update, SetPlay.assign_roles, SetPlay.override_roles, CambadaTeam._striker_roles,
                CambadaTeam._had_role, CambadaTeam._apply_overrides, pass_roles, barrier_roles)
"""The steps `CambadaTeam._assign_roles` fuses, as shipped: while any differs (a subclass
overrides it, or it is patched), it takes the composed path, which calls them."""

__all__ = ["CambadaTeam", "ROLES"]
