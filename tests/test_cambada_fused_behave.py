"""The fused behaviour phase (`CambadaTeam._behave`, agents/cambada/kernels_behave.py: the
behaviours, the last filters and the end of the cycle) against its reference, the former glue
(`CambadaTeam._behave_reference` then `CambadaTeam._finish_reference`), bit for bit: the
actions, ``approaching``, ``_pass_under_way``, ``_catching``, the ``stats``, the pass
protocol, the Striker's commitment and ``pa_clock``. On every call during short games (the
MSL rules; limited, noisy perception with a lossy radio; the three coordination strategies),
and on the same cycles with random roles and pass states (every path: Passer, Receiver, set
piece, Goalie clearing, role overrides; and with two robots exactly as far from the ball, the
area boxes' tie that numpy's boxes settle)."""

import copy

import numpy as np
import pytest

import soccer_env
from agents.cambada import kernels_behave as kb
from agents.cambada.params import CambadaParams
from agents.cambada.passing import NONE, PASSED, READY, TRYING
from agents.cambada.roles import R
from agents.cambada.team import CambadaTeam
from soccer_env.evaluation import team_actions
from tests.conftest import same as _same

SENSING = {"sensing": {"fov": 120.0, "noise_base": 0.05, "occlusion": True},
           "radio": {"quality": 0.6, "latency": 0.08}}
FUSED = CambadaTeam._behave


def _twin(team: CambadaTeam) -> CambadaTeam:
    """A shallow copy of ``team`` with its own copies of the state the behaviour phase
    changes (pass protocol, Striker commitment, penalty-area clock, stats)."""
    t = copy.copy(team)
    t.passes = copy.deepcopy(team.passes)
    t.striker = copy.copy(team.striker)
    t.striker.behaviour = team.striker.behaviour.copy()
    t.pa_clock = team.pa_clock.copy()
    t.stats = dict(team.stats)
    t._bf = copy.deepcopy(team._bf)  # its own scratch buffers (fresh ones of the same shape)
    return t


def _fresh_cycle(c):
    """``c`` without the per-cycle heading cache (`support.ball_heading`), so each path makes its own."""
    out = copy.copy(c)
    out.__dict__.pop("_ball_heading", None)
    return out


def _reference(team: CambadaTeam, c, role: np.ndarray) -> np.ndarray:
    cmd, catching = team._behave_reference(c, role)
    return team._finish_reference(c.view, role, cmd, catching)


def _same_state(a: CambadaTeam, b: CambadaTeam) -> None:
    for k in ("approaching", "_pass_under_way", "_catching", "pa_clock"):
        _same(getattr(a, k), getattr(b, k))
    for k in ("flag", "target", "clock", "origin"):
        _same(getattr(a.passes, k), getattr(b.passes, k))
    _same(a.striker.behaviour, b.striker.behaviour)
    assert a.stats == b.stats


def _randomised(team: CambadaTeam, role: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, dict]:
    """Random roles (any role for any robot, the Goalie mostly the keeper), pass flags,
    targets and incoming passes for both twins of a check."""
    B, n = role.shape
    role = rng.integers(0, len(R), (B, n))
    keep = rng.random((B, n)) < 0.3
    role[:, 0] = np.where(rng.random(B) < 0.8, R["goalie"], role[:, 0])
    role = np.where(keep, R["supporter"], role)
    flag = rng.choice([NONE, NONE, READY, TRYING, PASSED], (B, n))
    target = rng.integers(0, n, (B, n))
    incoming = np.where(rng.random((B, n)) < 0.5, rng.integers(0, n, (B, n)), -1)
    clock = rng.uniform(0, 3, (B, n))
    return role, {"flag": flag, "target": target, "clock": clock, "incoming": incoming}


def _tied(c):
    """A copy of the cycle ``c`` whose view has robots 1 and 2 of every field mirrored about
    the team's ball (exactly as far from it: the area boxes' tie, handed to numpy)."""
    out = _fresh_cycle(c)
    view = copy.copy(c.view)
    pos = view.pos.copy()
    d = pos[:, 1] - c.team_ball
    pos[:, 2, 0] = c.team_ball[:, 0] + d[:, 0]
    pos[:, 2, 1] = c.team_ball[:, 1] - d[:, 1]
    view.__dict__["pos"] = pos
    out.view = view
    return out


def _apply(team: CambadaTeam, state: dict) -> None:
    team.passes.flag = state["flag"].copy()
    team.passes.target = state["target"].copy()
    team.passes.clock = state["clock"].copy()
    team._incoming = state["incoming"].copy()


