"""Who goes for the ball: the three strategies, the team using them, and the seed's
experiments at small scale (benchmarks/coordination.py)."""

import numpy as np
import pytest

from agents.cambada import CambadaTeam
from agents.cambada.coordination import STRATEGIES, knowledge, success
from agents.cambada.roles import implicit_striker
from benchmarks import coordination as bench
from soccer_env.scenario import place
from soccer_env.vector import SoccerVectorEnv

OWN = np.array([[1.0, 2.0, 3.0]])  # robot 0 is the fastest
NONE = np.zeros((1, 3, 3), bool)
ALL = ~np.eye(3, dtype=bool)[None]
TIMES = np.broadcast_to(OWN[:, None, :], (1, 3, 3))


def _goers(strategy, sees=NONE, heard=NONE):
    times, known = knowledge(strategy, OWN, perceived=TIMES, sees=sees, announced=TIMES, reported=TIMES, heard=heard)
    return implicit_striker(times, known, NONE, 0.0)[0].tolist()


def test_explicit_nothing_received_means_everybody_goes():
    assert _goers("explicit") == [True, True, True]
    assert _goers("explicit", heard=ALL) == [True, False, False]
    assert _goers("explicit", sees=ALL) == [True, True, True]  # perception is not used


def test_implicit_uses_only_perception():
    assert _goers("implicit", heard=ALL) == [True, True, True]
    assert _goers("implicit", sees=ALL) == [True, False, False]
    # robot 2 sees robot 1 but not robot 0: robots 0 and 1 both go
    sees = np.zeros((1, 3, 3), bool)
    sees[0, 2, 1] = True
    sees[0, 1, 2] = True
    assert _goers("implicit", sees=sees) == [True, True, False]


def test_belief_combines_perception_and_radio():
    sees = np.zeros((1, 3, 3), bool)
    heard = np.zeros((1, 3, 3), bool)
    sees[0, 1, 0] = True   # robot 1 sees the fastest robot
    heard[0, 2, 0] = True  # robot 2 only hears from it
    assert _goers("implicit", sees=sees) == [True, False, True]
    assert _goers("explicit", heard=heard) == [True, True, False]
    assert _goers("implicit+belief", sees=sees, heard=heard) == [True, False, False]
    assert success(np.array([[True, False, False]])).tolist() == [True]


def test_unknown_strategy_is_a_clear_error():
    with pytest.raises(ValueError, match="implicit"):
        knowledge("telepathy", OWN)
    with pytest.raises(ValueError, match="strategy"):
        CambadaTeam({"coordination": {"strategy": "telepathy"}})


def _strikers(sensing=None, radio=None, **params):
    """Striker count after a few cycles: three field players around a free ball (``params``
    for `CambadaParams.from_dict`; ``sensing``, ``radio``: the blue team's env sections)."""
    env = SoccerVectorEnv(num_fields=1, team_size=4, controlled="blue", opponent="static", autoreset=False,
                          sensing=None if sensing is None else {"blue": sensing},
                          radio=None if radio is None else {"blue": radio})
    env.reset(seed=0)
    # All three face the ball (so a narrow view still sees it) and none faces another.
    place(env, ball=(2.0, 0.0), robots={"blue_1": (0.0, 3.0, -0.98), "blue_2": (0.5, -5.0, 1.28),
                                        "blue_3": (4.5, 0.5, 2.94)})
    team = CambadaTeam(params)
    team.reset(0, "blue", env.sizes, 1)
    for _ in range(4):
        env.step(team.act(env.team_view(0)))
    return int(team.approaching[0, 1:].sum())


def test_team_strategies_with_and_without_information():
    assert _strikers() == 1
    for s in STRATEGIES:
        assert _strikers(strategy=s) == 1
    # No radio: explicit robots hear nothing and all go; implicit is unaffected.
    assert _strikers(strategy="explicit", radio={"quality": 0.0}) == 3
    assert _strikers(strategy="implicit", radio={"quality": 0.0}) == 1
    # Tunnel vision (the ball, no teammate): implicit robots all go; belief uses the radio.
    blind = {"fov": 30.0}
    assert _strikers(strategy="implicit", sensing=blind) == 3
    assert _strikers(strategy="implicit+belief", sensing=blind) == 1


