"""The compiled set-play kernels (agents/cambada/kernels_setplay.py) against their numpy
references in `setplay.SetPlay` (``update_numpy``, ``assign_roles_numpy``,
``command_numpy``), bit for bit: on random inputs, and on every call during games (the
MSL rules, partial perception with a lossy radio, the volley and open set plays), so the
play and the behaviour fingerprints stay the same."""

import copy
import types

import numpy as np
import pytest

import soccer_env
from agents.cambada import behaviours as bh
from agents.cambada import setplay as setplay_module
from agents.cambada.params import SetPlayParams
from agents.cambada.prediction import AnalyticTimeToBall
from agents.cambada.roles import R
from agents.cambada.setplay import SetPlay
from soccer_env.config import RobotSpec, RulesSpec
from soccer_env.evaluation import team_actions
from soccer_env.field import FieldSpec
from soccer_env.referee import CORNER, FREE_KICK, GOAL_KICK, KICKOFF, PLAY, THROW_IN
from tests.conftest import random_set_piece_view

F = FieldSpec()
RB = RobotSpec()
STATE = ("prev_phase", "prev_ours", "blocked", "block_clock", "sp_clock", "open_spot", "clearing", "volley_sp",
         "volley_spot", "volley_robot", "volley_clock", "replacer_spot", "alone", "_live_any")


def _same(a, b) -> None:
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    if a.dtype.kind in "iub" and b.dtype.kind in "iub":  # the state's ints: values (prev_phase's dtype may differ)
        assert np.array_equal(a, b)
    else:
        assert a.dtype == b.dtype
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f")


def _same_state(a: SetPlay, b: SetPlay) -> None:
    for name in STATE:
        if name in ("prev_phase", "prev_ours"):  # the reference keeps the view's copy (its dtype), the kernel writes
            assert np.array_equal(getattr(a, name), getattr(b, name))  # into the state's own arrays
        else:
            _same(getattr(a, name), getattr(b, name))


def _same_command(a: bh.Command, b: bh.Command) -> None:
    for name in ("vel", "kick", "lob", "dribble"):
        _same(getattr(a, name), getattr(b, name))


def _setplay(B: int, n: int, rng, volley=True, open_setplays=True) -> SetPlay:
    """A SetPlay on B fields with random state."""
    sp = SetPlay(SetPlayParams(volley=volley, open_setplays=open_setplays), RB, AnalyticTimeToBall(RB))
    sp.reset(B, n, n - 1)
    sp.prev_phase = rng.choice([PLAY, FREE_KICK, THROW_IN, CORNER, KICKOFF, -1], B)
    sp.prev_ours = rng.choice([-1.0, 0.0, 1.0], B)
    sp.blocked = np.where(rng.random(B) < 0.4, rng.integers(0, n, B), -1)
    sp.block_clock = rng.uniform(0, 5, B)
    sp.sp_clock = rng.uniform(0, 5, B)
    sp.open_spot = rng.uniform(-8, 8, (B, 2))
    sp.clearing = rng.random(B) < 0.3
    sp.volley_sp = rng.random(B) < 0.4
    sp.volley_spot = rng.uniform(-8, 8, (B, 2))
    sp.volley_robot = np.where(rng.random(B) < 0.4, rng.integers(1, n, B), -1)
    sp.volley_clock = rng.uniform(0, 3, B)
    sp.replacer_spot = rng.uniform(-8, 8, (B, 2))
    sp.alone = rng.random((B, n)) < 0.2
    sp._live_any = True
    return sp


