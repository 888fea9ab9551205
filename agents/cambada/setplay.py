"""Our set plays as one state machine (`SetPlay`): Toucher-Replacer, the clearance deep in
our half, the lay-off-and-volley play, and the double-touch rule. The spots' geometry is in
`setplays`. Team frame (x towards the goal attacked), metres, seconds.

Per field, every cycle (`SetPlay.update`):

1. **Double touch**: when our set piece goes into play, its Toucher is ``blocked`` (may
   not take the ball) until another robot touches the ball or `DOUBLE_TOUCH_TIME` passes.
2. **Live volley**: a volley set play going into play makes its Replacer the volleying
   robot (``volley_robot``); the volley ends once the ball moves away from it, stops short
   of it, an opponent reaches the ball, play stops or `VOLLEY_TIME` passes.
3. **A set piece of ours is called** (a new phase, or one that turned ours): its clock
   ``sp_clock`` restarts; with ``open_setplays`` the open spot (`setplays.open_spot`) is
   chosen, and deep in our half (ball x below `CLEAR_X` of the half length, not a corner or
   kickoff) the Toucher will clear the ball there (``clearing``); with ``volley``, a free
   kick or throw-in with the goal unguarded and a `setplays.volley_spot` is played as a
   lay-off and volley (``volley_sp``).
4. The Replacer's spot (``replacer_spot``): `setplays.replacer_spot`, the open spot when
   clearing, the volley spot for a volley.

`SetPlay.assign_roles` then names the Toucher (fastest) and the Replacer (closest to its
spot) by each robot's belief, `SetPlay.override_roles` keeps a live volley's roles, and
`SetPlay.command` plays Toucher and Replacer.

`update`, `assign_roles` and `command` each run as one compiled call over all fields
(`kernels_setplay`), equal bit for bit to their numpy references `SetPlay.update_numpy`,
`SetPlay.assign_roles_numpy` and `SetPlay.command_numpy` (`toucher_replacer`); the choices
made when a set piece is called (`setplays.open_spot`, `setplays.volley_spot`) stay numpy.
In play `CambadaTeam._assign_roles` runs `update`, `assign_roles` and `override_roles` (but
`_called`) inside its one compiled call (`kernels_rolephase.roles_phase`), on the same state
arrays; these methods are its reference (`CambadaTeam._assign_roles_reference`).
"""

from __future__ import annotations

import numpy as np

from agents.cambada import behaviours as bh
from agents.cambada.cycle import Cycle
from agents.cambada.geometry import norm2
from agents.cambada.kernels import double_touch_rows
from agents.cambada import kernels_setplay as ks
from agents.cambada.params import SetPlayParams
from agents.cambada.passing import kick_power
from agents.cambada.prediction import AnalyticTimeToBall
from agents.cambada.roles import R, fastest_two
from agents.cambada.setplays import REPLACER_DISTANCE, open_spot, replacer_spot, toucher_spot, volley_point, volley_spot
from soccer_env.config import RobotSpec
from soccer_env.referee import CORNER, FREE_KICK, KICKOFF, PLAY, THROW_IN

CLEAR_X = -0.4
"""With ``open_setplays``, our throw-ins, goal kicks and free kicks with the ball x below
this fraction of the half length are cleared to the open spot."""
VOLLEY_TIME = 2.5
"""Longest live part of a volley set play (nobody else goes for the ball meanwhile), s."""
DOUBLE_TOUCH_TIME = 4.0
"""The Toucher may take the ball again this long after its set piece went into play, s."""
TOUCH_DISTANCE = 0.45
"""A robot this close to the ball (centre to centre) touches it, m."""
REPLACER_READY = 0.8
"""The Toucher pushes once the Replacer is this close to its spot, m."""
TOUCHER_PREFERENCE = 1.0
"""Credit of last cycle's Toucher in the Toucher choice (it keeps the role), s."""
KICKOFF_TAKER_LINE = -0.12
"""Until a kickoff is in play (``rules.kickoff_positions``) its taker keeps its centre at
x <= this, m (team frame): it kicks from behind the ball, forwards and aside."""
KICKOFF_PASS = (1.0, 1.2)
"""Where the kickoff taker pushes the ball under ``rules.kickoff_positions``, m (team
frame): forwards enough (53 degrees off +x at most) that it stands behind the ball in its
own half, 0.6 m behind it; the Replacer, waiting in our half at `KICKOFF_REPLACER`, runs
onto it once it is in play."""
KICKOFF_REPLACER = (-0.5, 1.4)
"""The Replacer's spot at our kickoff under ``rules.kickoff_positions``, m (team frame)."""
STEP_IN = 0.28
"""Under ``rules.double_touch_carry`` (and at kickoffs under ``rules.kickoff_positions``)
the Toucher steps in to this distance behind the ball (centre to centre, m), not through
it, and stops once the ball moves: it kicks the ball and never carries it."""
BALL_MOVING = 0.4
"""A ball this fast (m/s) has been played: the careful Toucher stops."""


