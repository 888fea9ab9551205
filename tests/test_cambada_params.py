"""CambadaParams (nested / flat options, validation) and the state owners below `act()`:
the pass protocol and the set-play state machine."""

import dataclasses

import numpy as np
import pytest

import soccer_env
from agents.cambada import CambadaParams, CambadaTeam
from agents.cambada.passing import NONE, PASSED, READY, TRYING, PassProtocol
from agents.cambada.roles import R
from soccer_env.referee import FREE_KICK, PLAY
from soccer_env.scenario import place
from soccer_env.vector import SoccerVectorEnv


def test_params_nested_flat_and_prefixed_names_agree():
    nested = CambadaParams.from_dict({"striker": {"tackle": False}, "setplays": {"protect_volley": True},
                                      "coordination": {"full_information": True}, "formation": "defensive"})
    flat = CambadaParams.from_dict({"tackle": False, "protect_volley": True, "coordination_full_information": True,
                                    "formation": "defensive"})
    assert nested == flat
    assert flat.striker.tackle is False and flat.setplays.protect_volley and flat.coordination.full_information
    assert flat.formation == "defensive" and flat.striker.shot_range == CambadaParams().striker.shot_range
    assert CambadaParams.from_dict({}) == CambadaParams() == CambadaParams.from_dict(None)
    # to_dict is the inverse (JSON-friendly: guard distances as a list) and the team takes either form.
    d = flat.to_dict()
    assert d["support"]["guard_distances"] == [1.2, 2.6] and CambadaParams.from_dict(d) == flat
    assert CambadaTeam(d).params == CambadaTeam(flat).params == flat
    with pytest.raises(dataclasses.FrozenInstanceError):
        flat.striker.tackle = True


def test_params_unknown_or_ambiguous_names_are_errors_listing_the_valid_ones():
    with pytest.raises(ValueError, match=r"unknown cambada option 'tackel'.*'tackle'"):
        CambadaParams.from_dict({"tackel": False})
    with pytest.raises(ValueError, match=r"striker\.volley.*shot_range"):
        CambadaParams.from_dict({"striker": {"volley": True}})
    with pytest.raises(ValueError, match="is a section"):
        CambadaParams.from_dict({"coordination": "implicit"})
    with pytest.raises(ValueError, match="given twice"):
        CambadaParams.from_dict({"tackle": False, "striker_tackle": True})
    # Through the env, naming the options given.
    with pytest.raises(ValueError, match=r"cambada options \['tackel'\]"):
        soccer_env.vector_env(team_size=2, action_level="role", cambada={"tackel": False})


@pytest.mark.parametrize("options, name", [
    ({"hysteresis": -0.1}, "hysteresis"), ({"coach_period": 0.0}, "coach_period"),
    ({"full_information": "yes"}, "full_information"),
    ({"shot_range": float("inf")}, "shot_range"), ({"poke_angle": 400}, "poke_angle"),
    ({"guard_distances": ()}, "guard_distances"), ({"guard_distances": (1.0, -2.0)}, "guard_distances"),
    ({"replacer_wait": "4"}, "replacer_wait"), ({"tackle": "yes"}, "tackle"),
    ({"strategy": "telepathy"}, "strategy"), ({"formation": "wall"}, "formation"),
])
def test_params_bad_values_name_the_option(options, name):
    with pytest.raises((TypeError, ValueError), match=name):   # TypeError for a wrong type, as the env's options
        CambadaParams.from_dict(options)
    with pytest.raises(ValueError, match=name):
        soccer_env.vector_env(team_size=2, action_level="role", cambada=options)


