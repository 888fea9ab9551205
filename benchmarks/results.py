"""docs/results.md from stored benchmark JSON: run a benchmark, keep its figures, render the tables.

    python -m benchmarks.results run cambada [shipped_5v5 speed ...]   # measure, write docs/results/NAME.json
    python -m benchmarks.results render                                # rewrite the tables of docs/results.md
    python -m benchmarks.results list

Each record ``docs/results/NAME.json`` holds ``{"name", "date", "command", "seconds",
"machine", "data"}``: ``data`` is what the benchmark returned (`benchmarks.cambada.run`,
`benchmarks.tournament.tournament(...).to_dict()`, `benchmarks.speed.run`). The tables of
``docs/results.md`` between ``<!-- BEGIN results:NAME -->`` and ``<!-- END results:NAME -->``
are rendered from those records only, so a table always says when and how it was measured;
a test checks they are current.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import pathlib
import platform
import time
from typing import Any, Callable

from soccer_env.docs import block_names, replace_block

ROOT = pathlib.Path(__file__).resolve().parent.parent
RECORDS = ROOT / "docs" / "results"
PAGE = ROOT / "docs" / "results.md"


# ---------------------------------------------------------------------- measuring
def _cambada() -> dict[str, Any]:
    from benchmarks.cambada import run

    return run(matches=100, duration=180.0, speed_seconds=5.0)


def _shipped(team_size: int, policy: str) -> Callable[[], dict[str, Any]]:
    def measure() -> dict[str, Any]:
        from benchmarks.tournament import tournament

        teams = {"learned": f"shipped:{policy}", "cambada": "cambada"}
        return tournament(teams, ["chase", "cambada"], matches=100, duration=180.0, team_size=team_size).to_dict()

    return measure


COORDINATION_PAIRINGS = (("learned", "cambada"), ("learned", "keeper"), ("learned", "zonal"),
                         ("cambada", "keeper"), ("cambada", "zonal"))
"""The headline pairings of the learned coordination layer (issue 18): the plain-role policy
against CAMBADA, and both against the two styles nobody tuned against."""


def _coordination_5v5() -> dict[str, Any]:
    from benchmarks.tournament import tournament

    specs = {"learned": "shipped:coordination_5v5", "cambada": "cambada", "keeper": "keeper", "zonal": "zonal"}
    pairings, config = [], None
    for a, b in COORDINATION_PAIRINGS:
        data = tournament({a: specs[a]}, {b: specs[b]}, matches=100, duration=180.0, team_size=5,
                          store=ROOT / "out" / "store_coordination_5v5").to_dict()  # a rerun resumes
        pairings += data["pairings"]
        config = config or data["config"]
    return {"pairings": pairings, "config": config}


def _tournament() -> dict[str, Any]:
    from benchmarks.tournament import tournament

    pairings, config = [], None
    for a, b in (("chase", "static"), ("chase", "random"), ("cambada", "chase")):
        data = tournament([a], [b], matches=20, duration=180.0, team_size=5).to_dict()
        pairings += data["pairings"]
        config = config or data["config"]
    return {"pairings": pairings, "config": config}


def _coordination() -> dict[str, Any]:
    import tempfile

    from benchmarks.coordination import run

    with tempfile.TemporaryDirectory() as tmp:  # the figure files are not kept
        data, failed = run(["all", "--json", "--out", tmp])
    for part in data.values():
        part.pop("files", None)
    data["shape_met"] = not failed
    return data


GRID_STORE = ROOT / "out" / "coordination_grid_store"
"""The in-play grid's task store: an interrupted `run coordination_grid` resumes per team."""


def _coordination_grid() -> dict[str, Any]:
    from benchmarks.coordination_grid import run

    out = RECORDS / "coordination_grid"  # the files are kept: grid.csv, grid.json, grid.png
    data, failed = run(["--json", "--out", str(out), "--store", str(GRID_STORE)])
    data.pop("files", None)
    data["shape_met"] = not failed
    data["shape_failed"] = failed
    return data


def _rules() -> dict[str, Any]:
    from benchmarks.rules import run

    return run(matches=100, duration=180.0, progress=True)


