"""The CAMBADA baseline measured: match results, set plays, passes, coordination, speed.

    python -m benchmarks.cambada [--matches 100] [--duration 180] [--quick] [--json]

* **matches**: CAMBADA against chase-ball in 5v5, 3v3 and 1v1, and against itself in
  5v5; ``matches`` per pairing, CAMBADA on the blue side in half of them and yellow in
  the other half, all played at once on a `SoccerVectorEnv`. Reports wins/draws/losses,
  the mean goal difference with its 95 % interval (normal approximation, t for small
  samples), passes attempted (non-shot kicks) and completed, set pieces per match by
  type, set-piece violations by CAMBADA, and coordination success (fraction of
  free-ball decision cycles with exactly one Striker).
* **speed**: CAMBADA vs CAMBADA on B = 64 fields, 5v5, in field-steps/s, against the raw
  vector env (random actions, no team policy) of the same size in the same run.
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

import soccer_env
from agents.cambada import CambadaTeam

SET_PIECES = ("kickoff", "throw_in", "goal_kick", "corner", "free_kick", "dropped_ball")


def interval95(x: np.ndarray) -> tuple[float, float, float]:
    """Mean and 95 % interval of the mean (t quantile for n < 30, else normal)."""
    n = len(x)
    m = float(np.mean(x))
    if n < 2:
        return m, m, m
    t = {2: 12.71, 3: 4.30, 4: 3.18, 5: 2.78, 6: 2.57, 8: 2.36, 10: 2.26, 16: 2.13, 20: 2.09}.get(n, 1.96 if n >= 30
                                                                                                    else 2.05)
    h = t * float(np.std(x, ddof=1)) / math.sqrt(n)
    return m, m - h, m + h


def evaluate(opponent: str, team_size: int, matches: int, duration: float, seed: int = 0) -> dict:
    """CAMBADA against ``opponent`` over ``matches`` (half as blue, half as yellow)."""
    half = max(1, matches // 2)
    rows = []
    coord = []
    for side in ("blue", "yellow"):
        us = CambadaTeam()
        them = CambadaTeam() if opponent == "cambada" else opponent
        blue, yellow = (us, them) if side == "blue" else (them, us)
        r = soccer_env.play_match(blue, yellow, team_size=team_size, duration=duration, seed=seed + (side == "yellow"),
                                  fields=half)
        k = 0 if side == "blue" else 1
        gd = r.goals[:, k] - r.goals[:, 1 - k]
        ev = {name: r.events[name][:, k] for name in r.events}
        ev_them = {name: r.events[name][:, 1 - k] for name in r.events}
        rows.append((gd, ev, ev_them))
        coord.append(us.coordination_success)
    gd = np.concatenate([g for g, _, _ in rows])
    ev = {name: np.concatenate([e[name] for _, e, _ in rows]) for name in rows[0][1]}
    mean, lo, hi = interval95(gd)
    n = len(gd)
    attempted = ev["kick"] - ev["shot"]
    return {
        "opponent": opponent, "team_size": team_size, "matches": n, "duration": duration,
        "wins": int((gd > 0).sum()), "draws": int((gd == 0).sum()), "losses": int((gd < 0).sum()),
        "win_rate": float((gd > 0).mean()), "goal_difference": mean, "gd_ci95": [lo, hi],
        "goals_for_per_match": float(ev["goal"].mean()),
        "passes_attempted_per_match": float(attempted.mean()),
        "passes_completed_per_match": float(ev["pass_completed"].mean()),
        "setpieces_per_match": {s: float(ev[s].mean()) for s in SET_PIECES},
        "setpiece_violations_per_match": float(ev["setpiece_violation"].mean()),
        "double_touches_per_match": float(ev["double_touch"].mean()),
        "coordination_success": float(np.nanmean(coord)),
    }


def speed(fields: int = 64, threads: int = 2, seconds: float = 5.0) -> dict:
    """CAMBADA vs CAMBADA against the raw vector env, field-steps/s, same run."""
    def run(env, act) -> float:
        for _ in range(10):
            env.step(act())
        n, t0 = 0, time.perf_counter()
        while time.perf_counter() - t0 < seconds:
            env.step(act())
            n += 1
        return n * fields / (time.perf_counter() - t0)

    blue = CambadaTeam()
    env = soccer_env.vector_env(num_fields=fields, nthread=threads, team_size=5, opponent=CambadaTeam())
    env.reset(seed=0)
    blue.reset(1, "blue", (5, 5), fields)
    cambada = run(env, lambda: blue.act(env.team_view(0)))
    raw_env = soccer_env.vector_env(num_fields=fields, nthread=threads, team_size=5, opponent="static")
    raw_env.reset(seed=0)
    rng = np.random.default_rng(0)
    pool = rng.uniform(-1, 1, (16, fields, 5, 6))
    i = [0]

    def random_actions() -> np.ndarray:
        i[0] += 1
        return pool[i[0] % len(pool)]

    raw = run(raw_env, random_actions)
    return {"fields": fields, "threads": threads, "cambada_steps_per_s": cambada, "raw_env_steps_per_s": raw,
            "ratio": cambada / raw, "target": 0.3}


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
    pairings = [("chase", 5), ("chase", 3), ("chase", 1), ("cambada", 5)]
    results = []
    from rich.progress import Progress

    with Progress(transient=True) as progress:
        task = progress.add_task("matches", total=len(pairings))
        for opp, n in pairings:
            results.append(evaluate(opp, n, args.matches, args.duration))
            progress.advance(task)
    out = {"matches": results}
    if not args.no_speed:
        out["speed"] = speed(seconds=1.0 if args.quick else 5.0)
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
        table.add_row(r["opponent"], f"{r['team_size']}v{r['team_size']}", f"{r['wins']}-{r['draws']}-{r['losses']}",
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
        sp.add_row(f"{r['opponent']} {r['team_size']}v{r['team_size']}",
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