def test_pass_protocol_runs_a_pass_through_its_own_methods():
    """Passer 0 -> receiver 1 on one field: READY handshake, kick, catch; and the aborts."""
    p = PassProtocol(1, 3)
    pos = np.array([[[0.0, 0.0], [4.0, 0.0], [-5.0, 3.0]]])
    ball = np.broadcast_to(np.array([0.2, 0.0]), (1, 3, 2)).copy()
    rpos = np.broadcast_to(pos[:, 1:2], (1, 3, 2))
    yes, no = np.ones((1, 3), bool), np.zeros((1, 3), bool)
    quiet = np.full((1, 3), -1.0)
    p.start(np.array([[True, False, False]]), np.array([[1, -1, -1]]))
    assert p.flag[0].tolist() == [TRYING, NONE, NONE] and p.target[0, 0] == 1
    # The receiver hears it and turns to the passer: READY once aligned.
    p.update_receivers(np.array([[-1, 0, -1]]), no, np.array([[False, False, False]]))
    assert p.flag[0, 1] == NONE
    p.update_receivers(np.array([[-1, 0, -1]]), no, np.array([[False, True, False]]))
    assert p.flag[0, 1] == READY
    # Aligning without kicking, then the kick: PASSED from where it kicked.
    p.update_passers(0.04, quiet, pos, yes, ball, rpos, no)
    assert p.flag[0, 0] == TRYING and p.clock[0, 0] == pytest.approx(0.04)
    p.update_passers(0.04, np.array([[0.5, -1.0, -1.0]]), pos, yes, ball, rpos, no)
    assert p.flag[0, 0] == PASSED and p.clock[0, 0] == 0.0 and p.origin[0, 0].tolist() == [0.0, 0.0]
    # In flight along the corridor, then caught: back to free play.
    p.update_passers(0.04, quiet, pos, no, ball + [[1.5, 0.0]], rpos, no)
    assert p.flag[0, 0] == PASSED
    p.update_passers(0.04, quiet, pos, no, ball + [[3.5, 0.0]], rpos, np.array([[True, False, False]]))
    assert p.flag[0, 0] == NONE and p.target[0, 0] == -1
    # The receiver, nobody passing to it any more, leaves READY.
    p.update_receivers(np.full((1, 3), -1), no, no)
    assert p.flag[0, 1] == NONE
    # Aborts: the ball leaves the corridor after the kick; no kick within align_time.
    p.start(np.array([[True, False, False]]), np.array([[1, -1, -1]]))
    p.update_passers(0.04, np.array([[0.5, -1.0, -1.0]]), pos, yes, ball, rpos, no)
    p.update_passers(0.04, quiet, pos, no, ball + [[1.0, 2.5]], rpos, no)
    assert p.flag[0, 0] == NONE
    p.start(np.array([[True, False, False]]), np.array([[1, -1, -1]]))
    for _ in range(int(p.align_time / 0.04) + 2):
        p.update_passers(0.04, quiet, pos, yes, ball, rpos, no)
    assert p.flag[0, 0] == NONE and p.target[0, 0] == -1


def test_setplay_bars_the_toucher_until_another_robot_touches_the_ball():
    """Our free kick against a keeper (the usual Toucher-Replacer play): once in play, the
    set-play state machine bars the Toucher (double touch), which is then never the
    Striker, until the Replacer takes the pushed ball."""
    env = SoccerVectorEnv(num_fields=1, team_size=3, controlled="blue", opponent="static", autoreset=False)
    env.reset(seed=0)
    place(env, robots={"yellow_0": (10.6, 0.0, np.pi), "yellow_1": (5.5, 1.4, np.pi), "yellow_2": (5.5, 0.6, np.pi)})
    env.referee.award(np.array([0]), FREE_KICK, np.array([0]), np.array([[2.0, 1.0]]), np.random.default_rng(0))
    env.observer.invalidate()
    team = CambadaTeam()
    team.reset(0, "blue", (3, 3), 1)
    toucher, barred, lifted = -1, 0, False
    for _ in range(200):
        was_live = env.referee.phase[0] == PLAY
        a = team.act(env.team_view(0))
        if not was_live and (team.role[0] == R["toucher"]).any():
            toucher = int(np.argmax(team.role[0] == R["toucher"]))
        if env.referee.phase[0] == PLAY and toucher >= 0:
            if team.setplay.blocked[0] == toucher:
                barred += 1
                assert team.role[0, toucher] != R["striker"]
            elif barred:
                lifted = True
                break
        env.step(a)
    assert toucher > 0 and barred >= 1 and lifted
    # A new episode forgets the set-play state.
    team.setplay.blocked[0] = toucher
    team.setplay.volley_robot[0] = 1
    env.reset(seed=1)
    team.act(env.team_view(0))
    assert team.setplay.blocked[0] == -1 and not team.setplay.volley_live[0]


def test_cambada_options_table_in_docs_is_current():
    from agents.cambada.params import DOC, render_doc

    text = DOC.read_text()
    assert render_doc(text) == text, "docs/cambada.md is stale: run python -m agents.cambada.params --write"