def _peers() -> dict[str, Any]:
    import importlib.util

    from benchmarks.peers import run

    missing = [m for m in ("vmas", "dm_control") if importlib.util.find_spec(m) is None]
    if missing:  # a record of "n/a" rows would replace the stored one
        raise SystemExit(f"the peers record needs {' and '.join(missing)}: run it in .venv-peers "
                         "(make bench-peers creates it: .venv-peers/bin/python -m benchmarks.results run peers)")
    return run(rounds=3, seconds=3.0, progress=True)


def _fidelity() -> dict[str, Any]:
    from benchmarks.fidelity import Setting, run

    names = ("ref", "dt10", "dt5_elliptic", "dt10_elliptic", "dt20", "dt20_elliptic", "dt10_it5")
    return run([Setting.parse(n) for n in names], threads=1, rounds=3, seconds=2.0, progress=True)


def _physics_game() -> dict[str, Any]:
    from benchmarks.rules import evaluate

    old_physics = {"physics_step": 0.005, "physics": {"cone": "pyramidal"}}
    out: dict[str, list] = {"old": [], "new": []}
    for key, extra in (("old", old_physics), ("new", {})):
        for b in ("chase", "cambada"):
            out[key].append(evaluate("cambada", b, 5, {"rules": "msl", **extra}, 100, 180.0))
    return out


def _speed() -> dict[str, Any]:
    from benchmarks.speed import run

    return run(seconds=3.0, fields=256, threads=2, team_size=5)


BENCHMARKS: dict[str, tuple[str, Callable[[], dict[str, Any]]]] = {
    "cambada": ("python -m benchmarks.cambada --json", _cambada),
    "shipped_5v5": ("soccer-env bench tournament learned=shipped:role_5v5_vs_chase cambada --vs chase cambada "
                    "--matches 100 --duration 180 --team-size 5", _shipped(5, "role_5v5_vs_chase")),
    "shipped_3v3": ("soccer-env bench tournament learned=shipped:role_3v3_vs_chase cambada --vs chase cambada "
                    "--matches 100 --duration 180 --team-size 3", _shipped(3, "role_3v3_vs_chase")),
    "coordination_5v5": ("soccer-env bench tournament learned=shipped:coordination_5v5 --vs cambada keeper zonal "
                         "--matches 100 --duration 180 --team-size 5, and cambada --vs keeper zonal",
                         _coordination_5v5),
    "speed": ("python -m benchmarks.speed --json", _speed),
    "rules": ("python -m benchmarks.rules --matches 100 --duration 180 --json", _rules),
    "physics_game": ("CAMBADA vs chase and vs CAMBADA, 5v5, 100 x 180 s, MSL rules, at the old physics (5 ms, "
                     "pyramidal cone) and at the defaults (10 ms, elliptic)", _physics_game),
    "peers": ("make bench-peers (python -m benchmarks.peers --rounds 3 --seconds 3, in .venv-peers)", _peers),
    "fidelity": ("python -m benchmarks.fidelity --settings ref dt10 dt5_elliptic dt10_elliptic dt20 dt20_elliptic "
                 "dt10_it5 --rounds 3 --seconds 2", _fidelity),
    "tournament": ("soccer-env bench tournament A --vs B --matches 20 --duration 180 --team-size 5, for (A, B) = "
                   "(chase, static), (chase, random), (cambada, chase)", _tournament),
    "coordination": ("python -m benchmarks.coordination all --json", _coordination),
    "coordination_grid": ("python -m benchmarks.coordination_grid --json", _coordination_grid),
}
"""Record name -> (the equivalent command, the measurement)."""


def machine() -> str:
    """The machine and the builds a record was measured with (the figures, and the
    behaviour fingerprints, depend on the MuJoCo, numpy and numba builds)."""
    import mujoco
    import numba
    import numpy

    return (f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
            f"mujoco {mujoco.__version__}, numpy {numpy.__version__}, numba {numba.__version__}")


def measure(name: str, out: pathlib.Path = RECORDS) -> pathlib.Path:
    """Run benchmark ``name`` and store its record; returns the JSON path."""
    if name not in BENCHMARKS:
        raise ValueError(f"unknown benchmark {name!r}; known: {sorted(BENCHMARKS)}")
    command, fn = BENCHMARKS[name]
    t0 = time.perf_counter()
    data = fn()
    record = {"name": name, "date": datetime.date.today().isoformat(), "command": command,
              "seconds": round(time.perf_counter() - t0, 1),
              "machine": machine(),
              "data": data}
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{name}.json"
    path.write_text(json.dumps(record, indent=1, default=float) + "\n")
    return path


