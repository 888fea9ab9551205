"""The fused role phase (`CambadaTeam._assign_roles`, one compiled call:
agents/cambada/kernels_rolephase.py) against its reference, bit for bit: the composed path
`CambadaTeam._assign_roles_reference` (one compiled call per step) and that path's numpy
references (``numpy=True``), with the role overrides of ``act(view, roles=...)``
(`CambadaTeam._apply_overrides`). Compared are the roles, ``_incoming``,
``_barrier_spot``, the believed-fastest teammates and the whole `SetPlay` state, on random
inputs carried over several cycles and on every call of short games (MSL rules; partial
perception with a lossy radio; each coordination strategy; a live volley)."""

import copy
import types

import numpy as np
import pytest

import soccer_env
from agents.cambada import CambadaParams, CambadaTeam
from agents.cambada import team as team_module
from agents.cambada.prediction import AnalyticTimeToBall
from agents.cambada.roles import R
from agents.cambada.setplay import SetPlay
from agents.cambada.worldmodel import MSG, MSG_SIZE
from soccer_env.config import RulesSpec
from soccer_env.field import FieldSpec
from soccer_env.referee import CORNER, FREE_KICK, GOAL_KICK, KICKOFF, PLAY, THROW_IN
from tests.conftest import random_set_piece_view, same

STATE = ("prev_phase", "prev_ours", "blocked", "block_clock", "sp_clock", "open_spot", "clearing", "volley_sp",
         "volley_spot", "volley_robot", "volley_clock", "replacer_spot", "alone", "_started", "_live_any")
SENSING = {"sensing": {"fov": 120.0, "noise_base": 0.05, "occlusion": True},
           "radio": {"quality": 0.6, "latency": 0.08}}


def _equal(a, b, exact: bool) -> None:
    """``same``, or with ``exact`` False (the numpy references' own dtypes for ints) equal values."""
    if exact:
        same(a, b)
    else:
        a, b = np.asarray(a), np.asarray(b)
        assert a.shape == b.shape and (a.dtype == b.dtype or a.dtype.kind in "iub" and b.dtype.kind in "iub")
        assert np.array_equal(a, b)


def _copy_for_reference(team: CambadaTeam) -> CambadaTeam:
    """A copy of ``team`` sharing everything the role phase only reads (the time model
    too); what it writes (the set-play state, the believed-fastest teammates) its own."""
    other = copy.copy(team)
    model = team.setplay.time_model  # kept: whether the Toucher choice reuses the times depends on it
    other.setplay = copy.deepcopy(team.setplay, {id(model): model})
    other._believed = team._believed.copy()
    return other


def _compare(team: CambadaTeam, ref: CambadaTeam, role, ref_role, exact: bool = True) -> None:
    same(role, ref_role) if exact else _equal(role, ref_role, False)
    _equal(team._incoming, ref._incoming, exact)
    same(team._barrier_spot, ref._barrier_spot)
    _equal(team._believed, ref._believed, exact)
    for name in STATE:
        if name == "_started" and not exact:  # the compiled path's own
            continue
        a, b = getattr(team.setplay, name), getattr(ref.setplay, name)
        if name in ("prev_phase", "prev_ours") and not exact:  # the numpy reference keeps the view's copies
            assert np.array_equal(a, b)
        else:
            _equal(a, b, exact)


def _checked(monkeypatch, numpy_too: bool = False) -> dict[str, int]:
    """Wrap `CambadaTeam._assign_roles` with the comparison against its references (run
    first on copies); returns the counts of the paths taken (filled while playing)."""
    calls: dict[str, int] = {}
    fused, kernel = CambadaTeam._assign_roles, team_module.roles_phase

    def count(name, k=1):
        calls[name] = calls.get(name, 0) + int(k)

    def roles_phase_counted(stage, *args):
        out = kernel(stage, *args)
        count(f"stage{stage}")
        count("need_call", out[0] & 1 > 0)
        count("need_times", out[0] & 2 > 0)
        return out

    def assign_checked(self, c, times, known, roles=None):
        refs = [(_copy_for_reference(self), False)] + ([(_copy_for_reference(self), True)] if numpy_too else [])
        expect = []
        for other, numpy in refs:
            role = other._assign_roles_reference(c, times, known, numpy=numpy)
            expect.append(role if roles is None else other._apply_overrides(role, roles))
        before = calls.get("stage0", 0)
        out = fused(self, c, times, known, roles)
        assert calls.get("stage0", 0) == before + 1  # the fused path was taken
        for (other, numpy), role in zip(refs, expect):
            _compare(self, other, out, role, exact=not numpy)
        count("cycles")
        count("own_sp", c.own_sp.any())
        count("predicted", c.own_sp.any() and self.params.coordination.strategy != "implicit+belief")
        count("opp_sp", c.opp_sp.any())
        count("live", self.setplay._live_any)
        count("overridden", roles is not None and (np.asarray(roles) >= 0).any())
        return out

    monkeypatch.setattr(team_module, "roles_phase", roles_phase_counted)
    monkeypatch.setattr(CambadaTeam, "_assign_roles", assign_checked)
    return calls


