"""Compiled (numba) kernels of the Supporter, the Barrier, the Goalie and the coach (issue 17):
each behaviour or role step in ONE compiled call over fields and robots.

* `supporter_rows`: `support.supporter` (the formation targets of `formation.Formation.targets`,
  the set-piece keep-away of `setplays.keep_away`, the guards of `support.guard_targets`, and
  bMove `behaviours.move`);
* `barrier_role_rows`: `support.barrier_roles` (`setplays.barrier_spots` and the greedy
  assignment in each robot's belief);
* `barrier_rows`: `support.barrier` (bMove to the spots);
* `goalie_rows` and `goalie_clear_rows`: `goalie.goalie` (bGoalieDefend; clearing a slow
  ball out of our penalty area, `behaviours.approach_and_catch` and `behaviours.kick_at`);
* `coach_rows`: `positioning.Coach.update`'s assignment (`formation.Formation.targets`,
  `positioning.priority_order`, `positioning.assign`).

They keep the rules of `agents.cambada.kernels` (its module doc): the float operations of the
numpy references (``*_numpy`` next to their callers) in the same order, so the results are
equal bit for bit and the behaviour fingerprints do not change; they call that module's
kernels (`move_rows`, `approach_rows`, `kick_rows`, `goalie_defend_rows`, `barrier_spot_rows`,
`keep_away_rows`, `greedy_assign`) for the pieces those already compute. ``arctan2`` stays
with numpy: the headings (to the ball, to the clearing point) come in as arguments.
``np.clip`` / ``np.maximum`` / ``np.minimum`` are written as numpy's comparisons
(``x if x > lo else lo`` ...). Parameters come packed in one float64 array (``prm``, the
``P_*`` indices below) to keep the per-call cost low. Team frame (x towards the goal
attacked; our goal at x = -half_length), metres, seconds, radians.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from agents.cambada.kernels import (approach_rows, barrier_spot_rows, goalie_defend_rows, greedy_assign,
                                    keep_away_rows, kick_rows, move_rows, np_argmin, np_min)

_jit = numba.njit(cache=True, nogil=True, fastmath=False)

# Indices of the packed parameters (``prm``, built by `support_params`).
(P_HALF_LENGTH, P_HALF_WIDTH, P_AREA_DEPTH, P_AREA_WIDTH, P_OBSTACLE_RADIUS, P_V_MAX, P_W_MAX, P_TURN_ACCEL,
 P_ACCEL, P_BALL_TURN_ACCEL, P_BALL_TURN_RATE, P_KEEP_AWAY, P_BARRIER, P_GUARD_TRIGGER,
 P_PLAY, P_DROPPED, P_SUPPORTER, P_BARRIER_ROLE, P_COS45, P_SIN45, P_GOAL_LOW, P_GOAL_HIGH, P_AREA_X, P_AREA_HALF,
 P_SLOW, P_CLEAR_Y, P_CLEAR_TOLERANCE, P_BALL_RADIUS, P_GOALIE_ROLE, P_SIZE) = range(30)


@_jit
def _move_masked(pos, yaw, target, face, obstacles, obstacle_ok, ball, use_ball, ball_radius, opp_sp, vel, mask,
                 prm, out):
    """`behaviours.move` (by `kernels.move_rows`) for the robots in ``mask`` (B, n), zeros in
    ``out`` (B, n, 3) elsewhere: pos / target (B, n, 2) m, yaw / face (B, n) rad, obstacles
    (B, n, K, 2) with obstacle_ok (B, n, K), ``ball`` (B, n, 2) the believed ball (an extra
    obstacle of ``ball_radius`` m when ``use_ball``; the centre of the set-piece circle of
    radius prm[P_BARRIER] kept out of on the ``opp_sp`` (B,) fields, `cycle.Cycle.their_circle`),
    vel (B, n, >= 2) the robots' velocities m/s. Brake 2.5 m/s^2, full speed."""
    B, n = mask.shape
    K = obstacle_ok.shape[2]
    M = 0
    for b in range(B):
        for i in range(n):
            out[b, i, 0] = 0.0
            out[b, i, 1] = 0.0
            out[b, i, 2] = 0.0
            if mask[b, i]:
                M += 1
    if M == 0:
        return
    p = np.empty((M, 2))
    y = np.empty(M)
    t = np.empty((M, 2))
    f = np.empty(M)
    obs = np.empty((M, K + 1, 2))
    ok = np.empty((M, K + 1), np.bool_)
    rad = np.full((M, K + 1), prm[P_OBSTACLE_RADIUS])
    cap = np.ones(M)
    centre = np.empty((M, 2))
    actual = np.empty((M, 2))
    j = 0
    for b in range(B):
        for i in range(n):
            if not mask[b, i]:
                continue
            p[j, 0], p[j, 1] = pos[b, i, 0], pos[b, i, 1]
            y[j] = yaw[b, i]
            t[j, 0], t[j, 1] = target[b, i, 0], target[b, i, 1]
            f[j] = face[b, i]
            for k in range(K):
                obs[j, k, 0], obs[j, k, 1] = obstacles[b, i, k, 0], obstacles[b, i, k, 1]
                ok[j, k] = obstacle_ok[b, i, k]
            # The ball as an obstacle (bMove's ball avoidance), or none (an obstacle never counted).
            obs[j, K, 0], obs[j, K, 1] = ball[b, i, 0], ball[b, i, 1]
            ok[j, K] = use_ball
            rad[j, K] = ball_radius
            if opp_sp[b]:
                centre[j, 0], centre[j, 1] = ball[b, i, 0], ball[b, i, 1]
            else:
                centre[j, 0], centre[j, 1] = 1e6, 1e6
            actual[j, 0], actual[j, 1] = vel[b, i, 0], vel[b, i, 1]
            j += 1
    res = np.empty((M, 3))
    move_rows(p, y, t, f, obs, ok, rad, cap, 2.5, centre, prm[P_BARRIER], actual, prm[P_V_MAX], prm[P_W_MAX],
              prm[P_TURN_ACCEL], prm[P_ACCEL], res)
    j = 0
    for b in range(B):
        for i in range(n):
            if mask[b, i]:
                out[b, i, 0], out[b, i, 1], out[b, i, 2] = res[j, 0], res[j, 1], res[j, 2]
                j += 1


