"""The behaviour phase of `CambadaTeam.act` fused (issue 17): `CambadaTeam._behave` (every
robot's Command for its role), `CambadaTeam._last_filters` (the rules' boxes and their set
piece's circle) and the end of the cycle (`CambadaTeam._finish_reference`: bookkeeping and
actions) in two compiled calls (three when the Goalie clears or the Striker kicks) with
numpy's ``arctan2`` between them (numpy's differs from libm's in the last bit on some hosts,
so the kernels never compute one):

1. `behave_prep`: the shot aim (`kernels.shot_aim_rows`, `striker.shot_aim`), the role masks
   (`kernels.behave_masks`) and the vectors whose headings numpy takes next: to the believed
   ball (`support.ball_heading`) and to the aim (the Striker's ``h_aim``);
2. `behave_main`: the Command zeroed (`behaviours.Command.zeros`), the Supporters
   (`kernels_support.supporter_rows`), the Barrier (`kernels_support.barrier_rows`), the
   Goalie (`kernels_support.goalie_rows`, its Command copied in unless it clears the ball)
   and the Striker's decision (`kernels_striker.striker_decide`); unless the Goalie clears or
   the Striker has rows to finish (both need numpy's arctan2: `goalie.goalie`'s clearing and
   `striker.Striker.command`'s headings run in numpy, then `behave_tail` is called from
   Python) it goes on with step 3 itself;
3. `behave_tail`: the Striker's command (`kernels_striker.striker_finish`) copied in, the
   passes it starts (`passing.PassProtocol.start`, in place), then, unless a Passer, a pass
   under way, a Receiver or a set piece's Toucher or Replacer needs the numpy-side calls
   (`passing.passer`, `passing.receiver`, `setplay.SetPlay.command`), `filters_finish`: the
   last filters (`kernels.obey_rules_rows`) and the end of the cycle (`kernels.finish_cycle`);
   on the cycles with those roles `filters_finish` is called after them. A tie in distance
   to the ball for the area boxes (`kernels.obey_rules_rows` returns True) is handed back to
   numpy (`CambadaTeam._tie_filters`) and `kernels.finish_cycle` called after it.

Every number is computed by the same row kernels, in the same order, as the Python glue it
replaces, which stays as the reference: `CambadaTeam._behave_reference` and
`CambadaTeam._finish_reference` (tests/test_cambada_fused_behave.py compares them bit for
bit). Frames and units as in those kernels: positions m and velocities m/s in the team
frame, headings rad, commands normalised in the robot frame.

numba's on-disk cache of these kernels holds the code of the row kernels they call (in
`kernels`, `kernels_striker`, `kernels_support`) but notices changes to this file only:
after changing any of those, delete the caches (``find agents soccer_env -name '*.nb[ic]'
-delete``, docs/cambada.md).
"""

from __future__ import annotations

import numba
import numpy as np

from agents.cambada.kernels import behave_masks, finish_cycle, obey_rules_rows, shot_aim_rows
from agents.cambada.kernels_striker import I_RECEIVER, striker_decide, striker_finish
from agents.cambada.kernels_support import barrier_rows, goalie_rows, supporter_rows

_jit = numba.njit(cache=True, nogil=True, fastmath=False)

# The role ids and constants of ``ids`` (int64), in this order.
(ID_GOALIE, ID_STRIKER, ID_SUPPORTER, ID_PASSER, ID_RECEIVER, ID_TOUCHER, ID_REPLACER, ID_BARRIER, ID_NONE,
 ID_TRYING, ID_PLAY, ID_SIZE) = range(12)
# The filters' parameters ``fprm`` (float64), in this order.
(F_TAKER_LINE, F_HALF_LINE, F_DT, F_PA_X, F_PA_Y, F_STAY, F_APPROACH, F_V_MAX, F_ACCEL, F_RADIUS,
 F_SIZE) = range(11)
