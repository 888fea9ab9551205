"""Compiled (numba) kernels of the Striker behaviour (`striker.Striker.command`), fused.

`Striker.command_numpy` (the reference) makes ~100 numpy calls on (B, n) arrays per cycle;
here the whole behaviour is at most two kernel calls with numpy's ``arctan2`` between them
(`Striker.command`; before them one ``arctan2``, the heading to the aim):

1. `striker_decide`: per field and robot `cycle.Cycle.goal_counts` and
   ``near_dribble_limit``, the shot path check, the pass receivers (as
   `kernels.choose_receiver_rows`), the behaviour by priority with commitment
   (`behaviours.arbitrate`), the approach to the free ball (the existing
   `kernels.approach_rows`), the dribble (as `kernels.move_rows`), the poke, the pass start
   and, for a clearance or release, the open direction (`behaviours.open_direction`). The
   rows whose command needs a heading not yet known (a shot, lob, clearance, release or
   back-off) are marked and their ``arctan2`` arguments packed; none: done;
2. `striker_finish`: those rows' kicks (as `kernels.kick_rows`), escape carry, release and
   back-off moves, from the headings numpy computed (for a clearance two in a row).

The rules of `kernels` hold: every float operation as in the numpy reference and in the
same order, ``hypot`` / ``sqrt`` / ``cos`` / ``sin`` / ``%`` as numpy's, ``arctan2`` left to
numpy, min and argmax with numpy's nan rule. What the reference computes but no output
depends on is skipped (a shot path for a robot without the ball, an open direction not
used), and exact distances are skipped where a squared distance decides a comparison for
certain (`SURE`). Positions in the team frame (x towards the goal attacked), m; headings
rad; velocity commands normalised (robot frame) as in `behaviours`.
tests/test_cambada_kernels_striker.py compares `command` with `command_numpy` bit for bit.
Note numba's cache does not see changes to `kernels.approach_rows` (another module): after
changing it, clear this module's cache (``__pycache__/kernels_striker*.nbi``/``.nbc``).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from agents.cambada.kernels import approach_rows, avoid_push, turn_command

_jit = numba.njit(cache=True, nogil=True, fastmath=False)

SHOOT, PASS, CLEAR, DRIBBLE, CATCH, LOB = 0, 1, 2, 3, 4, 5
"""The Striker's behaviours (as `striker`)."""

# Layout of the parameter vector ``prm`` (`striker.Striker._params`).
(P_SHOT_RANGE, P_SHOT_CLEARANCE, P_POKE_ANGLE, P_EMPTY_LOB, P_TACKLE, P_GUARDED_LOB, P_FIGHT_DISTANCE,
 P_FIGHT_ANGLE, P_RELEASE_POWER, P_RELEASE_TOLERANCE, P_BACK_PASS, P_PASS_MIN, P_PASS_MAX, P_PASS_CLEARANCE,
 P_GOAL_X, P_OBSTACLE_RADIUS, P_V_MAX, P_W_MAX, P_TURN_ACCEL, P_ACCEL, P_BALL_TURN_ACCEL, P_BALL_W_MAX,
 P_GRAB_DISTANCE, P_TAN_GRAB, P_FLAT_KICK, P_LOB_KICK, P_MIN_KICK, P_COS_LOB, P_SIN_2LOB, P_KICK_TOLERANCE,
 P_CLEAR_TOLERANCE, P_NEED_TOUCHES, P_DRIBBLE_ON, P_DRIBBLE_LINE, P_BRAKE2, P_OFFSETS) = range(36)
N_OFFSETS = 11
"""`behaviours.open_direction`'s candidate headings (its default ``candidates``)."""
N_PARAMS = P_OFFSETS + N_OFFSETS

