"""Tournaments between TeamPolicies: a round robin, or some teams against a list.

    python -m benchmarks.tournament chase static random [--matches 20] [--duration 180] [--json]
    soccer-env bench tournament cambada --vs chase random static [--team-size 3] [--out out/tournament]
    soccer-env bench tournament chase static random --ray [ADDRESS] [--store out/store]   (docs/cluster.md)

Teams are anything `soccer_env.teams.make_team` accepts (registered names: ``cambada``,
``chase``, ``random``, ``static``, ``learned:path.zip``, ...) and, from Python, TeamPolicy
objects or factories (a class or a zero-argument callable returning a TeamPolicy).

**Matches and figures** are `soccer_env.evaluation`'s (`play_pairing`, `PairingResult.figures`;
its module doc defines every figure): every pairing (A, B) plays ``matches`` matches of
``duration`` simulated seconds, A blue in ceil(matches / 2) of them, batch j of a pairing
seeded ``seed + j`` (the same seeds for every pairing: common random numbers). Every
figure of a team is from its own perspective, whichever side it played.

Outputs (`main`): a rich table on the console, ``--json`` (all figures, to stdout), and in
``--out`` (default ``out/tournament/``): ``tournament.json``, ``pairings.csv`` (one row per
pairing), ``matches.csv`` (one row per match) and ``tournament.png`` (goal difference with
its 95 % interval, and wins/draws/losses, per pairing).
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import itertools
import json
import pathlib
import time
from typing import Any, Callable, Mapping, Sequence, Union

import numpy as np

from soccer_env.evaluation import (ORIGINS, SPLIT, BatchSpec, Criterion, Entrant, GoingForBall, MatchRecorder,
                                   RankedGoingForBall, PairingResult, TeamSpec,
                                   batches, check_portable, combine, entrant, interval95, plan_pairing, play_pairing,
                                   run_batch, t975)
from soccer_env.evaluation import team_sizes as _sizes
from soccer_env.config import parse_overrides
from soccer_env.plan import RAY_HELP


def entrants(teams: Sequence[TeamSpec] | Mapping[str, TeamSpec]) -> list[Entrant]:
    """Entrants from a list of specs or a mapping label -> spec; repeated labels get
    ``#2``, ``#3``, ... appended."""
    items = list(teams.items()) if isinstance(teams, Mapping) else [(None, s) for s in teams]
    out: list[Entrant] = []
    seen: dict[str, int] = {}
    for label, spec in items:
        e = entrant(spec, label)
        seen[e.label] = seen.get(e.label, 0) + 1
        if seen[e.label] > 1:
            e = Entrant(f"{e.label}#{seen[e.label]}", e.spec)
        out.append(e)
    return out


def schedule(teams: Sequence[Entrant], opponents: Sequence[Entrant] | None = None,
             round_robin: bool = False) -> list[tuple[Entrant, Entrant]]:
    """Pairings: every unordered pair of ``teams`` (round robin), or with ``opponents``
    every team against every opponent (a team never meets its own label); with both
    ``opponents`` and ``round_robin``, the round robin first, then every team against every
    opponent (a pair of labels meets once)."""
    if opponents is None or round_robin:
        if len(teams) < 2 and not opponents:
            raise ValueError("a round robin needs at least two teams (or give opponents)")
        pairs = list(itertools.combinations(teams, 2))
        if opponents:
            met = {frozenset((a.label, b.label)) for a, b in pairs}
            for t in teams:
                for o in opponents:
                    key = frozenset((t.label, o.label))
                    if t.label != o.label and key not in met:
                        met.add(key)
                        pairs.append((t, o))
        return pairs
    pairs = [(t, o) for t in teams for o in opponents if t.label != o.label]
    if not pairs:
        raise ValueError("no pairings: every opponent has the team's label")
    return pairs