def test_static_experiment_has_the_seeds_shape():
    res = bench.static(robots=3, trials=200, predictor="analytic", progress=False)
    sh = res["shape"]
    assert bench.check_shape(sh, r_min=0.85, spread_max=8.0, margin_min=-6.0) == [], sh
    ex, im, be = (res["success"][s] for s in STRATEGIES)
    assert ex[-1].min() == 1.0 and ex[0].max() == 0.0       # lossless radio: always; no radio: never
    assert im[:, 0].max() == 0.0 and im[:, -1].min() > 0.9  # blind: never; all-round view: nearly always
    assert be[0, 0] == 0.0 and be[-1, 0] == 1.0


def test_dynamic_experiment_logs_decisions_and_fits_a_tree(tmp_path):
    res = bench.dynamic(fields=2, duration=16.0, predictor="analytic", progress=False)
    assert res["decisions"] > 200
    assert 0.7 < res["success"] <= 1.0
    assert len(res["dt"]) == len(res["ok"]) == res["decisions"]
    assert (res["dt"] >= 0).all()
    tree = res["tree"]
    assert 1 <= len(tree["thresholds"]) <= 3
    assert sum(leaf["decisions"] for leaf in tree["leaves"]) == res["decisions"]
    files = bench.write_dynamic(res, tmp_path)
    assert all(p.exists() for p in files)


def test_tree_finds_a_planted_threshold():
    rng = np.random.default_rng(0)
    dt = rng.uniform(0, 3, 5000)
    ok = np.where(dt < 0.5, rng.random(5000) < 0.3, rng.random(5000) < 0.99)
    tree = bench.fit_tree(dt, ok)
    assert abs(tree["fail_below"] - 0.5) < 0.1


def test_coordination_benchmark_cli_quick(tmp_path, capsys):
    from soccer_env.cli import main

    code = main(["bench", "coordination", "static", "--quick", "--predictor", "analytic", "--out", str(tmp_path)])
    assert code == 0
    assert (tmp_path / "static.csv").exists()
    assert "explicit_r_quality" in capsys.readouterr().out


def _grid_cli(tmp_path, *teams, extra=()):
    from benchmarks.coordination_grid import run

    return run(["--teams", *teams, "--quick", "--qualities", "0", "1", "--fovs", "90", "360", "--json",
                "--out", str(tmp_path), *extra])


def _check_grid_csv(path, teams, matches, cells=4):
    import csv

    from benchmarks.coordination_grid import COLUMNS

    with path.open() as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0]) == COLUMNS
    assert [r["team"] for r in rows] == [t for t in teams for _ in range(cells)]
    assert len({(r["team"], r["quality"], r["fov"]) for r in rows}) == len(teams) * cells
    for r in rows:
        assert int(r["matches"]) == matches == int(r["wins"]) + int(r["draws"]) + int(r["losses"])
        assert float(r["gd_lo"]) <= float(r["goal_diff"]) <= float(r["gd_hi"])
        if r["success"] != "":
            shares = [float(r[k]) for k in ("success", "two_go", "none_go")]
            assert all(0 <= x <= 1 for x in shares) and abs(sum(shares) - 1) < 1e-3  # rounded to 4 places
            assert int(r["decisions"]) > 0
    return rows


def test_real_play_grid_cambada_strategy(tmp_path):
    """The quick grid for a CAMBADA strategy: every column and cell in grid.csv, W-D-L
    summing to the matches, success + two or more + none = 1; with no packet arriving every
    explicit robot goes for the ball (two or more), with a lossless radio exactly one does."""
    report, failed = _grid_cli(tmp_path, "explicit")
    assert failed == [] and report["shape"] is None and report["diff"] == {}  # no shape without the three
    rows = _check_grid_csv(tmp_path / "grid.csv", ["explicit"], matches=2)
    by = {(float(r["quality"]), float(r["fov"])): r for r in rows}
    for fov in (90.0, 360.0):
        assert float(by[0.0, fov]["success"]) < 0.2 and float(by[0.0, fov]["two_go"]) > 0.8
        assert float(by[1.0, fov]["success"]) > 0.8
    assert all(r["blue_matches"] == 1 for r in report["rows"])  # sides swapped: one match blue, one yellow
    assert report["teams"][0] == {"label": "explicit", "spec": "cambada:explicit", "has_roles": True,
                                  "own_coordination": report["teams"][0]["own_coordination"]}
    assert {p.rsplit("/", 1)[-1] for p in report["files"]} == {"grid.csv", "grid.json", "grid.png"}
    import json

    assert json.loads((tmp_path / "grid.json").read_text())["rows"] == report["rows"]