# Bits of the per-robot flags (``info[I_FLAGS]``).
F_POKE, F_RELEASE, F_GO, F_FINISH, F_MASK_HOLD, F_FIELD = 1, 2, 4, 8, 16, 32
"""F_FIELD: a Striker holds the ball on the robot's field (elsewhere shots, lobs and clearances
are not computed: `striker.on_fields` gives a Command that stands still)."""
# Rows of ``info`` (7, B, n): the receiver, the behaviour chosen, the flags, and the slots in
# ``P`` (numpy's arctan2 of P[0] over P[1]) of the kick's aim (shot or lob), of the heading to
# the open direction's point (clearance, release) and to the ball (back-off), and the
# clearance's entry in P[2:5] (the robot's velocity y, x and the open direction).
I_RECEIVER, I_CHOICE, I_FLAGS, I_KICK, I_OUT, I_BALL, I_CLEAR = range(7)


@_jit
def _wrap(a):
    """`behaviours.wrap`: angle to (-pi, pi]."""
    return (a + math.pi) % (2 * math.pi) - math.pi


SURE = 1e-9
"""Relative margin of the squared-distance pre-checks: a squared distance q = dx * dx + dy * dy
beyond limit^2 (1 + SURE) means hypot(dx, dy) > limit for certain (q and hypot are both
within a few ulp of the true values), so the exact hypot is skipped without changing any
comparison's outcome."""


@_jit
def _min_distance(pts, b, i, x, y, limit):
    """``norm2(pts[b, i] - (x, y)).min(-1)`` with numpy's nan rule (nan if any is nan), exact
    when below ``limit``; otherwise some value >= ``limit`` (the callers only compare it with
    thresholds up to ``limit``)."""
    low = np.inf
    far = limit * limit * (1 + SURE)
    for k in range(pts.shape[2]):
        dx, dy = pts[b, i, k, 0] - x, pts[b, i, k, 1] - y
        if dx * dx + dy * dy > far:
            continue
        d = math.hypot(dx, dy)
        if math.isnan(d):
            return d
        if d < low:
            low = d
    return low


@_jit
def _path_clear(ax, ay, bx, by, obstacles, ok, b, i, clearance):
    """`behaviours.path_clear` for one robot: the segment (ax, ay) -> (bx, by) passes the
    obstacles ``obstacles[b, i]`` (with ``ok[b, i]``) at >= ``clearance`` m (beyond 0.3 m)."""
    abx, aby = bx - ax, by - ay
    L = max(math.hypot(abx, aby), 1e-9)
    return _segment_clear(ax, ay, abx / L, aby / L, L, obstacles, ok, b, i, clearance)


@_jit
def _segment_clear(ax, ay, ux, uy, L, obstacles, ok, b, i, clearance):
    """No obstacle of ``obstacles[b, i]`` (``ok[b, i]``) nearer than ``clearance`` m to the
    segment from (ax, ay) along the unit (ux, uy) for L m, beyond 0.3 m from its start."""
    near = clearance * clearance * (1 + SURE)
    for k in range(ok.shape[2]):
        if not ok[b, i, k]:
            continue
        ox, oy = obstacles[b, i, k, 0], obstacles[b, i, k, 1]
        t = min(max((ox - ax) * ux + (oy - ay) * uy, 0.0), L)
        if not t > 0.3:
            continue
        cx, cy = ax + ux * t, ay + uy * t
        ex, ey = ox - cx, oy - cy
        if ex * ex + ey * ey > near:
            continue
        if math.hypot(ex, ey) < clearance:
            return False
    return True


@_jit
def _receiver_row(pos, mates, mate_ok, opps, opp_ok, field_player, b, i, ahead, min_distance, max_distance,
                  clearance):
    """`kernels.choose_receiver_rows` for robot i of field b (same float operations; the
    exact distances skipped where a squared distance decides, see `SURE`): the index of
    the most forward teammate (first of equals) at least ``ahead`` m further in x, between
    ``min_distance`` and ``max_distance`` m away with a pass line clear of the opponents by
    ``clearance`` m; -1 none."""
    ax, ay = pos[b, i, 0], pos[b, i, 1]
    lo, hi = min_distance * min_distance * (1 - SURE), max_distance * max_distance * (1 + SURE)
    best, score = -1, -np.inf
    for j in range(mates.shape[2]):
        if j == i or not mate_ok[b, i, j] or not field_player[j]:
            continue
        mx, my = mates[b, i, j, 0], mates[b, i, j, 1]
        if not mx > ax + ahead:
            continue
        dx, dy = mx - ax, my - ay
        q = dx * dx + dy * dy
        if q < lo or q > hi:
            continue
        d = math.hypot(dx, dy)
        if not (d >= min_distance and d <= max_distance):
            continue
        L = max(d, 1e-9)
        if _segment_clear(ax, ay, dx / L, dy / L, L, opps, opp_ok, b, i, clearance) and mx > score:
            best, score = j, mx
    return best