def load(name: str, records: pathlib.Path = RECORDS) -> dict[str, Any]:
    """The stored record ``name``."""
    return json.loads((records / f"{name}.json").read_text())


# ---------------------------------------------------------------------- rendering
def _gd(x: float, ci: list[float]) -> str:
    return f"{x:+.2f} [{ci[0]:+.2f}, {ci[1]:+.2f}]".replace("-", "−")


def _wdl(f: dict[str, Any]) -> str:
    return f"{f['wins']}-{f['draws']}-{f['losses']}"


def _pct(x: float | None, digits: int = 0) -> str:
    return "n/a" if x is None else f"{100 * x:.{digits}f} %"


def _source(rec: dict[str, Any]) -> str:
    return (f"Measured {rec['date']} with `{rec['command']}` ({rec['machine']}; {rec['seconds']:.0f} s; "
            f"record `docs/results/{rec['name']}.json`).")


def render_cambada(rec: dict[str, Any]) -> str:
    rows = ["| pairing | W-D-L | goal diff [95 % CI] | goals for | passes done / tried | set-piece violations "
            "| coordination |", "|---|---|---|---|---|---|---|"]
    for r in rec["data"]["matches"]:
        opp = "CAMBADA" if r["opponent"] == "cambada" else r["opponent"]
        name = f"CAMBADA vs {opp} {r['team_size']}v{r['team_size']}" + (", pushing fouls" if r["pushing_fouls"] else "")
        rows.append(f"| {name} | {_wdl(r)} | {_gd(r['goal_difference'], r['gd_ci95'])} | "
                    f"{r['goals_for_per_match']:.2f} | {r['passes_completed_per_match']:.1f} / "
                    f"{r['passes_attempted_per_match']:.1f} | {r['setpiece_violations_per_match']:.2f} | "
                    f"{_pct(r['coordination_success'], 2)} |")
    text = _source(rec) + " " + (f"{rec['data']['matches'][0]['matches']} matches of "
                                 f"{rec['data']['matches'][0]['duration']:.0f} s per pairing, CAMBADA blue in half "
                                 "of them; per match, CAMBADA's own counts.\n\n") + "\n".join(rows)
    sp = rec["data"]["matches"][0]["setpieces_per_match"]
    text += ("\n\nSet pieces per match, first row: " + ", ".join(f"{k.replace('_', ' ')} {v:.1f}"
                                                                for k, v in sp.items()) + ".")
    if "speed" in rec["data"]:
        s = rec["data"]["speed"]
        text += (f"\n\nSpeed, same run: CAMBADA vs CAMBADA on {s['fields']} fields, "
                 f"{s['cambada_steps_per_s']:,.0f} field-steps/s, {s['ratio']:.2f} of the raw vector env "
                 f"({s['raw_env_steps_per_s']:,.0f}) in the same run (target ≥ {s['target']}).")
    return text


def render_tournament(rec: dict[str, Any]) -> str:
    rows = ["| A vs B | A's W-D-L | goal diff [95 % CI] | goals A / B | shots A | passes done / non-shot kicks A "
            "| possession A |", "|---|---|---|---|---|---|---|"]
    for f in rec["data"]["pairings"]:
        a, b = f["a"], f["b"]
        rows.append(f"| {a['team']} vs {b['team']} | {_wdl(f)} | {_gd(f['goal_difference'], f['gd_ci95'])} | "
                    f"{a['goals_per_match']:.2f} / {b['goals_per_match']:.2f} | {a['shots_per_match']:.1f} | "
                    f"{a['passes_completed_per_match']:.1f} / {a['passes_attempted_per_match']:.1f} | "
                    f"{_pct(a['possession'])} |")
    cfg = rec["data"]["config"]
    learned = any(f["a"]["team"] == "learned" for f in rec["data"]["pairings"])
    return (_source(rec) + f" {cfg['matches']} matches of {cfg['duration']:.0f} s per pairing, sides swapped, "
            "the same seeds for every pairing" + ("; `learned` is the shipped policy" if learned else "") + ".\n\n"
            + "\n".join(rows))