def test_real_play_grid_learned_shipped_team(tmp_path):
    """A shipped learned team (5v5, role level with role_auto, trained without the sections)
    plays the grid on the columns it was trained on (TrainedLayout) and gets the role-level
    figure; with CAMBADA's strategies beside it the diff table and grid_diff.png appear."""
    report, _ = _grid_cli(tmp_path, "explicit", "learned=shipped:role_5v5_vs_chase")
    _check_grid_csv(tmp_path / "grid.csv", ["explicit", "learned"], matches=2)
    learned = [r for r in report["rows"] if r["team"] == "learned"]
    assert all(r["success"] is not None and r["decisions"] > 0 for r in learned)
    assert report["teams"][1]["has_roles"]
    diff = report["diff"]["learned"]
    assert [(d["quality"], d["fov"]) for d in diff] == [(0.0, 90.0), (0.0, 360.0), (1.0, 90.0), (1.0, 360.0)]
    ex = {(r["quality"], r["fov"]): r for r in report["rows"] if r["team"] == "explicit"}
    for d, r in zip(diff, learned):
        assert d["goal_diff"] == pytest.approx(r["goal_diff"] - ex[d["quality"], d["fov"]]["goal_diff"])
        assert d["success"] == pytest.approx(r["success"] - ex[d["quality"], d["fov"]]["success"])
    assert [d["degraded"] for d in diff] == [True, False, False, False]
    assert (tmp_path / "grid_diff.png").exists()
    from benchmarks.results import render_coordination_grid

    rec = {"name": "coordination_grid", "date": "2026-01-02", "command": "cmd", "seconds": 1.0, "machine": "m",
           "data": {**report, "shape_met": True}}
    text = render_coordination_grid(rec)
    r = learned[0]
    assert f"| learned | 0 % | {100 * r['success']:.1f} ({100 * r['two_go']:.1f} / {100 * r['none_go']:.1f})" in text
    assert "learned minus the best of CAMBADA's strategies" in text and "2026-01-02" in text


def test_grid_trained_layout_gives_the_policy_its_trained_columns():
    """Under the sections the env appends age and radio columns after its own; the learned
    team gets the first ones (its trained layout), everything else from the view itself."""
    from benchmarks.coordination_grid import TrainedLayout, make_grid_team, trimmed_view
    from soccer_env.match import play_match

    team = make_grid_team("shipped:role_5v5_vs_chase")
    assert isinstance(team, TrainedLayout)
    seen = []
    inner_act = team.team.act
    team.team.act = lambda view: (seen.append(view), inner_act(view))[1]
    play_match(team, "cambada", duration=0.2, fields=1, sensing={"blue": {"fov": 120.0}, "yellow": None},
               radio={"blue": {"quality": 0.5}, "yellow": None})
    view = seen[0]
    k = len(team.meta.obs_features)
    assert view.obs.shape[-1] == k and tuple(view.obs_features) == tuple(team.meta.obs_features)
    assert view.sensed and view.sections["sensing"]["fov"] == 120.0
    with pytest.raises(AttributeError, match="true state"):
        view.ball_pos
    assert view.true("ball_pos").shape == (1, 3)
    full = trimmed_view(view, 3)
    assert full.obs.shape[-1] == 3 and np.array_equal(full.obs, view.obs[..., :3])


def test_grid_opponent_plays_under_full_information_unless_degraded():
    """The reference opponent has no sections (the same yardstick in every cell); with
    opponent_degraded it plays under the cell's sections like the measured team."""
    from benchmarks.coordination_grid import run_team
    from soccer_env.teams import register_team
    from agents.simple import ChaseTeam

    seen = []

    class Spy(ChaseTeam):
        def act(self, view):
            seen.append((view.sensed, view.sections))
            return super().act(view)

    register_team("grid_spy", Spy)
    for degraded in (False, True):
        seen.clear()
        res = run_team("explicit", "cambada:explicit", (0.5,), (180.0,), fields=2, duration=0.2,
                       opponent="grid_spy", opponent_degraded=degraded)
        assert res["a_blue"].tolist() == [True, False] and res["cell"].tolist() == [0, 0]
        assert {s for s, _ in seen} == {degraded}
        assert {sec["radio"] is None for _, sec in seen} == {not degraded}


def test_grid_store_resumes(tmp_path):
    """One task per team in the store; a rerun with the same store loads them (same rows)."""
    from benchmarks.coordination_grid import grid

    kw = dict(teams=["explicit", "b=implicit"], qualities=(1.0,), fovs=(360.0,), fields=2, duration=1.0,
              progress=False, store=tmp_path / "store")
    first = grid(**kw)
    assert len(list((tmp_path / "store").glob("task-*.pkl"))) == 2
    again = grid(**kw)
    assert again["rows"] == first["rows"] and again["seconds"] == first["seconds"]
    assert [t["label"] for t in first["teams"]] == ["explicit", "b"]


