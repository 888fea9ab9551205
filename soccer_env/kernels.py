"""Compiled (numba) loops for the per-step hot path, over fields and robots.

Every step of every field runs these, so they are written once as explicit loops and
compiled: numpy's per-call overhead (about 1 us per operation) would otherwise dominate a
single field. Everything that runs only on events (kicks, restarts, placements) stays
numpy code in the modules that own it. Units and frames as in `soccer_env.physics`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

_jit = numba.njit(cache=True, nogil=True, fastmath=False)


@_jit
def drive(command, yaw, held, target, ctrl, vmax, wmax, amax, ball_vmax, ball_wmax, ball_amax, accel, dt):
    """Turn robot-frame velocity commands into the wheel actuators' velocity targets.

    Args:
        command: (B, N, 3) vx, vy (robot frame, m/s), omega (rad/s).
        yaw: (B, N) headings, rad.
        held: (B, N) bool, robot holds the ball (the ``ball_*`` limits apply).
        target: (B, N, 3) velocity target (world frame), updated in place.
        ctrl: (B, 3N) actuator controls, written.
        vmax, wmax, amax: speed (m/s), turn-rate (rad/s) and turn-acceleration (rad/s^2) limits.
        accel: linear acceleration limit, m/s^2 (norm).
        dt: control period, s.
    """
    B, N = yaw.shape
    dv_max = accel * dt
    for b in range(B):
        for k in range(N):
            if held[b, k]:
                v_lim, w_lim, a_lim = ball_vmax, ball_wmax, ball_amax * dt
            else:
                v_lim, w_lim, a_lim = vmax, wmax, amax * dt
            cx, cy, w = command[b, k, 0], command[b, k, 1], command[b, k, 2]
            speed = math.sqrt(cx * cx + cy * cy)
            if speed > v_lim:
                cx *= v_lim / speed
                cy *= v_lim / speed
            w = min(max(w, -w_lim), w_lim)
            w_old = target[b, k, 2]
            w = w_old + min(max(w - w_old, -a_lim), a_lim)
            mid = yaw[b, k] + 0.5 * w * dt  # heading half-way through the period
            c, s = math.cos(mid), math.sin(mid)
            dvx = c * cx - s * cy - target[b, k, 0]
            dvy = s * cx + c * cy - target[b, k, 1]
            dv = math.sqrt(dvx * dvx + dvy * dvy)
            if dv > dv_max:
                dvx *= dv_max / dv
                dvy *= dv_max / dv
            target[b, k, 0] += dvx
            target[b, k, 1] += dvy
            target[b, k, 2] = w
            ctrl[b, 3 * k] = target[b, k, 0]
            ctrl[b, 3 * k + 1] = target[b, k, 1]
            ctrl[b, 3 * k + 2] = w


@_jit
def ball_geometry(pose, ball, grab_distance, tan_grab, grab_height, cos_out, sin_out, fwd, side, dist, zone):
    """The ball relative to every robot; writes the (B, N) outputs in place.

    Returns the number of (field, robot) pairs with the ball within ``2 * grab_distance``
    (0: kicker and dribbler have nothing to do this step).
    """
    B, N = dist.shape
    near = 0
    for b in range(B):
        bx, by, bz = ball[b, 0], ball[b, 1], ball[b, 2]
        for k in range(N):
            c, s = math.cos(pose[b, k, 2]), math.sin(pose[b, k, 2])
            rx, ry = bx - pose[b, k, 0], by - pose[b, k, 1]
            f, l_ = c * rx + s * ry, c * ry - s * rx
            d = math.sqrt(rx * rx + ry * ry)
            cos_out[b, k], sin_out[b, k], fwd[b, k], side[b, k], dist[b, k] = c, s, f, l_, d
            zone[b, k] = f > 0 and d <= grab_distance and abs(l_) <= f * tan_grab and bz <= grab_height
            if d <= 2 * grab_distance:
                near += 1
    return near


@_jit
def hold_update(held, dribble, kicked, in_zone, fwd, side, mouth_distance, hold_break_distance, out):
    """The dribbler's holds after this step's kicks (`physics.Physics.control`), all (B, N):
    ``held`` who holds the ball, ``dribble`` dribbler on, ``kicked`` who kicks now, and the
    ball geometry ``in_zone`` and ``fwd`` / ``side`` m in the robot frame. A hold
    stays while the dribbler is on, the robot does not kick and the ball is within
    ``hold_break_distance`` of the mouth (``mouth_distance`` ahead); with the ball in the
    zones of two robots with dribblers on (a ball fight) nobody holds it; a field without a
    hold and without a fight gives it to the robot with its dribbler on and the ball in its
    zone (there is at most one: two would be a fight). Writes ``out`` (B, N) and returns
    whether it differs from ``held``."""
    B, N = held.shape
    changed = False
    for b in range(B):
        fighters = 0
        for k in range(N):
            if in_zone[b, k] and dribble[b, k] and not kicked[b, k]:
                fighters += 1
        fight = fighters >= 2
        kept = False
        for k in range(N):
            keep = held[b, k] and dribble[b, k] and not kicked[b, k] and not fight and \
                math.hypot(fwd[b, k] - mouth_distance, side[b, k]) < hold_break_distance
            out[b, k] = keep
            kept = kept or keep
        if not kept and not fight:
            for k in range(N):
                if in_zone[b, k] and dribble[b, k] and not kicked[b, k]:
                    out[b, k] = True
        for k in range(N):
            if out[b, k] != held[b, k]:
                changed = True
    return changed


@_jit
def fill_source(pose, vel, holding, kick_timer, ball, ball_vel, cos_, sin_, fwd, side, dist, zone, robots, ball_out,
                rel):
    """Copy the per-robot and ball quantities into the observation source views.

    robots: (B, N, 10) x, y, yaw, vx, vy, omega, cos, sin, holding, kick_ready;
    ball_out: (B, 6) ball position and velocity; rel: (B, N, 4) fwd, left, dist, in_zone.
    """
    B, N = dist.shape
    for b in range(B):
        for j in range(3):
            ball_out[b, j] = ball[b, j]
            ball_out[b, 3 + j] = ball_vel[b, j]
        for k in range(N):
            for j in range(3):
                robots[b, k, j] = pose[b, k, j]
                robots[b, k, 3 + j] = vel[b, k, j]
            robots[b, k, 6] = cos_[b, k]
            robots[b, k, 7] = sin_[b, k]
            robots[b, k, 8] = 1.0 if holding[b, k] else 0.0
            robots[b, k, 9] = 1.0 if kick_timer[b, k] <= 0 else 0.0
            rel[b, k, 0] = fwd[b, k]
            rel[b, k, 1] = side[b, k]
            rel[b, k, 2] = dist[b, k]
            rel[b, k, 3] = 1.0 if zone[b, k] else 0.0


@_jit
def clip_rows(src, low, high):
    """Clip every row of ``src`` (B, S) to [low, high] (S,) in place."""
    B, S = src.shape
    for b in range(B):
        for j in range(S):
            v = src[b, j]
            if v < low[j]:
                src[b, j] = low[j]
            elif v > high[j]:
                src[b, j] = high[j]


@_jit
def decode(actions, max_speed, max_turn_rate, command, kick, lob, dribble):
    """Clip normalised motion actions (B, N, 6) to [-1, 1] and write the physical commands:
    command (B, N, 3) m/s, m/s, rad/s; kick power (B, N) in [0, 1]; lob, dribble (B, N) bool."""
    B, N = kick.shape
    for b in range(B):
        for k in range(N):
            a0 = min(max(actions[b, k, 0], -1.0), 1.0)
            a1 = min(max(actions[b, k, 1], -1.0), 1.0)
            a2 = min(max(actions[b, k, 2], -1.0), 1.0)
            command[b, k, 0] = a0 * max_speed
            command[b, k, 1] = a1 * max_speed
            command[b, k, 2] = a2 * max_turn_rate
            kick[b, k] = min(max(actions[b, k, 3], 0.0), 1.0)
            lob[b, k] = actions[b, k, 4] > 0
            dribble[b, k] = actions[b, k, 5] > 0


@_jit
def referee_scan(dist, ball, touching, new, restart_clock, phase, restart_spot, stuck_anchor, stuck_clock,
                 guarded, dt, touch_distance, touch_height, in_play_distance, setpiece_time, half_length, half_width,
                 ball_radius, stuck_radius, stuck_time, play_phase, dropped_phase):
    """Find which rules need work this step (no decision is taken).

    Updates ``touching`` (B, N) and writes ``new`` (touch began this step); moves the stuck
    anchor and clock. Returns counts over fields: [new touches, set pieces now in play,
    set pieces over time, balls out, stuck balls, guarded set pieces].
    """
    B, N = dist.shape
    counts = np.zeros(6, dtype=np.int64)
    for b in range(B):
        bx, by, bz = ball[b, 0], ball[b, 1], ball[b, 2]
        for k in range(N):
            t = dist[b, k] < touch_distance and bz < touch_height
            new[b, k] = t and not touching[b, k]
            touching[b, k] = t
            if new[b, k]:
                counts[0] += 1
        ph = phase[b]
        if ph != play_phase:
            dx, dy = bx - restart_spot[b, 0], by - restart_spot[b, 1]
            if dx * dx + dy * dy > in_play_distance * in_play_distance:
                counts[1] += 1
            if restart_clock[b] > setpiece_time and ph != dropped_phase:
                counts[2] += 1
        if abs(bx) > half_length + ball_radius or abs(by) > half_width + ball_radius:
            counts[3] += 1
        dx, dy = bx - stuck_anchor[b, 0], by - stuck_anchor[b, 1]
        if dx * dx + dy * dy > stuck_radius * stuck_radius:
            stuck_anchor[b, 0], stuck_anchor[b, 1] = bx, by
            stuck_clock[b] = 0.0
        else:
            stuck_clock[b] += dt
        if stuck_clock[b] > stuck_time and (ph == play_phase or ph == dropped_phase):
            counts[4] += 1
        if guarded[ph]:
            counts[5] += 1
    return counts


#: Calls of `rules_scan` (``call`` values).
CALL_NONE, CALL_DRIBBLE, CALL_CARRY, CALL_GOAL_AREA, CALL_PENALTY_AREA, CALL_KICKOFF = range(6)


@_jit
def rules_scan(pose, ball, touching, new, phase, sign, keeper, restart_spot, taker, taker_cont, carry_anchor, carried,
               ga_clock, pa_clock, call, offender, dt, half_length, ga_depth, ga_half_width, pa_depth, pa_half_width,
               dribble_limit, carry_distance, area_rules, max_defenders, max_attackers, pa_time, grace, kickoff_check,
               play_phase, kickoff_phase):
    """The per-step MSL rules of `soccer_env.referee` that watch robots (docs/rules.md):
    dribble distance, the set-piece taker's continuous touch, goal and penalty areas,
    kickoff positions. Runs after `referee_scan` (``touching``/``new`` of this step).

    Updates ``carry_anchor`` (B, N, 2: where each robot's current contact began), ``carried``
    (B, N: straight-line distance its centre moved since, m; 0 without contact), the area
    clocks ``ga_clock``/``pa_clock`` (B, N: seconds continuously in a goal area it may not
    enter / in a restricted penalty area; counted in play only) and ``taker_cont`` (B,).
    Writes ``call`` (B,: a CALL_* code, the first infraction found) and ``offender`` (B,
    robot index). ``sign`` (N,): +1 blue, -1 yellow (team-frame x = sign * x, own goal at
    -half_length); ``keeper`` (N,) bool. Returns the number of fields with a call.
    """
    B, N = touching.shape
    calls = 0
    count = np.zeros(4, dtype=np.int64)  # per penalty-area group (below), reset per field
    late = np.full(4, -1, dtype=np.int64)
    for b in range(B):
        call[b] = CALL_NONE
        offender[b] = -1
        ph = phase[b]
        live = ph == play_phase
        bx, by = ball[b, 0], ball[b, 1]
        for k in range(N):
            x, y = pose[b, k, 0], pose[b, k, 1]
            if new[b, k]:
                carry_anchor[b, k, 0], carry_anchor[b, k, 1] = x, y
            if touching[b, k]:
                dx, dy = x - carry_anchor[b, k, 0], y - carry_anchor[b, k, 1]
                carried[b, k] = math.sqrt(dx * dx + dy * dy)
            else:
                carried[b, k] = 0.0
            if live and dribble_limit > 0.0 and carried[b, k] > dribble_limit and call[b] == CALL_NONE:
                call[b], offender[b] = CALL_DRIBBLE, k
        t = taker[b]
        if taker_cont[b]:
            if t < 0 or not touching[b, t] or not live:
                taker_cont[b] = False
            else:
                dx, dy = bx - restart_spot[b, 0], by - restart_spot[b, 1]
                if dx * dx + dy * dy > carry_distance * carry_distance and call[b] == CALL_NONE:
                    call[b], offender[b] = CALL_CARRY, t
        if area_rules:
            # Penalty-area groups: 2 * team + 0 (team 0 blue, 1 yellow) its field robots in its own
            # penalty area, 2 * team + 1 its robots in the opponents'; per group the count and
            # the latest entrant (smallest clock).
            count[:] = 0
            late[:] = -1
            for k in range(N):
                u, y = sign[k] * pose[b, k, 0], pose[b, k, 1]
                in_own_ga = u < -half_length + ga_depth and abs(y) < ga_half_width
                in_opp_ga = u > half_length - ga_depth and abs(y) < ga_half_width
                in_own_pa = u < -half_length + pa_depth and abs(y) < pa_half_width and not keeper[k]
                in_opp_pa = u > half_length - pa_depth and abs(y) < pa_half_width
                if live and ((in_own_ga and not keeper[k]) or in_opp_ga):
                    ga_clock[b, k] += dt
                else:
                    ga_clock[b, k] = 0.0
                if live and (in_own_pa or in_opp_pa):
                    pa_clock[b, k] += dt
                else:
                    pa_clock[b, k] = 0.0
                if not live:
                    continue
                if ga_clock[b, k] > grace and call[b] == CALL_NONE:
                    call[b], offender[b] = CALL_GOAL_AREA, k
                if pa_clock[b, k] > pa_time and call[b] == CALL_NONE:
                    call[b], offender[b] = CALL_PENALTY_AREA, k
                team = 0 if sign[k] > 0 else 1
                for g, inside in ((2 * team, in_own_pa), (2 * team + 1, in_opp_pa)):
                    if inside:
                        count[g] += 1
                        if late[g] < 0 or pa_clock[b, k] < pa_clock[b, late[g]]:
                            late[g] = k
            if call[b] == CALL_NONE and live:
                for g in range(4):
                    limit = max_defenders if g % 2 == 0 else max_attackers
                    if count[g] > limit and pa_clock[b, late[g]] > grace:
                        call[b], offender[b] = CALL_PENALTY_AREA, late[g]
                        break
        if kickoff_check and ph == kickoff_phase and call[b] == CALL_NONE:
            for k in range(N):
                # The taker pushing the ball off the spot is not called (its contact carries it over).
                if sign[k] * pose[b, k, 0] > 0.0 and not touching[b, k]:
                    call[b], offender[b] = CALL_KICKOFF, k
                    break
        if call[b] != CALL_NONE:
            calls += 1
    return calls


@_jit
def sense(pose, rvel, ball, bvel, robots, n, sign, yaw_off, cos_half, all_round, max_range, occlusion, radius, noise,
          std_base, std_per_m, noisy, rows, dt, seen, age, mem_pos, mem_vel, mem_yaw):
    """Perceive the ball and all robots from each of a team's robots and update the memory
    (`soccer_env.partial.TeamSenses`), in the team's frame.

    Objects: 0 the ball, 1 + r the robot ``robots[r]`` (the team's n robots first, then
    the opponents). Robot i of field b sees object j when its bearing is within the half
    field of view (``ahead >= cos_half[b] * distance``, or ``all_round[b]``), ``distance <=
    max_range[b]``, and, with ``occlusion``, no other robot's disc of radius ``radius`` (m)
    lies on the segment between them (the observer's and the object's own discs never
    occlude). Object ``1 + i`` is robot i itself: always seen, exactly.

    Args:
        pose, rvel: (B, N, 3) world x, y, yaw and vx, vy, omega. ball, bvel: (B, 3) world.
        robots: (n + m,) robot indices. sign: +1 blue, -1 yellow (team frame = sign * world
            for positions and velocities); yaw_off: 0 or pi added to headings.
        cos_half, all_round, max_range: (B,) per-field vision.
        noise: (B, n, k, 2) standard normals, read when ``noisy``; std_base, std_per_m (B,).
        rows: field indices to update. dt: age growth of unseen objects, s; with dt < 0
            the fields start an episode (unseen objects get age inf and zeros).
        seen, age, mem_pos, mem_vel, mem_yaw: (B, n, k[, 2]) memory, updated in place.
    """
    k = robots.shape[0] + 1
    r2 = radius * radius
    same2 = 1e-18
    tx = np.empty(k)
    ty = np.empty(k)
    tvx = np.empty(k)
    tvy = np.empty(k)
    tyaw = np.empty(k)
    for b in rows:
        tx[0] = sign * ball[b, 0]
        ty[0] = sign * ball[b, 1]
        tvx[0] = sign * bvel[b, 0]
        tvy[0] = sign * bvel[b, 1]
        tyaw[0] = 0.0
        for r in range(k - 1):
            g = robots[r]
            tx[1 + r] = sign * pose[b, g, 0]
            ty[1 + r] = sign * pose[b, g, 1]
            tvx[1 + r] = sign * rvel[b, g, 0]
            tvy[1 + r] = sign * rvel[b, g, 1]
            tyaw[1 + r] = pose[b, g, 2] + yaw_off
        for i in range(n):
            px = tx[1 + i]
            py = ty[1 + i]
            c = math.cos(tyaw[1 + i])
            s = math.sin(tyaw[1 + i])
            for j in range(k):
                qx = tx[j]
                qy = ty[j]
                rx = qx - px
                ry = qy - py
                d = math.sqrt(rx * rx + ry * ry)
                if j == 1 + i:
                    ok = True
                else:
                    ok = d <= max_range[b] and (all_round[b] or rx * c + ry * s >= cos_half[b] * d)
                    if ok and occlusion:
                        inv = 1.0 / max(d, 1e-12)
                        ux = rx * inv
                        uy = ry * inv
                        for o in range(1, k):
                            ox = tx[o] - px
                            oy = ty[o] - py
                            o2 = ox * ox + oy * oy
                            if o2 < same2:
                                continue
                            wx = tx[o] - qx
                            wy = ty[o] - qy
                            if wx * wx + wy * wy < same2:
                                continue
                            along = ux * ox + uy * oy
                            if along > 0.0 and along < d and o2 - along * along < r2:
                                ok = False
                                break
                seen[b, i, j] = ok
                if ok:
                    mx = qx
                    my = qy
                    if noisy and j != 1 + i:
                        sd = std_base[b] + std_per_m[b] * d
                        mx += noise[b, i, j, 0] * sd
                        my += noise[b, i, j, 1] * sd
                    age[b, i, j] = 0.0
                    mem_pos[b, i, j, 0] = mx
                    mem_pos[b, i, j, 1] = my
                    mem_vel[b, i, j, 0] = tvx[j]
                    mem_vel[b, i, j, 1] = tvy[j]
                    mem_yaw[b, i, j] = tyaw[j]
                elif dt < 0.0:
                    age[b, i, j] = np.inf
                    mem_pos[b, i, j, 0] = 0.0
                    mem_pos[b, i, j, 1] = 0.0
                    mem_vel[b, i, j, 0] = 0.0
                    mem_vel[b, i, j, 1] = 0.0
                    mem_yaw[b, i, j] = 0.0
                else:
                    age[b, i, j] += dt


@_jit
def sensed_observation(X, held, obj, seen, last, mem_pos, ball_cols, blocks, slot_obj, self_cols, rel_cols, low, high,
                       age, age_objs, age_cap, out):
    """Observations as perceived (`soccer_env.partial.TeamSenses.observe`).

    Per field b and robot i: a held column (``held[i, d]``: a column of object
    ``obj[i, d]``) of an object not seen now keeps ``last``; the ball's and every robot
    block's x, y are the perceived ones (``mem_pos``); held columns are clipped to
    [low, high] and remembered in ``last``; the ball relative to the robot (``rel_cols``:
    fwd, left, dist) is recomputed from its own pose (``self_cols``: x, y, cos, sin) where
    the ball position differs from the true one at float32 precision; everything is clipped; then the ages
    ``min(age[b, i, age_objs[i, a]], age_cap)`` follow in ``out[b, i, D + a]`` (none when
    ``age_objs`` has no columns).

    Args:
        X: (B, n, D) true observations. held: (n, D) bool; obj: (n, D) int. seen: (B, n, k).
        last: (B, n, D) memory, updated. mem_pos: (B, n, k, 2). ball_cols: (2,) x, y columns.
        blocks: (R, 2) x, y columns of the robot blocks; slot_obj: (n, R) their objects.
        out: (B, n, >= D + A) float32, written.
    """
    B, n, D = X.shape
    R = blocks.shape[0]
    A = age_objs.shape[1]
    row = np.empty(D)
    bx, by = ball_cols[0], ball_cols[1]
    for b in range(B):
        for i in range(n):
            for d in range(D):
                v = X[b, i, d]
                if held[i, d] and not seen[b, i, obj[i, d]]:
                    v = last[b, i, d]
                row[d] = v
            row[bx] = mem_pos[b, i, 0, 0]
            row[by] = mem_pos[b, i, 0, 1]
            for s in range(R):
                o = slot_obj[i, s]
                row[blocks[s, 0]] = mem_pos[b, i, o, 0]
                row[blocks[s, 1]] = mem_pos[b, i, o, 1]
            for d in range(D):
                if held[i, d]:
                    row[d] = min(max(row[d], low[d]), high[d])
                    last[b, i, d] = row[d]
            # X holds float32 values: a perceived ball equal to the true one up to float32
            # rounding keeps the env's own relative columns (bit for bit the full-information ones).
            if np.float32(row[bx]) != np.float32(X[b, i, bx]) or np.float32(row[by]) != np.float32(X[b, i, by]):
                dx = row[bx] - X[b, i, self_cols[0]]
                dy = row[by] - X[b, i, self_cols[1]]
                c = X[b, i, self_cols[2]]
                s_ = X[b, i, self_cols[3]]
                row[rel_cols[0]] = c * dx + s_ * dy
                row[rel_cols[1]] = -s_ * dx + c * dy
                row[rel_cols[2]] = math.sqrt(dx * dx + dy * dy)
            for d in range(D):
                out[b, i, d] = min(max(row[d], low[d]), high[d])
            for a in range(A):
                out[b, i, D + a] = min(age[b, i, age_objs[i, a]], age_cap)


@_jit
def team_truth(pose, vel, ball, ball_vel, first, opp_first, sign, turn, pos_out, yaw_out, vel_out, vel2_out,
               opp_pos_out, opp_yaw_out, ball_pos_out, ball_vel_out):
    """A team's true state in its attacking frame, all at once (`SoccerVectorEnv._truth`,
    the same float operations): pose / vel (B, N, 3) world x, y, yaw / vx, vy, omega of every
    robot, ball / ball_vel (B, 3) world; the team's n robots from index ``first``, the m
    opponents from ``opp_first``; ``sign`` +1 (blue) or -1 (yellow) mirrors x and y, and
    ``turn`` adds pi to the headings (yellow; none added for blue). Writes pos_out (B, n, 2),
    yaw_out (B, n), vel_out (B, n, 3), vel2_out (B, n, 2) (its planar part, contiguous),
    opp_pos_out (B, m, 2), opp_yaw_out (B, m), ball_pos_out / ball_vel_out (B, 3) (z kept)."""
    B, n, m = pos_out.shape[0], pos_out.shape[1], opp_pos_out.shape[1]
    for b in range(B):
        for i in range(n):
            r = first + i
            pos_out[b, i, 0], pos_out[b, i, 1] = sign * pose[b, r, 0], sign * pose[b, r, 1]
            yaw_out[b, i] = pose[b, r, 2] + math.pi if turn else pose[b, r, 2]
            vx, vy = vel[b, r, 0] * sign, vel[b, r, 1] * sign
            vel_out[b, i, 0], vel_out[b, i, 1], vel_out[b, i, 2] = vx, vy, vel[b, r, 2] * 1.0
            vel2_out[b, i, 0], vel2_out[b, i, 1] = vx, vy
        for j in range(m):
            r = opp_first + j
            opp_pos_out[b, j, 0], opp_pos_out[b, j, 1] = sign * pose[b, r, 0], sign * pose[b, r, 1]
            opp_yaw_out[b, j] = pose[b, r, 2] + math.pi if turn else pose[b, r, 2]
        for a in range(2):
            ball_pos_out[b, a] = ball[b, a] * sign
            ball_vel_out[b, a] = ball_vel[b, a] * sign
        ball_pos_out[b, 2] = ball[b, 2] * 1.0
        ball_vel_out[b, 2] = ball_vel[b, 2] * 1.0


@_jit
def team_restart(phase, restart_team, t, out):
    """`TeamView.restart_ours` of team ``t`` into out (B,) int: 1 where it takes the restart
    in force, -1 where the other team does, 0 in play or without one (phase (B,) int, 0 =
    play; restart_team (B,) int, -1 = none)."""
    for b in range(phase.shape[0]):
        out[b] = (1 if restart_team[b] == t else -1) if phase[b] != 0 and restart_team[b] >= 0 else 0


@_jit
def team_touch(last_touch, first, n, out):
    """`TeamView.last_touch` into out (B,) int: the team's robot (0..n-1) that touched the
    ball last, -1 if none or an opponent (last_touch (B,) global robot index, -1 = none;
    the team's robots are ``first`` .. ``first`` + n - 1)."""
    for b in range(last_touch.shape[0]):
        lt = last_touch[b]
        out[b] = lt - first if first <= lt < first + n else -1