def _cycle(B: int, n: int, m: int, rng, rules=None, kickoff_positions=False):
    """A stand-in `Cycle` with random inputs: balls near the robots so that every branch
    (at the ball, behind it, around it) is taken."""
    ball, pos, opps, phase, ours, setpiece, view = random_set_piece_view(
        B, n, m, rng, rules, [PLAY, FREE_KICK, THROW_IN, CORNER, KICKOFF, GOAL_KICK], F)
    yaw = view.yaw
    obstacles = np.concatenate([np.broadcast_to(pos[:, None], (B, n, n, 2)),
                                np.broadcast_to(opps[:, None], (B, n, m, 2))], 2).copy()
    obstacle_ok = rng.random((B, n, n + m)) < 0.8
    mates = obstacles[:, :, :n] + rng.normal(0, 0.05, (B, n, n, 2))
    wm = types.SimpleNamespace(mates=mates, mate_yaw=np.broadcast_to(yaw[:, None], (B, n, n)).copy(),
                               mate_vel=rng.uniform(-1, 1, (B, n, n, 2)), ball=ball[:, None].repeat(n, 1),
                               ball_vel=rng.uniform(-1, 1, (B, n, 2)))
    c = types.SimpleNamespace(view=view, wm=wm, B=B, n=n, m=m, rules=rules, own_sp=setpiece & (ours > 0),
                              opp_sp=setpiece & (ours < 0), team_ball=ball,
                              team_ball_vel=rng.uniform(-1, 1, (B, 2)) * rng.choice([0.1, 1.0, 3.0], (B, 1)),
                              team_opps=opps, goal_open=rng.random(B) < 0.6, obstacles=obstacles,
                              obstacle_ok=obstacle_ok,
                              kickoff_line=(phase == KICKOFF) if kickoff_positions else np.zeros(B, bool))
    return c


@pytest.mark.parametrize("seed", range(6))
def test_update_random(seed):
    rng = np.random.default_rng(seed)
    B, n, m = 64, 5, 5
    rules = [None, RulesSpec(), RulesSpec(double_touch_carry=False)][seed % 3]
    c = _cycle(B, n, m, rng, rules, kickoff_positions=seed % 2 == 0)
    sp = _setplay(B, n, rng, volley=seed != 4, open_setplays=seed != 5)
    ref = copy.deepcopy(sp)
    prev_role = rng.choice([R["toucher"], R["replacer"], R["supporter"], R["striker"]], (B, n))
    for _ in range(3):  # a few cycles, the state carried over
        sp.update(c, prev_role)
        ref.update_numpy(c, prev_role)
        _same_state(sp, ref)
        c.view.phase = np.where(rng.random(B) < 0.5, PLAY, c.view.phase)
        c.own_sp = (c.view.phase != PLAY) & (c.view.restart_ours > 0)


@pytest.mark.parametrize("seed", range(4))
def test_assign_roles_random(seed):
    rng = np.random.default_rng(seed)
    B, n, m = 64, 5, 5
    c = _cycle(B, n, m, rng)
    sp = _setplay(B, n, rng)
    ref = copy.deepcopy(sp)
    role = rng.choice([R["striker"], R["supporter"], R["passer"]], (B, n))
    times = rng.uniform(0, 3, (B, n, n))
    times[:8, :, 1] = times[:8, :, 2]  # ties
    times[8:12, :, 3] = np.nan
    eligible = rng.random((B, n, n)) < 0.7
    eligible[12:16] = False  # nobody eligible
    eligible[16:20] = False
    eligible[16:20, :, 2] = True  # one eligible: no Replacer
    was = rng.random((B, n, n)) < 0.2
    for t in (times, None):
        _same(sp.assign_roles(c, role, t, eligible, was), ref.assign_roles_numpy(c, role, t, eligible, was))
        _same_state(sp, ref)
    c.own_sp[:] = False
    assert sp.assign_roles(c, role, times, eligible, was) is role


