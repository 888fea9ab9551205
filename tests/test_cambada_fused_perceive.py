"""CAMBADA's fused perception phase (`kernels_perceive.perceive_cycle` in
`CambadaTeam._perceive`, `kernels_perceive.message_rows` in `CambadaTeam._broadcast`)
equals its reference (`CambadaTeam._perceive_reference`, `WorldModel.message`) bit for bit:
on random perceptions, radio inboxes, noise and rules, and on every call of short games
(MSL rules; sensing with a lossy, late radio; each coordination strategy)."""

import copy
import dataclasses
import types

import numpy as np
import pytest

import soccer_env
import agents.cambada.team as team_module
from agents.cambada import CambadaTeam
from agents.cambada.cycle import Cycle
from agents.cambada.kernels_perceive import message_rows
from agents.cambada.prediction import AnalyticTimeToBall
from agents.cambada.worldmodel import MSG, MSG_SIZE, WorldModel
from soccer_env.config import RulesSpec
from soccer_env.field import FieldSpec
from soccer_env.partial import full_perception
from soccer_env.perception import Perception
from tests.conftest import same

SENSING = {"fov": 120.0, "noise_base": 0.05, "occlusion": True}
RADIO = {"quality": 0.6, "latency": 0.08}
RNG = np.random.default_rng(17)
_CACHED = ("goal_counts", "near_dribble_limit", "kickoff_line", "their_circle")
_WM = ("pos", "yaw", "vel", "ball", "ball_vel", "ball_known", "mates", "mate_yaw", "mate_vel", "mate_ok", "opps",
       "sight_noise", "_exact")


def _compare(team, ref, got, want) -> int:
    """Assert the fused `_perceive` outputs ``got`` (cycle, times, known) of ``team`` equal the
    reference's ``want`` (cycle, seen, times, known) of ``ref``; returns the arrays compared."""
    c, times, known = got
    rc, _, rtimes, rknown = want
    k = 0
    for f in dataclasses.fields(Cycle):
        if f.name in ("view", "wm"):
            continue
        same(getattr(c, f.name), getattr(rc, f.name))
        k += 1
    for name in _CACHED:
        same(getattr(c, name), getattr(rc, name))
    same(times, rtimes)
    same(known, rknown)
    for name in _WM:
        same(getattr(team.wm, name), getattr(ref.wm, name))
    assert team.wm._all_exact == ref.wm._all_exact
    same(team.coach.positioning, ref.coach.positioning)
    same(team.coach.clock, ref.coach.clock)
    return k + len(_CACHED) + 2 + len(_WM)


@pytest.fixture
def kernel_calls(monkeypatch):
    """Counts the calls of the compiled perception (the fused path, not the reference)."""
    calls = []
    for name in ("perceive_cycle", "perceive_full"):
        def counted(*a, fused=getattr(team_module, name), name=name):
            calls.append(name)
            return fused(*a)

        monkeypatch.setattr(team_module, name, counted)
    return calls


def _checked(team, calls):
    """Wrap ``team._perceive`` so that every call also runs the reference on a copy of the
    team taken before it (the same view, the radio as it was) and compares them."""
    fused = team._perceive

    def perceive(view):
        before = copy.deepcopy(team)
        got = fused(view)
        _compare(team, before, got, before._perceive_reference(view))
        calls.append(view.phase.copy())
        return got

    team._perceive = perceive


@pytest.mark.parametrize("strategy", ["implicit+belief", "implicit", "explicit"])
@pytest.mark.parametrize("sensed", [False, True])
def test_fused_perceive_equals_reference_in_games(strategy, sensed, kernel_calls):
    """Every call of a short MSL game (CAMBADA against CAMBADA, the second one checked too),
    with full information or the lossy sensing and radio sections."""
    sections = {"sensing": SENSING, "radio": RADIO} if sensed else {}
    blue, yellow = CambadaTeam({"strategy": strategy}), CambadaTeam({"strategy": strategy})
    calls = []
    _checked(blue, calls)
    _checked(yellow, calls)
    soccer_env.play_match(blue, yellow, team_size=5, duration=120 * 0.04, seed=5, fields=3, nthread=1,
                          rules="msl", **sections)
    assert len(calls) == 2 * 120 and len(kernel_calls) == len(calls)
    assert set(kernel_calls) == {"perceive_cycle" if sensed else "perceive_full"}  # a full perception: its sources
    phases = np.concatenate(calls)
    assert (phases != 0).any() and (phases == 0).any()  # set pieces and play