def _play(blue: CambadaTeam, cycles: int, seed: int = 5, fields: int = 4, overrides: bool = False, **options):
    """``blue`` against CAMBADA for ``cycles`` control cycles on ``fields`` fields; with
    ``overrides`` random role overrides (most -1) on every cycle."""
    env = soccer_env.vector_env(num_fields=fields, team_size=5, opponent="cambada", nthread=1, **options)
    env.reset(seed=seed)
    blue.reset(seed, "blue", env.sizes, env.num_fields)
    rng = np.random.default_rng(seed)
    for _ in range(cycles):
        roles = None
        if overrides:
            roles = np.where(rng.random((fields, 5)) < 0.2, rng.integers(0, len(R), (fields, 5)), -1)
        env.step(blue.act(env.team_view(0), roles=roles))


@pytest.mark.parametrize("strategy", ["implicit+belief", "implicit", "explicit"])
@pytest.mark.parametrize("options", [{}, SENSING], ids=["msl", "sensing"])
def test_fused_roles_match_reference_in_play(monkeypatch, strategy, options):
    """Every role phase of 500 control cycles of CAMBADA (``strategy``, blue) vs CAMBADA
    (both checked) equals the composed path and its numpy references, and each path is taken: our set
    pieces called (two calls), their set pieces, and for the strategies whose times are
    not the Toucher choice's the Toucher's times predicted in the kernel."""
    calls = _checked(monkeypatch, numpy_too=True)
    _play(CambadaTeam(CambadaParams.from_dict({"strategy": strategy})), 500, **options)
    names = ["cycles", "stage0", "stage1", "need_call", "own_sp", "opp_sp"]
    names += ["predicted"] if strategy != "implicit+belief" else []
    for name in names:
        assert calls.get(name, 0) > 0, (name, calls)
    assert calls.get("need_times", 0) == 0  # the analytic model's times: in the kernel
    # Both teams are CAMBADA (both checked); mostly one call a cycle.
    assert calls["stage0"] == calls["cycles"] == 1000 and calls["stage1"] < calls["stage0"] / 4, calls


@pytest.mark.parametrize("options", [{}, SENSING], ids=["msl", "sensing"])
def test_fused_roles_with_overrides_match_reference_in_play(monkeypatch, options):
    """With random role overrides (``act(view, roles=...)``, the learned role layer's hook) and
    ``protect_volley`` on and off, every fused role phase equals the composed path and then
    `CambadaTeam._apply_overrides`."""
    calls = _checked(monkeypatch)
    for protect in (True, False):
        _play(CambadaTeam(CambadaParams.from_dict({"protect_volley": protect})), 200, overrides=True, **options)
    assert calls["overridden"] > 100 and calls["own_sp"] > 0 and calls["opp_sp"] > 0, calls


def test_fused_roles_with_a_live_volley_match_reference(monkeypatch):
    """A free kick at an unguarded goal, played as a lay-off and volley: the live volley's
    roles (`SetPlay.override_roles`) in the fused call equal the reference's."""
    from tests.test_cambada import _free_kick_env

    calls = _checked(monkeypatch, numpy_too=True)
    env, team = _free_kick_env(keeper=False)
    for _ in range(300):
        _, _, _, _, info = env.step(team.act(env.team_view(0)))
        if info["events"]["goal"][0, 0]:
            break
    assert calls.get("live", 0) > 0 and calls.get("need_call", 0) > 0, calls