def render_speed(rec: dict[str, Any]) -> str:
    rows = ["| benchmark | env steps/s | reference steps/s | env / reference | target |", "|---|---|---|---|---|"]
    for r in rec["data"]["rows"]:
        rows.append(f"| {r['name']} | {r['env_steps_per_s']:,.0f} | {r['raw_steps_per_s']:,.0f} | "
                    f"{r['ratio']:.2f} | ≥ {r['target']} |")
    return _source(rec) + (" 5v5, random motion actions, measured in one run; the reference is raw MuJoCo on the "
                           "same model, for the sensing rows the same env without the sections.\n\n") + \
        "\n".join(rows)


def render_coordination(rec: dict[str, Any]) -> str:
    st, dy = rec["data"]["static"], rec["data"]["dynamic"]
    ref = dy["seed_reference"]
    rows = ["| experiment | measured | the seed |", "|---|---|---|",
            f"| static: explicit | success tracks radio quality (r = {st['explicit_r_quality']:.3f}); spread over "
            f"field of view {st['explicit_fov_spread']:.1f} points | tracks communication, independent of field of "
            "view |",
            f"| static: implicit | success tracks field of view (r = {st['implicit_r_fov']:.3f}); spread over quality "
            f"{st['implicit_quality_spread']:.1f} points | rises with field of view |",
            f"| static: implicit+belief | at least the better of the two at every grid point (minimum margin "
            f"{st['belief_margin_min']:.1f} points) | combines both |",
            f"| dynamic: success | {100 * dy['success']:.1f} % of {dy['decisions']:,} decisions | "
            f"{100 * ref['success']:.0f} % |",
            f"| dynamic: tree on dt | thresholds {', '.join(f'{t:.2f}' for t in dy['thresholds'])} s | failure "
            f"below {ref['fail_below']} s, success above {ref['success_above']} s |"]
    met = "met" if rec["data"]["shape_met"] else "NOT met"
    return (_source(rec) + f" {st['trials']} static trials per grid point, {st['robots']} robots, predictor "
            f"{st['predictor']}; the seed's figure-2 shape is {met}.\n\n" + "\n".join(rows))


def render_coordination_grid(rec: dict[str, Any]) -> str:
    from benchmarks.coordination_grid import table

    d = rec["data"]
    cfg, rows = d["config"], d["rows"]
    q, f = cfg["qualities"], cfg["fovs"]
    teams = [t["label"] for t in d["teams"]]
    head = "| team | quality \\ FOV | " + " | ".join(f"{x:.0f}°" for x in f) + " |"
    sep = "|---|---|" + "---|" * len(f)

    def grid_table(cell) -> list[str]:
        out = [head, sep]
        for t in teams:
            for i, qi in enumerate(q):
                out.append(f"| {t if i == 0 else ''} | {100 * qi:.0f} % | "
                           + " | ".join(cell(t, i, j) for j in range(len(f))) + " |")
        return out

    tabs = {k: {t: table(rows, t, k, q, f) for t in teams}
            for k in ("success", "two_go", "none_go", "goal_diff", "gd_hi")}

    def success(t: str, i: int, j: int) -> str:
        s = tabs["success"][t][i, j]
        if s != s:  # NaN: no roles
            return "n/a"
        return f"{100 * s:.1f} ({100 * tabs['two_go'][t][i, j]:.1f} / {100 * tabs['none_go'][t][i, j]:.1f})"

    def goals(t: str, i: int, j: int) -> str:
        g = tabs["goal_diff"][t][i, j]
        return f"{g:+.2f} ± {tabs['gd_hi'][t][i, j] - g:.2f}"

    opp = (f"`{cfg['opponent']}`" + (" under the same sections" if cfg["opponent_degraded"] else
                                     " under full information (no sections)"))
    decisions = sum(r["decisions"] for r in rows)
    times = ", ".join(f"{t} {d['seconds'][t] / 60:.0f} min" for t in teams)
    text = (_source(rec) + f" Every team 5v5 against {opp}, {cfg['fields']} matches x {cfg['duration']:.0f} s per "
            f"cell (half of them blue); only the measured team plays under the cell's sections (noise "
            f"{cfg['noise_base']} m + {cfg['noise_per_m']} m/m, no occlusion). {decisions:,} free-ball cycles; "
            f"time per team: {times}.")
    if d.get("shape") is not None:
        sh = d["shape"]
        verdict = "met" if d["shape_met"] else "NOT met: " + "; ".join(d.get("shape_failed", []))
        text += (f" The seed's figure-2 shape is {verdict} (explicit rises by {sh['explicit_rise_quality']:.1f} "
                 f"points from the lowest to the highest quality, spread over FOV {sh['explicit_fov_spread']:.1f}; "
                 f"implicit rises by {sh['implicit_rise_fov']:.1f} points from the narrowest to the widest FOV, "
                 f"spread over quality {sh['implicit_quality_spread']:.1f}; implicit+belief is at worst "
                 f"{sh['belief_margin_min']:+.1f} points from the better of the two).")
    text += ("\n\nCoordination success, % of the team's free-ball cycles with exactly one robot in a "
             "ball-approaching role (in brackets: two or more / none):\n\n" + "\n".join(grid_table(success))
             + "\n\nGoal difference per match against the reference opponent, mean ± half its 95 % interval:\n\n"
             + "\n".join(grid_table(goals)))
    for name, diff in (d.get("diff") or {}).items():
        text += (f"\n\n{name} minus the best of CAMBADA's strategies per cell (goal difference; success, points):"
                 "\n\n" + head + "\n" + sep + "\n")
        by = {(r["quality"], r["fov"]): r for r in diff}
        for i, qi in enumerate(q):
            cells = []
            for fj in f:
                r = by[(qi, fj)]
                su = "n/a" if r["success"] is None else f"{100 * r['success']:+.1f}"
                cells.append(f"{r['goal_diff']:+.2f}; {su}")
            text += f"| {name if i == 0 else ''} | {100 * qi:.0f} % | " + " | ".join(cells) + " |\n"
    return text.rstrip("\n") + "\n\n![grid](results/coordination_grid/grid.png)"