@_jit
def _clip(x, lo, hi):
    """``np.clip(x, lo, hi)`` of a float as numpy computes it (max then min, by comparisons)."""
    x = x if x > lo else lo
    return x if x < hi else hi


@_jit
def formation_target_rows(formation, ball, out):
    """`formation.Formation.targets`: formation (P, 11) per positioning its home (x, y), region
    (x_lo, x_hi, y_lo, y_hi), attraction (x, y), and (the same in every row) the formation's
    field's half length, the penalty area depth and half width enlarged by the 0.5 m margin
    (`Formation.table`); ball (B, 2). Writes out (B, P, 2) ``home + attraction * ball``
    clamped to the region, then pushed out of both enlarged penalty areas
    (`formation.push_out_of_areas`)."""
    for b in range(ball.shape[0]):
        bx, by = ball[b, 0], ball[b, 1]
        for j in range(formation.shape[0]):
            hl, depth, half = formation[j, 8], formation[j, 9], formation[j, 10]
            tx = formation[j, 0] + formation[j, 6] * bx
            ty = formation[j, 1] + formation[j, 7] * by
            tx = _clip(tx, formation[j, 2], formation[j, 3])
            ty = _clip(ty, formation[j, 4], formation[j, 5])
            ox = tx
            for side in (-1.0, 1.0):
                edge = side * (hl - depth)
                if side * tx > side * edge and abs(ty) < half:
                    ox = edge
            out[b, j, 0], out[b, j, 1] = ox, ty