@pytest.mark.parametrize("seed", range(8))
def test_command_random(seed):
    rng = np.random.default_rng(seed)
    B, n, m = 96, 5, 5
    rules = [None, RulesSpec(), RulesSpec(double_touch_carry=False)][seed % 3]
    c = _cycle(B, n, m, rng, rules, kickoff_positions=seed % 2 == 1)
    sp = _setplay(B, n, rng)
    role = np.full((B, n), R["supporter"])
    for b in range(B):
        who = rng.permutation(n)
        kind = rng.integers(0, 4)  # Toucher and Replacer, Toucher only, Replacer only, neither
        if kind in (0, 1):
            role[b, who[0]] = R["toucher"]
        if kind in (0, 2):
            role[b, who[1]] = R["replacer"]
        if rng.random() < 0.2:
            role[b, who[2]] = R["replacer"]  # two Replacers (a live volley's and the set piece's)
    # The volleying Replacer steady on its spot, facing the goal, on some fields.
    goal = np.array([F.half_length + 0.3, 0.0])
    for b in range(0, B, 3):
        r = np.flatnonzero(role[b] == R["replacer"])
        if len(r):
            sp.replacer_spot[b] = c.view.pos[b, r[0]] + rng.uniform(-0.2, 0.2, 2)
            d = goal - c.view.pos[b, r[0]]
            c.view.yaw[b, r[0]] = np.arctan2(d[1], d[0]) + rng.uniform(-0.04, 0.04)
            c.view.vel[b, r[0]] *= 0.1
    # The Toucher behind the ball on others.
    for b in range(1, B, 3):
        t = np.flatnonzero(role[b] == R["toucher"])
        if len(t):
            u = sp.replacer_spot[b] - c.team_ball[b]
            u /= np.hypot(*u)
            c.view.pos[b, t[0]] = c.team_ball[b] - rng.uniform(0.25, 0.9) * u + rng.normal(0, 0.03, 2)
            c.view.yaw[b, t[0]] = np.arctan2(u[1], u[0]) + rng.uniform(-0.1, 0.1)
    cmd = bh.Command(rng.uniform(-1, 1, (B, n, 3)), rng.uniform(-1, 1, (B, n)), rng.random((B, n)) < 0.5,
                     rng.random((B, n)) < 0.5)
    ref = copy.deepcopy(sp)
    out = sp.command(c, role, cmd)
    _same_command(out, ref.command_numpy(c, role, cmd))
    assert out.kick.max() > 0  # some Toucher pushes or a Replacer lobs


VARIANT = {"strategy": "explicit", "volley": False, "guards": False, "open_setplays": False}


@pytest.mark.parametrize("options", [
    {},
    {"sensing": {"fov": 120.0, "range": 9.0, "noise_base": 0.05, "noise_per_m": 0.02, "occlusion": True},
     "radio": {"quality": 0.6, "latency": 0.08}},
    {"rules": "lenient"},
    {"team_size": 3, "variant": True},
], ids=["msl", "sensing", "lenient", "variants"])
def test_setplay_matches_numpy_in_play(monkeypatch, options):
    """Every call of `SetPlay.update`, `assign_roles`, `override_roles` and `command` in
    600 control cycles of CAMBADA vs CAMBADA on 6 fields equals its numpy reference (run
    on a copy of the state machine), state included; with ``variant`` blue plays with
    the volley and the open set plays off and explicit coordination, 3v3."""
    from agents.cambada import CambadaParams, CambadaTeam
    calls: dict[str, int] = {}
    update, assign, command, override = SetPlay.update, SetPlay.assign_roles, SetPlay.command, SetPlay.override_roles

    def update_checked(self, c, prev_role):
        ref = copy.deepcopy(self)
        update(self, c, prev_role)
        ref.update_numpy(c, prev_role)
        _same_state(self, ref)
        calls["update"] = calls.get("update", 0) + 1
        calls["started"] = calls.get("started", 0) + int(self._started.sum())

    def assign_checked(self, c, role, times, eligible, was_toucher):
        ref = copy.deepcopy(self)
        out = assign(self, c, role, times, eligible, was_toucher)
        _same(out, ref.assign_roles_numpy(c, role, times, eligible, was_toucher))
        _same_state(self, ref)
        calls["assign"] = calls.get("assign", 0) + 1
        return out

    def override_checked(self, role):
        out = override(self, role)
        ref = copy.deepcopy(self)
        ref._live_any = True
        _same(out, override(ref, role.copy()))
        calls["override"] = calls.get("override", 0) + 1
        calls["live"] = calls.get("live", 0) + int(self._live_any)
        return out

    def command_checked(self, c, role, cmd):
        ref = copy.deepcopy(self)
        out = command(self, c, role, cmd)
        _same_command(out, ref.command_numpy(c, role, cmd))
        calls["command"] = calls.get("command", 0) + 1
        return out

    monkeypatch.setattr(SetPlay, "update", update_checked)
    monkeypatch.setattr(SetPlay, "assign_roles", assign_checked)
    monkeypatch.setattr(SetPlay, "override_roles", override_checked)
    monkeypatch.setattr(SetPlay, "command", command_checked)
    options = dict(options)
    blue = CambadaTeam(CambadaParams.from_dict(VARIANT)) if options.pop("variant", False) else "cambada"
    env = soccer_env.vector_env(num_fields=6, team_size=options.pop("team_size", 5), opponent="cambada", nthread=1,
                                duration=12.0, **options)
    env.reset(seed=5)
    act = team_actions(env, blue, 6)
    for _ in range(600):
        env.step(act())
    for name in ("update", "assign", "override", "command", "started"):
        assert calls.get(name, 0) > 0, name


