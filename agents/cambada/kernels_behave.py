"""The behaviour phase of `CambadaTeam.act` fused (issue 17): `CambadaTeam._behave` (every
robot's Command for its role), `CambadaTeam._last_filters` (the rules' boxes and their set
piece's circle) and the end of the cycle (`CambadaTeam._finish_reference`: bookkeeping and
actions) in two compiled calls with numpy's ``arctan2`` between them (numpy's differs from
libm's in the last bit on some hosts, so no kernel computes one itself):

1. `behave_prep`: the shot aim (`kernels.shot_aim_rows`, `striker.shot_aim`), the role masks
   (`kernels.behave_masks`) and the vectors whose headings numpy takes next: to the believed
   ball (`support.ball_heading`) and to the aim (the Striker's ``h_aim``);
2. `behave_rows`: the Command zeroed (`behaviours.Command.zeros`), the Supporters
   (`kernels_support.supporter_rows`), the Barrier (`kernels_support.barrier_rows`), the
   Goalie (`kernels_support.goalie_rows`, and its clearing `kernels_support.goalie_clear_rows`
   after numpy's arctan2 called in object mode, as `goalie.goalie`), the Striker
   (`kernels_striker.striker_decide`, numpy's arctan2 / sin / cos in object mode on the rows
   that need them, `kernels_striker.striker_finish`: `striker.Striker.command`), the passes
   it starts (`passing.PassProtocol.start`, in place) and, unless a Passer, a pass under way,
   a Receiver or a set piece's Toucher or Replacer needs the numpy-side calls
   (`passing.passer`, `passing.receiver`, `setplay.SetPlay.command`), `filters_finish`: the
   last filters (`kernels.obey_rules_rows`) and the end of the cycle (`kernels.finish_cycle`).
   On the cycles with those roles `filters_finish` is called after them. A tie in distance to
   the ball for the area boxes (`kernels.obey_rules_rows` returns True) is handed back to
   numpy (`CambadaTeam._tie_filters`) and `kernels.finish_cycle` called after it.

Every number is computed by the same row kernels, in the same order, as the Python glue it
replaces, which stays as the reference: `CambadaTeam._behave_reference` and
`CambadaTeam._finish_reference` (tests/test_cambada_fused_behave.py compares them bit for
bit). Frames and units as in those kernels: positions m and velocities m/s in the team
frame, headings rad, commands normalised in the robot frame.
"""

from __future__ import annotations

import numba
import numpy as np

from agents.cambada.kernels import behave_masks, finish_cycle, obey_rules_rows, shot_aim_rows
from agents.cambada.kernels_striker import I_RECEIVER, P_FLAT_KICK, P_MIN_KICK, striker_decide, striker_finish
from agents.cambada.kernels_support import (P_CLEAR_Y, barrier_rows, goalie_clear_rows, goalie_rows,
                                            supporter_rows)

_jit = numba.njit(cache=True, nogil=True, fastmath=False)

# The role ids and constants of ``ids`` (int64), in this order.
(ID_GOALIE, ID_STRIKER, ID_SUPPORTER, ID_PASSER, ID_RECEIVER, ID_TOUCHER, ID_REPLACER, ID_BARRIER, ID_NONE,
 ID_TRYING, ID_PLAY, ID_SIZE) = range(12)
# The filters' parameters ``fprm`` (float64), in this order.
(F_TAKER_LINE, F_HALF_LINE, F_DT, F_PA_X, F_PA_Y, F_STAY, F_APPROACH, F_V_MAX, F_ACCEL, F_RADIUS,
 F_SIZE) = range(11)
# ``state`` (int64) entries: what the calls found and counted.
(S_CLEAR, S_R, S_RC, S_STARTED, S_STATUS, S_FREE, S_ONE, S_KICKOFF, S_CIRCLE, S_SIZE) = range(10)
DONE, REST, TIE = 0, 1, 2
"""``state[S_STATUS]`` after `behave_rows` / `filters_finish`: the actions are written; the
numpy-side roles (Passer, Receiver, set piece) must run first (then `filters_finish`); a tie
in the area boxes (numpy's fallback, then `kernels.finish_cycle`)."""