@_jit
def _open_direction(px, py, base, obstacles, ok, b, i, prefer, prm, turn_cost, reach):
    """`behaviours.open_direction` for one robot at (px, py) heading ``base`` rad, the
    obstacles ``obstacles[b, i]`` (``ok[b, i]``), favouring ``prefer`` rad; the candidate
    offsets ``prm[P_OFFSETS:]`` (numpy's linspace). Returns the heading, rad."""
    best, best_score = 0, 0.0
    for c in range(N_OFFSETS):
        off = prm[P_OFFSETS + c]
        ang = base + off
        ux, uy = math.cos(ang), math.sin(ang)
        gap = np.inf
        for k in range(ok.shape[2]):
            if ok[b, i, k]:
                rx, ry = obstacles[b, i, k, 0] - px, obstacles[b, i, k, 1] - py
                t = min(max(rx * ux + ry * uy, 0.0), reach)
                g = math.hypot(rx - ux * t, ry - uy * t)
            else:
                g = np.inf
            if math.isnan(g) or math.isnan(gap):
                gap = math.nan
            elif g < gap:
                gap = g
        score = min(gap, 2.0) if not math.isnan(gap) else gap
        score = score - turn_cost * abs(off)
        towards = math.cos(ang - prefer)
        score = score + 0.4 * towards - 5.0 * (1.0 if towards < -0.2 else 0.0)
        # numpy's argmax: the first maximum, or the first nan.
        if c == 0:
            best, best_score = 0, score
        elif not math.isnan(best_score) and (math.isnan(score) or score > best_score):
            best, best_score = c, score
    return base + prm[P_OFFSETS + best]


@_jit
def _hold_turn(yaw, face, prm):
    """The angular command of `behaviours._robot_frame` with ``holding=True`` (normalised)."""
    err = _wrap(face - yaw)
    a = abs(err)
    rate = min(min(6.0 * a, 0.8 * math.sqrt(2 * prm[P_BALL_TURN_ACCEL] * a)), prm[P_BALL_W_MAX])
    sign = 1.0 if err > 0 else (-1.0 if err < 0 else err * 0.0)
    return sign * rate / prm[P_W_MAX]


@_jit
def _move_row(px, py, yaw, tx, ty, face, obstacles, ok, b, i, max_speed, brake, prm):
    """`kernels.move_rows` for one robot (no ball, no keep-out circle: `behaviours.move`
    with its defaults): at (px, py) heading ``yaw`` to (tx, ty) facing ``face``, the
    obstacles ``obstacles[b, i]`` (``ok[b, i]``), ``max_speed`` (fraction), ``brake`` m/s^2.
    Returns the normalised robot-frame (vx, vy, omega)."""
    v_max, w_max, radius = prm[P_V_MAX], prm[P_W_MAX], prm[P_OBSTACLE_RADIUS]
    dx, dy = tx - px, ty - py
    dist = math.sqrt(dx * dx + dy * dy)
    ux, uy = dx / max(dist, 1e-9), dy / max(dist, 1e-9)
    speed = min(max_speed * v_max, math.sqrt(2 * brake * dist)) / v_max
    vx, vy = ux * speed, uy * speed
    qx, qy = 0.0, 0.0
    if dist > 0.2:
        for k in range(ok.shape[2]):
            if not ok[b, i, k]:
                continue
            hit, gx, gy = avoid_push(px - obstacles[b, i, k, 0], py - obstacles[b, i, k, 1], ux, uy, radius)
            if hit:
                qx += gx
                qy += gy
    vx += 1.2 * qx
    vy += 1.2 * qy
    norm = math.sqrt(vx * vx + vy * vy)
    if norm > max_speed:
        vx, vy = vx / max(norm, 1e-9) * max_speed, vy / max(norm, 1e-9) * max_speed
    # (move_rows' keep-out circle lies at 1e9 m: it changes nothing.)
    c, s = math.cos(yaw), math.sin(yaw)
    return c * vx + s * vy, -s * vx + c * vy, turn_command(face, yaw, prm[P_TURN_ACCEL], w_max)