@_jit
def supporter_rows(pos, yaw, vel, face, ball, team_ball, team_opps, obstacles, obstacle_ok, positioning, role, mask,
                   field_player, opp_sp, phase, formation, guards, prm, out):
    """`support.supporter_numpy`, fused: each robot's target is its positioning's formation
    target (`formation_target_rows` for the team's ball ``team_ball`` (B, 2); ``positioning``
    (B, n), -1 or no positionings (``formation`` (0, 11)): its own position ``pos`` (B, n, 2)),
    kept prm[P_KEEP_AWAY] m from the team's ball on their set pieces ``opp_sp`` (B,)
    (`kernels.keep_away_rows`); with ``guards`` (G,) distances (m, none: no guards), while an
    opponent of ``team_opps`` (B, m, 2) is within prm[P_GUARD_TRIGGER] of the team's ball in
    open play (``phase`` (B,) prm[P_PLAY]), the spots on the line from the ball to our goal at
    those distances go greedily (`kernels.greedy_assign`) to the field players (``field_player``
    (n,)) with the Supporter ``role`` (B, n). Then bMove there (`_move_masked`) facing ``face``
    (B, n) rad (the heading to the believed ``ball`` (B, n, 2)), the ball an obstacle of
    prm[P_BALL_RADIUS] m, for the robots in ``mask`` (B, n); writes out (B, n, 3), zeros
    elsewhere."""
    B, n = mask.shape
    P = formation.shape[0]
    tgt = np.empty((B, n, 2))
    targets = np.empty((B, P, 2))
    formation_target_rows(formation, team_ball, targets)
    any_sp = False
    for b in range(B):
        if opp_sp[b]:
            any_sp = True
        for i in range(n):
            q = positioning[b, i]
            if P > 0 and q >= 0:
                tgt[b, i, 0], tgt[b, i, 1] = targets[b, q, 0], targets[b, q, 1]
            else:
                tgt[b, i, 0], tgt[b, i, 1] = pos[b, i, 0], pos[b, i, 1]
    if any_sp:
        away = np.empty((B, n, 2))
        keep_away_rows(tgt, team_ball, prm[P_KEEP_AWAY], prm[P_HALF_LENGTH], prm[P_HALF_WIDTH], away)
        for b in range(B):
            if opp_sp[b]:
                for i in range(n):
                    tgt[b, i, 0], tgt[b, i, 1] = away[b, i, 0], away[b, i, 1]
    G = guards.shape[0]
    if G > 0:
        m = team_opps.shape[1]
        d = np.empty(m)
        spots = np.empty((1, G, 2))
        free = np.empty((1, n), np.bool_)
        order = np.empty((1, G), np.int64)
        got = np.empty((1, n), np.int64)
        for g in range(G):
            order[0, g] = g
        supporter_id = int(prm[P_SUPPORTER])
        for b in range(B):
            bx, by = team_ball[b, 0], team_ball[b, 1]
            for k in range(m):
                d[k] = math.hypot(team_opps[b, k, 0] - bx, team_opps[b, k, 1] - by)
            if not (np_min(d) < prm[P_GUARD_TRIGGER] and not opp_sp[b] and phase[b] == int(prm[P_PLAY])):
                continue
            ux, uy = -prm[P_HALF_LENGTH] - bx, 0.0 - by
            L = math.hypot(ux, uy)
            L = L if L > 1e-9 else 1e-9
            ux, uy = ux / L, uy / L
            for g in range(G):
                spots[0, g, 0], spots[0, g, 1] = bx + guards[g] * ux, by + guards[g] * uy
            for i in range(n):
                free[0, i] = role[b, i] == supporter_id and field_player[i]
            greedy_assign(spots, pos[b:b + 1], free, order, got)
            for i in range(n):
                if got[0, i] >= 0:
                    tgt[b, i, 0], tgt[b, i, 1] = spots[0, got[0, i], 0], spots[0, got[0, i], 1]
    _move_masked(pos, yaw, tgt, face, obstacles, obstacle_ok, ball, True, prm[P_BALL_RADIUS], opp_sp, vel, mask,
                 prm, out)


