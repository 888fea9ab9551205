"""Compiled (numba) kernels of the set-play state machine (`setplay.SetPlay`), issue 17.

Each fuses one whole step of `SetPlay` into a single call that loops over fields and
robots, repeating its numpy reference's float operations in the same order (the rules of
`agents.cambada.kernels`: ``hypot`` / ``sqrt`` / ``%`` as numpy, sums of two terms left to
right, numpy's ``argmin`` by `kernels.np_argmin`, ``arctan2`` left to numpy), so the
results are equal bit for bit:

* `setplay_update_rows`: `SetPlay.update` (the double touch as `kernels.double_touch_rows`,
  the live volley, the set piece's clock, clearing and the Replacer's spot by
  `kernels.replacer_spot_rows`), the choices made when a set piece is called (the open and
  volley spots, numpy) left to the caller, which then recomposes the spot of those fields
  with `compose_spot_rows`;
* `assign_rows`: `SetPlay.assign_roles` after the time prediction (`roles.fastest_two`);
* `command_prep_rows` and `command_rows`: `SetPlay.command` (`setplay.toucher_replacer`),
  split where numpy's ``arctan2`` of each Toucher's and Replacer's heading is computed
  between them; the motions by `kernels.move_rows`.

Team frame (x towards the goal attacked), metres, seconds, radians throughout. The numpy
references are `SetPlay.update_numpy`, `SetPlay.assign_roles_numpy` and
`SetPlay.command_numpy`; tests/test_cambada_kernels_setplay.py compares them.
"""

from __future__ import annotations

import math

import numpy as np

from agents.cambada.kernels import _jit, lift_block, move_rows, np_argmin, replacer_spot_rows
from agents.cambada.roles import R
from soccer_env.referee import CORNER, KICKOFF, PLAY

TOUCHER, REPLACER, SUPPORTER = R["toucher"], R["replacer"], R["supporter"]

# Indices of the parameter vector of `setplay_update_rows` / `compose_spot_rows`.
U_TOUCH, U_TIMEOUT, U_DT, U_GRAB, U_HL, U_HW, U_PAD, U_RDIST, U_CLEAR, U_OPEN, U_VOLLEY, U_ALONE, U_KRX, U_KRY, \
    U_VTOUCH, U_VTIME = range(16)
U_SIZE = 16

# Indices of the parameter vector of `command_prep_rows` / `command_rows`.
(C_HL, C_GX, C_GY, C_REACH, C_KPX, C_KPY, C_LIMX, C_LIMY, C_WAIT, C_STRICT, C_STEP, C_MOVING, C_OBSR, C_MINK,
 C_FLATK, C_LOBK, C_G, C_SIN2, C_TOL_LAY, C_TOL, C_STEADY, C_READY, C_VMAX, C_WMAX, C_TACC, C_ACC) = range(26)
C_SIZE = 26

# Columns of the per-field scratch of the command kernels.
F_ACTIVE, F_SPX, F_SPY, F_PUX, F_PUY, F_VOLLEY, F_LAYOFF, F_FIRST, F_LONE = range(9)
F_SIZE = 9


@_jit
def compose_spot_row(b, own_sp, kickoff, open_spot, clearing, volley_sp, volley_robot, volley_spot, par,
                     replacer_spot):
    """Field ``b``'s Replacer spot (`SetPlay._call` after `setplays.replacer_spot`, which
    ``replacer_spot`` (B, 2) holds on entry): the kickoff spot under ``rules.kickoff_positions``,
    the open spot when clearing, the volley spot for a volley (with ``par[U_VOLLEY]``)."""
    sx, sy = replacer_spot[b, 0], replacer_spot[b, 1]
    if kickoff[b] and own_sp[b]:
        sx, sy = par[U_KRX], par[U_KRY]
    if clearing[b]:
        sx, sy = open_spot[b, 0], open_spot[b, 1]
    if par[U_VOLLEY] != 0.0 and (volley_sp[b] or volley_robot[b] >= 0):
        sx, sy = volley_spot[b, 0], volley_spot[b, 1]
    replacer_spot[b, 0], replacer_spot[b, 1] = sx, sy