@_jit
def behave_prep(role, incoming, pass_flag, ids, goal, opps, pos, ball, masks, anyof, aim, D):
    """Step 1 (module doc): role / incoming / pass_flag (B, n) int, ids (``ID_*``), goal
    (2,) the goal line's x and the goal's width (m), opps (B, n, m, 2) each robot's opponent
    estimates (m), pos (B, n, 2) m, ball (B, n, 2) the believed ball (m). Writes
    masks (7, B, n) / anyof (8,) as `kernels.behave_masks`, aim (B, n, 2) as
    `kernels.shot_aim_rows`, and D (2, 2, B, n): D[0] the y, D[1] the x components (m) of
    the vectors to the ball (D[:, 0]) and to the aim (D[:, 1]) for numpy's arctan2."""
    shot_aim_rows(opps, goal[0], goal[1], aim)
    behave_masks(role, incoming, pass_flag, ids[ID_GOALIE], ids[ID_STRIKER], ids[ID_SUPPORTER], ids[ID_PASSER],
                 ids[ID_RECEIVER], ids[ID_TOUCHER], ids[ID_REPLACER], ids[ID_BARRIER], ids[ID_NONE], masks, anyof)
    B, n = role.shape
    for b in range(B):
        for i in range(n):
            # `behaviours.heading_to`: d = point - pos, componentwise.
            D[1, 0, b, i] = ball[b, i, 0] - pos[b, i, 0]
            D[0, 0, b, i] = ball[b, i, 1] - pos[b, i, 1]
            D[1, 1, b, i] = aim[b, i, 0] - pos[b, i, 0]
            D[0, 1, b, i] = aim[b, i, 1] - pos[b, i, 1]


@_jit
def _copy_where(mask, vel, kick, lob, dribble, cmd_vel, cmd_kick, cmd_lob, cmd_dribble):
    """`behaviours.Command.update`: the (B, n) Command arrays vel / kick / lob / dribble
    copied into cmd_* where ``mask`` (B, n)."""
    B, n = mask.shape
    for b in range(B):
        for i in range(n):
            if mask[b, i]:
                cmd_vel[b, i, 0], cmd_vel[b, i, 1], cmd_vel[b, i, 2] = vel[b, i, 0], vel[b, i, 1], vel[b, i, 2]
                cmd_kick[b, i] = kick[b, i]
                cmd_lob[b, i] = lob[b, i]
                cmd_dribble[b, i] = dribble[b, i]


@_jit
def filters_finish(areas, ids, fprm, role, pos, vel, yaw, velocity, kickoff_line, pa_clock, keeper, team_ball, own_sp,
                   allowed, geometry, their_sp, centre, flag, catching, volley_robot, phase, holding, kick, lob,
                   dribble, out_vel, live, approaching, under_way, in_flight, actions, state):
    """The last filters and the end of the cycle: when some rule applies (``areas``: the
    area rules; a kickoff not in play on a field of ``kickoff_line`` (B,) bool) or their set
    piece's circle (``their_sp`` (B,) bool) `kernels.obey_rules_rows` from the Command's vel
    (B, n, 3) into out_vel (the robots' actual velocities the first two columns of
    ``velocity`` (B, n, 3) m/s; the other parameters in ``fprm`` (``F_*``) and as there); on
    a tie state[S_STATUS] = TIE and nothing more. Then `kernels.finish_cycle` with the
    filtered velocities (vel without filters), the volley live where volley_robot (B,) >= 0
    (``live`` (B,) bool scratch), writing approaching / under_way / in_flight (B, n) bool and
    actions (B, n, 6), and state[S_FREE], state[S_ONE] its counts, state[S_STATUS] = DONE;
    state[S_KICKOFF] and state[S_CIRCLE] say whether the kickoff box and the circle applied."""
    kickoff, circle = False, False
    for b in range(kickoff_line.shape[0]):
        kickoff = kickoff or kickoff_line[b]
        circle = circle or their_sp[b]
    state[S_KICKOFF], state[S_CIRCLE] = kickoff, circle
    final = vel
    if areas or kickoff or circle:
        tie = obey_rules_rows(pos, vel, yaw, velocity[:, :, :2], role, ids[ID_TOUCHER], kickoff, kickoff_line,
                              fprm[F_TAKER_LINE], fprm[F_HALF_LINE], areas, pa_clock, fprm[F_DT], fprm[F_PA_X],
                              fprm[F_PA_Y], keeper, team_ball, own_sp, fprm[F_STAY], allowed, geometry,
                              fprm[F_APPROACH], fprm[F_V_MAX], fprm[F_ACCEL], circle, their_sp, centre,
                              fprm[F_RADIUS], out_vel)
        if tie:
            state[S_STATUS] = TIE
            return
        final = out_vel
    for b in range(live.shape[0]):
        live[b] = volley_robot[b] >= 0
    free, one = finish_cycle(role, flag, catching, live, phase, holding, final, kick, lob, dribble, ids[ID_STRIKER],
                             ids[ID_PASSER], ids[ID_RECEIVER], ids[ID_REPLACER], ids[ID_NONE], ids[ID_PLAY],
                             approaching, under_way, in_flight, actions)
    state[S_FREE], state[S_ONE] = free, one
    state[S_STATUS] = DONE