@_jit
def barrier_rows(pos, yaw, vel, face, ball, obstacles, obstacle_ok, spot, mask, opp_sp, prm, out):
    """`support.barrier_numpy`: bMove (`_move_masked`) of the robots in ``mask`` (B, n) to
    ``spot`` (B, n, 2) facing ``face`` (B, n) rad (the heading to the believed ``ball``
    (B, n, 2)), out of the set-piece circle; writes out (B, n, 3), zeros elsewhere."""
    _move_masked(pos, yaw, spot, face, obstacles, obstacle_ok, ball, False, 0.0, opp_sp, vel, mask, prm, out)


@_jit
def barrier_role_rows(team_ball, pos, mates, mate_ok, field_player, opp_sp, role, prm, role_out, spot_out):
    """`support.barrier_roles_numpy`: the Barrier spots (`kernels.barrier_spot_rows` then
    `kernels.keep_away_rows`, prm[P_BARRIER] m from ``team_ball`` (B, 2)), the first k (the
    number of field players ``field_player`` (n,), at most 5) taken greedily
    (`kernels.greedy_assign`) in each robot i's belief (``mates`` (B, n, n, 2) with
    ``mate_ok`` (B, n, n)); where robot i's belief equals robot i - 1's bit for bit (exact
    perception) the same assignment is reused (the same numbers). Writes spot_out (B, n, 2)
    the spot robot i gave itself (its position ``pos`` (B, n, 2) with none) and role_out
    (B, n): on the ``opp_sp`` (B,) fields Barrier (prm[P_BARRIER_ROLE]) for those with a spot
    and Supporter for the others, ``role`` elsewhere."""
    B, n = role.shape
    k = 0
    for j in range(n):
        if field_player[j]:
            k += 1
    kk = min(k, 5)
    raw = np.empty((B, 5, 2))
    spots = np.empty((B, kk, 2))  # only the first kk are taken
    barrier_spot_rows(team_ball, prm[P_BARRIER], prm[P_HALF_LENGTH], prm[P_HALF_WIDTH], prm[P_AREA_DEPTH],
                      prm[P_COS45], prm[P_SIN45], raw)
    keep_away_rows(raw[:, :kk], team_ball, prm[P_BARRIER], prm[P_HALF_LENGTH], prm[P_HALF_WIDTH], spots)
    order = np.empty((1, kk), np.int64)
    for r in range(kk):
        order[0, r] = r
    active = np.empty((1, n), np.bool_)
    got = np.empty((1, n), np.int64)
    barrier_id, supporter_id = int(prm[P_BARRIER_ROLE]), int(prm[P_SUPPORTER])
    for b in range(B):
        for i in range(n):
            alike = i > 0
            for j in range(n):
                a = mate_ok[b, i, j] and field_player[j]
                if alike and not (a == active[0, j] and mates[b, i, j, 0] == mates[b, i - 1, j, 0]
                                  and mates[b, i, j, 1] == mates[b, i - 1, j, 1]):
                    alike = False
                active[0, j] = a
            if not alike:
                greedy_assign(spots[b:b + 1], mates[b, i:i + 1], active, order, got)
            own = got[0, i]
            if own >= 0:
                spot_out[b, i, 0], spot_out[b, i, 1] = spots[b, own, 0], spots[b, own, 1]
            else:
                spot_out[b, i, 0], spot_out[b, i, 1] = pos[b, i, 0], pos[b, i, 1]
            if opp_sp[b]:
                role_out[b, i] = barrier_id if own >= 0 else supporter_id
            else:
                role_out[b, i] = role[b, i]


