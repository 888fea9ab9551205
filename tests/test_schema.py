"""The schema-based team (agents/schema, docs/schema.md): behaviour, not implementation."""

from __future__ import annotations

import numpy as np
import pytest

from agents.schema import BEHAVIOURS, SchemaParams, SchemaTeam
from agents.schema.team import MSG_SIZE
from agents.schema import vision
from soccer_env.match import play_match
from soccer_env.scenario import place
from soccer_env.teams import make_team
from soccer_env.vector import SoccerVectorEnv

MASTER_WORDS = ("acquire master", "advocate master")


def _exchange_env(radio=None):
    """3 v 3 (keeper + two field players) on 2 fields, the opponents static and far away;
    blue_1 stands at the ball, blue_2 three metres aside."""
    env = SoccerVectorEnv(num_fields=2, team_size=3, controlled="blue", opponent="static", autoreset=False,
                          radio=radio)
    env.reset(seed=0)
    for f in range(2):
        place(env, field=f, ball=(-1.7, 0.0), robots={"blue_1": (-2.0, 0.0, 0.0), "blue_2": (-2.0, 3.0, 0.0),
                                                       "yellow_0": (10.5, 0.0, 0.0), "yellow_1": (8.0, 5.0, 0.0),
                                                       "yellow_2": (8.0, -5.0, 0.0)})
    team = SchemaTeam()
    team.reset(0, "blue", (3, 3), 2)
    return env, team


def _run(env, team, steps, until_pass=True):
    states = []
    for _ in range(steps):
        a = team.act(env.team_view(0))
        if until_pass and team.stats["passes"]:
            break
        states.append(team.last["role"].copy())
        env.step(a)
    return np.array(states)  # (T, B, n)


def _collapse(seq):
    out = []
    for s in seq:
        if not out or out[-1] != s:
            out.append(s)
    return out


def test_lossless_exchange_role_sequence_and_exactly_one_master():
    env, team = _exchange_env()
    states = _run(env, team, 40)
    assert len(states) >= 5
    for f in range(2):
        assert _collapse(states[:, f, 1]) == ["acquire master", "advocate master"]
        assert _collapse(states[:, f, 2]) == ["assume supporter", "acquire supporter"]
        assert (states[:, f, 0] == "none").all()  # the keeper takes no role
    masters = np.isin(states, MASTER_WORDS).sum(-1)
    assert (masters == 1).all()


@pytest.mark.parametrize("quality", [0.7, 0.3])
def test_lossy_radio_two_master_and_no_master_steps_are_counted(quality):
    team = SchemaTeam()
    play_match(team, "chase", team_size=3, duration=20.0, fields=2, seed=3, radio={"quality": quality})
    fig = team.master_figures
    assert fig["play_cycles"] > 0
    assert 0.0 <= fig["two_masters"] <= 1.0 and 0.0 <= fig["no_master"] <= 1.0
    assert fig["two_masters"] + fig["no_master"] < 0.8  # the protocol still yields one master most of the time
    print(f"quality {quality}: two masters {fig['two_masters']:.3f}, no master {fig['no_master']:.3f}")


def test_pass_goes_to_the_supporter_before_a_shot():
    env, team = _exchange_env()
    _run(env, team, 100)
    assert team.stats["passes"] >= 1
    assert team.last["deliberative"]["pass_target"][team.last["behaviour"] == "pass"].tolist() in ([2], [2, 2], [])


@pytest.mark.parametrize("opponent", ["chase", "cambada"])
@pytest.mark.parametrize("sections", [{}, {"sensing": {"fov": 120}, "radio": {"quality": 0.5}}])
def test_short_matches_play_without_errors(opponent, sections):
    team = SchemaTeam()
    r = play_match(team, opponent, team_size=5, duration=8.0, fields=2, seed=1, **sections)
    assert r.goals.shape == (2, 2)
    L = team.last
    assert set(L) >= {"perception", "reactive", "implicit", "goal", "role", "deliberative", "learning", "behaviour"}
    assert set(L["behaviour"].ravel()) <= {b[0] for b in BEHAVIOURS}
    assert len(team.describe(0)) == 5


def test_schema_is_a_registered_team_with_options():
    assert isinstance(make_team("schema"), SchemaTeam)
    t = make_team("schema:notify_time=0.2,yield_margin=2")
    assert t.params.notify_time == 0.2 and t.params.yield_margin == 2.0


