"""The role phase of `CambadaTeam.act` (`CambadaTeam._assign_roles`) as one compiled call
(issue 17).

`roles_phase` does, over every field and robot, what `CambadaTeam._assign_roles_reference`
does with one Python call per step, by calling the existing row kernels in the same order
on the same arrays (so the float operations, and the results, are the same bit for bit):

1. `SetPlay.update` (`kernels_setplay.setplay_update_rows`; the kickoff line of
   `cycle.Cycle.kickoff_line` made here from the referee's phase);
2. the Striker choice (`CambadaTeam._striker_roles`: `kernels_roles.striker_roles_rows`);
3. the pass protocol's roles (`passing.pass_roles`: `kernels_roles.pass_roles_rows`);
4. at our set pieces Toucher and Replacer (`SetPlay.assign_roles`:
   `kernels_roles.had_role_rows` then `kernels_setplay.assign_rows`);
5. at their set pieces the Barrier (`support.barrier_roles`:
   `kernels_support.barrier_role_rows`; the Barrier spots are the robots' positions on a
   cycle without any set piece of theirs, as there);
6. the Goalie, a live volley's roles (`SetPlay.override_roles`) and the role overrides of
   ``act(view, roles=...)`` (`CambadaTeam._apply_overrides`).

The times to the ball of the Toucher choice are the coordination's where they can be reused
(the analytic predictor under ``implicit+belief``), else `SetPlay.time_model`'s, predicted
here by the analytic model's row kernel (`_toucher_times`). One step stays numpy, between
two calls of the kernel (``stage`` 0, then 1), on the cycles that call a set piece of ours:
the choices made then (`SetPlay._called`, numpy's ``arctan2``); and the Toucher's times are
asked of the caller only for a time model other than the analytic one. Every other cycle
is one call.

The reference is `CambadaTeam._assign_roles_reference` (the Python composition of the
steps above, each with its own numpy reference); tests/test_cambada_fused_roles.py
compares them. Units: m, s, team frame (x towards the goal attacked).
"""

from __future__ import annotations

import numpy as np

from agents.cambada.kernels import _jit
from agents.cambada.kernels_roles import _predict, _put, had_role_rows, pass_roles_rows, striker_roles_rows
from agents.cambada.kernels_setplay import assign_rows, setplay_update_rows
from agents.cambada.kernels_support import barrier_role_rows
from agents.cambada.roles import R
from soccer_env.referee import KICKOFF

NEED_CALL = 1
"""`roles_phase` stopped after stage 0: a set piece of ours was called (`SetPlay._called`)."""
NEED_TIMES = 2
"""`roles_phase` stopped after stage 0: the Toucher choice needs its own times to the ball."""
TIMES_SAME, TIMES_PREDICT, TIMES_GIVEN, TIMES_ASK = range(4)
"""The Toucher choice's times to the ball (`roles_phase` ``times_mode``): the coordination's
``times``; predicted here by the packed analytic model (`prediction.AnalyticTimeToBall.packed`)
into ``sp_times``; given in ``sp_times``; asked of the caller (`NEED_TIMES`)."""

_GOALIE, _STRIKER, _SUPPORTER = R["goalie"], R["striker"], R["supporter"]
_TOUCHER, _REPLACER = R["toucher"], R["replacer"]


@_jit
def _toucher_times(own_sp, mates, mate_yaw, mate_vel, ball, ball_vel, prm, out):
    """`SetPlay.time_model`'s times (`kernels_roles._predict`, row by row as
    `prediction.AnalyticTimeToBall.predict`) of every teammate ``mates`` (B, n, n, 2) m /
    ``mate_yaw`` (B, n, n) rad / ``mate_vel`` (B, n, n, 2) m/s to each robot's ``ball`` /
    ``ball_vel`` (B, n, 2): out (B, n, n) s on the ``own_sp`` (B,) fields (left as they are
    elsewhere)."""
    B, n, k = mate_yaw.shape
    M = 0
    for b in range(B):
        if own_sp[b]:
            M += n * k
    P, Y, V, BL, BV, t = np.empty((M, 2)), np.empty(M), np.empty((M, 2)), np.empty((M, 2)), np.empty((M, 2)), \
        np.empty(M)
    r = 0
    for b in range(B):
        if own_sp[b]:
            for i in range(n):
                for j in range(k):
                    _put(P, Y, V, BL, BV, r, mates[b, i, j, 0], mates[b, i, j, 1], mate_yaw[b, i, j],
                         mate_vel[b, i, j, 0], mate_vel[b, i, j, 1], ball[b, i, 0], ball[b, i, 1], ball_vel[b, i, 0],
                         ball_vel[b, i, 1])
                    r += 1
    _predict(P, Y, V, BL, BV, prm, t)
    r = 0
    for b in range(B):
        if own_sp[b]:
            for i in range(n):
                for j in range(k):
                    out[b, i, j] = t[r]
                    r += 1