@dataclasses.dataclass
class TournamentResult:
    """Pairing results and the standings of a tournament."""

    pairings: list[PairingResult]
    config: dict[str, Any]
    wall_time: float
    """Seconds of wall time for the whole tournament."""

    def standings(self) -> list[dict[str, Any]]:
        """Per team over all its pairings: matches, W/D/L, points (3 a win, 1 a draw), goals
        for and against, mean goal difference per match; sorted by points, then goal difference."""
        table: dict[str, dict[str, Any]] = {}
        for p in self.pairings:
            for k in (0, 1):
                gd = p.goal_difference * (1 if k == 0 else -1)
                row = table.setdefault(p.teams[k], {"team": p.teams[k], "matches": 0, "wins": 0, "draws": 0,
                                                    "losses": 0, "goals_for": 0, "goals_against": 0})
                row["matches"] += len(gd)
                row["wins"] += int((gd > 0).sum())
                row["draws"] += int((gd == 0).sum())
                row["losses"] += int((gd < 0).sum())
                row["goals_for"] += int(p.goals[:, k].sum())
                row["goals_against"] += int(p.goals[:, 1 - k].sum())
        rows = list(table.values())
        for row in rows:
            row["points"] = 3 * row["wins"] + row["draws"]
            row["goal_difference_per_match"] = (row["goals_for"] - row["goals_against"]) / row["matches"]
        return sorted(rows, key=lambda r: (-r["points"], -r["goal_difference_per_match"], r["team"]))

    def to_dict(self) -> dict[str, Any]:
        """Everything as plain JSON types."""
        return {"config": self.config, "wall_time_s": self.wall_time,
                "pairings": [p.figures() for p in self.pairings], "standings": self.standings()}

    def write(self, out: str | pathlib.Path, plot: bool = True) -> dict[str, pathlib.Path]:
        """Write ``tournament.json``, ``pairings.csv``, ``matches.csv`` and (``plot``)
        ``tournament.png`` into ``out``; returns name -> path."""
        out = pathlib.Path(out)
        out.mkdir(parents=True, exist_ok=True)
        paths = {"json": out / "tournament.json", "pairings_csv": out / "pairings.csv",
                 "matches_csv": out / "matches.csv"}
        data = self.to_dict()
        paths["json"].write_text(json.dumps(data, indent=2))
        _write_csv(paths["pairings_csv"], [_flat_pairing(f) for f in data["pairings"]])
        _write_csv(paths["matches_csv"], [row for p in self.pairings for row in p.match_rows()])
        if plot:
            paths["plot"] = out / "tournament.png"
            plot_tournament(data["pairings"], paths["plot"])
        return paths


def _criterion_dict(criterion: Criterion) -> dict[str, Any]:
    """The kinematic criterion of a tournament's config: its class name and parameters."""
    params = dataclasses.asdict(criterion) if dataclasses.is_dataclass(criterion) else {}
    return {"name": getattr(criterion, "__name__", type(criterion).__name__), **params}


def _flat_pairing(f: dict[str, Any]) -> dict[str, Any]:
    """One CSV row of a pairing's figures (nested per-team figures prefixed a_ / b_)."""
    row = {"a": f["teams"][0], "b": f["teams"][1], "size_a": f["team_size"][0], "size_b": f["team_size"][1],
           "matches": f["matches"], "duration_s": f["duration"], "wins": f["wins"], "draws": f["draws"],
           "losses": f["losses"], "win_rate": f["win_rate"], "goal_difference": f["goal_difference"],
           "gd_ci95_lo": f["gd_ci95"][0], "gd_ci95_hi": f["gd_ci95"][1], "in_play_fraction": f["in_play_fraction"],
           "a_as_blue_wdl": "{wins}-{draws}-{losses}".format(**f["a_as_blue"]),
           "a_as_yellow_wdl": "{wins}-{draws}-{losses}".format(**f["a_as_yellow"])}
    for side in "ab":
        for key, value in f[side].items():
            if key == "goals_by_origin":
                row.update({f"{side}_goals_after_{name}": v for name, v in value.items()})
            elif key in ("coordination_role_split", "coordination_kinematic_split"):
                row.update({f"{side}_{key}_{name}": "" if value is None else value[name] for name in SPLIT})
            elif key == "coordination_confusion":  # role-level class, then kinematic class
                row.update({f"{side}_coordination_confusion_{r}_{c}": "" if value is None else value[r][c]
                            for r in SPLIT for c in SPLIT})
            elif key not in ("team", "events_per_match"):
                row[f"{side}_{key}"] = "" if value is None else value
    row["wall_time_s"] = f["wall_time_s"]
    return row


