"""Figures of the opponent styles "keeper" and "zonal" (docs/styles.md): each against chase,
CAMBADA and the schema team and against each other, the infractions per match, and the cost
of one act.

    python -m benchmarks.styles [--matches 40] [--matches-3v3 20] [--duration 180] [--json]
    python -m benchmarks.styles --quick                 # 4 matches of 30 s per pairing, a short speed run
    python -m benchmarks.styles --only speed            # only the cost per act

Pairings are played by `soccer_env.evaluation.play_pairing` (A blue in half of the matches,
sides swapped; seed 0; MSL rules, full information): per pairing W-D-L, A's goal difference
with its 95 % interval (`soccer_env.evaluation.interval95`), goals per match, and per team
the infractions per match by rule (`soccer_env.referee.INFRACTIONS`, counted as
`benchmarks.rules` counts them) and the disallowed goals.

The cost per act: ``team.act(view)`` on a 5v5 env against chase, at B = 1 and B = 64
fields, in process CPU time (so a loaded machine inflates it less than wall time), the
view's perception computed beforehand; the teams measured in alternating rounds and the
median of the rounds reported. The styles' and CAMBADA's figures come from the same run.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import time
from typing import Any

import numpy as np

from soccer_env.evaluation import play_pairing
from soccer_env.referee import INFRACTIONS

PAIRINGS_5V5: tuple[tuple[str, str], ...] = (
    ("keeper", "chase"), ("keeper", "cambada"), ("keeper", "schema"),
    ("zonal", "chase"), ("zonal", "cambada"), ("zonal", "schema"),
    ("keeper", "zonal"),
)
"""(A, B) of the 5v5 pairings."""
PAIRINGS_3V3: tuple[tuple[str, str], ...] = (
    ("keeper", "chase"), ("keeper", "cambada"), ("zonal", "chase"), ("zonal", "cambada"), ("keeper", "zonal"),
)
"""(A, B) of the 3v3 pairings."""
TEAMS_TIMED = ("keeper", "zonal", "cambada", "chase")


def pairing(a: str, b: str, matches: int, duration: float, team_size: int, seed: int = 0) -> dict[str, Any]:
    """One pairing's figures (module doc)."""
    t0 = time.perf_counter()
    r = play_pairing(a, b, matches=matches, duration=duration, team_size=team_size, fields=max(1, min(32, matches // 2)),
                     seed=seed)
    f = r.figures()

    def team(k: str) -> dict[str, Any]:
        ev = f[k]["events_per_match"]
        return {"team": f[k]["team"], "goals_per_match": f[k]["goals_per_match"],
                "infractions_per_match": sum(ev[e] for e in INFRACTIONS), "by_rule": {e: ev[e] for e in INFRACTIONS},
                "goal_disallowed_per_match": ev["goal_disallowed"],
                "passes_completed_per_match": f[k]["passes_completed_per_match"]}

    out = {"a": a, "b": b, "team_size": team_size, "matches": f["matches"], "duration": duration, "wins": f["wins"],
           "draws": f["draws"], "losses": f["losses"], "goal_difference": f["goal_difference"],
           "gd_ci95": f["gd_ci95"], "teams": {"a": team("a"), "b": team("b")},
           "wall_time_s": round(time.perf_counter() - t0, 1)}
    print(json.dumps({k: out[k] for k in ("a", "b", "team_size", "matches", "wins", "draws", "losses",
                                          "goal_difference", "gd_ci95", "wall_time_s")}), flush=True)
    return out


def act_cost(teams: tuple[str, ...] = TEAMS_TIMED, fields: tuple[int, ...] = (1, 64), rounds: int = 5,
             warmup: int = 150) -> dict[str, dict[str, float]]:
    """Median µs (process time) per ``act`` of each team at each B (module doc)."""
    from soccer_env.teams import make_team
    from soccer_env.vector import SoccerVectorEnv

    out: dict[str, dict[str, float]] = {}
    for B in fields:
        setups = {}
        for name in teams:
            env = SoccerVectorEnv(num_fields=B, team_size=5, opponent="chase", nthread=1)
            env.reset(seed=0)
            team = make_team(name)
            team.reset(1, "blue", env.sizes, B)
            for _ in range(warmup):
                env.step(team.act(env.team_view(0)))
            setups[name] = (env, team)
        per = {name: [] for name in teams}
        steps = 100 if B == 1 else 25
        for _ in range(rounds):
            for name in teams:
                env, team = setups[name]
                total = 0.0
                for _ in range(steps):
                    view = env.team_view(0)
                    _ = view.pos, view.perception
                    t = time.process_time()
                    actions = team.act(view)
                    total += time.process_time() - t
                    env.step(actions)
                per[name].append(total / steps * 1e6)
        out[f"B={B}"] = {name: round(float(np.median(v)), 1) for name, v in per.items()}
        print(json.dumps({f"B={B}": out[f"B={B}"]}), flush=True)
    return out


def run(matches: int = 40, matches_3v3: int = 20, duration: float = 180.0, only: str | None = None,
        speed_rounds: int = 5) -> dict[str, Any]:
    """Every pairing and the cost per act (``only``: "pairings" or "speed")."""
    out: dict[str, Any] = {}
    if only in (None, "pairings"):
        out["pairings_5v5"] = [pairing(a, b, matches, duration, 5) for a, b in PAIRINGS_5V5]
        out["pairings_3v3"] = [pairing(a, b, matches_3v3, duration, 3) for a, b in PAIRINGS_3V3] if matches_3v3 else []
    if only in (None, "speed"):
        out["act_us"] = act_cost(rounds=speed_rounds)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--matches", type=int, default=40, help="matches per 5v5 pairing")
    parser.add_argument("--matches-3v3", type=int, default=20, help="matches per 3v3 pairing (0: none)")
    parser.add_argument("--duration", type=float, default=180.0, help="simulated seconds per match")
    parser.add_argument("--only", choices=("pairings", "speed"))
    parser.add_argument("--quick", action="store_true", help="4 matches of 30 s per pairing, 2 speed rounds")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    parser.add_argument("--out", help="also write the figures to this JSON file")
    args = parser.parse_args(argv)
    rounds = 5
    if args.quick:
        args.matches, args.matches_3v3, args.duration, rounds = 4, 2, 30.0, 2
    t0 = time.perf_counter()
    data = run(args.matches, args.matches_3v3, args.duration, args.only, rounds)
    data["seconds"] = round(time.perf_counter() - t0, 1)
    if args.out:
        pathlib.Path(args.out).write_text(json.dumps(data, indent=1, default=float) + "\n")
    if args.json:
        print(json.dumps(data, indent=1, default=float))
        return 0
    for key in ("pairings_5v5", "pairings_3v3"):
        for r in data.get(key, []):
            lo, hi = r["gd_ci95"]
            ta, tb = r["teams"]["a"], r["teams"]["b"]
            print(f"{r['a']} vs {r['b']} {r['team_size']}v{r['team_size']} ({r['matches']}): "
                  f"{r['wins']}-{r['draws']}-{r['losses']}  GD {r['goal_difference']:+.2f} [{lo:+.2f}, {hi:+.2f}]  "
                  f"goals {ta['goals_per_match']:.2f}/{tb['goals_per_match']:.2f}  "
                  f"infractions {ta['infractions_per_match']:.2f}/{tb['infractions_per_match']:.2f}")
    for b, row in data.get("act_us", {}).items():
        print(b, "  ".join(f"{k} {v:.0f} us" for k, v in row.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