@_jit
def _kick_row(px, py, yaw, face, holding, power, obstacles, ok, b, i, tolerance, clear_length, prm):
    """`kernels.kick_rows` for one robot. Returns (vx, vy, omega, kick, dribble)."""
    c, s = math.cos(yaw), math.sin(yaw)
    v0 = c * 0.0 + s * 0.0
    v1 = -s * 0.0 + c * 0.0
    err = _wrap(face - yaw)
    v2 = _hold_turn(yaw, face, prm)
    clear = True
    for k in range(ok.shape[2]):
        rx, ry = obstacles[b, i, k, 0] - px, obstacles[b, i, k, 1] - py
        fwd = c * rx + s * ry
        lat = -s * rx + c * ry
        if ok[b, i, k] and fwd > 0.1 and fwd < clear_length + 0.3 and abs(lat) < 0.35 + 0.25:
            clear = False
    fire = holding and abs(err) < tolerance and clear
    return v0, v1, v2, (power if fire else -1.0), not fire


@_jit
def _lob_power(distance, prm):
    """`behaviours.lob_power` of one distance, m (g = 9.81 m/s^2)."""
    v = math.sqrt(max(distance, 0.0) * 9.81 / prm[P_SIN_2LOB])
    p = (v - prm[P_MIN_KICK]) / (prm[P_LOB_KICK] - prm[P_MIN_KICK])
    return min(max(p, 0.0), 1.0)