def test_bad_options_raise_clear_errors():
    with pytest.raises(ValueError, match="notify_time"):
        SchemaParams(notify_time=-1.0)
    with pytest.raises(TypeError, match="claim_timeout"):
        SchemaParams(claim_timeout="soon")
    with pytest.raises(ValueError, match="unknown schema option"):
        SchemaTeam({"notify": 0.1})
    with pytest.raises(ValueError, match="pass_min"):
        SchemaParams(pass_min=5.0, pass_max=4.0)
    with pytest.raises(ValueError, match="not a number"):
        make_team("schema:notify_time=abc")
    with pytest.raises(ValueError, match="name=value"):
        make_team("schema:notify_time")
    with pytest.raises(TypeError, match="learning"):
        SchemaTeam(learning=3)


def test_learning_hook_replaces_the_behaviour():
    env, team = _exchange_env()
    defend = [b[0] for b in BEHAVIOURS].index("defend")
    team.learning = lambda view, last: np.full((view.num_fields, view.n), defend)
    team.act(env.team_view(0))
    assert (team.last["behaviour"] == "defend").all()
    team.learning = lambda view, last: np.zeros((1, 1), int)
    with pytest.raises(ValueError, match="learning hook"):
        team.act(env.team_view(0))


def test_distributed_vision_uses_a_teammates_report_when_blind():
    B, n = 1, 2
    ball = np.zeros((B, n, 2))
    ball[0, 1] = (3.0, 1.0)
    own = (ball, np.zeros((B, n, 2)), np.array([[np.inf, 0.0]]), np.array([[5.0, 1.0]]))
    inbox = np.zeros((B, n, n, len(vision.REPORT)))
    inbox[0, 0, 1] = vision.report(ball, np.zeros((B, n, 2)), np.array([[9.0, 0.0]]), np.array([[5.0, 1.0]]))[0, 1]
    age = np.array([[[np.inf, 0.1], [0.1, np.inf]]])
    fused = vision.fuse(own, inbox, age, np.zeros((B, 2)), max_age=1.5, drift=1.0, floor=0.02)
    assert fused.known.all()
    np.testing.assert_allclose(fused.pos[0, 0], (3.0, 1.0))  # robot 0 is blind: its mate's measurement
    assert not fused.own[0, 0] and fused.own[0, 1]
    # Too old a report is not fused.
    old = vision.fuse(own, inbox, age + 5.0, np.zeros((B, 2)), max_age=1.5, drift=1.0, floor=0.02)
    assert not old.known[0, 0]


def test_set_piece_taker_plays_the_ball_once():
    """Our set pieces (the kickoffs against a static team): the taker pushes the ball once
    (takeSetPiece) and no double touch is called."""
    team = SchemaTeam()
    seen = set()
    act = team.act

    def tracked(view):
        out = act(view)
        seen.update(team.last["behaviour"].ravel().tolist())
        return out

    team.act = tracked
    r = play_match(team, "static", team_size=3, duration=30.0, fields=2, seed=2)
    assert "takeSetPiece" in seen
    assert r.events["double_touch"][:, 0].sum() == 0


# ---------------------------------------------------------------------- no radio, re-notification, handover, scoring
def test_without_radio_the_team_falls_back_to_implicit_coordination():
    """Radio quality 0: nothing is heard, each robot fuses its own ball only, and the
    nearest robot (every robot sees the same ball) is the one master."""
    env, team = _exchange_env(radio={"quality": 0.0})
    states = _run(env, team, 40)
    assert len(states) >= 5
    assert not team.last["heard"].any()
    assert (team.last["perception"]["ball_sources"][:, 1:] == 1).all()  # own measurement only
    masters = np.isin(states, MASTER_WORDS).sum(-1)
    assert (masters == 1).all()
    assert np.isin(states[:, :, 1], MASTER_WORDS).all()  # blue_1, at the ball
    assert np.isin(states[:, :, 2], ("assume supporter", "acquire supporter")).all()