_jit_objmode = numba.njit(cache=True, fastmath=False)
"""`behave_rows` and its numpy calls: compiled like the others but keeping the GIL (numpy's
arctan2 is called in object mode)."""


@_jit_objmode
def np_arctan2(y, x, out):
    """numpy's ``arctan2(y, x)`` (rad) into ``out``, called in object mode (the same ufunc
    loop as from Python)."""
    with numba.objmode():
        np.arctan2(y, x, out=out)


@_jit_objmode
def np_clear_heading(out, sp, vy, vx, face):
    """`striker.Striker.command`'s clearance headings by numpy, in object mode: ``face`` (Rc,)
    = arctan2(sin(out) sp - vy, cos(out) sp - vx) rad, for the point headings ``out`` (Rc,)
    rad, the kick speed ``sp`` m/s and the robots' velocities vy, vx (Rc,) m/s."""
    with numba.objmode():
        np.arctan2(np.sin(out) * sp - vy, np.cos(out) * sp - vx, out=face)


@_jit_objmode
def behave_rows(masks, anyof, ids, role, prev_role, pos, yaw, vel, H, ball, ball_vel, team_ball, team_opps,
                obstacles, obstacle_ok, positioning, field_player, opp_sp, phase, formation, guards, prm, spot,
                keeper, hold, behaviour, aim, opps, opp_ok, mates, mate_ok, wm_opps, touched, open_own, carried,
                flag, target, clock, kprm, cmd_vel, cmd_kick, cmd_lob, cmd_dribble, sup, bar, g_vel, g_kick, g_lob,
                g_dribble, g_clear, was, s_vel, s_kick, s_outb, s_info, P, CI, areas, fprm, kickoff_line, pa_clock,
                area_keeper, own_sp, allowed, geometry, centre, catching, volley_robot, out_vel, live, approaching,
                under_way, in_flight, actions, state):
    """Steps 2 and 3 (module doc) in one call, the arguments as the row kernels named there
    take them: H (2, B, n) the headings to the believed ball and to the aim (rad, numpy's,
    after `behave_prep`), prm the `kernels_support` and kprm the `kernels_striker`
    parameters, prev_role (B, n) last cycle's roles, flag / target / clock (B, n) the pass
    protocol's state (`passing.PassProtocol`, the starts written in place), ``keeper`` the
    Goalie's column, ``area_keeper`` the area rules' keeper (-1: none); the filters' and
    `filters_finish`'s arguments as there.

    1. The Command cmd_* (B, n) zeroed (kick -1: no kick, lob and dribbler off), then the
       Supporters' and Barrier's velocities (sup, bar scratch (B, n, 3)), the Goalie's
       Command g_* (its clearing: the heading to its clearing point by numpy's arctan2 in
       object mode, then `kernels_support.goalie_clear_rows`), state[S_CLEAR] the robots
       clearing;
    2. the Striker (`kernels_striker.striker_decide`, numpy's arctan2 (and sin / cos of the
       clearances) of its state[S_R] slots in object mode as `striker.Striker.command`,
       `kernels_striker.striker_finish`) into s_*, copied in where it plays; its pass starts
       set flag TRYING, target the receiver and clock 0 (state[S_STARTED] of them);
    3. state[S_STATUS] = REST when a Passer, a pass under way (also one started now), a
       Receiver with a pass coming or a set piece's robot is there (their calls run in
       Python, then `filters_finish`), else `filters_finish` here."""
    B, n = role.shape
    face, h_aim = H[0], H[1]
    for b in range(B):
        for i in range(n):
            cmd_vel[b, i, 0], cmd_vel[b, i, 1], cmd_vel[b, i, 2] = 0.0, 0.0, 0.0
            cmd_kick[b, i] = -1.0
            cmd_lob[b, i] = False
            cmd_dribble[b, i] = False
    support, barriers, goalies, striking = masks[0], masks[1], masks[2], masks[3]
    supporter_rows(pos, yaw, vel, face, ball, team_ball, team_opps, obstacles, obstacle_ok, positioning, role,
                   support, field_player, opp_sp, phase, formation, guards, prm, sup)
    for b in range(B):
        for i in range(n):
            if support[b, i]:
                cmd_vel[b, i, 0], cmd_vel[b, i, 1], cmd_vel[b, i, 2] = sup[b, i, 0], sup[b, i, 1], sup[b, i, 2]
    if anyof[1]:
        barrier_rows(pos, yaw, vel, face, ball, obstacles, obstacle_ok, spot, barriers, opp_sp, prm, bar)
        for b in range(B):
            for i in range(n):
                if barriers[b, i]:
                    cmd_vel[b, i, 0], cmd_vel[b, i, 1], cmd_vel[b, i, 2] = bar[b, i, 0], bar[b, i, 1], bar[b, i, 2]
    state[S_CLEAR], state[S_R], state[S_RC], state[S_STARTED] = 0, 0, 0, 0
    if anyof[2]:
        clearing = goalie_rows(role, keeper, pos, yaw, face, ball, ball_vel, phase, prm, g_vel, g_kick, g_lob,
                               g_dribble, g_clear)
        state[S_CLEAR] = clearing
        if clearing > 0:  # `goalie.goalie`: the heading to the point aside on the ball's side, numpy's arctan2
            dy, dx, kick_face = np.empty((B, n)), np.empty((B, n)), np.empty((B, n))
            side = prm[P_CLEAR_Y]
            for b in range(B):
                for i in range(n):
                    dx[b, i] = 0.0 - pos[b, i, 0]
                    dy[b, i] = (side if ball[b, i, 1] > 0 else -side) - pos[b, i, 1]
            np_arctan2(dy, dx, kick_face)
            goalie_clear_rows(g_clear, pos, yaw, ball, ball_vel, kick_face, hold, obstacles, obstacle_ok, prm, g_vel,
                              g_kick, g_dribble)
        _copy_where(goalies, g_vel, g_kick, g_lob, g_dribble, cmd_vel, cmd_kick, cmd_lob, cmd_dribble)
    if anyof[3]:
        striker = ids[ID_STRIKER]
        for b in range(B):
            for i in range(n):
                was[b, i] = prev_role[b, i] == striker
        R, Rc = striker_decide(pos, yaw, hold, striking, was, behaviour, aim, h_aim, opps, opp_ok, mates, mate_ok,
                               wm_opps, field_player, touched, open_own, obstacles, obstacle_ok, ball, ball_vel, vel,
                               carried, flag, kprm, s_vel, s_kick, s_outb, s_info, P, CI)
        state[S_R], state[S_RC] = R, Rc
        if R > 0:  # the kicks' and moves' headings by numpy's arctan2 (`striker.Striker.command`)
            ang = np.empty(R)
            py, px = P[0, :R], P[1, :R]
            np_arctan2(py, px, ang)
            face_clear = ang
            if Rc > 0:  # the clearances: the heading that sends the ball there with the robot's motion
                face_clear = np.empty(Rc)
                out = np.empty(Rc)
                for k in range(Rc):
                    out[k] = ang[CI[k]]
                vy, vx = P[2, :Rc], P[3, :Rc]
                np_clear_heading(out, kprm[P_MIN_KICK] + 0.8 * (kprm[P_FLAT_KICK] - kprm[P_MIN_KICK]), vy, vx,
                                 face_clear)
            striker_finish(pos, yaw, hold, aim, ball, obstacles, obstacle_ok, ang, face_clear, s_info, P, kprm, s_vel,
                           s_kick, s_outb)
        trying = ids[ID_TRYING]
        started = 0
        for b in range(B):
            for i in range(n):
                if s_outb[2, b, i]:  # `passing.PassProtocol.start`
                    flag[b, i] = trying
                    target[b, i] = s_info[I_RECEIVER, b, i]
                    clock[b, i] = 0.0
                    started += 1
                if striking[b, i]:
                    cmd_vel[b, i, 0], cmd_vel[b, i, 1], cmd_vel[b, i, 2] = s_vel[b, i, 0], s_vel[b, i, 1], s_vel[b, i, 2]
                    cmd_kick[b, i] = s_kick[b, i]
                    cmd_lob[b, i] = s_outb[0, b, i]
                    cmd_dribble[b, i] = s_outb[1, b, i]
        state[S_STARTED] = started
    if anyof[4] or anyof[7] or state[S_STARTED] > 0 or anyof[5] or anyof[6]:
        state[S_STATUS] = REST
        return
    filters_finish(areas, ids, fprm, role, pos, cmd_vel, yaw, vel, kickoff_line, pa_clock, area_keeper, team_ball,
                   own_sp, allowed, geometry, opp_sp, centre, flag, catching, volley_robot, phase, hold, cmd_kick,
                   cmd_lob, cmd_dribble, out_vel, live, approaching, under_way, in_flight, actions, state)