@_jit
def goalie_rows(role, keeper, pos, yaw, face, ball, ball_vel, phase, prm, vel, kick, lob, dribble, clear):
    """`goalie.goalie_numpy` without its clearing: bGoalieDefend (`kernels.goalie_defend_rows`)
    for the keeper's column ``keeper``, or for every column when there is none (-1) or a role
    override gives another robot the Goalie ``role`` (B, n) (prm[P_GOALIE_ROLE]) on some field;
    from pos (B, n, 2) m, yaw (B, n) rad, face (B, n) their heading to the believed ball
    ``ball`` (B, n, 2) (numpy's arctan2), ball_vel (B, n, 2) m/s. Writes the (B, n) Command
    arrays vel (B, n, 3), kick, lob, dribble (zero Commands in the other columns) and clear
    (B, n) bool: in those columns the ball slower than prm[P_SLOW] m/s in our penalty area
    while in play or dropped (``phase`` (B,)), for `goalie_clear_rows`. Returns the number of
    those."""
    B, n = yaw.shape
    alone = keeper >= 0
    goalie_id = int(prm[P_GOALIE_ROLE])
    if alone:
        for b in range(B):
            for i in range(n):
                if i != keeper and role[b, i] == goalie_id:
                    alone = False
    G = 1 if alone else n
    cols = np.empty(G, np.int64)
    for g in range(G):
        cols[g] = keeper if alone else g
    gp = np.empty((B, G, 2))
    gc = np.empty((B, G))
    gs = np.empty((B, G))
    gy = np.empty((B, G))
    gf = np.empty((B, G))
    gb = np.empty((B, G, 2))
    gv = np.empty((B, G, 2))
    for b in range(B):
        for i in range(n):
            vel[b, i, 0], vel[b, i, 1], vel[b, i, 2] = 0.0, 0.0, 0.0
            kick[b, i] = -1.0
            lob[b, i] = False
            dribble[b, i] = False
            clear[b, i] = False
        for g in range(G):
            c = cols[g]
            gp[b, g, 0], gp[b, g, 1] = pos[b, c, 0], pos[b, c, 1]
            gy[b, g] = yaw[b, c]
            gc[b, g], gs[b, g] = math.cos(yaw[b, c]), math.sin(yaw[b, c])
            gf[b, g] = face[b, c]
            gb[b, g, 0], gb[b, g, 1] = ball[b, c, 0], ball[b, c, 1]
            gv[b, g, 0], gv[b, g, 1] = ball_vel[b, c, 0], ball_vel[b, c, 1]
    res = np.empty((B, G, 3))
    goalie_defend_rows(gp, gc, gs, gy, gf, gb, gv, -prm[P_HALF_LENGTH], prm[P_GOAL_LOW], prm[P_GOAL_HIGH],
                       prm[P_V_MAX], prm[P_TURN_ACCEL], prm[P_W_MAX], res)
    count = 0
    play, dropped = int(prm[P_PLAY]), int(prm[P_DROPPED])
    for b in range(B):
        live = phase[b] == play or phase[b] == dropped
        for g in range(G):
            c = cols[g]
            vel[b, c, 0], vel[b, c, 1], vel[b, c, 2] = res[b, g, 0], res[b, g, 1], res[b, g, 2]
            in_area = gb[b, g, 0] < prm[P_AREA_X] and abs(gb[b, g, 1]) < prm[P_AREA_HALF]
            slow = math.hypot(gv[b, g, 0], gv[b, g, 1]) < prm[P_SLOW]
            clear[b, c] = in_area and slow and live
            if clear[b, c]:
                count += 1
    return count