def test_without_radio_a_match_degrades_but_still_has_a_master():
    """Radio quality 0 in a match: the protocol hears no claim, implicit coordination keeps
    one master most of the time, and the team still plays the ball: it kicks and passes."""
    team = SchemaTeam()
    r = play_match(team, "static", team_size=5, duration=40.0, fields=2, seed=0, radio={"quality": 0.0})
    fig = team.master_figures
    assert fig["play_cycles"] > 0
    assert fig["two_masters"] + fig["no_master"] < 0.4
    assert r.events["kick"][:, 0].sum() >= 4 and r.events["pass_completed"][:, 0].sum() >= 2


def test_claims_are_renotified_over_a_lossy_radio_and_time_out_when_silent():
    """Quality 0.5: every packet repeats the claim, so the supporter hears the master's
    claim nearly always; once the radio goes silent the claim is forgotten after
    ``claim_timeout`` and the roles stay by implicit coordination."""
    env, _ = _exchange_env(radio={"quality": 0.5})
    team = SchemaTeam({"pass_max": 2.0})  # blue_2 (3 m away) out of pass range: no handover here
    team.reset(0, "blue", (3, 3), 2)
    heard = []
    for _ in range(40):
        a = team.act(env.team_view(0))
        heard.append(team.last["heard"][:, 2, 1].copy())  # blue_2 hears blue_1's master claim
        env.step(a)
    assert np.mean(heard[5:]) > 0.8
    radio = env.team_view(0).radio.channel(team.radio_channel, MSG_SIZE)
    radio.set_links(np.arange(2), 0.0, 0.0)
    steps = int(np.ceil((team.params.claim_timeout + 0.25) / env.team_view(0).dt))
    for _ in range(steps):
        env.step(team.act(env.team_view(0)))
    assert not team.last["heard"].any()
    roles = team.last["role"]
    assert np.isin(roles[:, 1], MASTER_WORDS).all() and not np.isin(roles[:, 2], MASTER_WORDS).any()


def _handover_env():
    """3 v 3 on 2 fields in the attacking half: blue_1 at the ball, blue_2 ahead to the
    left, the static opponents' keeper in its goal and two robots far aside."""
    env = SoccerVectorEnv(num_fields=2, team_size=3, controlled="blue", opponent="static", autoreset=False)
    env.reset(seed=0)
    for f in range(2):
        place(env, field=f, ball=(3.3, 0.0), robots={"blue_1": (3.0, 0.0, 0.0), "blue_2": (6.0, 2.5, 0.0),
                                                      "yellow_0": (10.5, 0.0, np.pi), "yellow_1": (8.0, -5.5, np.pi),
                                                      "yellow_2": (-5.0, -5.5, np.pi)})
    team = SchemaTeam()
    team.reset(0, "blue", (3, 3), 2)
    return env, team


def test_handover_master_passes_supporter_becomes_master_receives_and_scores():
    """No goal counts yet (one toucher): the master passes to its supporter, which is
    invited by the pass notice, becomes master (the passer supporter), receives and
    shoots: the goal counts (two robots touched)."""
    env, team = _handover_env()
    roles, events = [], {"pass_completed": 0, "shot": 0}
    for _ in range(300):
        a = team.act(env.team_view(0))
        roles.append(team.last["role"].copy())
        _, _, _, _, info = env.step(a)
        for k in events:
            events[k] += int(info["events"][k][:, 0].sum())
        if (env.referee.score[:, 0] > 0).all():
            break
    roles = np.array(roles)
    assert events["pass_completed"] >= 2 and events["shot"] >= 2
    assert (env.referee.score[:, 0] == 1).all()
    for f in range(2):
        m1 = np.isin(roles[:, f, 1], MASTER_WORDS)
        m2 = np.isin(roles[:, f, 2], MASTER_WORDS)
        assert m1[0] and not m2[0]                      # blue_1 starts as master
        swap = np.flatnonzero(m2)[0]                    # blue_2 takes over ...
        assert not m1[swap:].any()                      # ... and blue_1 stays supporter
        assert _collapse(roles[swap:, f, 2]) == ["acquire master", "advocate master"]


def test_the_team_shoots_and_scores_against_a_static_team():
    team = SchemaTeam()
    r = play_match(team, "static", team_size=5, duration=60.0, fields=2, seed=1)
    assert r.events["shot"][:, 0].sum() >= 2
    assert r.goals[:, 0].sum() >= 1 and r.goals[:, 1].sum() == 0
    assert r.events["goal_disallowed"][:, 0].sum() == 0
    assert team.stats["shots"] >= 1