class SetPlay:
    """The set-play state machine of a team on B fields (see module doc)."""

    def __init__(self, params: SetPlayParams, robot: RobotSpec, time_model: AnalyticTimeToBall) -> None:
        self.p, self.robot = params, robot
        self.time_model = time_model
        """Time to a still ball for the Toucher choice (the Toucher walks to a still ball)."""

    def reset(self, B: int, n: int, k: int) -> None:
        """New team: n robots, k of them field players, on B fields."""
        self.B, self.n, self.k = B, n, k
        self.prev_phase = np.full(B, KICKOFF)  # the referee phase of the last cycle
        self.prev_ours = np.zeros(B)           # its restart side (> 0 ours)
        self.blocked = np.full(B, -1)          # toucher barred from touching again (double touch), -1 none
        self.block_clock = np.zeros(B)         # s since the set piece went into play
        self.sp_clock = np.zeros(B)            # s since our set piece was called
        self.open_spot = np.zeros((B, 2))
        self.clearing = np.zeros(B, bool)      # the Toucher clears the ball to the open spot
        self.volley_sp = np.zeros(B, bool)     # our set piece is played as a lay-off and volley
        self.volley_spot = np.zeros((B, 2))
        self.volley_robot = np.full(B, -1)     # the volleying Replacer once the ball is live, -1 none
        self.volley_clock = np.zeros(B)        # s since the volley went live
        self.replacer_spot = np.zeros((B, 2))  # where the Replacer waits (this cycle)
        self.alone = np.zeros((B, n), bool)    # per observer: nobody to push the ball to
        self._started = np.zeros(B, bool)      # our set piece called this cycle (`update`)
        self._live_any = False                 # a volley was live after the last `update`
        self._fb = np.zeros((B, ks.F_SIZE))    # per-field scratch of the command kernels
        self._D = np.zeros((B * n, 2))         # the heading vectors of `command`
        self._update_key = self._command_key = None

    def __setstate__(self, state: dict) -> None:
        """Unpickling, also of a state machine pickled before the compiled path: its scratch
        arrays made, ``alone`` a writable array (the kernels write the state in place)."""
        self.__dict__.update(state)
        if "B" in state and "_fb" not in state:
            B, n = self.B, self.n
            self._started, self._live_any = np.zeros(B, bool), bool((self.volley_robot >= 0).any())
            self._fb, self._D = np.zeros((B, ks.F_SIZE)), np.zeros((B * n, 2))
            self._update_key = self._command_key = None
            self.alone = np.array(self.alone, bool)

    def reset_fields(self, fields: np.ndarray) -> None:
        """New episodes on ``fields``: the first phase counts as a new one."""
        self.blocked[fields] = -1
        self.prev_phase[fields] = -1
        self.prev_ours[fields] = 0
        self.sp_clock[fields] = 0.0
        self.clearing[fields] = False
        self.volley_sp[fields] = False
        self.volley_robot[fields] = -1

    @property
    def volley_live(self) -> np.ndarray:
        """(B,) bool: a volley set play is in play (its Replacer waits for the lay-off)."""
        return self.volley_robot >= 0

    # ------------------------------------------------------------------ state machine
    def update(self, c: Cycle, prev_role: np.ndarray) -> None:
        """Steps 1-4 of the module doc for this cycle; ``prev_role`` (B, n) last cycle's roles.
        Compiled (`kernels_setplay.setplay_update_rows`, in place), but for the choices made
        when a set piece is called (`_called`, numpy); equal to `update_numpy`."""
        view = c.view
        started = self._started
        count, live = ks.setplay_update_rows(
            view.phase, view.restart_ours, c.own_sp, c.kickoff_line, prev_role, view.pos, c.team_ball, c.team_ball_vel,
            c.team_opps, self._update_params(c), self.prev_phase, self.prev_ours, self.blocked, self.block_clock,
            self.sp_clock, self.clearing, self.volley_sp, self.volley_robot, self.volley_clock, self.open_spot,
            self.volley_spot, self.replacer_spot, self.alone, started)
        if count:
            self._called(c, np.flatnonzero(started))
        self._live_any = live > 0

    def _update_params(self, c: Cycle) -> np.ndarray:
        """The `kernels_setplay.U_*` parameter vector for this cycle's field, rules and control
        period (kept while they stay the same objects)."""
        view, r = c.view, c.rules
        key = (view.field, r, view.dt)
        old = self._update_key
        if old is not None and old[0] is key[0] and old[1] is key[1] and old[2] == key[2]:
            return self._update_par
        strict = r is not None and r.double_touch_free_kick and r.double_touch_carry
        f = view.field
        par = np.zeros(ks.U_SIZE)
        par[ks.U_TOUCH] = r.touch_distance - 0.05 if strict else TOUCH_DISTANCE
        par[ks.U_TIMEOUT] = np.inf if strict else DOUBLE_TOUCH_TIME  # the referee's rule has no timeout
        par[ks.U_DT] = view.dt
        par[ks.U_GRAB] = self.robot.grab_distance
        par[ks.U_HL], par[ks.U_HW], par[ks.U_PAD] = f.half_length, f.half_width, f.penalty_area_depth
        par[ks.U_RDIST] = REPLACER_DISTANCE
        par[ks.U_CLEAR] = CLEAR_X * f.half_length
        par[ks.U_OPEN], par[ks.U_VOLLEY] = bool(self.p.open_setplays), bool(self.p.volley)
        par[ks.U_ALONE] = self.k < 2
        par[ks.U_KRX], par[ks.U_KRY] = KICKOFF_REPLACER
        par[ks.U_VTOUCH], par[ks.U_VTIME] = TOUCH_DISTANCE, VOLLEY_TIME
        self._update_key, self._update_par = key, par
        return par

    def _called(self, c: Cycle, st: np.ndarray) -> None:
        """Our set pieces called this cycle on fields ``st``: with ``open_setplays`` their open
        spot, with ``volley`` whether they are played as a volley and its spot (numpy), then
        their Replacer's spot again (`kernels_setplay.compose_spot_rows`)."""
        view, ball = c.view, c.team_ball
        if self.p.open_setplays:
            self.open_spot[st] = open_spot(ball[st], c.team_opps[st], view.field, self.p.open_spot_distance)
        if self.p.volley:
            vspot, inside = volley_spot(ball[st], view.field)
            kind = (view.phase[st] == FREE_KICK) | (view.phase[st] == THROW_IN)
            can = inside & c.goal_open[st] & kind & ~self.clearing[st]
            self.volley_sp[st] = can & (self.k >= 2)  # a Toucher and a Replacer
            self.volley_spot[st] = vspot
        ks.compose_spot_rows(st, view.phase, c.own_sp, c.kickoff_line, ball, self.open_spot, self.clearing,
                             self.volley_sp, self.volley_robot, self.volley_spot, self._update_params(c),
                             self.replacer_spot)

    def update_numpy(self, c: Cycle, prev_role: np.ndarray) -> None:
        """The numpy reference of `update`."""
        view = c.view
        went_live = (self.prev_phase != PLAY) & (view.phase == PLAY)
        started = c.own_sp & ((self.prev_phase != view.phase) | (self.prev_ours <= 0))
        self._double_touch(c, prev_role, went_live)
        self._live_volley_numpy(c, prev_role, went_live)
        self._call_numpy(c, started)
        self.prev_phase = view.phase.copy()
        self.prev_ours = view.restart_ours.copy()
        self._live_any = bool(self.volley_live.any())

    def _double_touch(self, c: Cycle, prev_role: np.ndarray, went_live: np.ndarray) -> None:
        """The double-touch block (step 1 of the module doc): ``blocked`` and ``block_clock``
        by the compiled `kernels.double_touch_rows`, equal to `_double_touch_numpy`."""
        r = c.rules
        strict = r is not None and r.double_touch_free_kick and r.double_touch_carry
        touch = r.touch_distance - 0.05 if strict else TOUCH_DISTANCE
        timeout = np.inf if strict else DOUBLE_TOUCH_TIME  # the referee's rule has no timeout
        blocked, clock = self.blocked.astype(np.int64), self.block_clock.astype(float)
        double_touch_rows(prev_role == R["toucher"], went_live, c.view.pos, c.team_ball, c.team_opps, float(touch),
                          float(timeout), float(c.view.dt), blocked, clock)
        self.blocked, self.block_clock = blocked, clock

    def _double_touch_numpy(self, c: Cycle, prev_role: np.ndarray, went_live: np.ndarray) -> None:
        """The numpy reference of `_double_touch`."""
        view = c.view
        was_toucher = prev_role == R["toucher"]
        toucher_prev = np.argmax(was_toucher, axis=1)
        had_toucher = was_toucher.any(1)
        self.blocked = np.where(went_live & had_toucher, toucher_prev, self.blocked)
        self.block_clock = np.where(went_live & had_toucher, 0.0, self.block_clock + view.dt)
        # Anyone else touching the ball lifts the restriction.
        ball = c.team_ball[:, None]
        r = c.rules
        strict = r is not None and r.double_touch_free_kick and r.double_touch_carry
        touch = r.touch_distance - 0.05 if strict else TOUCH_DISTANCE
        timeout = np.inf if strict else DOUBLE_TOUCH_TIME  # the referee's rule has no timeout
        mate_touch = norm2(view.pos - ball) < touch
        mate_touch[np.arange(c.B), np.maximum(self.blocked, 0)] = False
        other_touch = mate_touch.any(1) | (norm2(c.team_opps - ball) < touch).any(1)
        self.blocked = np.where((self.block_clock > timeout) | other_touch, -1, self.blocked)

    def _live_volley_numpy(self, c: Cycle, prev_role: np.ndarray, went_live: np.ndarray) -> None:
        """Step 2 of the module doc (numpy, part of `update_numpy`)."""
        view = c.view
        rep = prev_role == R["replacer"]
        start = went_live & self.volley_sp & rep.any(1)  # volley_sp: still last cycle's
        self.volley_robot = np.where(start, np.argmax(rep, axis=1), self.volley_robot)
        self.volley_clock = np.where(start, 0.0, self.volley_clock + view.dt)
        live = self.volley_robot >= 0
        if not live.any():
            return
        r = np.maximum(self.volley_robot, 0)
        me = view.pos[np.arange(c.B), r]
        ball, bvel = c.team_ball, c.team_ball_vel
        rel = ball - me
        away = ((rel * bvel).sum(-1) > 0) & (norm2(rel) > 0.6)
        stopped = (norm2(bvel) < 0.3) & (norm2(rel) > self.robot.grab_distance)  # the lay-off fell short
        theirs = (norm2(c.team_opps - ball[:, None]) < TOUCH_DISTANCE).any(1)
        end = away | stopped | theirs | (view.phase != PLAY) | (self.volley_clock > VOLLEY_TIME)
        self.volley_robot = np.where(live & end, -1, self.volley_robot)

    def _call_numpy(self, c: Cycle, started: np.ndarray) -> None:
        """Steps 3-4 of the module doc (numpy, part of `update_numpy`): our set pieces' clock,
        the open spot, clearing, the volley, the Replacer's spot."""
        view, own_sp = c.view, c.own_sp
        phase, ball = view.phase, c.team_ball
        spot = replacer_spot(ball, phase == CORNER, view.field)
        spot = np.where((c.kickoff_line & own_sp)[:, None], np.array(KICKOFF_REPLACER), spot)
        self.sp_clock = np.where(started, 0.0, self.sp_clock + view.dt)
        if self.p.open_setplays and started.any():
            self.open_spot[started] = open_spot(ball[started], c.team_opps[started], view.field,
                                                self.p.open_spot_distance)
        # Deep in our half the Toucher clears the ball long through the most open line.
        self.clearing = own_sp & (ball[:, 0] < CLEAR_X * view.field.half_length) & (phase != CORNER) & (
            phase != KICKOFF) & self.p.open_setplays
        spot = np.where(self.clearing[:, None], self.open_spot, spot)
        if self.p.volley:
            # An unguarded goal: the Toucher lays the ball back to the Replacer, which lobs it
            # first time over the players round the ball (decided when the set piece is called).
            st = np.flatnonzero(started)
            if len(st):
                vspot, inside = volley_spot(ball[st], view.field)
                kind = (phase[st] == FREE_KICK) | (phase[st] == THROW_IN)
                can = inside & c.goal_open[st] & kind & ~self.clearing[st]
                self.volley_sp[st] = can & (self.k >= 2)  # a Toucher and a Replacer
                self.volley_spot[st] = vspot
            self.volley_sp &= own_sp
            spot = np.where((self.volley_sp | self.volley_live)[:, None], self.volley_spot, spot)
        self.replacer_spot = spot
        self.alone = np.full((self.B, self.n), self.k < 2)

    # ------------------------------------------------------------------ roles
    def assign_roles(self, c: Cycle, role: np.ndarray, times: np.ndarray | None, eligible: np.ndarray,
                     was_toucher: np.ndarray) -> np.ndarray:
        """``role`` (B, n) with Toucher and Replacer on the fields of our set pieces, by each
        robot's belief: Toucher the eligible teammate fastest to the ball (``times`` (B, n, n)
        s, or None to predict them with ``time_model``; last cycle's Toucher ``was_toucher``
        (B, n, n) gets `TOUCHER_PREFERENCE`), Replacer the one of the others closest to the
        Replacer's spot; everybody else supports. After the times compiled
        (`kernels_setplay.assign_rows`), equal to `assign_roles_numpy`."""
        own_sp = c.own_sp
        if not own_sp.any():
            return role
        wm = c.wm
        if times is None:
            times = self.time_model.predict(wm.mates, wm.mate_yaw, wm.mate_vel, wm.ball[:, :, None, :],
                                            wm.ball_vel[:, :, None, :])
        out = np.empty(role.shape, np.int64)
        ks.assign_rows(own_sp, wm.mates, self.replacer_spot, times, was_toucher, eligible, TOUCHER_PREFERENCE, role,
                       self.alone, out)
        return out

    def assign_roles_numpy(self, c: Cycle, role: np.ndarray, times: np.ndarray | None, eligible: np.ndarray,
                     was_toucher: np.ndarray) -> np.ndarray:
        """``role`` (B, n) with Toucher and Replacer on the fields of our set pieces, by each
        robot's belief: Toucher the eligible teammate fastest to the ball (``times`` (B, n, n)
        s, or None to predict them with ``time_model``; last cycle's Toucher ``was_toucher``
        (B, n, n) gets `TOUCHER_PREFERENCE`), Replacer the one of the others closest to the
        Replacer's spot; everybody else supports. The numpy reference of `assign_roles`."""
        own_sp = c.own_sp
        if not own_sp.any():
            return role
        wm = c.wm
        d_spot = norm2(wm.mates - self.replacer_spot[:, None, None, :])
        if times is None:
            times = self.time_model.predict(wm.mates, wm.mate_yaw, wm.mate_vel, wm.ball[:, :, None, :],
                                            wm.ball_vel[:, :, None, :])
        toucher, replacer = fastest_two(times - TOUCHER_PREFERENCE * was_toucher, eligible, d_spot)
        self.alone = np.where(own_sp[:, None], replacer < 0, self.alone)
        mine = np.arange(c.n)[None, :]
        sp_role = np.where(toucher == mine, R["toucher"], np.where(replacer == mine, R["replacer"], R["supporter"]))
        return np.where(own_sp[:, None], sp_role, role)

    def override_roles(self, role: np.ndarray) -> np.ndarray:
        """A live volley: its Replacer keeps the role and waits for the laid-off ball; nobody
        else goes for it (Strikers support)."""
        if not self._live_any:  # no volley live after this cycle's `update`
            return role
        live = self.volley_live
        if not live.any():
            return role
        role = np.where(live[:, None] & (role == R["striker"]), R["supporter"], role)
        f = np.flatnonzero(live)
        role[f, self.volley_robot[f]] = R["replacer"]
        return role

    # ------------------------------------------------------------------ behaviours
    def command(self, c: Cycle, role: np.ndarray, cmd: bh.Command) -> bh.Command:
        """``cmd`` (B, n) with the Toucher's and Replacer's commands, computed on the fields
        that have one: the Toucher pushes the ball to the Replacer (once it is ready) and
        withdraws; the Replacer waits at its spot, then plays (or volleys). Compiled
        (`kernels_setplay.command_prep_rows`, numpy's ``arctan2`` of the headings,
        `kernels_setplay.command_rows`), equal to `command_numpy`."""
        view = c.view
        par, kickoff, D = self._command_params(c), c.kickoff_line, self._D
        m = ks.command_prep_rows(role, view.pos, c.team_ball, self.replacer_spot, self.alone, self.volley_sp,
                                 self.volley_robot, kickoff, par, self._fb, D)
        ang = np.arctan2(D[:m, 1], D[:m, 0])
        out = bh.Command(cmd.vel.copy(), cmd.kick.copy(), cmd.lob.copy(), cmd.dribble.copy())
        ks.command_rows(role, view.pos, view.yaw, view.vel, c.team_ball, c.team_ball_vel, c.obstacles, c.obstacle_ok,
                        self.sp_clock, self.clearing, self.volley_robot, kickoff, self.replacer_spot, par, self._fb,
                        ang, out.vel, out.kick, out.lob, out.dribble)
        return out

    def _command_params(self, c: Cycle) -> np.ndarray:
        """The `kernels_setplay.C_*` parameter vector of `command` for this cycle's field and
        rules (kept while they stay the same objects)."""
        f, r = c.view.field, c.rules
        old = self._command_key
        if old is not None and old[0] is f and old[1] is r:
            return self._command_par
        key = (f, r)
        rb = self.robot
        par = np.zeros(ks.C_SIZE)
        par[ks.C_HL] = f.half_length
        par[ks.C_GX], par[ks.C_GY] = f.half_length + 0.3, 0.0
        par[ks.C_REACH] = 0.32  # `setplays.volley_point`
        par[ks.C_KPX], par[ks.C_KPY] = KICKOFF_PASS
        par[ks.C_LIMX] = f.half_length + f.border - 0.3  # `setplays.toucher_spot`, the Toucher's waypoint
        par[ks.C_LIMY] = f.half_width + f.border - 0.3
        par[ks.C_WAIT] = self.p.replacer_wait
        par[ks.C_STRICT] = bool(r is not None and r.double_touch_free_kick and r.double_touch_carry)
        par[ks.C_STEP], par[ks.C_MOVING], par[ks.C_READY] = STEP_IN, BALL_MOVING, REPLACER_READY
        par[ks.C_OBSR] = bh.OBSTACLE_RADIUS + rb.radius + 0.35  # `behaviours.move`
        par[ks.C_MINK], par[ks.C_FLATK], par[ks.C_LOBK] = rb.min_kick_speed, rb.flat_kick_speed, rb.lob_kick_speed
        par[ks.C_G], par[ks.C_SIN2] = 9.81, np.sin(2 * rb.lob_angle)  # `behaviours.lob_power`
        par[ks.C_TOL_LAY], par[ks.C_TOL], par[ks.C_STEADY] = np.radians(3.0), np.radians(8.0), np.radians(2.0)
        par[ks.C_VMAX], par[ks.C_WMAX] = rb.max_speed, rb.max_turn_rate
        par[ks.C_TACC], par[ks.C_ACC] = rb.max_turn_accel, rb.max_accel
        self._command_key, self._command_par = key, par
        return par

    def command_numpy(self, c: Cycle, role: np.ndarray, cmd: bh.Command) -> bh.Command:
        """``cmd`` (B, n) with the Toucher's and Replacer's commands, computed on the fields
        that have one: the Toucher pushes the ball to the Replacer (once it is ready) and
        withdraws; the Replacer waits at its spot, then plays (or volleys). The numpy
        reference of `command`."""
        view = c.view
        f = np.flatnonzero(((role == R["toucher"]) | (role == R["replacer"])).any(1))
        sub = bh.Command(cmd.vel[f], cmd.kick[f], cmd.lob[f], cmd.dribble[f])
        rep = role[f] == R["replacer"]
        rep_d = np.where(rep, norm2(view.pos[f] - self.replacer_spot[f, None, :]), np.inf).min(1)
        volley = self.volley_sp[f] | (self.volley_robot[f] >= 0)
        goal = np.array([view.field.half_length + 0.3, 0.0])
        if volley.any():  # the volleying Replacer stands still, facing the goal, on its spot
            err = np.abs(bh.wrap(bh.heading_to(view.pos[f], goal) - view.yaw[f]))
            steady = (err < np.radians(2.0)) & (norm2(view.vel[f, :, :2]) < 0.3)
            rep_d = np.where(volley & (~(rep & steady).any(1) | (rep_d > 0.3)), np.inf, rep_d)
        ready = (rep_d < REPLACER_READY) | ~rep.any(1) | (self.sp_clock[f] > self.p.replacer_wait) | self.clearing[f]
        r = c.rules
        kickoff = c.kickoff_line[f]
        careful = kickoff | (r is not None and r.double_touch_free_kick and r.double_touch_carry)
        moving = norm2(c.team_ball_vel[f]) > BALL_MOVING
        part = toucher_replacer(sub, self.robot, view.pos[f], view.yaw[f], c.team_ball[f], self.alone[f, 0],
                                self.replacer_spot[f], role[f], c.obstacles[f], c.obstacle_ok[f], view.field,
                                ready, self.clearing[f], volley, self.volley_robot[f] >= 0, goal,
                                careful=np.broadcast_to(careful, kickoff.shape), moving=moving,
                                push_point=np.where(kickoff[:, None], np.array(KICKOFF_PASS), np.nan))
        out = bh.Command(cmd.vel.copy(), cmd.kick.copy(), cmd.lob.copy(), cmd.dribble.copy())
        out.vel[f], out.kick[f], out.lob[f], out.dribble[f] = part.vel, part.kick, part.lob, part.dribble
        return out