@_jit
def goalie_clear_rows(clear, pos, yaw, ball, ball_vel, kick_face, holding, obstacles, obstacle_ok, prm, vel, kick,
                      dribble):
    """The clearing of `goalie.goalie_numpy`, after `goalie_rows`: the robots where ``clear``
    (B, n) approach and catch the ball (`kernels.approach_rows`, aiming at the point
    prm[P_CLEAR_Y] m aside of the centre on the ball's side) or, holding it (``holding``
    (B, n)), kick it there at full power (`kernels.kick_rows` within prm[P_CLEAR_TOLERANCE]
    rad; ``kick_face`` (B, n) their heading to that point, numpy's arctan2). Overwrites those
    robots' vel (B, n, 3), kick and dribble (B, n)."""
    B, n = yaw.shape
    K = obstacle_ok.shape[2]
    M = 0
    for b in range(B):
        for c in range(n):
            if clear[b, c]:
                M += 1
    p = np.empty((1, M, 2))
    y = np.empty((1, M))
    cy = np.empty((1, M))
    sy = np.empty((1, M))
    bb = np.empty((M, 2))
    bv = np.empty((M, 2))
    aim = np.empty((M, 2))
    behind = np.full(M, 0.5)
    obs = np.empty((1, M, K, 2))
    ok = np.empty((1, M, K), np.bool_)
    every = np.ones(M, np.bool_)
    face = np.empty((1, M))
    hold = np.empty((1, M), np.bool_)
    power = np.ones((1, M))
    j = 0
    for b in range(B):
        for c in range(n):
            if not clear[b, c]:
                continue
            p[0, j, 0], p[0, j, 1] = pos[b, c, 0], pos[b, c, 1]
            y[0, j] = yaw[b, c]
            cy[0, j], sy[0, j] = math.cos(yaw[b, c]), math.sin(yaw[b, c])
            bb[j, 0], bb[j, 1] = ball[b, c, 0], ball[b, c, 1]
            bv[j, 0], bv[j, 1] = ball_vel[b, c, 0], ball_vel[b, c, 1]
            aim[j, 0] = 0.0
            aim[j, 1] = prm[P_CLEAR_Y] if ball[b, c, 1] > 0 else -prm[P_CLEAR_Y]
            for k in range(K):
                obs[0, j, k, 0], obs[0, j, k, 1] = obstacles[b, c, k, 0], obstacles[b, c, k, 1]
                ok[0, j, k] = obstacle_ok[b, c, k]
            face[0, j] = kick_face[b, c]
            hold[0, j] = holding[b, c]
            j += 1
    catch_vel = np.empty((M, 3))
    catch_drib = np.empty(M, np.bool_)
    approach_rows(p[0], y[0], bb, bv, aim, behind, obs[0], ok[0], every, prm[P_OBSTACLE_RADIUS], prm[P_V_MAX],
                  prm[P_W_MAX], prm[P_TURN_ACCEL], prm[P_ACCEL], catch_vel, catch_drib)
    kick_vel = np.empty((1, M, 3))
    kick_power = np.empty((1, M))
    kick_drib = np.empty((1, M), np.bool_)
    kick_rows(p, cy, sy, y, face, hold, power, obs, ok, prm[P_CLEAR_TOLERANCE], 1.0, prm[P_BALL_TURN_ACCEL],
              prm[P_BALL_TURN_RATE], prm[P_W_MAX], kick_vel, kick_power, kick_drib)
    j = 0
    for b in range(B):
        for c in range(n):
            if not clear[b, c]:
                continue
            if hold[0, j]:
                vel[b, c, 0], vel[b, c, 1], vel[b, c, 2] = kick_vel[0, j, 0], kick_vel[0, j, 1], kick_vel[0, j, 2]
                kick[b, c] = kick_power[0, j]
                dribble[b, c] = kick_drib[0, j]
            else:
                vel[b, c, 0], vel[b, c, 1], vel[b, c, 2] = catch_vel[j, 0], catch_vel[j, 1], catch_vel[j, 2]
                kick[b, c] = -1.0
                dribble[b, c] = catch_drib[j]
            j += 1


@_jit
def coach_rows(formation, ball, pos, field_player, clock, dt, period, positioning):
    """`positioning.Coach.update_numpy`: advances every field's ``clock`` (B,) by ``dt`` s and
    on the fields where it reaches ``period`` s assigns the formation's positionings again
    and restarts the clock: the targets (`formation_target_rows` for ``ball`` (B, 2)) in
    `positioning.priority_order` (the one nearest the ball, numpy's argmin, then the others
    in order), greedily (`kernels.greedy_assign`) to the field players ``field_player`` (n,)
    at ``pos`` (B, n, 2); writes those fields' rows of ``positioning`` (B, n)."""
    B, n = positioning.shape
    P = formation.shape[0]
    targets = np.empty((1, P, 2))
    d = np.empty(P)
    order = np.empty((1, P), np.int64)
    active = np.empty((1, n), np.bool_)
    got = np.empty((1, n), np.int64)
    for i in range(n):
        active[0, i] = field_player[i]
    for b in range(B):
        clock[b] = clock[b] + dt
        if not clock[b] >= period:
            continue
        clock[b] = 0.0
        if P == 0:  # no field players (the reference raises)
            continue
        formation_target_rows(formation, ball[b:b + 1], targets)
        for j in range(P):
            d[j] = math.hypot(targets[0, j, 0] - ball[b, 0], targets[0, j, 1] - ball[b, 1])
        first = np_argmin(d)
        order[0, 0] = first
        r = 1
        for j in range(P):
            if j != first:
                order[0, r] = j
                r += 1
        greedy_assign(targets, pos[b:b + 1], active, order, got)
        for i in range(n):
            positioning[b, i] = got[0, i]