def _team(name: str) -> str:
    return "CAMBADA" if name == "cambada" else name.replace("shipped:", "")


def render_rules(rec: dict[str, Any]) -> str:
    from soccer_env.referee import INFRACTIONS

    rows = ["| A vs B | size | rules | W-D-L | A's goal diff [95 % CI] | goals A / B | infractions A / B "
            "| disallowed goals A / B |", "|---|---|---|---|---|---|---|---|"]
    for r in rec["data"]["pairings"]:
        ta, tb = r["teams"]["a"], r["teams"]["b"]
        rows.append(f"| {_team(r['a'])} vs {_team(r['b'])} | {r['team_size']}v{r['team_size']} | "
                    f"{r['rules'].replace('+', ', ')} | {_wdl(r)} | {_gd(r['goal_difference'], r['gd_ci95'])} | "
                    f"{ta['goals_per_match']:.2f} / {tb['goals_per_match']:.2f} | "
                    f"{ta['infractions_per_match']:.2f} / {tb['infractions_per_match']:.2f} | "
                    f"{ta['goal_disallowed_per_match']:.2f} / {tb['goal_disallowed_per_match']:.2f} |")
    m = rec["data"]["pairings"][0]
    rows += ["", f"Infractions per match by team under the MSL rules (pushing fouls off), averaged over its "
             f"pairings above ({m['matches']} matches of {m['duration']:.0f} s each):", "",
             "| team | " + " | ".join(INFRACTIONS) + " | total | disallowed goals |",
             "|---|" + "---|" * (len(INFRACTIONS) + 2)]
    for name, row in rec["data"]["infractions"].items():
        rows.append(f"| {_team(name)} | " + " | ".join(f"{row[e]:.2f}" for e in (*INFRACTIONS, "total",
                                                                               "goal_disallowed")) + " |")
    return "\n".join(rows) + "\n\n" + _source(rec)