def _write_csv(path: pathlib.Path, rows: list[dict[str, Any]]) -> None:
    with path.open("w", newline="") as fh:
        if not rows:
            return
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def plot_tournament(pairings: list[dict[str, Any]], path: str | pathlib.Path) -> None:
    """Two panels per pairing (``figures()`` dicts): A's mean goal difference with its 95 %
    interval as error bars, and A's wins/draws/losses as a stacked fraction of matches."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = [f"{f['teams'][0]} vs {f['teams'][1]}" for f in pairings]
    y = np.arange(len(pairings))
    gd = np.array([f["goal_difference"] for f in pairings])
    lo = np.array([f["gd_ci95"][0] for f in pairings])
    hi = np.array([f["gd_ci95"][1] for f in pairings])
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 1.2 + 0.45 * len(pairings)), sharey=True)
    ax1.barh(y, gd, xerr=np.stack([gd - lo, hi - gd]), color=np.where(gd >= 0, "tab:blue", "tab:red"), capsize=3)
    ax1.axvline(0.0, color="k", lw=0.8)
    ax1.set_yticks(y, labels)
    ax1.invert_yaxis()
    ax1.set_xlabel("goal difference per match (first team's view), 95 % CI")
    left = np.zeros(len(pairings))
    for key, colour in (("wins", "tab:green"), ("draws", "tab:gray"), ("losses", "tab:red")):
        frac = np.array([f[key] / f["matches"] for f in pairings])
        ax2.barh(y, frac, left=left, color=colour, label=key)
        for i, f in enumerate(pairings):
            if f[key]:
                ax2.text(left[i] + frac[i] / 2, y[i], str(f[key]), ha="center", va="center", fontsize=8, color="w")
        left += frac
    ax2.set_xlim(0, 1)
    ax2.set_xlabel("fraction of matches (first team's wins / draws / losses)")
    ax2.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=3, fontsize=8, frameon=False)
    fig.suptitle(f"{pairings[0]['matches']} matches of {pairings[0]['duration']:.0f} s per pairing, sides swapped"
                 if pairings else "tournament")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


Teams = Union[Sequence[TeamSpec], Mapping[str, TeamSpec]]
"""A list of team specs, or a mapping label -> spec."""


def tournament(teams: Teams, opponents: Teams | None = None, matches: int = 20, duration: float = 180.0,
               team_size: int | tuple[int, int] = 5, fields: int = 32, seed: int = 0, nthread: int = 0,
               criterion: Criterion | None = None, progress: Callable[[str, int], None] | None = None,
               ray: str | None = None, store: str | pathlib.Path | None = None,
               on_task: Callable[[int, int], None] | None = None, round_robin: bool = False,
               **options: Any) -> TournamentResult:
    """A round robin over ``teams``, or every team of ``teams`` against every one of
    ``opponents`` (with ``round_robin`` both: `schedule`); see `play_pairing` for the
    arguments (``team_size`` a pair: robots of
    the first and of the second team of every pairing). ``progress(pairing_label, steps)``
    is called as control steps are played (in this process only, not with ``ray``).
    Team specs are all checked before any match.

    All batches of all pairings form one plan (`soccer_env.plan.run_plan`): with ``ray``
    ("local" or a cluster address) they are Ray tasks shared by all workers, with the same
    figures as the local run (each batch's seed is fixed by its place in its pairing);
    ``store`` keeps finished batches for a resume; ``on_task(done, total)`` follows them."""
    from soccer_env.plan import run_plan

    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be None or a callable(pairing_label, steps), got {progress!r}")
    ts = entrants(teams)
    os_ = entrants(opponents) if opponents is not None else None
    pairs = schedule(ts, os_, round_robin)
    config = {"teams": [t.label for t in ts], "opponents": None if os_ is None else [o.label for o in os_],
              "round_robin": os_ is None or round_robin,
              "specs": {e.label: e.spec if isinstance(e.spec, str) else repr(e.spec) for e in ts + (os_ or [])},
              "matches": matches, "duration": duration, "team_size": list(_sizes(team_size)), "fields": fields,
              "seed": seed, "criterion": _criterion_dict(criterion or RankedGoingForBall()),
              "options": {k: repr(v) for k, v in options.items()}}
    plans = [plan_pairing(a, b, matches=matches, duration=duration, team_size=team_size, fields=fields, seed=seed,
                          nthread=nthread, criterion=criterion, **options) for a, b in pairs]
    specs = [s for plan in plans for s in plan]
    if ray is not None:
        check_portable(specs)
    t0 = time.perf_counter()
    if progress is None or ray is not None:
        fn: Callable[[BatchSpec], dict[str, Any]] = run_batch
    else:
        def fn(spec: BatchSpec) -> dict[str, Any]:
            label = f"{spec.a.label} vs {spec.b.label}"
            return run_batch(spec, lambda steps: progress(label, steps))
    parts = run_plan(specs, fn, ray=ray, store=store, progress=on_task)
    results, i = [], 0
    for plan in plans:
        results.append(combine(plan, parts[i:i + len(plan)]))
        i += len(plan)
    return TournamentResult(results, config, time.perf_counter() - t0)


def tournament_with_bar(teams: Teams, opponents: Teams | None = None, *, matches: int = 20, duration: float = 180.0,
                        fields: int = 32, ray: str | None = None, round_robin: bool = False, title: str = "tournament",
                        **kwargs: Any) -> TournamentResult:
    """`tournament` under a rich progress bar on stderr: control steps played in this
    process, or with ``ray`` batches done across the cluster (``title`` names the bar)."""
    from rich.console import Console
    from rich.progress import MofNCompleteColumn, Progress

    ts = entrants(teams)
    os_ = entrants(opponents) if opponents is not None else None
    n_pairs = len(schedule(ts, os_, round_robin))
    columns = (*Progress.get_default_columns(), MofNCompleteColumn())
    with Progress(*columns, console=Console(stderr=True), transient=True) as bar:
        n_batches = n_pairs * len(batches(matches, fields))
        if ray is None:  # control steps played here
            task = bar.add_task(title, total=total_steps(n_pairs, matches, fields, duration))

            def advance(label: str, steps: int) -> None:
                bar.update(task, advance=steps, description=label)
        else:  # batches done across the cluster
            task, advance = bar.add_task(f"{title} on Ray ({n_batches} batches)", total=n_batches), None

        def tasks_done(done: int, total: int) -> None:
            if ray is not None:
                bar.update(task, completed=done)

        return tournament(ts, os_, matches=matches, duration=duration, fields=fields, progress=advance, ray=ray,
                          on_task=tasks_done, round_robin=round_robin, **kwargs)


def total_steps(pairings: int, matches: int, fields: int, duration: float, control_period: float = 0.04) -> int:
    """Control steps a tournament plays (batches x steps per match), for a progress bar."""
    return pairings * len(batches(matches, fields)) * int(round(duration / control_period))


def _pct(x: float | None) -> str:
    return "n/a" if x is None else f"{100 * x:.0f}%"


def _share(x: float, team: dict[str, Any]) -> str:
    return _pct(x / team["goals_per_match"] if team["goals_per_match"] else None)


def _origins(team: dict[str, Any], top: int = 3) -> str:
    """The ``top`` restarts most goals of ``team`` came after, with their shares."""
    ranked = sorted(team["goals_by_origin"].items(), key=lambda kv: -kv[1])[:top]
    return ", ".join(f"{name.replace('_', ' ')} {_share(v, team)}" for name, v in ranked if v > 0) or "-"


def _with_split(value: float | None, split: dict[str, float] | None) -> str:
    """A coordination share with its failures: "82% (3, 15)" = one 82 %, two or more 3 %, none 15 %."""
    if value is None or split is None:
        return _pct(value)
    return f"{_pct(value)} ({100 * split['two_or_more']:.0f}, {100 * split['none']:.0f})"


def print_tables(result: TournamentResult, console: Any = None) -> None:
    """Rich tables: the pairings (first team's view), every team's figures per pairing and,
    for more than two teams, the standings."""
    from rich.console import Console
    from rich.table import Table

    console = console or Console()
    data = result.to_dict()
    cfg = data["config"]
    size = cfg["team_size"]
    table = Table(title=f"{cfg['matches']} matches of {cfg['duration']:.0f} s per pairing, {size[0]}v{size[1]}, "
                        "sides swapped (first team's view)")
    table.add_column("pairing", no_wrap=True)
    for col in ("W-D-L", "goal diff [95% CI]", "goals", "as blue", "as yellow", "time"):
        table.add_column(col, justify="right", no_wrap=True)
    for f in data["pairings"]:
        lo, hi = f["gd_ci95"]
        table.add_row(f"{f['teams'][0]} vs {f['teams'][1]}", f"{f['wins']}-{f['draws']}-{f['losses']}",
                      f"{f['goal_difference']:+.2f} [{lo:+.2f}, {hi:+.2f}]",
                      f"{f['a']['goals_per_match']:.2f}-{f['b']['goals_per_match']:.2f}",
                      "{wins}-{draws}-{losses}".format(**f["a_as_blue"]),
                      "{wins}-{draws}-{losses}".format(**f["a_as_yellow"]), f"{f['wall_time_s']:.1f} s")
    console.print(table)
    teams = Table(title="per team and pairing, own view, per match (poss.: has the ball, held: in the dribbler, "
                        "share of in-play time; coord.: one robot going for a free ball, own figure / by roles "
                        "(two or more, none) / kinematic (two or more, none); agree: role and kinematic verdicts)")
    for col in ("team", "vs"):
        teams.add_column(col, no_wrap=True)
    for col in ("goals", "shots", "passes ok/tried", "poss.", "held", "coord. own", "coord. role", "coord. kin.",
                "agree"):
        teams.add_column(col, justify="right", no_wrap=True)
    for f in data["pairings"]:
        for me, them in (("a", "b"), ("b", "a")):
            t = f[me]
            teams.add_row(t["team"], f[them]["team"], f"{t['goals_per_match']:.2f}", f"{t['shots_per_match']:.1f}",
                          f"{t['passes_completed_per_match']:.1f}/{t['passes_attempted_per_match']:.1f}",
                          _pct(t["possession"]), _pct(t["ball_held"]), _pct(t["coordination"]),
                          _with_split(t["coordination_role"], t["coordination_role_split"]),
                          _with_split(t["coordination_kinematic"], t["coordination_kinematic_split"]),
                          _pct(t["coordination_agreement"]))
    console.print(teams)
    goals = Table(title="where the goals came from (share of the team's goals: last touched by the conceding "
                        "team; the restarts they followed)")
    for col in ("team", "vs", "goals", "deflected in", "mostly after"):
        goals.add_column(col, no_wrap=col in ("team", "vs"), justify="right" if col in ("goals", "deflected in") else "left")
    for f in data["pairings"]:
        for me, them in (("a", "b"), ("b", "a")):
            t = f[me]
            goals.add_row(t["team"], f[them]["team"], f"{t['goals_per_match']:.2f}",
                          _share(t["goals_deflected_per_match"], t), _origins(t))
    console.print(goals)
    standings = data["standings"]
    if len(standings) > 2:
        st = Table(title="standings (3 points a win, 1 a draw)")
        for col in ("team", "matches", "W-D-L", "points", "goals", "goal diff / match"):
            st.add_column(col, justify="right")
        for r in standings:
            st.add_row(r["team"], str(r["matches"]), f"{r['wins']}-{r['draws']}-{r['losses']}", str(r["points"]),
                       f"{r['goals_for']}-{r['goals_against']}", f"{r['goal_difference_per_match']:+.2f}")
        console.print(st)
    console.print(f"wall time {data['wall_time_s']:.1f} s")


def add_run_options(parser: argparse.ArgumentParser, out: str, quick: str) -> None:
    """The options of a tournament-like command after its teams and seeds: physics threads,
    outputs (``--out`` default ``out``), ``--json``, ``--no-plot``, ``--quick`` (help
    ``quick``), ``--env``, ``--ray`` and ``--store``."""
    parser.add_argument("--threads", type=int, default=None,
                        help="physics threads per batch (0: all cores; default 0, with --ray 1 per task)")
    parser.add_argument("--out", default=out, help="directory for json, csv and png")
    parser.add_argument("--json", action="store_true", help="print all figures as JSON instead of tables")
    parser.add_argument("--no-plot", action="store_true")
    parser.add_argument("--quick", action="store_true", help=quick)
    parser.add_argument("--env", action="append", default=[], metavar="KEY=VALUE",
                        help="an env option for every match (dotted for sections, value as YAML), e.g. "
                             "--env sensing.fov=120 --env radio.quality=0.5 (docs/sensing.md)")
    parser.add_argument("--ray", nargs="?", const="local", default=None, metavar="ADDRESS",
                        help=RAY_HELP + "; every batch of every pairing is a task; teams by name")
    parser.add_argument("--store", default=None, metavar="DIR",
                        help="keep every finished batch in DIR as it arrives; a rerun with the same DIR resumes")


def main(argv: list[str] | None = None) -> int:
    """Command line (see the module doc and ``--help``)."""
    parser = argparse.ArgumentParser(prog="soccer-env bench tournament", description=__doc__.split("\n")[0])
    parser.add_argument("teams", nargs="+", help="team specs (cambada, chase, random, static, learned:path.zip, "
                                                 "...), optionally as LABEL=SPEC")
    parser.add_argument("--vs", nargs="+", metavar="TEAM", help="play every team against each of these instead "
                                                                "of a round robin")
    parser.add_argument("--matches", type=int, default=20, help="matches per pairing (sides swapped in half)")
    parser.add_argument("--duration", type=float, default=180.0, help="simulated seconds per match")
    parser.add_argument("--team-size", type=int, default=5, help="robots per side")
    parser.add_argument("--fields", type=int, default=32, help="largest number of matches played at once")
    parser.add_argument("--seed", type=int, default=0)
    add_run_options(parser, "out/tournament", "4 matches of 30 s per pairing")
    args = parser.parse_args(argv)
    if args.quick:
        args.matches, args.duration = 4, 30.0
    from rich.console import Console

    try:
        env_options = parse_overrides(args.env)
        ts = entrants(args.teams)
        os_ = entrants(args.vs) if args.vs else None
        schedule(ts, os_)
    except (ValueError, TypeError) as err:
        parser.exit(2, f"soccer-env bench tournament: error: {err}\n")
    try:
        result = tournament_with_bar(ts, os_, matches=args.matches, duration=args.duration, team_size=args.team_size,
                                     fields=args.fields, seed=args.seed,
                                     nthread=(0 if args.ray is None else 1) if args.threads is None else args.threads,
                                     ray=args.ray, store=args.store, **env_options)
    except (ValueError, TypeError, ImportError) as err:  # e.g. a learned team trained for other team sizes
        parser.exit(2, f"soccer-env bench tournament: error: {err}\n")
    return report(result, args, print_tables, width=120)


def report(result: Any, args: argparse.Namespace, print_tables: Any, width: int) -> int:
    """The end of a tournament-like command: write ``result`` to ``args.out``, then print it
    as JSON (``args.json``) or as tables (``print_tables(result, console)``; a console
    ``width`` characters wide when the output is not a terminal) and the files written."""
    from rich.console import Console

    paths = result.write(args.out, plot=not args.no_plot)
    if args.json:
        print(json.dumps(result.to_dict(), indent=2))
        return 0
    console = Console()
    if not console.is_terminal:  # logs and pipes: room for the tables
        console = Console(width=width)
    print_tables(result, console)
    console.print("written: " + ", ".join(str(p) for p in paths.values()))
    return 0


__all__ = ["ORIGINS", "TeamSpec", "Entrant", "GoingForBall", "RankedGoingForBall", "MatchRecorder", "PairingResult", "TournamentResult",
           "Teams", "batches", "entrant", "entrants", "interval95", "main", "play_pairing", "plot_tournament",
           "print_tables", "schedule", "t975", "total_steps", "tournament", "tournament_with_bar"]


if __name__ == "__main__":
    raise SystemExit(main())