def _checked(monkeypatch, rng: np.random.Generator, random_every: int) -> dict:
    """Patch `CambadaTeam._behave` to check every call against the reference (and, every
    ``random_every`` calls, a randomised copy of the call); returns the path counts."""
    calls: dict[str, int] = {}

    def count(name):
        calls[name] = calls.get(name, 0) + 1

    def paths(team):
        anyof, st = team._bf.anyof, team._bf.state
        for k, name in enumerate(("support", "barrier", "goalie", "striker", "passer", "receiver", "set_piece")):
            if anyof[k]:
                count(name)
        for k, name in ((0, "goalie_clear"), (1, "striker_finish"), (3, "pass_started")):
            if st[k]:
                count(name)

    def checked(self, c, role):
        calls["cycles"] = calls.get("cycles", 0) + 1
        if calls["cycles"] % random_every == 0:
            rrole, state = _randomised(self, role, rng)
            a, b = _twin(self), _twin(self)
            _apply(a, state)
            _apply(b, state)
            tie = calls["cycles"] % (2 * random_every) == 0
            ca = _tied(c) if tie else _fresh_cycle(c)
            cb = copy.copy(ca)
            got = FUSED(a, ca, rrole)
            ref = _reference(b, cb, rrole)
            _same(got, ref)
            _same_state(a, b)
            count("random")
            paths(a)
            if a._bf.state[kb.S_STATUS] == kb.TIE:
                count("tie")
        twin = _twin(self)
        ref = _reference(twin, _fresh_cycle(c), role)
        got = FUSED(self, c, role)
        _same(got, ref)
        _same_state(self, twin)
        paths(self)
        return got

    monkeypatch.setattr(CambadaTeam, "_behave", checked)
    return calls


@pytest.mark.parametrize("strategy", ["implicit+belief", "implicit", "explicit"])
@pytest.mark.parametrize("options", [{}, SENSING], ids=["msl", "sensing"])
def test_behave_fused_matches_reference_in_play(monkeypatch, strategy, options):
    """Every `_behave` call in 250 control cycles of CAMBADA (``strategy``, blue) vs CAMBADA
    (yellow) equals the reference, and so do randomised copies of every 7th call (every
    other one with an area-box tie); the Supporter, Goalie, Striker (and its finishing rows),
    set-piece, Passer, Receiver and tie paths are taken."""
    calls = _checked(monkeypatch, np.random.default_rng(3), 7)
    blue = CambadaTeam(CambadaParams.from_dict({"strategy": strategy}))
    env = soccer_env.vector_env(num_fields=4, team_size=5, opponent="cambada", nthread=1, **options)
    env.reset(seed=7)
    act = team_actions(env, blue, 5)
    for _ in range(250):
        env.step(act())
    for name in ("support", "goalie", "striker", "striker_finish", "set_piece", "passer", "receiver", "random", "tie"):
        assert calls.get(name, 0) > 0, (name, calls)


def test_behave_fused_single_field_and_overrides(monkeypatch):
    """B = 1, the lenient rules (no area rules) and role overrides (blue; yellow is a CambadaTeam
    too, so 400 calls are checked) (`act(roles=...)`: a
    second Goalie, a Barrier in open play) agree with the reference too."""
    calls = _checked(monkeypatch, np.random.default_rng(4), 5)
    env = soccer_env.vector_env(num_fields=1, team_size=5, opponent="cambada", nthread=1, rules="lenient")
    env.reset(seed=2)
    team = CambadaTeam()
    team.reset(1, "blue", env.sizes, env.num_fields)
    rng = np.random.default_rng(9)
    for k in range(200):
        roles = np.full((1, 5), -1)
        if k % 3 == 0:
            roles[0, rng.integers(1, 5)] = rng.choice([R["goalie"], R["barrier"], R["striker"]])
        env.step(team.act(env.team_view(0), roles=roles))
    assert calls["cycles"] == 400 and calls.get("random", 0) > 0 and calls.get("goalie", 0) > 0



def test_behave_fused_survives_copy_and_pickle():
    """A deep copy and a pickle round trip of a team mid-game (its scratch arrays made anew:
    `team._BehaveBuffers`, views of the packed arrays again) play on exactly as the team
    itself: the same actions and state in three runs of the same game."""
    import pickle

    def play(swap):
        env = soccer_env.vector_env(num_fields=3, team_size=5, opponent="cambada", nthread=1)
        env.reset(seed=4)
        team = CambadaTeam()
        team.reset(1, "blue", env.sizes, env.num_fields)
        out = []
        for k in range(150):
            if k == 60:
                team = swap(team)
                assert team._bf.cmd_vel.base is team._bf.V and team._bf.no_catching.base is team._bf.Bo
            out.append(team.act(env.team_view(0)))
            env.step(out[-1])
        return np.array(out), team

    ref, team = play(lambda t: t)
    for swap in (copy.deepcopy, lambda t: pickle.loads(pickle.dumps(t))):
        got, other = play(swap)
        _same(got, ref)
        _same_state(other, team)