@_jit
def compose_spot_rows(fields, phase, own_sp, kickoff, ball, open_spot, clearing, volley_sp, volley_robot,
                      volley_spot, par, replacer_spot):
    """`compose_spot_row` (from `setplays.replacer_spot` of ``ball`` (B, 2)) again for the
    ``fields`` (int array) whose set piece was called this cycle, once the caller has chosen
    their open and volley spots."""
    B = ball.shape[0]
    corner = np.empty(B, np.bool_)
    for b in range(B):
        corner[b] = phase[b] == CORNER
    spot = np.empty((B, 2))
    replacer_spot_rows(ball, corner, par[U_HL], par[U_HW], par[U_PAD], par[U_RDIST], spot)
    for j in range(fields.shape[0]):
        b = fields[j]
        replacer_spot[b, 0], replacer_spot[b, 1] = spot[b, 0], spot[b, 1]
        compose_spot_row(b, own_sp, kickoff, open_spot, clearing, volley_sp, volley_robot, volley_spot, par,
                         replacer_spot)


@_jit
def setplay_update_rows(phase, ours, own_sp, kickoff, prev_role, pos, ball, ball_vel, opps, par, prev_phase,
                        prev_ours, blocked, block_clock, sp_clock, clearing, volley_sp, volley_robot, volley_clock,
                        open_spot, volley_spot, replacer_spot, alone, started):
    """`SetPlay.update` on B fields, in place, but for the choices made when a set piece of
    ours is called: phase / ours (B,) the referee's phase and restart side, own_sp /
    kickoff (B,) bool (`Cycle.own_sp`, `Cycle.kickoff_line`), prev_role (B, n) last
    cycle's roles, pos (B, n, 2) m, ball / ball_vel (B, 2) the team's ball (m, m/s), opps
    (B, m, 2) the team's opponents, par the `U_*` parameters; the state arrays of
    `SetPlay` updated (prev_phase ... alone); writes started (B,) bool (our set piece
    called this cycle). Returns how many were called and on how many fields a volley is
    live. On the fields called the caller picks the open spot and the volley (numpy's
    ``arctan2``) and recomposes their spot (`compose_spot_rows`)."""
    B, n = prev_role.shape
    dt = par[U_DT]
    corner = np.empty(B, np.bool_)
    count, live = 0, 0
    for b in range(B):
        corner[b] = phase[b] == CORNER
    replacer_spot_rows(ball, corner, par[U_HL], par[U_HW], par[U_PAD], par[U_RDIST], replacer_spot)
    for b in range(B):
        went_live = (prev_phase[b] != PLAY) and (phase[b] == PLAY)
        started[b] = own_sp[b] and ((prev_phase[b] != phase[b]) or (prev_ours[b] <= 0))
        # 1. The double touch (`kernels.double_touch_rows`; the touch test skipped where
        # nobody is blocked, as it could only unblock).
        first = -1
        for i in range(n):
            if prev_role[b, i] == TOUCHER:
                first = i
                break
        if went_live and first >= 0:
            blocked[b] = first
            block_clock[b] = 0.0
        else:
            block_clock[b] = block_clock[b] + dt
        if blocked[b] >= 0:
            lift_block(b, pos, ball, opps, par[U_TOUCH], par[U_TIMEOUT], blocked, block_clock)
        # 2. The live volley (volley_sp still last cycle's).
        first, rep = 0, False
        for i in range(n):
            if prev_role[b, i] == REPLACER:
                first, rep = i, True
                break
        if went_live and volley_sp[b] and rep:
            volley_robot[b] = first
            volley_clock[b] = 0.0
        else:
            volley_clock[b] = volley_clock[b] + dt
        if volley_robot[b] >= 0:
            r = volley_robot[b]
            bx, by = ball[b, 0], ball[b, 1]
            vx, vy = ball_vel[b, 0], ball_vel[b, 1]
            rx, ry = bx - pos[b, r, 0], by - pos[b, r, 1]
            d = math.hypot(rx, ry)
            away = (rx * vx + ry * vy > 0) and (d > 0.6)
            stopped = (math.hypot(vx, vy) < 0.3) and (d > par[U_GRAB])
            theirs = False
            for k in range(opps.shape[1]):
                if math.hypot(opps[b, k, 0] - bx, opps[b, k, 1] - by) < par[U_VTOUCH]:
                    theirs = True
            if away or stopped or theirs or phase[b] != PLAY or volley_clock[b] > par[U_VTIME]:
                volley_robot[b] = -1
        # 3-4. The call: clock, clearing, the Replacer's spot.
        if started[b]:
            sp_clock[b] = 0.0
            count += 1
        else:
            sp_clock[b] = sp_clock[b] + dt
        clearing[b] = own_sp[b] and ball[b, 0] < par[U_CLEAR] and phase[b] != CORNER and phase[b] != KICKOFF \
            and par[U_OPEN] != 0.0
        if par[U_VOLLEY] != 0.0:
            volley_sp[b] = volley_sp[b] and own_sp[b]
        compose_spot_row(b, own_sp, kickoff, open_spot, clearing, volley_sp, volley_robot, volley_spot, par,
                         replacer_spot)
        for i in range(n):
            alone[b, i] = par[U_ALONE] != 0.0
        prev_phase[b] = phase[b]
        prev_ours[b] = ours[b]
        if volley_robot[b] >= 0:
            live += 1
    return count, live