def test_patched_steps_take_the_composed_path(monkeypatch):
    """A patched step (here `SetPlay.update`) is honoured: `_assign_roles` then calls the
    steps one by one, and the fused kernel not at all."""
    seen = {"update": 0, "kernel": 0}
    update, kernel = SetPlay.update, team_module.roles_phase
    blue = CambadaTeam()

    def update_counted(self, c, prev_role):
        seen["update"] += self is blue.setplay  # not the opponent's
        update(self, c, prev_role)

    def kernel_counted(*a):
        seen["kernel"] += 1
        return kernel(*a)

    monkeypatch.setattr(SetPlay, "update", update_counted)
    monkeypatch.setattr(team_module, "roles_phase", kernel_counted)
    _play(blue, 20, fields=1)
    assert seen == {"update": 20, "kernel": 0}


# ---------------------------------------------------------------------- random inputs
F = FieldSpec()


def _random_cycle(B: int, n: int, m: int, rng, rules):
    """A stand-in `Cycle` with random inputs (set pieces of both sides, radio packets with
    random roles and pass flags, beliefs near the truth)."""
    ball, pos, opps, phase, ours, setpiece, view = random_set_piece_view(
        B, n, m, rng, rules, [PLAY, PLAY, FREE_KICK, THROW_IN, CORNER, KICKOFF, GOAL_KICK], F)
    yaw = view.yaw
    mates = pos[:, None] + rng.normal(0, 0.05, (B, n, n, 2)) * (rng.random((B, n, 1, 1)) < 0.5)
    mate_ok = rng.random((B, n, n)) < 0.85
    wm = types.SimpleNamespace(mates=mates, mate_ok=mate_ok, mate_yaw=np.broadcast_to(yaw[:, None], (B, n, n)).copy(),
                               mate_vel=rng.uniform(-1, 1, (B, n, n, 2)), ball=ball[:, None].repeat(n, 1),
                               ball_vel=rng.uniform(-1, 1, (B, n, 2)))
    inbox = rng.normal(0, 1, (B, n, n, MSG_SIZE))
    inbox[..., MSG["role"]] = rng.integers(0, len(R), (B, n, n)) + rng.choice([0.0, 0.2, 0.5], (B, n, n))
    inbox[..., MSG["pass_flag"]] = rng.integers(0, 4, (B, n, n))
    inbox[..., MSG["pass_target"]] = rng.integers(-1, n, (B, n, n))
    field_player = np.arange(n) != 0
    kickoff = rules is not None and rules.kickoff_positions
    return types.SimpleNamespace(
        view=view, wm=wm, B=B, n=n, m=m, k=int(field_player.sum()), rules=rules, inbox=inbox,
        fresh=rng.random((B, n, n)) < 0.7, field_player=field_player, own_sp=setpiece & (ours > 0),
        opp_sp=setpiece & (ours < 0), team_ball=ball, team_opps=opps, goal_open=rng.random(B) < 0.6,
        team_ball_vel=rng.uniform(-1, 1, (B, 2)) * rng.choice([0.1, 1.0, 3.0], (B, 1)),
        kickoff_line=(phase == KICKOFF) if kickoff else np.zeros(B, bool))


def _random_state(team: CambadaTeam, rng) -> None:
    """Random last-cycle roles, beliefs, pass flags and set-play state on ``team``."""
    B, n, sp = team.B, team.n, team.setplay
    team.role = rng.choice([R["toucher"], R["replacer"], R["supporter"], R["striker"], R["goalie"]], (B, n))
    team._believed = rng.integers(-1, n, (B, n))
    team.passes.flag = rng.integers(0, 4, (B, n))
    sp.prev_phase = rng.choice([PLAY, FREE_KICK, THROW_IN, CORNER, KICKOFF, -1], B)
    sp.prev_ours = rng.choice([-1.0, 0.0, 1.0], B)
    sp.blocked = np.where(rng.random(B) < 0.4, rng.integers(0, n, B), -1)
    sp.block_clock, sp.sp_clock = rng.uniform(0, 5, B), rng.uniform(0, 5, B)
    sp.volley_sp = rng.random(B) < 0.4
    sp.volley_robot = np.where(rng.random(B) < 0.7, rng.integers(1, n, B), -1)
    sp.volley_clock = rng.uniform(0, 3, B)
    sp.open_spot, sp.volley_spot = rng.uniform(-8, 8, (B, 2)), rng.uniform(-8, 8, (B, 2))