_PACKED: dict = {}
"""`packed_params` cache: (id(field), id(robot)) -> (field, robot, prm)."""


def packed_params(field, robot) -> np.ndarray:
    """(P_SIZE,) float64 ``prm`` of the kernels above for a `soccer_env.field.FieldSpec` and a
    `soccer_env.config.RobotSpec` (None: the robot's entries zero), with `support.GUARD_TRIGGER`
    and `goalie.SLOW_BALL`; cached per field and robot object (read-only). Each value is the
    float expression its numpy reference uses."""
    key = (id(field), id(robot))
    hit = _PACKED.get(key)
    if hit is not None and hit[0] is field and hit[1] is robot:
        return hit[2]
    # Imported here: these modules import this one.
    from agents.cambada.behaviours import OBSTACLE_RADIUS
    from agents.cambada.goalie import SLOW_BALL
    from agents.cambada.roles import R
    from agents.cambada.setplays import _COS45, _SIN45, BARRIER_DISTANCE
    from agents.cambada.support import GUARD_TRIGGER
    from soccer_env.referee import DROPPED_BALL, PLAY

    prm = np.zeros(P_SIZE)
    prm[P_HALF_LENGTH], prm[P_HALF_WIDTH] = field.half_length, field.half_width
    prm[P_AREA_DEPTH], prm[P_AREA_WIDTH] = field.penalty_area_depth, field.penalty_area_width
    if robot is not None:
        prm[P_OBSTACLE_RADIUS] = OBSTACLE_RADIUS + robot.radius + 0.35
        prm[P_V_MAX], prm[P_W_MAX] = robot.max_speed, robot.max_turn_rate
        prm[P_TURN_ACCEL], prm[P_ACCEL] = robot.max_turn_accel, robot.max_accel
        prm[P_BALL_TURN_ACCEL], prm[P_BALL_TURN_RATE] = robot.ball_max_turn_accel, robot.ball_max_turn_rate
    prm[P_KEEP_AWAY], prm[P_BARRIER] = BARRIER_DISTANCE + 0.2, BARRIER_DISTANCE
    prm[P_GUARD_TRIGGER] = GUARD_TRIGGER
    prm[P_PLAY], prm[P_DROPPED] = PLAY, DROPPED_BALL
    prm[P_SUPPORTER], prm[P_BARRIER_ROLE], prm[P_GOALIE_ROLE] = R["supporter"], R["barrier"], R["goalie"]
    prm[P_COS45], prm[P_SIN45] = _COS45, _SIN45
    prm[P_GOAL_LOW], prm[P_GOAL_HIGH] = -field.goal_width / 2 + 0.15, field.goal_width / 2 - 0.15
    prm[P_AREA_X] = -field.half_length + field.penalty_area_depth
    prm[P_AREA_HALF] = field.penalty_area_width / 2
    prm[P_SLOW] = SLOW_BALL
    prm[P_CLEAR_Y] = field.half_width * 0.6
    prm[P_CLEAR_TOLERANCE] = np.radians(20)
    prm[P_BALL_RADIUS] = 0.8
    prm.flags.writeable = False
    if len(_PACKED) > 64:
        _PACKED.clear()
    _PACKED[key] = (field, robot, prm)
    return prm