def test_fused_broadcast_equals_world_model_message():
    """`message_rows` writes `WorldModel.message` and the own times; in games the fused
    `_broadcast` sends what the reference sends (the radios stay equal)."""
    B, n = 4, 5
    wm = WorldModel(B, n, 3)
    seen = types.SimpleNamespace(ball=RNG.normal(size=(B, n, 2)), ball_vel=RNG.normal(size=(B, n, 2)),
                                 sees_ball=RNG.random((B, n)) < 0.5)
    wm.pos, wm.yaw, wm.vel = RNG.normal(size=(B, n, 2)), RNG.normal(size=(B, n)), RNG.normal(size=(B, n, 2))
    wm.seen = seen
    role, flag, target = RNG.integers(0, 8, (B, n)), RNG.integers(0, 4, (B, n)), RNG.integers(-1, n, (B, n))
    times = RNG.exponential(2.0, (B, n, n))
    times[0, 1, 1] = np.inf
    own, out = np.empty((B, n)), np.full((B, n, MSG_SIZE), np.nan)
    message_rows(wm.pos, wm.yaw, wm.vel, seen.ball, seen.ball_vel, seen.sees_ball, role, flag, target, times,
                 np.array(list(MSG.values()), np.int64), own, out)
    ref_own = np.diagonal(times, axis1=1, axis2=2)
    same(own, ref_own)
    same(out, wm.message(role, flag, target, ref_own))

    def radios(team_kwargs):
        teams = []
        for ref in (False, True):
            team = CambadaTeam(team_kwargs)
            if ref:
                team._broadcast = team._broadcast_reference
            env = soccer_env.vector_env(num_fields=2, team_size=4, opponent=team, controlled="blue",
                                        sensing=SENSING, radio=RADIO)
            env.reset(seed=2)
            rng = np.random.default_rng(0)
            for _ in range(60):
                env.step(rng.uniform(-1, 1, (2, 4, 6)))
            teams.append(team)
        return teams

    fused, ref = radios({"strategy": "explicit"})
    same(fused.radio.inbox, ref.radio.inbox)
    same(fused.radio.sent_at, ref.radio.sent_at)
    same(fused._announced, ref._announced)
    assert np.isfinite(fused._announced).any()


class _Radio:
    """A radio stand-in that hands out a fixed inbox."""

    def __init__(self, inbox, age):
        self.inbox, self.age = inbox, age

    def receive(self, now):
        return self.inbox, self.age