class _OtherModel(AnalyticTimeToBall):
    """Another time model (the same numbers): the fused call asks the caller for its times."""


@pytest.mark.parametrize("seed", range(8))
def test_fused_roles_random(monkeypatch, seed):
    """Random inputs, 4 cycles with the state carried over, each strategy and rule set, with
    and without overrides, the Toucher's times reused, predicted in the kernel or (another
    time model) by the caller: the fused call equals the composed path and the numpy one."""
    codes = []
    kernel = team_module.roles_phase

    def roles_phase_logged(stage, *args):
        out = kernel(stage, *args)
        codes.append((stage, out[0]))
        return out

    monkeypatch.setattr(team_module, "roles_phase", roles_phase_logged)
    rng = np.random.default_rng(seed)
    B, n, m = 48, 5, 5
    rules = [None, RulesSpec(), RulesSpec(double_touch_carry=False)][seed % 3]
    strategy = ["implicit+belief", "implicit", "explicit", "implicit+belief"][seed % 4]
    team = CambadaTeam(CambadaParams.from_dict({"strategy": strategy, "protect_volley": seed % 2 == 0}))
    if seed >= 6:
        team.setplay.time_model = _OtherModel(team.robot)
    team.reset(seed, "blue", (n, m), B)
    _random_state(team, rng)
    live = 0
    for cycle in range(4):
        c = _random_cycle(B, n, m, rng, rules)
        times = rng.uniform(0, 6, (B, n, n))
        known = rng.random((B, n, n)) < 0.8
        roles = np.where(rng.random((B, n)) < 0.2, rng.integers(0, len(R), (B, n)), -1) if cycle % 2 else None
        if cycle == 3:  # other dtypes (np.where's promotion, as `_apply_overrides`), a broadcast row
            roles = [roles.astype(np.int32), roles.astype(float), roles[0], roles.astype(np.uint8)][seed % 4]
        refs = [_copy_for_reference(team), _copy_for_reference(team)]
        expect = []
        for other, numpy in zip(refs, (False, True)):
            role = other._assign_roles_reference(c, times, known, numpy=numpy)
            expect.append(role if roles is None else other._apply_overrides(role, roles))
        out = team._assign_roles(c, times, known, roles)
        for other, numpy, role in zip(refs, (False, True), expect):
            _compare(team, other, out, role, exact=not numpy)
        live += int(team.setplay._live_any)
        team.role = out
    assert live > 0
    assert any(stage == 0 and code & 1 for stage, code in codes) and (1, 0) in codes  # a set piece called
    assert any(stage == 0 and code & 2 for stage, code in codes) == (seed >= 6)  # times asked of the caller


def test_second_call_arguments_line_up():
    """`_assign_roles` swaps in the Toucher's times and their mode at the kernel's own
    positions of ``sp_times`` / ``times_mode`` for the second call."""
    import inspect

    from agents.cambada.kernels_rolephase import roles_phase

    names = list(inspect.signature(roles_phase.py_func).parameters)
    assert names[team_module._SP_TIMES_ARG:team_module._SP_TIMES_ARG + 2] == ["sp_times", "times_mode"]


def test_unpickled_from_before_the_fused_phase_plays_as_the_reference():
    """A team pickled without the role phase's buffers makes them on its next role phase,
    which equals the reference's."""
    import pickle

    env = soccer_env.vector_env(num_fields=2, team_size=5, opponent="cambada", nthread=1)
    env.reset(seed=3)
    team = CambadaTeam()
    team.reset(3, "blue", env.sizes, env.num_fields)
    for _ in range(30):
        env.step(team.act(env.team_view(0)))
    c, times, known = team.cycle, team.last_times, team.last_known
    state = {k: v for k, v in team.__getstate__().items()
             if k not in ("_incoming", "_barrier_spot", "_incoming_out", "_barrier_spot_out", "_eligible_out",
                          "_sp_times", "_no_overrides", "_role_key", "_role_par")}
    old = CambadaTeam.__new__(CambadaTeam)
    old.__dict__.update(state)
    old = pickle.loads(pickle.dumps(old))
    ref = _copy_for_reference(old)
    expect = ref._assign_roles_reference(c, times, known)
    _compare(old, ref, old._assign_roles(c, times, known), expect)