@_jit
def assign_rows(own_sp, mates, spot, times, was_toucher, eligible, preference, role, alone, out):
    """`SetPlay.assign_roles_numpy` after the times: on the fields of our set pieces (own_sp
    (B,)), per observer i, the Toucher the eligible teammate (eligible (B, n, n)) with the
    least time (times (B, n, n) s, less ``preference`` s for last cycle's Toucher
    was_toucher (B, n, n)), the Replacer the other eligible one closest to the Replacer's
    spot (spot (B, 2) m; mates (B, n, n, 2) m as robot i believes them), numpy's argmin
    (`roles.fastest_two`); writes out (B, n) the roles (``role`` elsewhere, Supporter for
    the rest) and alone (B, n) (no Replacer) on those fields."""
    B, n = role.shape
    k = times.shape[2]
    eff = np.empty(k)
    d = np.empty(k)
    for b in range(B):
        if not own_sp[b]:
            for i in range(n):
                out[b, i] = role[b, i]
            continue
        sx, sy = spot[b, 0], spot[b, 1]
        for i in range(n):
            for j in range(k):
                e = times[b, i, j] - preference * (1.0 if was_toucher[b, i, j] else 0.0)
                eff[j] = e if eligible[b, i, j] else np.inf
            toucher = np_argmin(eff)
            has_t = math.isfinite(eff[toucher])
            for j in range(k):
                if eligible[b, i, j] and j != toucher:
                    d[j] = math.hypot(mates[b, i, j, 0] - sx, mates[b, i, j, 1] - sy)
                else:
                    d[j] = np.inf
            replacer = np_argmin(d)
            has_r = math.isfinite(d[replacer])
            t = toucher if has_t else -1
            r = replacer if has_r else -1
            alone[b, i] = r < 0
            out[b, i] = TOUCHER if t == i else (REPLACER if r == i else SUPPORTER)


@_jit
def command_prep_rows(role, pos, ball, replacer_spot, alone, volley_sp, volley_robot, kickoff, par, fb, D):
    """`SetPlay.command` up to the headings: per field with a Toucher or a Replacer (role
    (B, n)), where the Toucher pushes the ball (`setplay.toucher_replacer`'s ``push_at``:
    at the goal when alone (B, n; observer 0's), just in front of the volleying Replacer
    (`setplays.volley_point`), at `setplay.KICKOFF_PASS` at a kickoff (kickoff (B,))) and
    the Replacer's spot, into fb (B, `F_SIZE`). Writes D (rows, 2) the vectors whose
    ``arctan2`` the caller takes, robot by robot in order: each Toucher's to the push point,
    each Replacer's to the goal (``par[C_GX]``, volley) or the ball (pos, ball m). Returns
    the number of rows."""
    B, n = role.shape
    gx, gy = par[C_GX], par[C_GY]
    m = 0
    for b in range(B):
        first, has_r, active = 0, False, False
        for i in range(n):
            if role[b, i] == REPLACER:
                if not has_r:
                    first = i
                has_r, active = True, True
            elif role[b, i] == TOUCHER:
                active = True
        fb[b, F_ACTIVE] = 1.0 if active else 0.0
        if not active:
            continue
        volley = volley_sp[b] or volley_robot[b] >= 0
        lone = alone[b, 0]
        if lone:
            sx, sy = par[C_HL], 0.0
        else:
            sx, sy = replacer_spot[b, 0], replacer_spot[b, 1]
        lay_off = volley and not lone
        px, py = sx, sy
        if lay_off:
            if has_r:
                ax, ay = pos[b, first, 0], pos[b, first, 1]
            else:
                ax, ay = sx, sy
            ux, uy = gx - ax, gy - ay
            L = max(math.hypot(ux, uy), 1e-9)
            px, py = ax + par[C_REACH] * ux / L, ay + par[C_REACH] * uy / L
        if kickoff[b]:
            px, py = par[C_KPX], par[C_KPY]
        fb[b, F_SPX], fb[b, F_SPY], fb[b, F_PUX], fb[b, F_PUY] = sx, sy, px, py
        fb[b, F_VOLLEY] = 1.0 if volley else 0.0
        fb[b, F_LAYOFF] = 1.0 if lay_off else 0.0
        fb[b, F_FIRST] = m
        fb[b, F_LONE] = 1.0 if lone else 0.0
        for i in range(n):
            if role[b, i] == TOUCHER:
                D[m, 0], D[m, 1] = px - pos[b, i, 0], py - pos[b, i, 1]
                m += 1
            elif role[b, i] == REPLACER:
                if volley:
                    D[m, 0], D[m, 1] = gx - pos[b, i, 0], gy - pos[b, i, 1]
                else:
                    D[m, 0], D[m, 1] = ball[b, 0] - pos[b, i, 0], ball[b, 1] - pos[b, i, 1]
                m += 1
    return m