@_jit
def striker_decide(pos, yaw, hold, mask, was, behaviour, aim, h_aim, opps, opp_ok, mates, mate_ok, wm_opps,
                   field_player, touched, open_own, obstacles, obstacle_ok, ball, ball_vel, vel, carried, flag,
                   prm, out_vel, out_kick, outb, info, P, CI):
    """The Striker's decision and most of its command (module doc, step 1).

    Inputs (B fields, n robots, m opponents, K obstacles; team frame): pos (B, n, 2) m,
    yaw (B, n) rad, hold / mask / was (B, n) bool (holds the ball / plays Striker now /
    had the role last cycle), behaviour (B, n) the commitment state (updated in place for
    ``was``), aim (B, n, 2) the shot aim, h_aim (B, n) the heading to it (numpy's arctan2),
    opps (B, n, m, 2) / opp_ok (B, n, m) the robots' own opponent estimates (`Cycle.opps`),
    mates (B, n, n, 2) / mate_ok (B, n, n) / wm_opps (B, n, m, 2) the world models',
    field_player (n,) bool, touched (B, n) bool (``view.touched``, read when
    ``prm[P_NEED_TOUCHES]`` > 1), open_own (B, n) bool (`Cycle.goal_open_own`), carried
    (B, n) m (``view.carried``, read when ``prm[P_DRIBBLE_ON]``), obstacles (B, n, K, 2) / obstacle_ok
    (B, n, K), ball / ball_vel (B, n, 2) the world models' ball, vel (B, n, 3) the robots'
    velocities, flag (B, n) the pass flags, prm the parameters (``P_*``).

    Writes out_vel (B, n, 3), out_kick (B, n), outb (3, B, n) bool (lob, dribbler, pass
    start), info (7, B, n) (``I_*``: receiver, behaviour chosen, flags ``F_*``, slots) and,
    for the rows `striker_finish` completes, the packed P (5, 3 B n) and CI (B n,) (``I_*``:
    the arctan2 arguments in P[0] (y) and P[1] (x); per clearance the slot of its point's
    heading CI, its robot's velocity P[2] (y), P[3] (x) m/s and open direction P[4] rad).
    Returns (R, Rc): the slots and clearances used (R = 0: no row needs `striker_finish`)."""
    B, n = yaw.shape
    K = obstacles.shape[2]
    M = B * n
    rng = prm[P_SHOT_RANGE]
    pa, ya, ba, bva, aa = np.empty((M, 2)), np.empty(M), np.empty((M, 2)), np.empty((M, 2)), np.empty((M, 2))
    be, oa, oka, ma = np.empty(M), np.empty((M, K, 2)), np.empty((M, K), np.bool_), np.empty(M, np.bool_)
    gd, dball = np.empty((B, n)), np.empty((B, n))
    anyhold, striker_holds = np.zeros(B, np.bool_), np.zeros(B, np.bool_)
    counts, near = np.ones((B, n), np.bool_), np.zeros((B, n), np.bool_)
    need_touches = prm[P_NEED_TOUCHES]
    for b in range(B):
        # Cycle.goal_counts: a goal robot i scored now would count (rules.goal_touches).
        if need_touches > 1:
            total = 0
            for i in range(n):
                if touched[b, i]:
                    total += 1
            for i in range(n):
                counts[b, i] = total + (0 if touched[b, i] else 1) >= need_touches
        # Cycle.near_dribble_limit: the carry within the margin plus the braking distance.
        if prm[P_DRIBBLE_ON] > 0:
            for i in range(n):
                v = math.hypot(vel[b, i, 0], vel[b, i, 1])
                near[b, i] = carried[b, i] > prm[P_DRIBBLE_LINE] - v * v / prm[P_BRAKE2]
    R, Rc = 0, 0
    for b in range(B):
        lone = False
        for i in range(n):
            if hold[b, i]:
                anyhold[b] = True
                if mask[b, i]:
                    striker_holds[b] = True
            if not counts[b, i]:
                lone = True
        for i in range(n):
            px, py = pos[b, i, 0], pos[b, i, 1]
            tx, ty = aim[b, i, 0], aim[b, i, 1]
            h = hold[b, i]
            # The distance to the aim (needed by the holder; -1: not computed).
            g = math.hypot(tx - px, ty - py) if h else -1.0
            gd[b, i] = g
            shot_clear, rc = False, -1
            if striker_holds[b]:  # shot, pass and clearance matter only where a Striker holds the ball
                if h:  # (the shot's path matters only to the holder)
                    shot_clear = _path_clear(px, py, tx, ty, opps, opp_ok, b, i, prm[P_SHOT_CLEARANCE])
                rc = _receiver_row(pos, mates, mate_ok, wm_opps, opp_ok, field_player, b, i, 0.5, prm[P_PASS_MIN],
                                   prm[P_PASS_MAX], prm[P_PASS_CLEARANCE])
                if lone and not counts[b, i] and rc < 0:  # a goal needs another touch first: passes backwards
                    rc = _receiver_row(pos, mates, mate_ok, wm_opps, opp_ok, field_player, b, i, prm[P_BACK_PASS],
                                       prm[P_PASS_MIN], prm[P_PASS_MAX], prm[P_PASS_CLEARANCE])
            info[I_RECEIVER, b, i] = rc
            # The behaviour by priority with commitment (Striker._choose, behaviours.arbitrate).
            cnt = counts[b, i]
            can_shoot = h and g < rng and shot_clear and cnt
            lob_max = prm[P_EMPTY_LOB] if open_own[b, i] else prm[P_GUARDED_LOB]
            can_lob = h and not can_shoot and g > 4.8 and g < lob_max and cnt
            can_pass = h and rc >= 0 and not can_shoot and not can_lob
            near_opp = h and _min_distance(opps, b, i, px, py, 1.0) < 1.0
            pressured = h and near_opp and not can_shoot and not can_pass
            if can_shoot:
                first = SHOOT
            elif can_pass:
                first = PASS
            elif pressured and not can_lob:
                first = CLEAR
            elif h and not can_lob:
                first = DRIBBLE
            elif not h and not can_lob:
                first = CATCH
            elif can_lob:
                first = LOB
            else:
                first = 6
            running = behaviour[b, i] if was[b, i] else -1
            if running == SHOOT:
                com = h and shot_clear and g < rng + 1 and cnt
            elif running == PASS:
                com = can_pass
            elif running == CLEAR:
                com = h and near_opp
            elif running == DRIBBLE:
                com = h
            elif running == CATCH:
                com = not h
            elif running == LOB:
                com = h and g > 4.0 and g < lob_max + 0.5 and cnt
            else:
                com = False
            if running >= 0 and com and first >= running:
                choice = running
            else:
                choice = first if first < 6 else -1
            if was[b, i]:
                behaviour[b, i] = choice
            info[I_CHOICE, b, i] = choice
            # The approach to the free ball (Striker._catch), rows for approach_rows.
            bx, by = ball[b, i, 0], ball[b, i, 1]
            moving = mask[b, i] and not h
            # The opponents' nearest approach to the ball (needed by the moving robots; -1: not computed).
            dmin = _min_distance(opps, b, i, bx, by, 1.5) if moving else -1.0
            dball[b, i] = dmin
            j = b * n + i
            pa[j, 0], pa[j, 1], ya[j] = px, py, yaw[b, i]
            ba[j, 0], ba[j, 1] = bx, by
            bva[j, 0], bva[j, 1] = ball_vel[b, i, 0], ball_vel[b, i, 1]
            aa[j, 0], aa[j, 1] = tx, ty
            be[j] = 0.0 if moving and dmin < 1.5 else 0.5
            ma[j] = moving
            for k in range(K):
                oa[j, k, 0], oa[j, k, 1] = obstacles[b, i, k, 0], obstacles[b, i, k, 1]
                oka[j, k] = obstacle_ok[b, i, k]
    if prm[P_TACKLE] > 0:  # a ball an opponent holds is approached straight, facing it
        for b in range(B):
            for i in range(n):
                if dball[b, i] >= 0 and dball[b, i] < 0.42 and not anyhold[b]:
                    j = b * n + i
                    px, py = pos[b, i, 0], pos[b, i, 1]
                    qx, qy = ball[b, i, 0] - px, ball[b, i, 1] - py
                    q = max(math.hypot(qx, qy), 1e-9)
                    aa[j, 0], aa[j, 1] = px + 10.0 * (qx / q), py + 10.0 * (qy / q)
    av, ad = np.empty((M, 3)), np.empty(M, np.bool_)
    approach_rows(pa, ya, ba, bva, aa, be, oa, oka, ma, prm[P_OBSTACLE_RADIUS], prm[P_V_MAX], prm[P_W_MAX],
                  prm[P_TURN_ACCEL], prm[P_ACCEL], av, ad)
    tan_grab, grab = prm[P_TAN_GRAB], prm[P_GRAB_DISTANCE]
    grab_far = grab * grab * (1 + SURE)
    for b in range(B):
        for i in range(n):
            j = b * n + i
            px, py, yw = pos[b, i, 0], pos[b, i, 1], yaw[b, i]
            h, choice, g = hold[b, i], info[I_CHOICE, b, i], gd[b, i]
            start = choice == PASS and flag[b, i] == 0
            v0, v1, v2, kick, lob, drib = av[j, 0], av[j, 1], av[j, 2], -1.0, False, ad[j]
            c0, c1, c2 = 0.0, 0.0, 0.0
            if choice == DRIBBLE or start:  # bDribble towards the goal, facing the aim
                c0, c1, unused = (_move_row(px, py, yw, prm[P_GOAL_X], 0.0, h_aim[b, i], obstacles, obstacle_ok, b, i,
                                       0.6, 2.5, prm) if mask[b, i] and h else (0.0, 0.0, 0.0))
                c2 = _hold_turn(yw, h_aim[b, i], prm)
                if choice == DRIBBLE:
                    v0, v1, v2, drib = c0, c1, c2, True
            # Poke: a loose ball in the kick zone kicked at once (Striker.poke).
            bx, by = ball[b, i, 0], ball[b, i, 1]
            rx, ry = bx - px, by - py
            in_zone = False
            if not h and not rx * rx + ry * ry > grab_far:  # (beyond: out of the kick zone for certain)
                c, s = math.cos(yw), math.sin(yw)
                fwd = c * rx + s * ry
                side = -s * rx + c * ry
                in_zone = fwd > 0 and math.hypot(fwd, side) < grab and abs(side) < fwd * tan_grab
            poke = False
            if in_zone:  # (and not holding)
                toward = abs(_wrap(h_aim[b, i] - yw)) < prm[P_POKE_ANGLE]
                if toward and counts[b, i]:
                    if g < 0:
                        g = math.hypot(aim[b, i, 0] - px, aim[b, i, 1] - py)
                    poke = g < rng + 4 and _path_clear(px, py, aim[b, i, 0], aim[b, i, 1], opps, opp_ok, b, i, 0.3)
                dmin = dball[b, i]
                if dmin < 0:
                    dmin = _min_distance(opps, b, i, bx, by, 1.5)
                poke = poke or (dmin < prm[P_FIGHT_DISTANCE] and abs(_wrap(yw)) < prm[P_FIGHT_ANGLE])
            if poke:
                kick = 1.0
            release = mask[b, i] and h and near[b, i] and choice != SHOOT and choice != LOB and choice != PASS
            go = mask[b, i] and not h and near[b, i]
            if start:  # the protocol takes over from the next cycle; meanwhile carry
                v0, v1, v2, kick, lob, drib = c0, c1, c2, -1.0, False, True
            finish = not start and (choice == SHOOT or choice == LOB or choice == CLEAR or release or go)
            if finish:
                if choice == SHOOT or choice == LOB:  # the kick's heading: at the aim less the own motion
                    if choice == SHOOT:
                        sp = prm[P_MIN_KICK] + 1.0 * (prm[P_FLAT_KICK] - prm[P_MIN_KICK])
                    else:
                        p = _lob_power(g - 1.0, prm)
                        sp = (prm[P_MIN_KICK] + min(max(p, 0.0), 1.0) * (prm[P_LOB_KICK] - prm[P_MIN_KICK])) \
                            * prm[P_COS_LOB]
                    P[0, R] = math.sin(h_aim[b, i]) * sp - vel[b, i, 1]
                    P[1, R] = math.cos(h_aim[b, i]) * sp - vel[b, i, 0]
                    info[I_KICK, b, i] = R
                    R += 1
                if choice == CLEAR or release:  # the open direction (behaviours.open_direction)
                    e = yw
                    if striker_holds[b]:
                        e = _open_direction(px, py, yw, opps, opp_ok, b, i, h_aim[b, i], prm, 0.6, 4.0)
                    P[0, R] = (py + 5.0 * math.sin(e)) - py
                    P[1, R] = (px + 5.0 * math.cos(e)) - px
                    info[I_OUT, b, i] = R
                    if choice == CLEAR:
                        CI[Rc] = R
                        P[2, Rc], P[3, Rc], P[4, Rc] = vel[b, i, 1], vel[b, i, 0], e
                        info[I_CLEAR, b, i] = Rc
                        Rc += 1
                    R += 1
                if go:
                    P[0, R], P[1, R] = by - py, bx - px
                    info[I_BALL, b, i] = R
                    R += 1
            out_vel[b, i, 0], out_vel[b, i, 1], out_vel[b, i, 2] = v0, v1, v2
            out_kick[b, i] = kick
            outb[0, b, i], outb[1, b, i], outb[2, b, i] = lob, drib, start
            info[I_FLAGS, b, i] = ((F_POKE if poke else 0) | (F_RELEASE if release else 0) | (F_GO if go else 0)
                             | (F_FINISH if finish else 0) | (F_MASK_HOLD if mask[b, i] and h else 0)
                             | (F_FIELD if striker_holds[b] else 0))
    return R, Rc