def test_grid_team_specs():
    """Strategy names and cambada:<strategy> are CAMBADA with that strategy; label=spec names
    an entrant; anything else a team name; a bad spec is a clear error."""
    from benchmarks.coordination_grid import main, make_grid_team, parse_team

    assert parse_team("explicit") == ("explicit", "cambada:explicit")
    assert parse_team("cambada:implicit+belief") == ("implicit+belief", "cambada:implicit+belief")
    assert parse_team("b=implicit") == ("b", "cambada:implicit")
    assert parse_team("shipped:role_5v5_vs_chase") == ("shipped:role_5v5_vs_chase", "shipped:role_5v5_vs_chase")
    assert parse_team("chase") == ("chase", "chase")
    assert parse_team("cambada") == ("cambada", "cambada")  # the default strategy, implicit+belief
    assert parse_team("cambada:strategy=explicit") == ("explicit", "cambada:strategy=explicit")
    from benchmarks.coordination_grid import strategy_of

    assert [strategy_of(s) for s in ("cambada", "cambada:implicit", "cambada:strategy=explicit,striker.tackle=false",
                                     "chase")] == ["implicit+belief", "implicit", None, None]
    assert make_grid_team("cambada:explicit").params.coordination.strategy == "explicit"
    with pytest.raises(ValueError, match="unknown CAMBADA strategy 'bogus'"):
        parse_team("cambada:bogus")
    with pytest.raises(ValueError, match="'nosuchteam' is not a team: unknown team"):
        parse_team("nosuchteam")
    with pytest.raises(ValueError, match="is not a team"):
        parse_team("learned:/nonexistent/model.zip")
    assert main(["--teams", "explicit", "nosuchteam", "--quick"]) == 2


def test_grid_diff_table_is_learned_minus_the_best_strategy():
    from benchmarks.coordination_grid import diff_table

    def row(team, q, f, gd, su):
        return {"team": team, "quality": q, "fov": f, "goal_diff": gd, "success": su}

    rows = [row("explicit", 0.0, 90.0, -1.0, 0.0), row("explicit", 1.0, 360.0, 0.5, 0.99),
            row("implicit", 0.0, 90.0, 0.2, 0.6), row("implicit", 1.0, 360.0, 0.1, 0.95),
            row("belief", 0.0, 90.0, -0.3, 0.7), row("belief", 1.0, 360.0, 0.7, 0.97),
            row("learned", 0.0, 90.0, 0.5, 0.5), row("learned", 1.0, 360.0, 0.0, None)]
    d = diff_table(rows, "learned", ["explicit", "implicit", "belief"])
    assert d[0] == pytest.approx({"quality": 0.0, "fov": 90.0, "degraded": True, "goal_diff": 0.3,
                                  "best_goal_diff": "implicit", "success": -0.2, "best_success": "belief"})
    assert d[1]["goal_diff"] == pytest.approx(-0.7) and d[1]["best_goal_diff"] == "belief"
    assert d[1]["success"] is None and not d[1]["degraded"]
    with pytest.raises(ValueError):
        diff_table(rows, "learned", [])


def test_grid_shape_figures():
    from benchmarks.coordination_grid import check_shape, shape_figures

    rates = {"explicit": np.array([[0.0, 0.0], [1.0, 1.0]]), "implicit": np.array([[0.2, 0.9], [0.2, 0.9]]),
             "implicit+belief": np.array([[0.2, 0.9], [1.0, 1.0]])}
    shape = shape_figures(rates, np.array([0.0, 1.0]), np.array([90.0, 360.0]))
    assert shape["explicit_rise_quality"] == 100.0 and shape["implicit_quality_spread"] == 0.0
    assert shape["implicit_rise_fov"] == pytest.approx(70.0)
    assert check_shape(shape) == []
    assert check_shape(dict(shape, belief_margin_min=-20.0))


def test_grid_plays_a_policy_trained_under_the_sections():
    """shipped:coordination_5v5 was trained under the grid's per-field sections: it plays a
    cell with its own layout (nothing trimmed), quietly, and gives its roles."""
    import warnings

    from benchmarks.coordination_grid import run_team

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = run_team("c", "shipped:coordination_5v5", (0.5,), (120.0,), fields=2, duration=3.0)
    assert res["has_roles"] and res["role_split"].sum() > 0