# ``state`` (int64) entries: what the calls found and counted.
(S_CLEAR, S_R, S_RC, S_STARTED, S_STATUS, S_FREE, S_ONE, S_KICKOFF, S_CIRCLE, S_TAILED, S_SIZE) = range(11)
# The packed scratch of `behave_main`: V (6, B, n, 3), K (3, B, n), Bo (14, B, n) bool (the
# role masks of `behave_prep` first).
V_CMD, V_SUP, V_BAR, V_GOALIE, V_STRIKER, V_OUT, V_SIZE = range(7)
K_CMD, K_GOALIE, K_STRIKER, K_SIZE = range(4)
B_LOB, B_DRIBBLE, B_G_LOB, B_G_DRIBBLE, B_G_CLEAR, B_WAS, B_NO_CATCH, B_SIZE = range(7, 15)
DONE, REST, TIE = 0, 1, 2
"""``state[S_STATUS]`` after `behave_tail` / `filters_finish`: the actions are written; the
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
def behave_main(anyof, ids, role, prev_role, pos, yaw, vel, H, ball, ball_vel, team_ball, team_opps, obstacles,
                obstacle_ok, positioning, field_player, opp_sp, phase, formation, guards, prm, spot, keeper, hold,
                behaviour, aim, opps, opp_ok, mates, mate_ok, wm_opps, touched, open_own, carried, flag, kprm, V, K, Bo,
                s_outb, s_info, P, CI, target, clock, areas, fprm, kickoff_line, pa_clock, area_keeper, own_sp,
                allowed, geometry, centre, volley_robot, live, approaching, under_way, in_flight, actions, state):
    """Step 2 (module doc), the arguments as the row kernels named there take them (H
    (2, B, n) the headings to the believed ball and to the aim, rad, numpy's; prm the
    `kernels_support` and kprm the `kernels_striker` parameters; prev_role (B, n) last
    cycle's roles), the scratch packed (`V_*`, `K_*`, `B_*`: V (6, B, n, 3) the Command's,
    Supporters', Barrier's, Goalie's, Striker's and the filtered velocities, K (3, B, n) the
    Command's, Goalie's and Striker's kick powers, Bo (14, B, n) bool the role masks of
    `behave_prep`, lob / dribbler of the Command and the Goalie's, the Goalie's clear, the
    Strikers of last cycle, and no robot catching a pass). Writes the Command (zeros, kick -1:
    no kick, lob and dribbler off, then the Supporters' and Barrier's velocities and the
    Goalie's Command), the Goalie's Command with its clear, the Striker's arrays s_outb /
    s_info / P / CI as `kernels_striker.striker_decide`, and state[S_CLEAR] (robots clearing: the
    Goalie's Command still to finish and copy), state[S_R], state[S_RC] (the Striker's rows
    for `kernels_striker.striker_finish`, 0 without a Striker). When neither needs numpy's
    arctan2 (no clearing Goalie, no Striker rows to finish) it goes on with `behave_tail`
    itself (its arguments as there; ``area_keeper`` the area rules' keeper, -1 none) and
    sets state[S_TAILED]."""
    B, n = role.shape
    face, h_aim = H[0], H[1]
    cmd_vel, sup, bar, g_vel, s_vel, out_vel = V[V_CMD], V[V_SUP], V[V_BAR], V[V_GOALIE], V[V_STRIKER], V[V_OUT]
    cmd_kick, g_kick, s_kick = K[K_CMD], K[K_GOALIE], K[K_STRIKER]
    cmd_lob, cmd_dribble, g_lob, g_dribble = Bo[B_LOB], Bo[B_DRIBBLE], Bo[B_G_LOB], Bo[B_G_DRIBBLE]
    g_clear, was, catching = Bo[B_G_CLEAR], Bo[B_WAS], Bo[B_NO_CATCH]
    for b in range(B):
        for i in range(n):
            cmd_vel[b, i, 0], cmd_vel[b, i, 1], cmd_vel[b, i, 2] = 0.0, 0.0, 0.0
            cmd_kick[b, i] = -1.0
            cmd_lob[b, i] = False
            cmd_dribble[b, i] = False
    support, barriers, goalies, striking = Bo[0], Bo[1], Bo[2], Bo[3]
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
    state[S_CLEAR], state[S_R], state[S_RC] = 0, 0, 0
    if anyof[2]:
        clearing = goalie_rows(role, keeper, pos, yaw, face, ball, ball_vel, phase, prm, g_vel, g_kick, g_lob,
                               g_dribble, g_clear)
        state[S_CLEAR] = clearing
        if clearing == 0:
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
    state[S_TAILED] = 0
    if state[S_CLEAR] == 0 and state[S_R] == 0:
        state[S_TAILED] = 1
        none = np.empty(0)
        behave_tail(anyof, striking, pos, yaw, hold, aim, ball, obstacles, obstacle_ok, none, none, s_info, P, kprm,
                    s_vel, s_kick, s_outb, cmd_vel, cmd_kick, cmd_lob, cmd_dribble, target, clock, areas, ids, fprm,
                    role, vel, kickoff_line, pa_clock, area_keeper, team_ball, own_sp, allowed, geometry, opp_sp,
                    centre, flag, catching, volley_robot, phase, out_vel, live, approaching, under_way, in_flight,
                    actions, state)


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


@_jit
def behave_tail(anyof, striking, pos, yaw, hold, aim, ball, obstacles, obstacle_ok, ang, face_clear, s_info, P, kprm,
                s_vel, s_kick, s_outb, cmd_vel, cmd_kick, cmd_lob, cmd_dribble, target, clock, areas, ids, fprm,
                role, velocity, kickoff_line, pa_clock, keeper, team_ball, own_sp, allowed, geometry, their_sp, centre,
                flag, catching, volley_robot, phase, out_vel, live, approaching, under_way, in_flight, actions, state):
    """Step 3 (module doc): with state[S_R] rows `kernels_striker.striker_finish` (ang (R,)
    and face_clear (Rc,) numpy's headings, rad), the Striker's Command s_* copied into cmd_*
    where ``striking`` (B, n); its pass starts (s_outb[2]) set flag TRYING, target the
    receiver and clock 0 in place (`passing.PassProtocol.start`), counted in
    state[S_STARTED]. Then state[S_STATUS] = REST when a Passer, a pass under way (also one
    started now), a Receiver with a pass coming or a set piece's robot is there
    (``anyof`` as `kernels.behave_masks`), else `filters_finish` on cmd_*."""
    B, n = striking.shape
    state[S_STARTED] = 0
    if anyof[3]:
        if state[S_R] > 0:
            striker_finish(pos, yaw, hold, aim, ball, obstacles, obstacle_ok, ang, face_clear, s_info, P, kprm, s_vel,
                           s_kick, s_outb)
        trying = ids[ID_TRYING]
        started = 0
        for b in range(B):
            for i in range(n):
                if s_outb[2, b, i]:
                    flag[b, i] = trying
                    target[b, i] = s_info[I_RECEIVER, b, i]
                    clock[b, i] = 0.0
                    started += 1
                if striking[b, i]:
                    for k in range(3):
                        cmd_vel[b, i, k] = s_vel[b, i, k]
                    cmd_kick[b, i] = s_kick[b, i]
                    cmd_lob[b, i] = s_outb[0, b, i]
                    cmd_dribble[b, i] = s_outb[1, b, i]
        state[S_STARTED] = started
    if anyof[4] or anyof[7] or state[S_STARTED] > 0 or anyof[5] or anyof[6]:
        state[S_STATUS] = REST
        return
    filters_finish(areas, ids, fprm, role, pos, cmd_vel, yaw, velocity, kickoff_line, pa_clock, keeper, team_ball,
                   own_sp, allowed, geometry, their_sp, centre, flag, catching, volley_robot, phase, hold, cmd_kick,
                   cmd_lob, cmd_dribble, out_vel, live, approaching, under_way, in_flight, actions, state)
