"""The league: ratings, the payoff matrix, the match order, outputs, the cambada: spec, the CLI."""

import csv
import json

import numpy as np
import pytest

from agents.cambada import CambadaParams, CambadaTeam
from benchmarks.league import (DEFAULT_TEAMS, default_teams, league, match_order, rate_league, rating_model)
from benchmarks.tournament import entrants, schedule
from soccer_env.cli import main
from soccer_env.teams import make_team

SHORT = dict(matches=4, duration=30.0, team_size=2, fields=4, nthread=1, rules="lenient")  # chase scores alone


@pytest.fixture(scope="module")
def played():
    return league(["chase", "static", "random"], **SHORT)


def _rows(result):
    return {r["team"]: r for r in result.ratings}


def test_payoff_is_antisymmetric_and_counts_every_match(played):
    p = played.payoff
    assert sorted(p.teams) == ["chase", "random", "static"] and p.teams == played.teams
    off = ~np.eye(3, dtype=bool)
    np.testing.assert_allclose(p.goal_difference[off], -p.goal_difference.T[off])
    np.testing.assert_allclose(p.ci95_lo[off], -p.ci95_hi.T[off])
    assert (p.wins == p.losses.T).all() and (p.draws == p.draws.T).all()
    assert (p.matches[off] == 4).all() and (p.matches.diagonal() == 0).all()
    assert np.isnan(p.goal_difference.diagonal()).all()
    np.testing.assert_allclose(p.score[off] + p.score.T[off], 1.0)
    # Each cell is its pairing's own figures.
    for pr in played.tournament.pairings:
        i, j = p.teams.index(pr.teams[0]), p.teams.index(pr.teams[1])
        assert p.goal_difference[i, j] == pytest.approx(pr.goal_difference.mean())
    for r in played.ratings:  # the cross-check: every entrant played 8 matches
        assert r["matches"] == 8 == r["wins"] + r["draws"] + r["losses"]
        i = p.teams.index(r["team"])
        assert r["goal_difference_per_match"] == pytest.approx(np.nansum(p.goal_difference[i] * p.matches[i]) / 8)


def test_a_team_that_cannot_move_rates_below_chase(played):
    rows = _rows(played)
    assert rows["chase"]["ordinal"] > rows["static"]["ordinal"] and rows["chase"]["mu"] > rows["static"]["mu"]
    assert played.teams[0] == "chase" and rows["chase"]["goal_difference_per_match"] > 0
    assert rows["static"]["wins"] == 0
    i, j = played.teams.index("chase"), played.teams.index("static")
    assert played.win_probability[i, j] > 0.5 and played.win_probability[i, j] + played.win_probability[j, i] == \
        pytest.approx(1.0)
    for r in played.ratings:
        assert r["ordinal"] == pytest.approx(r["mu"] - 3 * r["sigma"])
        assert r["sigma"] < 25 / 3  # every entrant's uncertainty shrank from the prior
        assert 1 <= r["rank_range"][0] <= r["rank_range"][1] <= 3 and r["mu_order_sd"] >= 0


def test_same_seed_gives_identical_ratings(played):
    again = league(["chase", "static", "random"], **SHORT)
    assert again.ratings == played.ratings and again.order == played.order
    np.testing.assert_array_equal(again.win_probability, played.win_probability)
    # Rating the same matches again, in the same order, gives the same numbers; another order seed another order.
    re = rate_league(played.tournament, seed=0)
    assert [(r["team"], r["mu"], r["sigma"]) for r in re.ratings] == [(r["team"], r["mu"], r["sigma"])
                                                                       for r in played.ratings]
    other = rate_league(played.tournament, seed=5)
    assert other.order != played.order and sorted(other.order) == sorted(played.order)


def test_match_order_interleaves_pairings_and_sides(played):
    pairings = played.tournament.pairings
    order = match_order(pairings, seed=0)
    assert sorted(order) == [(j, i) for j in range(3) for i in range(4)]
    for k in range(4):  # round k: the k-th match of every pairing, sides alternating
        rnd = order[3 * k:3 * k + 3]
        assert sorted(j for j, _ in rnd) == [0, 1, 2]
        for j, i in rnd:
            assert bool(pairings[j].a_blue[i]) == (k % 2 == 0)
    assert match_order(pairings, seed=0) == order


def test_outputs(played, tmp_path):
    paths = played.write(tmp_path)
    for name in ("ratings", "payoff", "payoff_matrix", "win_probability", "matches", "json", "plot"):
        assert paths[name].exists() and paths[name].stat().st_size > 0
    ratings = list(csv.DictReader(paths["ratings"].open()))
    assert [r["team"] for r in ratings] == played.teams and ratings[0]["rank"] == "1"
    assert {"mu", "sigma", "ordinal", "goal_difference_per_match", "gd_ci95_lo", "gd_ci95_hi"} <= set(ratings[0])
    payoff = list(csv.DictReader(paths["payoff"].open()))
    assert len(payoff) == 6
    cell = {(r["row"], r["column"]): r for r in payoff}
    for (a, b), r in cell.items():
        assert float(r["goal_difference"]) == -float(cell[b, a]["goal_difference"])
        assert int(r["wins"]) + int(r["draws"]) + int(r["losses"]) == int(r["matches"]) == 4
        assert (r["wins"], r["losses"]) == (cell[b, a]["losses"], cell[b, a]["wins"])
    matches = list(csv.DictReader(paths["matches"].open()))
    assert len(matches) == 12 and [int(m["order"]) for m in matches] == list(range(12))
    data = json.loads(paths["json"].read_text())
    assert data["config"]["rating"]["library"] == "openskill" and data["config"]["round_robin"]
    assert [r["team"] for r in data["ratings"]] == data["payoff"]["teams"] == data["win_probability"]["teams"]
    assert data["payoff"]["goal_difference"][0][0] is None and len(data["pairings"]) == 3