@_jit
def _wrap(a):
    """`behaviours.wrap` of a float."""
    return (a + math.pi) % (2 * math.pi) - math.pi


@_jit
def _clip(x, lo, hi):
    """``np.clip`` of a float (nan stays nan)."""
    x = lo if x < lo else x
    return hi if x > hi else x


@_jit
def _maximum(x, y):
    """``np.maximum`` of two floats (nan wins)."""
    if math.isnan(x):
        return x
    return x if x >= y else y


@_jit
def command_rows(role, pos, yaw, vel, ball, ball_vel, obstacles, obstacle_ok, sp_clock, clearing, volley_robot,
                 kickoff, replacer_spot, par, fb, ang, out_vel, out_kick, out_lob, out_drib):
    """`SetPlay.command` after `command_prep_rows` (fb) and numpy's ``arctan2`` of its rows
    (ang, rad): on every field with a Toucher or Replacer, writes their commands into
    out_vel (B, n, 3), out_kick, out_lob, out_drib (B, n) (the caller's copies of the
    incoming commands; the other robots' rows untouched). pos (B, n, 2) m, yaw (B, n) rad,
    vel (B, n, 3) the robots' velocities, ball / ball_vel (B, 2) the team's ball,
    obstacles (B, n, K, 2) with obstacle_ok (B, n, K), sp_clock (B,) s, clearing (B,) bool,
    volley_robot (B,), kickoff (B,) bool, replacer_spot (B, 2), par the `C_*` parameters.
    The motions by `kernels.move_rows`, one robot at a time."""
    B, n = role.shape
    K = obstacle_ok.shape[2]
    gx, gy = par[C_GX], par[C_GY]
    limx, limy = par[C_LIMX], par[C_LIMY]
    # One-row inputs of move_rows (bMove with the ball as the last obstacle).
    p1, y1, t1, f1, ms = np.empty((1, 2)), np.empty(1), np.empty((1, 2)), np.empty(1), np.empty(1)
    obs = np.empty((1, K + 1, 2))
    ok = np.empty((1, K + 1), np.bool_)
    rad = np.full((1, K + 1), par[C_OBSR])
    centre = np.full((1, 2), 1e9)
    actual = np.zeros((1, 2))
    res = np.empty((1, 3))
    idx = np.empty(n, np.int64)
    for b in range(B):
        if fb[b, F_ACTIVE] == 0.0:
            continue
        sx, sy, px, py = fb[b, F_SPX], fb[b, F_SPY], fb[b, F_PUX], fb[b, F_PUY]
        volley, lay_off = fb[b, F_VOLLEY] != 0.0, fb[b, F_LAYOFF] != 0.0
        live = volley_robot[b] >= 0
        bx, by = ball[b, 0], ball[b, 1]
        m = int(fb[b, F_FIRST])
        has_r = False
        rep_d = np.inf
        steady_any = False
        for i in range(n):
            idx[i] = -1
            if role[b, i] == TOUCHER or role[b, i] == REPLACER:
                idx[i] = m
                m += 1
            if role[b, i] == REPLACER:
                has_r = True
                d = math.hypot(pos[b, i, 0] - replacer_spot[b, 0], pos[b, i, 1] - replacer_spot[b, 1])
                if not math.isnan(rep_d) and (math.isnan(d) or d < rep_d):
                    rep_d = d
                if volley:
                    err = abs(_wrap(ang[idx[i]] - yaw[b, i]))
                    if err < par[C_STEADY] and math.hypot(vel[b, i, 0], vel[b, i, 1]) < 0.3:
                        steady_any = True
        if volley and (not steady_any or rep_d > 0.3):
            rep_d = np.inf
        ready = rep_d < par[C_READY] or not has_r or sp_clock[b] > par[C_WAIT] or clearing[b]
        careful = kickoff[b] or par[C_STRICT] != 0.0
        moving = math.hypot(ball_vel[b, 0], ball_vel[b, 1]) > par[C_MOVING]
        lone_or_clear = fb[b, F_LONE] != 0.0 or clearing[b]
        # The Toucher's push, per field.
        dx, dy = px - bx, py - by
        L = max(math.hypot(dx, dy), 1e-9)
        ux, uy = dx / L, dy / L
        tsx, tsy = _clip(bx - 0.6 * ux, -limx, limx), _clip(by - 0.6 * uy, -limy, limy)
        perpx, perpy = -uy, ux
        push_d = math.hypot(px - bx, py - by)
        arrive = 2.5 if lay_off else 1.0
        v0 = math.sqrt(arrive * arrive + 2 * 0.4 * push_d) + 0.8
        power = _clip((v0 - par[C_MINK]) / (par[C_FLATK] - par[C_MINK]), 0.02, 1.0)
        if lone_or_clear and not lay_off:
            power = 1.0
        tolerance = par[C_TOL_LAY] if lay_off else par[C_TOL]
        for i in range(n):
            if idx[i] < 0:
                continue
            face = ang[idx[i]]
            p1[0, 0], p1[0, 1] = pos[b, i, 0], pos[b, i, 1]
            y1[0] = yaw[b, i]
            f1[0] = face
            for k in range(K):
                obs[0, k, 0], obs[0, k, 1] = obstacles[b, i, k, 0], obstacles[b, i, k, 1]
                ok[0, k] = obstacle_ok[b, i, k]
            ok[0, K] = True
            if role[b, i] == TOUCHER:
                rx, ry = bx - pos[b, i, 0], by - pos[b, i, 1]
                dist = math.hypot(rx, ry)
                along = rx * ux + ry * uy
                behind = along > 0.93 * dist and dist < 0.9
                at_ball = behind or (dist < 0.4 and along > 0.7 * dist)
                side = 1.0 if (pos[b, i, 0] - bx) * perpx + (pos[b, i, 1] - by) * perpy >= 0 else -1.0
                wx = _clip(bx + 0.85 * side * perpx - 0.5 * ux, -limx, limx)
                wy = _clip(by + 0.85 * side * perpy - 0.5 * uy, -limy, limy)
                around = along < 0.35 and dist < 2.5 and not at_ball
                if at_ball and ready:
                    if careful:
                        t1[0, 0], t1[0, 1] = bx - par[C_STEP] * ux, by - par[C_STEP] * uy
                    else:
                        t1[0, 0], t1[0, 1] = bx, by
                elif around:
                    t1[0, 0], t1[0, 1] = wx, wy
                else:
                    t1[0, 0], t1[0, 1] = tsx, tsy
                if at_ball:
                    obs[0, K, 0], obs[0, K, 1] = 1e6, 1e6
                else:
                    obs[0, K, 0], obs[0, K, 1] = bx, by
                rad[0, K] = 0.75
                ms[0] = 0.35 if at_ball else 1.0
                move_rows(p1, y1, t1, f1, obs, ok, rad, ms, 3.0, centre, 3.2, actual, par[C_VMAX], par[C_WMAX],
                          par[C_TACC], par[C_ACC], res)
                aligned = abs(_wrap(face - yaw[b, i])) < tolerance
                kick = power if (at_ball and aligned and ready) else -1.0
                if careful and moving:
                    out_vel[b, i, 0], out_vel[b, i, 1], out_vel[b, i, 2] = 0.0, 0.0, 0.0
                    kick = -1.0
                else:
                    out_vel[b, i, 0], out_vel[b, i, 1], out_vel[b, i, 2] = res[0, 0], res[0, 1], res[0, 2]
                out_kick[b, i] = kick
                out_lob[b, i] = False
                out_drib[b, i] = False
            else:
                t1[0, 0], t1[0, 1] = sx, sy
                if volley and live:
                    obs[0, K, 0], obs[0, K, 1] = 1e6, 1e6
                else:
                    obs[0, K, 0], obs[0, K, 1] = bx, by
                rad[0, K] = 0.8
                ms[0] = 1.0
                move_rows(p1, y1, t1, f1, obs, ok, rad, ms, 2.5, centre, 3.2, actual, par[C_VMAX], par[C_WMAX],
                          par[C_TACC], par[C_ACC], res)
                out_vel[b, i, 0], out_vel[b, i, 1], out_vel[b, i, 2] = res[0, 0], res[0, 1], res[0, 2]
                kick = -1.0
                if volley:
                    if live:
                        dist = math.hypot(gx - pos[b, i, 0], gy - pos[b, i, 1]) - 1.0
                        v = math.sqrt(_maximum(dist, 0.0) * par[C_G] / par[C_SIN2])
                        kick = _clip((v - par[C_MINK]) / (par[C_LOBK] - par[C_MINK]), 0.0, 1.0)
                out_kick[b, i] = kick
                out_lob[b, i] = volley
                out_drib[b, i] = not volley

