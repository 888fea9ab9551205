"""Figures of the schema team (docs/schema.md): pairings vs chase and cambada, infractions,
and two-master / no-master fractions in play at radio quality 1.0, 0.7, 0.3.

    python -m benchmarks.schema_figures [matches] [quality_matches]

Writes the record docs/results/schema.json in the form of `benchmarks.results` records
(name, date, command, seconds, machine, data).
"""

from __future__ import annotations

import datetime
import json
import os
import pathlib
import platform
import sys
import time

from agents.schema import SchemaTeam
from soccer_env.evaluation import play_pairing

from soccer_env.referee import INFRACTIONS


def run(opp: str, matches: int, **options) -> dict:
    teams: list[SchemaTeam] = []

    def factory() -> SchemaTeam:
        t = SchemaTeam()
        teams.append(t)
        return t

    factory.__name__ = "schema"
    t0 = time.time()
    r = play_pairing(factory, opp, matches=matches, duration=180.0, team_size=5, fields=50, **options)
    f = r.figures()
    play = sum(t.stats["play_cycles"] for t in teams)
    out = {k: f[k] for k in ("teams", "matches", "wins", "draws", "losses", "goal_difference", "gd_ci95")}
    ev = f["a"]["events_per_match"]
    out["infractions_per_match"] = {k: ev[k] for k in INFRACTIONS}
    out["opponent_infractions_per_match"] = {k: f["b"]["events_per_match"][k] for k in INFRACTIONS}
    out["goals_per_match"] = ev.get("goal"), f["b"]["events_per_match"].get("goal")
    out["masters"] = {"play_cycles": play,
                      "two_masters": sum(t.stats["two_master_cycles"] for t in teams) / max(play, 1),
                      "no_master": sum(t.stats["no_master_cycles"] for t in teams) / max(play, 1)}
    for k in ("shot", "pass_completed", "pass_intercepted", "goal_disallowed"):
        out[f"{k}_per_match"] = ev.get(k), f["b"]["events_per_match"].get(k)
    out["infractions_total_per_match"] = sum(out["infractions_per_match"].values()), sum(
        out["opponent_infractions_per_match"].values())
    out["passes_per_match"] = sum(t.stats["passes"] for t in teams) / matches
    out["team_per_match"] = {k: sum(t.stats[k] for t in teams) / matches
                             for k in ("passes", "shots", "long_kicks", "releases")}
    out["options"] = {k: v for k, v in options.items()}
    out["wall_s"] = round(time.time() - t0, 1)
    print(json.dumps(out), flush=True)
    return out


if __name__ == "__main__":
    matches = int(sys.argv[1]) if len(sys.argv) > 1 else 100
    qm = int(sys.argv[2]) if len(sys.argv) > 2 else 20
    t0 = time.time()
    res = {"chase": run("chase", matches), "cambada": run("cambada", matches)}
    for q in (0.7, 0.3):
        res[f"cambada_radio_{q}"] = run("cambada", qm, radio={"quality": q})
    record = {"name": "schema", "date": datetime.date.today().isoformat(),
              "command": f"python -m benchmarks.schema_figures {matches} {qm}", "seconds": round(time.time() - t0, 1),
              "machine": f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}",
              "data": res}
    path = pathlib.Path("docs/results/schema.json")
    path.write_text(json.dumps(record, indent=2) + "\n")
    print("wrote", path)