def _random_view(B, n, m, rules, ages, noise):
    """A stand-in TeamView with a random perception (ages or none), phases and rule inputs."""
    pos = RNG.uniform(-6, 6, (B, n, 2))
    sees_ball = RNG.random((B, n)) < 0.6
    sees_mate = RNG.random((B, n, n)) < (1.0 if not ages else 0.6)
    sees_mate[:, np.arange(n), np.arange(n)] = True
    sees_opp = RNG.random((B, n, m)) < 0.5
    sees_opp[: B // 3] = True  # some fields see every opponent
    per = dict(pos=pos, yaw=RNG.uniform(-np.pi, np.pi, (B, n)), vel=RNG.normal(size=(B, n, 2)),
               ball=RNG.uniform(-6, 6, (B, n, 2)), ball_vel=RNG.normal(size=(B, n, 2)), sees_ball=sees_ball,
               mates=RNG.uniform(-6, 6, (B, n, n, 2)), mate_yaw=RNG.uniform(-np.pi, np.pi, (B, n, n)),
               mate_vel=RNG.normal(size=(B, n, n, 2)), sees_mate=sees_mate, opps=RNG.uniform(-6, 6, (B, n, m, 2)),
               sees_opp=sees_opp)
    if ages is True:
        def age(seen):
            a = np.where(seen, 0.0, RNG.choice([0.04, 0.5, 1.9, 2.0, 3.0, np.inf], seen.shape))
            return a
        per.update(ball_age=age(sees_ball), mate_age=age(sees_mate), opp_age=age(sees_opp))
    if not ages and B > 2:
        per["ball"][1] = per["ball"][1, :1]  # a field whose robots see one ball (ties to the nearest)
        per["ball_vel"][1] = per["ball_vel"][1, :1]
    perception = Perception(**per)
    if ages == "full":  # the env's full perception (`soccer_env.partial.FullPerception`), its arrays not read yet
        perception = full_perception(pos, per["yaw"], per["vel"], RNG.uniform(-6, 6, (B, 3)), RNG.normal(size=(B, 3)),
                                     RNG.uniform(-6, 6, (B, m, 2)))
    vel = np.concatenate([per["vel"], RNG.normal(size=(B, n, 1))], -1)
    return types.SimpleNamespace(
        num_fields=B, n=n, m=m, field=FieldSpec(), dt=0.04, rules=rules, perception=perception, pos=pos,
        vel=vel, yaw=per["yaw"], phase=RNG.integers(0, 7, B), restart_ours=RNG.integers(-1, 2, B),
        touched=RNG.random((B, n)) < 0.4, carried=RNG.uniform(0.0, 3.5, (B, n)), sensing_noise=noise)


@pytest.mark.parametrize("strategy", ["implicit+belief", "implicit", "explicit"])
@pytest.mark.parametrize("ages", [False, True, "full"])
def test_fused_perceive_equals_reference_on_random_inputs(strategy, ages, kernel_calls):
    """Random perceptions (without ages, with ages, the env's full perception), inboxes
    (fresh, stale, never heard), noise (exact and noisy fields), rules (MSL, none, no
    dribble limit or kickoff positions) and predictors."""
    B, n, m = 9, 5, 4
    for trial, rules in enumerate([RulesSpec(), None, RulesSpec(dribble_limit=0.0, kickoff_positions=False,
                                                                 goal_touches=1)]):
        team = CambadaTeam({"strategy": strategy})
        team.reset(trial, "blue", (n, m), B)
        team.coach.load(FieldSpec())
        team.wm.ball = RNG.normal(size=(B, n, 2))  # a belief from earlier cycles
        team.wm.opps = RNG.normal(size=(B, n, m, 2))
        team._announced = np.where(RNG.random((B, n)) < 0.5, RNG.exponential(2.0, (B, n)), np.inf)
        if trial == 1:
            team.predictor = _Slow(team.robot)  # not the analytic model: the times are _times_numpy's
        for step in range(4):
            noise = np.zeros((B, 2)) if (step == 0 and not ages) else np.where(
                RNG.random((B, 1)) < 0.5, 0.0, RNG.uniform(0.0, 0.1, (B, 2)))
            view = _random_view(B, n, m, rules, ages, noise)
            inbox = RNG.normal(size=(B, n, n, MSG_SIZE)) * 3.0
            inbox[..., MSG["sees_ball"]] = RNG.random((B, n, n)) < 0.7
            inbox[..., MSG["role"]] = RNG.integers(0, 8, (B, n, n))
            age = RNG.choice([0.0, 0.1, 0.2, 0.3, 1.0, 2.0, 2.5, np.inf], (B, n, n))
            if step == 3:
                inbox[:2] = inbox[:2, :, :1]  # every sender agrees: the inlier logic's ties
            team.radio = _Radio(inbox, age)
            before = copy.deepcopy(team)
            got = team._perceive(view)
            assert _compare(team, before, got, before._perceive_reference(view)) > 20
            assert len(kernel_calls) == 4 * trial + step + 1  # the compiled call, every time
            assert kernel_calls[-1] == ("perceive_full" if ages == "full" else "perceive_cycle")
            team.coach.clock[::2] = np.inf  # assign again on some fields


class _Slow(AnalyticTimeToBall):
    """The analytic model under another type (`CambadaTeam._times` takes its numpy path)."""


def test_sight_noise_as_the_reference_takes_it():
    """A wrong shape raises the reference's ValueError; one pair is every field's."""
    team = CambadaTeam()
    team.reset(0, "blue", (3, 3), 2)
    team.coach.load(FieldSpec())
    view = _random_view(2, 3, 3, None, False, np.zeros(3))
    team.radio = _Radio(np.zeros((2, 3, 3, MSG_SIZE)), np.full((2, 3, 3), np.inf))
    with pytest.raises(ValueError, match="sight_noise"):
        team._perceive(view)
    for pair in ([0.0, 0.0], [0.05, 0.01]):  # one (base, per_m) pair for every field, as the reference takes it
        view = _random_view(2, 3, 3, None, False, np.array(pair))
        before = copy.deepcopy(team)
        assert _compare(team, before, team._perceive(view), before._perceive_reference(view)) > 20


def test_a_copy_plays_on_like_the_original():
    """A deep copy of a team mid-game (its buffers' views made again) acts exactly as the
    original from the same views."""
    team = CambadaTeam()
    env = soccer_env.vector_env(num_fields=2, team_size=4, opponent=team, controlled="blue", autoreset=False)
    env.reset(seed=4)
    rng = np.random.default_rng(1)
    for _ in range(30):
        env.step(rng.uniform(-1, 1, (2, 4, 6)))
    twin = copy.deepcopy(team)
    twin.radio = None
    assert twin.wm.ball is not team.wm.ball
    for _ in range(30):
        view = env.team_view(1)
        twin_view = copy.copy(view)
        radio = copy.deepcopy(view.radio.channel(team.radio_channel, MSG_SIZE))
        twin_view.__dict__["radio"] = types.SimpleNamespace(channel=lambda name, size, r=radio: r)
        out, twin_out = team.act(view), twin.act(twin_view)
        same(out, twin_out)
        same(team.cycle.team_ball, twin.cycle.team_ball)
        same(team.wm.ball, twin.wm.ball)
        env.step(rng.uniform(-1, 1, (2, 4, 6)))


def test_a_replaced_method_is_used(kernel_calls):
    """Where a method the compiled call stands for is replaced (here `_times` in a
    subclass), `_perceive` runs the reference path with it."""
    seen = []

    class Team(CambadaTeam):
        def _times(self, c, perception):
            seen.append(1)
            return super()._times(c, perception)

    soccer_env.play_match(Team(), CambadaTeam(), team_size=3, duration=10 * 0.04, seed=1, fields=1, nthread=1)
    assert len(seen) >= 10 and len(kernel_calls) == len(seen)  # the other team's calls only