def test_fixed_opponents_join_the_rating_but_do_not_meet():
    ts, os_ = entrants(["chase", "static"]), entrants(["random", "lazy=static"])
    pairs = [(a.label, b.label) for a, b in schedule(ts, os_, round_robin=True)]
    assert pairs == [("chase", "static"), ("chase", "random"), ("chase", "lazy"), ("static", "random"),
                     ("static", "lazy")]
    assert [(a.label, b.label) for a, b in schedule(ts, entrants(["static", "random"]), round_robin=True)] == [
        ("chase", "static"), ("chase", "random"), ("static", "random")]  # a pair of labels meets once
    r = league(["chase", "static"], ["random", "lazy=static"], matches=2, duration=10.0, team_size=1, fields=2,
               nthread=1)
    assert sorted(r.teams) == ["chase", "lazy", "random", "static"]
    i, j = r.payoff.teams.index("random"), r.payoff.teams.index("lazy")
    assert r.payoff.matches[i, j] == 0 and np.isnan(r.payoff.goal_difference[i, j])
    assert len(r.payoff.rows()) == 10 and {x["team"]: x["matches"] for x in r.ratings}["chase"] == 6


def test_cambada_spec_builds_the_variant():
    team = make_team("cambada:strategy=explicit")
    assert isinstance(team, CambadaTeam) and team.params.coordination.strategy == "explicit"
    team = make_team("cambada:coordination.strategy=implicit,formation=defensive,striker.tackle=false,"
                     "support.guard_distances=[1.0,2.0]")
    p = team.params
    assert (p.coordination.strategy, p.formation, p.striker.tackle, p.support.guard_distances) == (
        "implicit", "defensive", False, (1.0, 2.0))
    assert make_team("cambada").params == CambadaParams() == make_team("cambada:").params
    assert CambadaTeam({"striker": {"tackle": False}}).params.striker.tackle is False
    assert CambadaParams.parse("hysteresis=0.5").coordination.hysteresis == 0.5
    with pytest.raises(ValueError, match=r"unknown cambada option 'stratgy'; valid keys: .*coordination\.strategy"):
        make_team("cambada:stratgy=explicit")
    with pytest.raises(ValueError, match=r"striker has \['shot_range'"):
        make_team("cambada:striker.tackel=false")
    with pytest.raises(ValueError, match=r"valid keys"):
        make_team("cambada:nosuch.strategy=explicit")
    with pytest.raises(ValueError, match=r"must be a bool"):  # a wrong type is a ValueError of the spec too
        make_team("cambada:tackle=1")
    with pytest.raises(ValueError, match=r"unknown coordination strategy"):
        make_team("cambada:strategy=telepathy")
    with pytest.raises(ValueError, match=r"key=value"):
        make_team("cambada:explicit")
    with pytest.raises(ValueError, match=r"given twice"):
        make_team("cambada:tackle=true,tackle=false")


def test_default_teams_skip_unregistered_names(monkeypatch):
    import soccer_env.teams as teams

    notes = []
    monkeypatch.delitem(teams._TEAMS, "keeper", raising=False)
    monkeypatch.delitem(teams._TEAMS, "zonal", raising=False)
    got = default_teams(5, notes.append)
    assert got == [s for s in DEFAULT_TEAMS if s not in ("keeper", "zonal")]
    assert len(notes) == 2 and "'keeper'" in notes[0] and "'zonal'" in notes[1]
    monkeypatch.setitem(teams._TEAMS, "keeper", "agents.simple:StaticTeam")
    assert "keeper" in default_teams(5)
    three = default_teams(3)
    assert "shipped=shipped:role_3v3_vs_chase" in three
    assert not any("coordination_5v5" in t for t in three)  # a 5v5 policy stays out of a 3v3 league
    assert "coordination_5v5=shipped:coordination_5v5" in default_teams(5)  # not rewritten to another policy
    notes.clear()
    assert not any(s.startswith("shipped") for s in default_teams(2, notes.append)) and any("2v2" in n for n in notes)
    for spec in default_teams(5):  # every default entrant is a valid spec
        entrants([spec])


def test_rating_model_is_checked():
    assert type(rating_model()).__name__ == "PlackettLuce"
    with pytest.raises(ValueError, match="plackett-luce"):
        rating_model("elo")
    with pytest.raises(ValueError, match="tau"):
        rating_model(tau=-1.0)


def test_cli(tmp_path, capsys):
    out = tmp_path / "league"
    assert main(["bench", "league", "--quick", "--teams", "chase", "static", "--team-size", "1", "--fields", "2",
                 "--threads", "1", "--out", str(out), "--no-plot"]) == 0
    text = capsys.readouterr().out
    assert "league ratings" in text and "payoff" in text
    assert (out / "ratings.csv").exists() and (out / "payoff.csv").exists() and not (out / "payoff.png").exists()
    assert main(["bench", "league", "--quick", "--teams", "chase", "static", "--team-size", "1", "--threads", "1",
                 "--out", str(out), "--no-plot", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["config"]["matches"] == 2 and data["config"]["duration"] == 10.0
    assert sum(r["matches"] for r in data["ratings"]) == 4
    with pytest.raises(SystemExit) as err:
        main(["bench", "league", "--quick", "--teams", "chase", "cambada:nosuch=1", "--out", str(out)])
    assert err.value.code == 2 and "valid keys" in capsys.readouterr().err