def toucher_replacer(cmd: bh.Command, robot: RobotSpec, pos: np.ndarray, yaw: np.ndarray, ball: np.ndarray,
                     alone: np.ndarray, replacer_spot: np.ndarray, role: np.ndarray, obstacles: np.ndarray,
                     obstacle_ok: np.ndarray, field, ready: np.ndarray, clearing: np.ndarray, volley: np.ndarray,
                     live: np.ndarray, goal: np.ndarray, careful: np.ndarray | None = None,
                     moving: np.ndarray | None = None, push_point: np.ndarray | None = None) -> bh.Command:
    """Toucher and Replacer on F fields (every argument has that leading dimension): ``cmd``
    (F, n) with their commands. ``alone`` (F,) the Toucher has nobody to push to (it plays
    at the goal); ``ready`` (F,) it may push; ``clearing`` (F,) it kicks at full power;
    ``volley`` (F,) the lay-off-and-volley play (the Replacer lobs first time at ``goal``
    (2,)), ``live`` (F,) its ball is in play (the Replacer's lob is armed only then).
    ``careful`` (F,) the Toucher steps in only to `STEP_IN` behind the ball and stands
    still once the ball is ``moving`` (F,) (no carry); ``push_point`` (F, 2) where the
    Toucher sends the ball instead of the Replacer's spot (nan: the spot)."""
    rb = robot
    # Without a Replacer the Toucher plays the ball at the goal itself.
    spot = np.where(alone[:, None], np.array([field.half_length, 0.0]), replacer_spot)
    lay_off = volley & ~alone
    push_at = spot  # where the Toucher sends the ball
    if lay_off.any():  # just in front of the volleying Replacer's mouth, where it stands
        is_rep = role == R["replacer"]
        at = np.where(is_rep.any(1)[:, None], pos[np.arange(len(pos)), np.argmax(is_rep, 1)], spot)
        push_at = np.where(lay_off[:, None], volley_point(at, goal), spot)
    if push_point is not None:
        push_at = np.where(np.isnan(push_point), push_at, push_point)
    tspot = toucher_spot(ball, push_at, field)
    # Toucher: to its spot behind the ball (going round it), face the replacer, then
    # step in and push when aligned.
    rel = ball[:, None, :] - pos
    dist = norm2(rel)
    to_rep = push_at - ball
    to_rep = to_rep / np.maximum(norm2(to_rep)[..., None], 1e-9)
    b = (rel * to_rep[:, None, :]).sum(-1)  # how far behind the ball along the push, m
    behind = (b > 0.93 * dist) & (dist < 0.9)
    at_ball = behind | ((dist < 0.4) & (b > 0.7 * dist))  # not from aside
    # Not yet behind the ball: first to its side (a waypoint 0.85 m beside it, on the
    # robot's side), so the Toucher never runs through the ball to reach its spot.
    perp = np.stack([-to_rep[:, 1], to_rep[:, 0]], -1)[:, None, :]
    side = np.where(((pos - ball[:, None, :]) * perp).sum(-1) >= 0, 1.0, -1.0)[..., None]
    waypoint = ball[:, None, :] + 0.85 * side * perp - 0.5 * to_rep[:, None, :]  # b = 0.5 there
    lim = np.array([field.half_length + field.border - 0.3, field.half_width + field.border - 0.3])
    waypoint = np.clip(waypoint, -lim, lim)
    around = (b < 0.35) & (dist < 2.5) & ~at_ball
    target = np.where(around[..., None], waypoint, tspot[:, None, :])
    strike = ball[:, None, :]
    if careful is not None and careful.any():
        strike = np.where(careful[:, None, None], ball[:, None, :] - STEP_IN * to_rep[:, None, :], strike)
    go = bh.move(pos, yaw, np.where((at_ball & ready[:, None])[..., None], strike, target),
                 bh.heading_to(pos, push_at[:, None, :]), obstacles, obstacle_ok, rb,
                 ball=np.where(at_ball[..., None], np.full_like(pos, 1e6), np.broadcast_to(ball[:, None], pos.shape)),
                 ball_radius=0.75, brake=3.0, max_speed=np.where(at_ball, 0.35, 1.0),
                 mask=role == R["toucher"])  # only the Toucher's rows are used
    push_d = norm2(push_at - ball)[:, None]
    arrive = np.where(lay_off, 2.5, 1.0)[:, None]  # a firmer lay-off: the volley needs no catch
    power = kick_power(np.broadcast_to(push_d, dist.shape), rb.min_kick_speed, rb.flat_kick_speed, arrive=arrive)
    power = np.where(((alone | clearing) & ~lay_off)[:, None], 1.0, power)
    tolerance = np.where(lay_off, np.radians(3.0), np.radians(8.0))[:, None]  # the volley needs a precise lay-off
    aligned = np.abs(bh.wrap(bh.heading_to(pos, push_at[:, None, :]) - yaw)) < tolerance
    in_zone = at_ball & aligned & ready[:, None]
    toucher = bh.Command.moving(go)
    toucher.kick = np.where(in_zone, power, -1.0)
    if careful is not None and careful.any():
        played = (careful & moving)[:, None]
        toucher.vel = np.where(played[..., None], 0.0, toucher.vel)
        toucher.kick = np.where(played, -1.0, toucher.kick)
    cmd = cmd.where(role == R["toucher"], toucher)
    # Replacer: wait at the spot facing the ball, dribbler ready, keeping clear of the ball.
    # Volleying, it faces the goal; once the ball is live it stands its ground (no ball
    # avoidance), dribbler off, its lob armed.
    v = volley[:, None]
    face = np.where(v, bh.heading_to(pos, goal), bh.heading_to(pos, ball[:, None, :]))
    avoid = np.where((volley & live)[:, None, None], np.full_like(pos, 1e6), np.broadcast_to(ball[:, None], pos.shape))
    wait = bh.move(pos, yaw, np.broadcast_to(spot[:, None, :], pos.shape), face, obstacles, obstacle_ok, rb,
                   ball=avoid, ball_radius=0.8, mask=role == R["replacer"])
    replacer = bh.Command.moving(wait, ~np.broadcast_to(v, face.shape))
    if volley.any():
        lob = np.where((volley & live)[:, None], bh.lob_power(norm2(goal - pos) - 1.0, rb), -1.0)
        replacer.kick = np.where(v, lob, replacer.kick)
        replacer.lob = np.broadcast_to(v, face.shape).copy()
    return cmd.where(role == R["replacer"], replacer)