@_jit
def roles_phase(stage, phase, ours, own_sp, opp_sp, kickoff_positions, pos, team_ball, team_ball_vel, team_opps,
                inbox, fresh, col_role, col_flag, col_target, mates, mate_ok, mate_yaw, mate_vel, ball, ball_vel,
                times, known, sp_times, times_mode, tprm, field_player, strategy, hysteresis, goalie, prev_role,
                believed, pass_flag, upar, bprm, preference, prev_phase, prev_ours, blocked, block_clock, sp_clock,
                clearing, volley_sp, volley_robot, volley_clock, open_spot, volley_spot, replacer_spot, alone,
                started, overrides, protect_volley, role, incoming, eligible, barrier_spot):
    """`CambadaTeam._assign_roles_reference` followed by `CambadaTeam._apply_overrides`, in
    place (see the module doc).

    Inputs, per field (B) and robot (n): the referee's ``phase`` / ``ours`` (B,), ``own_sp`` /
    ``opp_sp`` (B,) bool (`Cycle`), ``kickoff_positions`` (the rule is in force), ``pos``
    (B, n, 2) m, the team's ball ``team_ball`` / ``team_ball_vel`` (B, 2) m, m/s and
    opponents ``team_opps`` (B, m, 2) m, the radio ``inbox`` (B, n, n, K) (columns
    ``col_role``, ``col_flag``, ``col_target``) and ``fresh`` (B, n, n), the beliefs
    ``mates`` (B, n, n, 2) m, ``mate_ok`` (B, n, n), ``mate_yaw`` (B, n, n) rad, ``mate_vel``
    (B, n, n, 2) m/s and each robot's ``ball`` / ``ball_vel`` (B, n, 2) m, m/s, the
    coordination's ``times`` (B, n, n) s and ``known`` (B, n, n), ``sp_times`` (B, n, n) s the
    Toucher choice's times by ``times_mode`` (`TIMES_SAME` ...; the model ``tprm`` for
    `TIMES_PREDICT`, which fills them on the fields of our set pieces), ``field_player``
    (n,), ``strategy`` (`kernels_roles.STRATEGY_CODE`), ``hysteresis`` s, ``goalie`` its
    index (-1 none), ``prev_role`` (B, n) last cycle's roles, ``pass_flag`` (B, n) the own
    pass flags, ``upar`` (`kernels_setplay.U_*`), ``bprm`` (`kernels_support.packed_params`),
    ``preference`` s (`setplay.TOUCHER_PREFERENCE`), ``overrides`` (B, n) roles replacing
    CAMBADA's (-1 keep; not on a live volley's field with ``protect_volley``).

    State updated in place: ``believed`` (B, n) and the `SetPlay` arrays ``prev_phase`` ...
    ``started``. Outputs: ``role`` (B, n), ``incoming`` (B, n) the teammate passing to each
    robot (-1 none), ``eligible`` (B, n, n) (`CambadaTeam._eligible`), ``barrier_spot``
    (B, n, 2) m.

    Stage 0 runs steps 1-3 and returns (`NEED_CALL` | `NEED_TIMES`, live) when the caller has
    numpy work before steps 4-6, which stage 1 then runs; else it runs them too and returns
    (0, live). ``live``: the number of fields with a live volley after the update."""
    B, n = prev_role.shape
    heard_role = inbox[:, :, :, col_role]
    if stage == 0:
        kickoff = np.empty(B, np.bool_)
        for b in range(B):
            kickoff[b] = kickoff_positions and phase[b] == KICKOFF
        count, live = setplay_update_rows(phase, ours, own_sp, kickoff, prev_role, pos, team_ball, team_ball_vel,
                                          team_opps, upar, prev_phase, prev_ours, blocked, block_clock, sp_clock,
                                          clearing, volley_sp, volley_robot, volley_clock, open_spot, volley_spot,
                                          replacer_spot, alone, started)
        striker_roles_rows(strategy, times, known, field_player, blocked, prev_role, heard_role, fresh, hysteresis,
                           believed, role, eligible)
        pass_roles_rows(pass_flag, inbox, fresh, col_flag, col_target, role, role, incoming)
        need = NEED_CALL if count > 0 else 0
        if times_mode == TIMES_ASK:
            for b in range(B):
                if own_sp[b]:
                    need |= NEED_TIMES
                    break
        if need:
            return need, live
    # 4. Toucher and Replacer at our set pieces.
    any_own = False
    for b in range(B):
        any_own = any_own or own_sp[b]
    if any_own:
        if times_mode == TIMES_PREDICT:
            _toucher_times(own_sp, mates, mate_yaw, mate_vel, ball, ball_vel, tprm, sp_times)
        was_toucher = np.empty((B, n, n), np.bool_)
        had_role_rows(_TOUCHER, prev_role, heard_role, fresh, was_toucher)
        assign_rows(own_sp, mates, replacer_spot, times if times_mode == TIMES_SAME else sp_times, was_toucher,
                    eligible, preference, role, alone, role)
    # 5. The Barrier at theirs.
    any_opp = False
    for b in range(B):
        any_opp = any_opp or opp_sp[b]
    if any_opp:
        barrier_role_rows(team_ball, pos, mates, mate_ok, field_player, opp_sp, role, bprm, role, barrier_spot)
    else:
        for b in range(B):
            for i in range(n):
                barrier_spot[b, i, 0], barrier_spot[b, i, 1] = pos[b, i, 0], pos[b, i, 1]
    # 6. The Goalie, a live volley, the overrides.
    if goalie >= 0:
        for b in range(B):
            role[b, goalie] = _GOALIE
    live = 0
    for b in range(B):
        r = volley_robot[b]
        if r >= 0:
            live += 1
            for i in range(n):
                if role[b, i] == _STRIKER:
                    role[b, i] = _SUPPORTER
            role[b, r] = _REPLACER
    for b in range(B):
        if protect_volley and volley_robot[b] >= 0:
            continue
        for i in range(n):
            if overrides[b, i] >= 0:
                role[b, i] = overrides[b, i]
    return 0, live
