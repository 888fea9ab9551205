"""Compiled (numba) row kernels of the styles' hottest geometry (docs/styles.md, cost).

Each kernel does, row by row, what a short numpy expression in `agents.styles.common`
would do over (B, n, ...) arrays; at a few hundred small numpy calls per control cycle
the per-call overhead, not the arithmetic, was the styles' cost. The callers flatten
their arrays to rows (`rows`) and reshape the results. tests/test_styles.py compares
each kernel with a numpy reference on random inputs.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from agents.cambada.kernels import turn_command

_jit = numba.njit(cache=True, nogil=True)


@_jit
def _segment_clearance(ax, ay, dx, dy, pts, ok, r):
    """Smallest distance from the points pts[r] (K, 2) with ok[r] (K,) to the segment from
    (ax, ay) along (dx, dy); points behind the start count only within 0.5 m of it (inf: none)."""
    L = max(math.sqrt(dx * dx + dy * dy), 1e-9)
    ux, uy = dx / L, dy / L
    best = np.inf
    for k in range(ok.shape[1]):
        if not ok[r, k]:
            continue
        px, py = pts[r, k, 0] - ax, pts[r, k, 1] - ay
        t = px * ux + py * uy
        if t <= -0.5:
            continue
        tc = min(max(t, 0.0), L)
        qx, qy = px - ux * tc, py - uy * tc
        d = math.sqrt(qx * qx + qy * qy)
        if d < best:
            best = d
    return best


@_jit
def clearance_rows(a, b, pts, ok, out):
    """Smallest distance from the points pts (R, K, 2) with ok (R, K) to the segments
    a -> b (R, 2); points behind ``a`` count only within 0.5 m of it (inf: none)."""
    for r in range(ok.shape[0]):
        ax, ay = a[r, 0], a[r, 1]
        out[r] = _segment_clearance(ax, ay, b[r, 0] - ax, b[r, 1] - ay, pts, ok, r)


@_jit
def drive_rows(pos, yaw, target, face, max_speed, brake, v_max, w_max, turn_accel, out):
    """`common.drive` for R robots: pos (R, 2), yaw (R,), target (R, 2), face (R,),
    max_speed (R,) (fraction of v_max), brake (R,) m/s^2; out (R, 3) normalised vx, vy, omega."""
    for r in range(pos.shape[0]):
        tx, ty = target[r, 0] - pos[r, 0], target[r, 1] - pos[r, 1]
        d = math.sqrt(tx * tx + ty * ty)
        speed = min(max_speed[r] * v_max, math.sqrt(2.0 * brake[r] * d)) / v_max
        inv = speed / max(d, 1e-9)
        vx, vy = tx * inv, ty * inv
        c, s = math.cos(yaw[r]), math.sin(yaw[r])
        out[r, 0] = c * vx + s * vy
        out[r, 1] = -s * vx + c * vy
        out[r, 2] = turn_command(face[r], yaw[r], turn_accel, w_max)


@_jit
def reach_rows(mates, ball, ball_vel, samples, decel, speed, react, t_out, point_out):
    """`common.StyleTeam.reach`: mates (F, n, 2), ball and ball_vel (F, 2); samples (T,) s;
    writes t_out (F, n) s and point_out (F, n, 2)."""
    F, n = mates.shape[0], mates.shape[1]
    T = samples.shape[0]
    bp = np.empty((T, 2))
    for f in range(F):
        vx, vy = ball_vel[f, 0], ball_vel[f, 1]
        sp = math.sqrt(vx * vx + vy * vy)
        ux, uy = (vx / sp, vy / sp) if sp > 1e-9 else (0.0, 0.0)
        t_stop = sp / decel
        for k in range(T):
            tt = min(samples[k], t_stop)
            s = sp * tt - 0.5 * decel * tt * tt
            bp[k, 0] = ball[f, 0] + ux * s
            bp[k, 1] = ball[f, 1] + uy * s
        for i in range(n):
            px, py = mates[f, i, 0], mates[f, i, 1]
            first = T - 1
            need_last = 0.0
            for k in range(T):
                dx, dy = bp[k, 0] - px, bp[k, 1] - py
                need = math.sqrt(dx * dx + dy * dy) / speed + react
                if k == 0:
                    d0 = math.sqrt(dx * dx + dy * dy)
                if need <= samples[k]:
                    first = k
                    need_last = need
                    break
                need_last = need
            t = max(need_last, samples[first])
            qx, qy = bp[first, 0], bp[first, 1]
            dx, dy = qx - px, qy - py
            d = math.sqrt(dx * dx + dy * dy)
            towards_x = dx / max(d, 1e-9)
            around = 0.25 * (1.0 - towards_x) if d0 > 0.6 else 0.0
            t_out[f, i] = t + around
            point_out[f, i, 0] = qx
            point_out[f, i, 1] = qy


@_jit
def greedy_rows(mates, free, spots, prefer, credit, who):
    """`common.StyleTeam.greedy`: each spot (F, k, 2) in order to the nearest robot still
    free (F, n) (the robot prefer (F, k) gets ``credit`` m); writes who (F, k) (-1 none)
    and clears ``free`` of the robots given a spot."""
    F, n = free.shape
    k = spots.shape[1]
    for f in range(F):
        for s in range(k):
            best, j = np.inf, -1
            for i in range(n):
                if not free[f, i]:
                    continue
                dx, dy = mates[f, i, 0] - spots[f, s, 0], mates[f, i, 1] - spots[f, s, 1]
                d = math.sqrt(dx * dx + dy * dy)
                if prefer[f, s] == i:
                    d -= credit
                if d < best:
                    best, j = d, i
            who[f, s] = j
            if j >= 0:
                free[f, j] = False


@_jit
def outside_boxes_rows(p, half_length, w, d, out):
    """Points p (R, 2) moved out of both boxes |x| > half_length - d, |y| < w (the penalty
    areas grown by a margin): through the front side or the nearer long side, whichever is
    nearer; out (R, 2)."""
    for r in range(p.shape[0]):
        x, y = p[r, 0], p[r, 1]
        front = half_length - d
        if abs(x) > front and abs(y) < w:
            fx = math.copysign(front, x)
            dx = abs(x - fx)
            ys = w if y > 0.0 else -w
            dy = abs(y - ys)
            if dx <= dy:
                x = fx
            else:
                y = ys
        out[r, 0] = x
        out[r, 1] = y


def rows(x, shape: tuple[int, ...], dtype=np.float64) -> np.ndarray:
    """``x`` (an array or a scalar) as a C-contiguous array of ``shape`` (broadcast only
    when needed: `np.broadcast_to` costs more than these kernels at small sizes)."""
    if isinstance(x, (float, int, bool, np.floating, np.integer, np.bool_)):
        return np.full(shape, x, dtype)
    if x.shape != shape:
        x = np.broadcast_to(x, shape)
    if x.dtype != dtype or not x.flags.c_contiguous:
        x = np.ascontiguousarray(x, dtype)
    return x


__all__ = ["clearance_rows", "drive_rows", "reach_rows", "greedy_rows", "outside_boxes_rows", "rows"]


@_jit
def pass_rows(src, mates, opps, opp_ok, me, field, lo, hi, lane, grow, mark, half_length, pa_depth, pa_half_width,
              ok_out, clear_out, length_out):
    """`common.StyleTeam.pass_valid` for M passers: src (M, 2), mates (M, n, 2), opps
    (M, m, 2), opp_ok (M, m), me (M,), field (n,) bool; writes ok_out, clear_out,
    length_out (M, n)."""
    M, n = mates.shape[0], mates.shape[1]
    m = opps.shape[1]
    for r in range(M):
        ax, ay = src[r, 0], src[r, 1]
        for j in range(n):
            bx, by = mates[r, j, 0], mates[r, j, 1]
            dx, dy = bx - ax, by - ay
            L = math.sqrt(dx * dx + dy * dy)
            Ls = max(L, 1e-9)
            ux, uy = dx / Ls, dy / Ls
            best = np.inf
            marked = np.inf
            for k in range(m):
                if not opp_ok[r, k]:
                    continue
                px, py = opps[r, k, 0] - ax, opps[r, k, 1] - ay
                t = px * ux + py * uy
                if t > -0.5:
                    tc = min(max(t, 0.0), Ls)
                    qx, qy = px - ux * tc, py - uy * tc
                    d = math.sqrt(qx * qx + qy * qy)
                    if d < best:
                        best = d
                ex, ey = opps[r, k, 0] - bx, opps[r, k, 1] - by
                e = math.sqrt(ex * ex + ey * ey)
                if e < marked:
                    marked = e
            in_pa = abs(bx) > half_length - pa_depth and abs(by) < pa_half_width
            ok_out[r, j] = (L > lo and L < hi and best > lane + grow * L and j != me[r] and field[j]
                            and marked > mark and not in_pa)
            clear_out[r, j] = best
            length_out[r, j] = L


@_jit
def shot_rows(src, opps, opp_ok, ys, x_goal, pt_out, clear_out):
    """`common.StyleTeam.shot_choice` for R robots: src (R, 2), opps (R, m, 2), opp_ok
    (R, m), ys (C,) goal-mouth points at x = x_goal; writes pt_out (R, 2) and clear_out (R,)."""
    for r in range(opp_ok.shape[0]):
        ax, ay = src[r, 0], src[r, 1]
        best_s, best_c = -np.inf, 0
        for c in range(ys.shape[0]):
            clear = _segment_clearance(ax, ay, x_goal - ax, ys[c] - ay, opps, opp_ok, r)
            score = clear - 0.05 * abs(ys[c])
            if score > best_s:
                best_s, best_c = score, c
        pt_out[r, 0] = x_goal
        pt_out[r, 1] = ys[best_c]
        clear_out[r] = best_s


@_jit
def keeper_rows(pos, yaw, ball, ball_vel, half_length, depth, width, goal_width, ga_depth, ga_width, lo, hi, v_max,
                w_max, turn_accel, target_out, vel_out):
    """`common.StyleTeam.keeper_command`'s positioning for B keepers: pos, ball, ball_vel
    (B, 2), yaw (B,). The target: where the line from the goal centre to the ball crosses
    the ellipse of semi-axes depth, width round the goal centre, or where a ball rolling
    at the goal crosses the ellipse's front line (or the nearest point of its path in the
    goal area when that is nearer); writes target_out (B, 2) and vel_out (B, 3), the
    command there (`drive_rows` at 6 m/s^2, facing the ball) kept in the box [lo, hi]
    (`keep_in_rows`)."""
    gx = -half_length
    speed = np.ones(1)
    brake = np.full(1, 6.0)
    face = np.empty(1)
    tgt = np.empty((1, 2))
    one = np.empty((1, 3))
    for b in range(pos.shape[0]):
        rx, ry = ball[b, 0] - gx, ball[b, 1]
        ang = math.atan2(ry, max(rx, 1e-3))
        ang = min(max(ang, -1.35), 1.35)
        c, s = math.cos(ang), math.sin(ang)
        rr = 1.0 / math.sqrt((c / depth) ** 2 + (s / width) ** 2)  # the ellipse along the ray to the ball
        tx, ty = gx + rr * c, rr * s
        vx, vy = ball_vel[b, 0], ball_vel[b, 1]
        line_x = gx + depth
        vxn = min(vx, -1e-3)
        t_line = (line_x - ball[b, 0]) / vxn
        y_line = ball[b, 1] + vy * t_line
        y_goal = ball[b, 1] + vy * (gx - ball[b, 0]) / vxn
        if vx < -0.5 and t_line > 0 and abs(y_goal) < goal_width / 2 + 0.4:
            cx = line_x
            cy = min(max(y_line, -goal_width / 2 - 0.1), goal_width / 2 + 0.1)
            sp = math.sqrt(vx * vx + vy * vy)
            ux, uy = vx / max(sp, 1e-9), vy / max(sp, 1e-9)
            along = max((pos[b, 0] - ball[b, 0]) * ux + (pos[b, 1] - ball[b, 1]) * uy, 0.0)
            nx = min(max(ball[b, 0] + ux * along, gx + 0.15), gx + ga_depth + 0.4)
            ny = min(max(ball[b, 1] + uy * along, -ga_width / 2), ga_width / 2)
            dn = math.hypot(nx - pos[b, 0], ny - pos[b, 1])
            dc = math.hypot(cx - pos[b, 0], cy - pos[b, 1])
            if dn < dc:
                tx, ty = nx, ny
            else:
                tx, ty = cx, cy
        target_out[b, 0] = tx
        target_out[b, 1] = ty
        tgt[0, 0], tgt[0, 1] = tx, ty
        face[0] = math.atan2(ball[b, 1] - pos[b, 1], ball[b, 0] - pos[b, 0])
        drive_rows(pos[b:b + 1], yaw[b:b + 1], tgt, face, speed, brake, v_max, w_max, turn_accel, one)
        keep_in_rows(pos[b:b + 1], yaw[b:b + 1], one, lo, hi, v_max, vel_out[b:b + 1])


@_jit
def keep_in_rows(pos, yaw, vel, lo, hi, v_max, out):
    """`common.StyleTeam._keep_in`: the command vel (B, 3) of robots at pos (B, 2) heading
    yaw (B,) with no part out of the box [lo, hi] (2,) near its sides (braking at 3 m/s^2);
    a robot outside heads back at 0.3; writes out (B, 3)."""
    for b in range(pos.shape[0]):
        c, s = math.cos(yaw[b]), math.sin(yaw[b])
        w0 = c * vel[b, 0] - s * vel[b, 1]
        w1 = s * vel[b, 0] + c * vel[b, 1]
        for axis in range(2):
            w = w0 if axis == 0 else w1
            room_hi = hi[axis] - pos[b, axis]
            room_lo = pos[b, axis] - lo[axis]
            cap_hi = math.sqrt(6.0 * max(room_hi, 0.0)) / v_max
            cap_lo = math.sqrt(6.0 * max(room_lo, 0.0)) / v_max
            w = min(max(w, -cap_lo), cap_hi)
            if room_hi < 0:
                w = -0.3
            elif room_lo < 0:
                w = 0.3
            if axis == 0:
                w0 = w
            else:
                w1 = w
        out[b, 0] = c * w0 + s * w1
        out[b, 1] = -s * w0 + c * w1
        out[b, 2] = vel[b, 2]


@_jit
def keeper_spots_rows(ball, k, half_length, half_width, pa_depth, pa_half_width, share, gap, ahead, wide, margin,
                      spots):
    """`keeper.KeeperTeam.assign`'s spots for k field players, F rows: ball (F, 2); writes
    spots (F, k, 2): the sweeper's (on the line from our goal centre to the ball, ``share``
    of the way, at least ``gap`` behind the ball, outside our penalty area), then up to
    three supporters' ``ahead`` m ahead of the ball: ``wide`` m towards the middle, to the
    other side, and 2.5 m further up the middle (the line shifted in near a side line; out
    of the penalty areas grown by ``margin``)."""
    hl, hw = half_length, half_width
    lim = hw - 1.0
    for f in range(ball.shape[0]):
        bx, by = ball[f, 0], ball[f, 1]
        spots[f, 0, 0] = max(min(-hl + (bx + hl) * share, bx - gap), -hl + pa_depth + 0.6)
        spots[f, 0, 1] = min(max(by * share, -pa_half_width), pa_half_width)
        if k < 2:
            continue
        x = min(max(bx + ahead, -hl + 4.0), hl - 1.0)
        side = -1.0 if by >= 0 else 1.0
        y1, y2 = by + side * wide, by - side * wide
        shift = max(max(y1, y2) - lim, 0.0) - max(-lim - min(y1, y2), 0.0)
        for s in range(1, k):
            if s == 1:
                sx, sy = x, y1 - shift
            elif s == 2:
                sx, sy = x, y2 - shift
            else:
                sx, sy = min(x + 2.5, hl - 1.0), by + side * 0.3 * wide - shift
            sy = min(max(sy, -hw + 1.0), hw - 1.0)
            # Out of the penalty areas (as `outside_boxes_rows`).
            front = hl - pa_depth - margin
            w = pa_half_width + margin
            if abs(sx) > front and abs(sy) < w:
                fx = math.copysign(front, sx)
                ys = w if sy > 0.0 else -w
                if abs(sx - fx) <= abs(sy - ys):
                    sx = fx
                else:
                    sy = ys
            spots[f, s, 0] = sx
            spots[f, s, 1] = sy