def test_volley_in_play_matches_numpy(monkeypatch):
    """A free kick with the goal unguarded is played as a lay-off and volley; its every
    `SetPlay` call equals the numpy reference (the set piece, the live volley)."""
    from tests.test_cambada import _free_kick_env

    seen = {"live": 0, "command": 0}
    update, command = SetPlay.update, SetPlay.command

    def update_checked(self, c, prev_role):
        ref = copy.deepcopy(self)
        update(self, c, prev_role)
        ref.update_numpy(c, prev_role)
        _same_state(self, ref)
        seen["live"] += int(self._live_any)

    def command_checked(self, c, role, cmd):
        ref = copy.deepcopy(self)
        out = command(self, c, role, cmd)
        _same_command(out, ref.command_numpy(c, role, cmd))
        seen["command"] += 1
        return out

    monkeypatch.setattr(SetPlay, "update", update_checked)
    monkeypatch.setattr(SetPlay, "command", command_checked)
    env, team = _free_kick_env(keeper=False)
    for _ in range(300):
        _, _, _, _, info = env.step(team.act(env.team_view(0)))
        if info["events"]["goal"][0, 0]:
            break
    assert seen["command"] > 0 and seen["live"] > 0


def test_setplay_module_keeps_toucher_replacer():
    """`setplay.toucher_replacer` (used by the schema agents) is still the numpy play."""
    assert callable(setplay_module.toucher_replacer)


def test_pickled_before_the_compiled_path_still_plays():
    """A `SetPlay` pickled without the compiled path's scratch (and with the reference's
    read-only ``alone``) gets them back when unpickled, and updates as the reference."""
    import pickle

    rng = np.random.default_rng(3)
    B, n, m = 8, 5, 5
    c = _cycle(B, n, m, rng)
    sp = _setplay(B, n, rng)
    sp.alone = np.broadcast_to(False, (B, n))
    state = {k: v for k, v in sp.__dict__.items()
             if k not in ("_started", "_live_any", "_fb", "_D", "_update_key", "_command_key")}
    old = SetPlay.__new__(SetPlay)
    old.__dict__.update(state)
    restored = pickle.loads(pickle.dumps(old))
    ref = copy.deepcopy(restored)
    prev_role = rng.choice([R["toucher"], R["replacer"], R["supporter"]], (B, n))
    restored.update(c, prev_role)
    ref.update_numpy(c, prev_role)
    _same_state(restored, ref)