def render_peers(rec: dict[str, Any]) -> str:
    from benchmarks.peers import ROWS, summary

    what = {"b1": "vector env, B = 1", "b64": "vector env, B = 64", "b256": "vector env, B = 256",
            "parallel": "`parallel_env`, random opponent", "parallel_cambada": "`parallel_env`, CAMBADA opponent",
            "scripted_b256": "vector env vs CAMBADA, B = 256", "single": "one field (B = 1)"}
    peer = {"b1": "VMAS football, 1 env", "b64": "VMAS, 64 envs", "b256": "VMAS, 256 envs",
            "parallel": "VMAS, 1 env", "parallel_cambada": "VMAS vs its AI, 1 env",
            "scripted_b256": "VMAS vs its AI, 256 envs", "single": "dm_control soccer (boxhead), 1 env"}
    rows = ["| ours | env-steps/s | peer | env-steps/s | ours / peer (per round) |", "|---|---|---|---|---|"]
    for r in summary(rec["data"]):
        ratios = ", ".join(f"{x:.2f}" for x in r["ratios"]) if r["ratios"] else "n/a"
        ratio = f"**{r['ratio']:.2f}** ({ratios})" if r["ratio"] else "n/a"
        theirs = f"{r['peer']:,.0f}" if r["peer"] else "n/a"
        rows.append(f"| {what[r['row']]} | {r['ours']:,.0f} | {peer[r['row']]} | {theirs} | {ratio} |")
    assert set(what) == set(ROWS)
    return "\n".join(rows) + "\n\n5v5, uniform random actions unless a scripted side is named; median of " \
        f"{rec['data']['rounds']} interleaved rounds. " + _source(rec)


def render_physics_game(rec: dict[str, Any]) -> str:
    rows = ["| pairing | physics | W-D-L | goal diff [95 % CI] | goals A / B | infractions A / B |",
            "|---|---|---|---|---|---|"]
    for key, label in (("old", "5 ms, pyramidal (old)"), ("new", "10 ms, elliptic (default)")):
        for r in rec["data"][key]:
            ta, tb = r["teams"]["a"], r["teams"]["b"]
            rows.append(f"| {_team(r['a'])} vs {_team(r['b'])} | {label} | {_wdl(r)} | "
                        f"{_gd(r['goal_difference'], r['gd_ci95'])} | {ta['goals_per_match']:.2f} / "
                        f"{tb['goals_per_match']:.2f} | {ta['infractions_per_match']:.2f} / "
                        f"{tb['infractions_per_match']:.2f} |")
    return "\n".join(rows) + "\n\n" + _source(rec)


def render_fidelity(rec: dict[str, Any]) -> str:
    from benchmarks.fidelity import table

    data = rec["data"]
    return table(data) + f"\nCheapest setting passing everything: `{data.get('cheapest_passing')}`. " + _source(rec)


RENDERERS: dict[str, Callable[[dict[str, Any]], str]] = {
    "cambada": render_cambada, "shipped_5v5": render_tournament, "coordination_5v5": render_tournament, "shipped_3v3": render_tournament,
    "rules": render_rules, "peers": render_peers, "fidelity": render_fidelity, "physics_game": render_physics_game,
    "speed": render_speed, "tournament": render_tournament, "coordination": render_coordination,
    "coordination_grid": render_coordination_grid,
}

def render(page: str, records: pathlib.Path = RECORDS) -> str:
    """``page`` with every ``results:NAME`` block re-rendered from its stored record."""
    for name in block_names(page, "results:"):
        if name not in RENDERERS:
            raise ValueError(f"docs/results.md has a block {name!r} with no renderer; known: {sorted(RENDERERS)}")
        page = replace_block(page, f"results:{name}", RENDERERS[name](load(name, records)), "docs/results.md")
    return page


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="benchmarks.results", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    run = sub.add_parser("run", help="measure and store records")
    run.add_argument("names", nargs="+", choices=sorted(BENCHMARKS))
    sub.add_parser("render", help="rewrite the generated tables of docs/results.md")
    sub.add_parser("list", help="the stored records")
    a = p.parse_args(argv)
    if a.cmd == "run":
        for name in a.names:
            print(f"{name}: {BENCHMARKS[name][0]} ...", flush=True)
            print(f"  wrote {measure(name)}", flush=True)
        a.cmd = "render"
    if a.cmd == "render":
        PAGE.write_text(render(PAGE.read_text()))
        print(f"rendered {PAGE}")
    if a.cmd == "list":
        for path in sorted(RECORDS.glob("*.json")):
            rec = json.loads(path.read_text())
            print(f"{rec['name']:12s} {rec['date']}  {rec['command']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
