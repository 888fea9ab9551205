"""The CAMBADA baseline measured: match results, set plays, passes, coordination, speed.

    python -m benchmarks.cambada [--matches 100] [--duration 180] [--quick] [--json]

* **matches**: CAMBADA against chase-ball in 5v5, 3v3 and 1v1, against itself in 5v5, and
  against chase 5v5 with pushing fouls called (`RulesSpec.pushing_fouls`); ``matches`` per
  pairing, CAMBADA on the blue side in half of them and yellow in the other half, all
  played at once on a `SoccerVectorEnv`. Reports wins/draws/losses,
  the mean goal difference with its 95 % interval (Student t), passes attempted (non-shot
  kicks) and completed, set pieces per match by type, set-piece violations by CAMBADA,
  and coordination success (fraction of free-ball decision cycles with exactly one robot
  approaching the ball, `CambadaTeam.coordination_success`). Matches and statistics come
  from `soccer_env.evaluation` (`play_pairing`, `interval95`).
* **speed**: CAMBADA vs CAMBADA on B = 64 fields, 5v5, in field-steps/s, against the raw
  vector env (random actions, no team policy) of the same size in the same run
  (`soccer_env.evaluation.teams_vs_raw`).
"""

from __future__ import annotations

import argparse
import json

from agents.cambada import CambadaTeam
from soccer_env.evaluation import Entrant, interval95, play_pairing, teams_vs_raw

__all__ = ["SET_PIECES", "evaluate", "interval95", "main", "speed"]

SET_PIECES = ("kickoff", "throw_in", "goal_kick", "corner", "free_kick", "dropped_ball")


def evaluate(opponent: str, team_size: int, matches: int, duration: float, seed: int = 0,
             pushing_fouls: bool = False) -> dict:
    """CAMBADA against ``opponent`` over ``matches`` (half as blue, half as yellow), from
    CAMBADA's perspective; the matches and statistics are `soccer_env.evaluation`'s
    (`play_pairing`, `interval95`), all matches of a side on one env. ``pushing_fouls``
    plays with `RulesSpec.pushing_fouls` on."""
    half = max(1, matches // 2)
    rules = {"pushing_fouls": True} if pushing_fouls else {}
    pairing = play_pairing(Entrant("cambada", CambadaTeam), opponent, matches=2 * half, duration=duration,
                           team_size=team_size, fields=half, seed=seed, rules=rules)
    f = pairing.figures()
    us = f["a"]
    per_match = us["events_per_match"]
    return {
        "opponent": opponent, "team_size": team_size, "pushing_fouls": pushing_fouls, "matches": f["matches"],
        "duration": duration,
        "wins": f["wins"], "draws": f["draws"], "losses": f["losses"], "win_rate": f["win_rate"],
        "goal_difference": f["goal_difference"], "gd_ci95": f["gd_ci95"],
        "goals_for_per_match": us["goals_per_match"],
        "passes_attempted_per_match": us["passes_attempted_per_match"],
        "passes_completed_per_match": us["passes_completed_per_match"],
        "setpieces_per_match": {s: per_match[s] for s in SET_PIECES},
        "setpiece_violations_per_match": per_match["setpiece_violation"],
        "double_touches_per_match": per_match["double_touch"],
        "fouls_per_match": per_match["foul"],
        "opponent_fouls_per_match": f["b"]["events_per_match"]["foul"],
        "coordination_success": us["coordination"] if us["coordination"] is not None else float("nan"),
        "possession": us["possession"],
        "coordination_kinematic": us["coordination_kinematic"],
    }


def speed(fields: int = 64, threads: int = 2, seconds: float = 5.0) -> dict:
    """CAMBADA vs CAMBADA against the raw vector env, field-steps/s, same run."""
    r = teams_vs_raw(CambadaTeam(), CambadaTeam(), fields=fields, team_size=5, nthread=threads, seconds=seconds,
                     warmup=10, seed=0)
    return {"fields": fields, "threads": threads, "cambada_steps_per_s": r["team_steps_per_s"],
            "raw_env_steps_per_s": r["raw_steps_per_s"], "ratio": r["ratio"], "target": 0.8}


PAIRINGS: tuple[tuple[str, int, bool], ...] = (("chase", 5, False), ("chase", 3, False), ("chase", 1, False),
                                               ("cambada", 5, False), ("chase", 5, True))
"""(opponent, team size, pushing fouls) of the benchmark's pairings."""


def run(matches: int = 100, duration: float = 180.0, speed_seconds: float | None = 5.0,
        progress: bool = False) -> dict:
    """Every pairing of `PAIRINGS` (`evaluate`), and `speed` unless ``speed_seconds`` is None:
    ``{"matches": [...], "speed": {...}}``."""
    import contextlib

    results = []
    if progress:
        from rich.progress import Progress

        bar = Progress(transient=True)
    with bar if progress else contextlib.nullcontext():
        task = bar.add_task("matches", total=len(PAIRINGS)) if progress else None
        for opp, n, fouls in PAIRINGS:
            results.append(evaluate(opp, n, matches, duration, pushing_fouls=fouls))
            if progress:
                bar.advance(task)
    out: dict = {"matches": results}
    if speed_seconds is not None:
        out["speed"] = speed(seconds=speed_seconds)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--matches", type=int, default=100)
    parser.add_argument("--duration", type=float, default=180.0, help="simulated seconds per match")
    parser.add_argument("--quick", action="store_true", help="4 matches of 30 s per pairing, short speed run")
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--no-speed", action="store_true")
    args = parser.parse_args(argv)
    if args.quick:
        args.matches, args.duration = 4, 30.0
    out = run(args.matches, args.duration, None if args.no_speed else (1.0 if args.quick else 5.0),
              progress=not args.json)
    results = out["matches"]
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"CAMBADA, {args.matches} matches of {args.duration:.0f} s per pairing (sides swapped)")
    for col in ("opponent", "size", "W-D-L", "win %", "goal diff [95% CI]", "passes done/tried", "violations",
                "coord."):
        table.add_column(col, justify="right")
    for r in results:
        lo, hi = r["gd_ci95"]
        name = r["opponent"] + (" (fouls)" if r["pushing_fouls"] else "")
        table.add_row(name, f"{r['team_size']}v{r['team_size']}", f"{r['wins']}-{r['draws']}-{r['losses']}",
                      f"{100 * r['win_rate']:.0f}", f"{r['goal_difference']:+.2f} [{lo:+.2f}, {hi:+.2f}]",
                      f"{r['passes_completed_per_match']:.1f}/{r['passes_attempted_per_match']:.1f}",
                      f"{r['setpiece_violations_per_match']:.2f}", f"{100 * r['coordination_success']:.1f}%")
    console = Console()
    console.print(table)
    sp = Table(title="set pieces per match (CAMBADA's own)")
    sp.add_column("pairing")
    for s in SET_PIECES:
        sp.add_column(s, justify="right")
    for r in results:
        sp.add_row(f"{r['opponent']} {r['team_size']}v{r['team_size']}" + (" (fouls)" if r["pushing_fouls"] else ""),
                   *[f"{r['setpieces_per_match'][s]:.1f}" for s in SET_PIECES])
    console.print(sp)
    if "speed" in out:
        s = out["speed"]
        console.print(f"speed, CAMBADA vs CAMBADA, B={s['fields']}, 5v5: {s['cambada_steps_per_s']:,.0f} "
                      "field-steps/s; "
                      f"raw vector env {s['raw_env_steps_per_s']:,.0f}; ratio {s['ratio']:.2f} (target {s['target']})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