@_jit
def striker_finish(pos, yaw, hold, aim, ball, obstacles, obstacle_ok, ang, face_clear, info, P, prm, out_vel,
                   out_kick, outb):
    """The rows `striker_decide` marked (module doc, step 2): ang (R,) numpy's arctan2 of its
    slots (rad), face_clear (Rc,) the clearances' kick headings (rad, numpy's); the other
    arrays as there. Updates out_vel, out_kick and outb's lob and dribbler rows in place."""
    B, n = yaw.shape
    for b in range(B):
        for i in range(n):
            fl = info[I_FLAGS, b, i]
            if not fl & F_FINISH:
                continue
            choice = info[I_CHOICE, b, i]
            px, py, yw, h = pos[b, i, 0], pos[b, i, 1], yaw[b, i], hold[b, i]
            v0, v1, v2, kick = out_vel[b, i, 0], out_vel[b, i, 1], out_vel[b, i, 2], out_kick[b, i]
            lob, drib = outb[0, b, i], outb[1, b, i]
            if (choice == CLEAR or choice == SHOOT or choice == LOB) and not fl & F_FIELD:
                v0, v1, v2, kick, lob, drib = 0.0, 0.0, 0.0, -1.0, False, False
            elif choice == CLEAR:  # kick towards the open direction; until possible carry the ball there
                e = P[4, info[I_CLEAR, b, i]]
                v0, v1, v2, kick, drib = _kick_row(px, py, yw, face_clear[info[I_CLEAR, b, i]], h, 0.8, obstacles,
                                                   obstacle_ok, b, i, prm[P_CLEAR_TOLERANCE], 0.6, prm)
                lob = False
                if not kick > 0:
                    if fl & F_MASK_HOLD:
                        v0, v1, unused = _move_row(px, py, yw, px + 5.0 * math.cos(e), py + 5.0 * math.sin(e), e,
                                              obstacles, obstacle_ok, b, i, 0.8, 2.5, prm)
                    else:
                        v0, v1 = 0.0, 0.0
            elif choice == SHOOT:
                v0, v1, v2, kick, drib = _kick_row(px, py, yw, ang[info[I_KICK, b, i]], h, 1.0, obstacles, obstacle_ok,
                                                   b, i, prm[P_KICK_TOLERANCE], 1.0, prm)
                lob = False
            elif choice == LOB:
                p = _lob_power(math.hypot(aim[b, i, 0] - px, aim[b, i, 1] - py) - 1.0, prm)
                v0, v1, v2, kick, drib = _kick_row(px, py, yw, ang[info[I_KICK, b, i]], h, p, obstacles, obstacle_ok,
                                                   b, i, prm[P_KICK_TOLERANCE], 0.4, prm)
                lob = True
            if fl & F_POKE:
                kick = 1.0
            if fl & F_RELEASE:  # let the ball go softly before the dribble limit
                v0, v1, v2, kick, off = _kick_row(px, py, yw, ang[info[I_OUT, b, i]], h, prm[P_RELEASE_POWER],
                                                  obstacles, obstacle_ok, b, i, prm[P_RELEASE_TOLERANCE], 0.3, prm)
                lob, drib = False, False
            if fl & F_GO:  # step back from a loose ball pushed near the dribble limit
                bx, by = ball[b, i, 0], ball[b, i, 1]
                ax, ay = px - bx, py - by
                d = max(math.hypot(ax, ay), 1e-9)
                v0, v1, v2 = _move_row(px, py, yw, bx + 0.9 * (ax / d), by + 0.9 * (ay / d), ang[info[I_BALL, b, i]],
                                       obstacles, obstacle_ok, b, i, 0.5, 2.5, prm)
                kick, lob, drib = -1.0, False, False
            out_vel[b, i, 0], out_vel[b, i, 1], out_vel[b, i, 2] = v0, v1, v2
            out_kick[b, i] = kick
            outb[0, b, i], outb[1, b, i] = lob, drib
