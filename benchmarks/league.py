"""A league: a round robin of team specs, rated with openskill, and its payoff matrix.

    python -m benchmarks.league [--teams SPEC ...] [--vs SPEC ...] [--matches 20] [--duration 180] [--json]
    soccer-env bench league --quick --out out/league_quick
    soccer-env bench league --teams chase static random --team-size 2 --matches 10 --duration 60
    soccer-env bench league --ray [ADDRESS] [--store out/store]   (docs/cluster.md)

**Matches** are `benchmarks.tournament`'s (`tournament` with ``round_robin``, itself
`soccer_env.evaluation.play_pairing`): every pair of entrants, and with ``--vs`` every entrant
against each fixed opponent too, plays ``--matches`` matches of ``--duration`` s, sides
swapped (the first team blue in ceil(matches / 2)), batch j of every pairing seeded
``seed + j`` (common random numbers). Entrants are `make_team` specs, ``label=spec`` to name
one (`DEFAULT_TEAMS` without ``--teams``).

**Ratings** (`rate`): one openskill rating per entrant (the team spec is the rated player;
its robots are not rated apart: a team spec is what one changes and compares). Every
match is a game of two one-player teams, ranked by its score, a draw a tie (equal ranks).
openskill's Weng-Lin update is sequential, so the order matters: `match_order` interleaves
the pairings (round k holds the k-th match of every pairing, a pairing's matches alternating
its sides) and shuffles each round with a generator seeded by the order seed. The model is
`PlackettLuce` with ``tau = 0`` (the teams are fixed policies: their skill does not drift
within a league, so no match should weigh more for coming late). Reported per entrant:
``mu``, ``sigma``, the ordinal ``mu - 3 sigma`` (the sort key), and how much the order
moves them: ``mu_order_sd``, the standard deviation of ``mu`` over ``orders`` seeded orders,
and ``rank_range``, the best and worst place by ordinal over those orders. The
win-probability matrix is the model's ``predict_win`` for every pair (row beats column;
the model has no draws, so read it as the expected score with a draw counted half) next to
the observed score (W + D/2) / N.

**Cross-check** without the library: every entrant's mean goal difference per match over
all its matches, with its 95 % interval (`interval95`), and its W-D-L and points.

**Payoff matrix** (`Payoff`): row team against column team, the row's mean goal difference
per match with its 95 % interval, W-D-L and score, from the row's point of view; it is
antisymmetric (the column's view is the negative, its W-D-L reversed); pairs that did not
play (two fixed opponents) are empty. Rows and columns in rating order.

Outputs in ``--out`` (default ``out/league/``): ``ratings.csv``, ``ratings.json`` (config,
ratings, win probabilities, payoff, standings and every pairing's figures; the ``--json``
output), ``payoff.csv`` (one row per ordered pair), ``payoff_matrix.csv`` (goal differences
as a matrix), ``win_probability.csv``, ``payoff.png`` (heat map of the goal difference with
the numbers in the cells) and ``matches.csv`` (one row per match, in rating order).
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import itertools
import json
import math
import pathlib
import sys
from typing import Any, Callable, Sequence

import numpy as np

from benchmarks.tournament import Teams, TournamentResult, entrants, schedule, tournament, tournament_with_bar
from soccer_env.config import parse_overrides
from soccer_env.evaluation import PairingResult, interval95
from soccer_env.teams import team_names

DEFAULT_TEAMS: tuple[str, ...] = (
    "cambada",
    "cambada-explicit=cambada:strategy=explicit",
    "cambada-defensive=cambada:formation=defensive",
    "chase",
    "schema",
    "shipped=shipped:role_5v5_vs_chase",
    "coordination_5v5=shipped:coordination_5v5",
    "keeper",
    "zonal",
)
"""The league's entrants without ``--teams``: CAMBADA as shipped; CAMBADA with explicit
coordination (who goes for the ball from the times announced over the radio only, instead
of its own perception fused with the teammates' reports); CAMBADA in its defensive
formation (the coach's positionings pulled back); chase; the schema team; the shipped
learned role policies (``shipped``: 5v5 on top of CAMBADA with "auto", trained against chase;
``coordination_5v5``: the 8 plain roles, trained in a league under degraded sensing, playing
here at full information); and the opponent styles ``keeper`` and
``zonal`` where registered (`default_teams` skips names that are not)."""

MODELS: dict[str, str] = {
    "plackett-luce": "PlackettLuce",
    "bradley-terry-full": "BradleyTerryFull",
    "bradley-terry-part": "BradleyTerryPart",
    "thurstone-mosteller-full": "ThurstoneMostellerFull",
    "thurstone-mosteller-part": "ThurstoneMostellerPart",
}
"""``--model`` names -> openskill's model classes (`openskill.models`)."""


def default_teams(team_size: int = 5, note: Callable[[str], None] | None = None) -> list[str]:
    """`DEFAULT_TEAMS` that can play: names not registered (`team_names`) are left out, and
    the shipped policy is the one of ``team_size`` (``role_NvN_vs_chase``; left out when
    none is shipped); ``note`` is told of each one left out."""
    known = set(team_names())
    out = []
    for spec in DEFAULT_TEAMS:
        label, sep, rest = spec.partition("=")
        name = (rest if sep else spec).partition(":")[0]
        if name not in known:
            if note is not None:
                note(f"league: team {name!r} is not registered here; left out")
            continue
        if name == "shipped":
            from agents.learned import SHIPPED, load_meta

            policy = rest.partition(":")[2] if sep else spec.partition(":")[2]
            if policy == "role_5v5_vs_chase":  # the "auto" policy: the one of this team size
                policy = f"role_{team_size}v{team_size}_vs_chase"
            path = SHIPPED / f"{policy}.zip"
            if not path.exists() or tuple(load_meta(path).team_size) != (team_size, team_size):
                if note is not None:
                    note(f"league: no shipped policy {policy!r} for {team_size}v{team_size}; {label!r} left out")
                continue
            spec = f"{label}=shipped:{policy}"
        out.append(spec)
    return out


def rating_model(name: str = "plackett-luce", tau: float = 0.0) -> Any:
    """An openskill model (`MODELS`) with dynamics ``tau`` (0: skills do not drift)."""
    import openskill.models

    if name not in MODELS:
        raise ValueError(f"unknown rating model {name!r}; choose one of {sorted(MODELS)}")
    if isinstance(tau, bool) or not isinstance(tau, (int, float)) or not 0.0 <= tau < math.inf:
        raise ValueError(f"tau must be a finite number >= 0, got {tau!r}")
    return getattr(openskill.models, MODELS[name])(tau=float(tau))


# ---------------------------------------------------------------------- ratings
def match_order(pairings: Sequence[PairingResult], seed: int = 0) -> list[tuple[int, int]]:
    """The order matches are rated in, as (pairing index, match index): round k holds the
    k-th match of every pairing that has one, a pairing's matches alternating its sides
    (first blue, first yellow, second blue, ...); each round's pairings in an order drawn
    by ``numpy.random.default_rng(seed)``."""
    per = []
    for p in pairings:
        blue, yellow = np.flatnonzero(p.a_blue), np.flatnonzero(~p.a_blue)
        per.append([int(i) for pair in itertools.zip_longest(blue, yellow) for i in pair if i is not None])
    rng = np.random.default_rng(seed)
    order = []
    for k in range(max((len(s) for s in per), default=0)):
        live = [j for j, s in enumerate(per) if k < len(s)]
        order.extend((int(j), per[j][k]) for j in rng.permutation(live))
    return order


def _ranks(gd: int) -> list[int]:
    """openskill ranks of (A, B) for A's goal difference (lower wins; a draw is a tie)."""
    return [0, 1] if gd > 0 else [1, 0] if gd < 0 else [0, 0]


def rate(pairings: Sequence[PairingResult], labels: Sequence[str], order: Sequence[tuple[int, int]],
         model: Any) -> dict[str, Any]:
    """openskill ratings (label -> rating object) after every match of ``pairings`` in
    ``order`` (`match_order`), each a game of two one-player teams ranked by its score."""
    ratings = {label: model.rating(name=label) for label in labels}
    for j, i in order:
        p = pairings[j]
        a, b = p.teams
        [[ra], [rb]] = model.rate([[ratings[a]], [ratings[b]]], ranks=_ranks(int(p.goal_difference[i])))
        ratings[a], ratings[b] = ra, rb
    return ratings


@dataclasses.dataclass
class Payoff:
    """The payoff matrix over ``teams`` (row's view): (K, K) arrays, NaN / 0 where a pair did
    not play and on the diagonal."""

    teams: list[str]
    goal_difference: np.ndarray
    """Mean goal difference per match, row minus column."""
    ci95_lo: np.ndarray
    ci95_hi: np.ndarray
    """The 95 % interval of that mean (Student t, `interval95`)."""
    wins: np.ndarray
    draws: np.ndarray
    losses: np.ndarray
    """Matches the row won, drew, lost against the column."""

    @property
    def matches(self) -> np.ndarray:
        return self.wins + self.draws + self.losses

    @property
    def score(self) -> np.ndarray:
        """(W + D/2) / N, NaN where the pair did not play."""
        n = self.matches
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(n > 0, (self.wins + 0.5 * self.draws) / np.maximum(n, 1), np.nan)

    @classmethod
    def from_pairings(cls, pairings: Sequence[PairingResult], teams: Sequence[str]) -> Payoff:
        k = len(teams)
        index = {t: i for i, t in enumerate(teams)}
        gd, lo, hi = (np.full((k, k), np.nan) for _ in range(3))
        w, d, l_ = (np.zeros((k, k), int) for _ in range(3))
        for p in pairings:
            a, b = index[p.teams[0]], index[p.teams[1]]
            x = p.goal_difference
            m, lo_, hi_ = interval95(x)
            gd[a, b], lo[a, b], hi[a, b] = m, lo_, hi_
            gd[b, a], lo[b, a], hi[b, a] = -m + 0.0, -hi_ + 0.0, -lo_ + 0.0  # + 0.0: no -0.0
            w[a, b], d[a, b], l_[a, b] = int((x > 0).sum()), int((x == 0).sum()), int((x < 0).sum())
            w[b, a], d[b, a], l_[b, a] = l_[a, b], d[a, b], w[a, b]
        return cls(list(teams), gd, lo, hi, w, d, l_)

    def rows(self) -> list[dict[str, Any]]:
        """One dict per ordered pair that played (row, column), for ``payoff.csv``."""
        out = []
        score = self.score
        for i, r in enumerate(self.teams):
            for j, c in enumerate(self.teams):
                if i == j or self.matches[i, j] == 0:
                    continue
                out.append({"row": r, "column": c, "matches": int(self.matches[i, j]),
                            "goal_difference": float(self.goal_difference[i, j]),
                            "gd_ci95_lo": float(self.ci95_lo[i, j]), "gd_ci95_hi": float(self.ci95_hi[i, j]),
                            "wins": int(self.wins[i, j]), "draws": int(self.draws[i, j]),
                            "losses": int(self.losses[i, j]), "score": float(score[i, j])})
        return out

    def to_dict(self) -> dict[str, Any]:
        def plain(a: np.ndarray) -> list[list[Any]]:
            return [[None if isinstance(v, float) and math.isnan(v) else v for v in row] for row in a.tolist()]

        return {"teams": self.teams, "goal_difference": plain(self.goal_difference), "gd_ci95_lo": plain(self.ci95_lo),
                "gd_ci95_hi": plain(self.ci95_hi), "wins": self.wins.tolist(), "draws": self.draws.tolist(),
                "losses": self.losses.tolist(), "matches": self.matches.tolist(), "score": plain(self.score)}


@dataclasses.dataclass
class LeagueResult:
    """A played league and its ratings (`rate_league`)."""

    tournament: TournamentResult
    model: str
    tau: float
    order_seed: int
    orders: int
    ratings: list[dict[str, Any]]
    """Per entrant, best first (ordinal, then mu): team, mu, sigma, ordinal, mu_order_sd,
    rank_range and the library-free cross-check (matches, W-D-L, points, goals, mean goal
    difference per match with its 95 % interval)."""
    win_probability: np.ndarray
    """(K, K) the model's probability that the row beats the column (rating order; NaN on the diagonal)."""
    payoff: Payoff
    order: list[tuple[int, int]]
    """(pairing index, match index) in the order the ratings were updated."""

    @property
    def teams(self) -> list[str]:
        """Entrants in rating order."""
        return [r["team"] for r in self.ratings]

    def to_dict(self) -> dict[str, Any]:
        t = self.tournament.to_dict()
        wp = [[None if i == j else float(v) for j, v in enumerate(row)] for i, row in enumerate(self.win_probability)]
        config = {**t["config"], "rating": {"library": "openskill", "version": _openskill_version(),
                                             "model": self.model, "tau": self.tau, "order_seed": self.order_seed,
                                             "orders": self.orders}}
        return {"config": config, "wall_time_s": t["wall_time_s"], "ratings": self.ratings,
                "win_probability": {"teams": self.teams, "matrix": wp}, "payoff": self.payoff.to_dict(),
                "standings": t["standings"], "pairings": t["pairings"]}

    def match_rows(self) -> list[dict[str, Any]]:
        """One row per match in rating order: its place, pairing, result for A, then the
        pairing's own per-match row (`PairingResult.match_rows`)."""
        per = [p.match_rows() for p in self.tournament.pairings]
        rows = []
        for n, (j, i) in enumerate(self.order):
            row = per[j][i]
            gd = row["goals_a"] - row["goals_b"]
            rows.append({"order": n, "pairing": j, "match": i, "result_a": "W" if gd > 0 else "L" if gd < 0 else "D",
                         **row})
        return rows

    def write(self, out: str | pathlib.Path, plot: bool = True) -> dict[str, pathlib.Path]:
        """Write the files of the module doc into ``out``; returns name -> path."""
        out = pathlib.Path(out)
        out.mkdir(parents=True, exist_ok=True)
        paths = {name: out / f"{name}.csv" for name in ("ratings", "payoff", "payoff_matrix", "win_probability",
                                                       "matches")}
        paths["json"] = out / "ratings.json"
        paths["json"].write_text(json.dumps(self.to_dict(), indent=2))
        _write_csv(paths["ratings"], [{"rank": n + 1, **{k: _cell(v) for k, v in r.items()}}
                                      for n, r in enumerate(self.ratings)])
        _write_csv(paths["payoff"], self.payoff.rows())
        _write_matrix(paths["payoff_matrix"], self.teams, self.payoff.goal_difference)
        _write_matrix(paths["win_probability"], self.teams, self.win_probability)
        _write_csv(paths["matches"], self.match_rows())
        if plot:
            paths["plot"] = out / "payoff.png"
            plot_payoff(self, paths["plot"])
        return paths


def _openskill_version() -> str:
    from importlib.metadata import version

    return version("openskill")


def _cell(v: Any) -> Any:
    return "-".join(map(str, v)) if isinstance(v, (list, tuple)) else v


def _write_csv(path: pathlib.Path, rows: list[dict[str, Any]]) -> None:
    with path.open("w", newline="") as fh:
        if rows:
            writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)


def _write_matrix(path: pathlib.Path, teams: list[str], m: np.ndarray) -> None:
    with path.open("w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["row \\ column", *teams])
        for t, row in zip(teams, m):
            writer.writerow([t, *("" if math.isnan(v) else f"{v:.6g}" for v in row)])


def rate_league(result: TournamentResult, model: str = "plackett-luce", tau: float = 0.0, seed: int = 0,
                orders: int = 16) -> LeagueResult:
    """Ratings, win probabilities and the payoff matrix of a played round robin.

    The ratings are those after the matches in the order `match_order` draws with ``seed``;
    ``orders`` >= 1 orders (seeds ``seed``, ``seed + 1``, ...) give each entrant's
    ``mu_order_sd`` and ``rank_range`` (the first of them is the reported one)."""
    if isinstance(orders, bool) or not isinstance(orders, int) or orders < 1:
        raise ValueError(f"orders must be an int >= 1, got {orders!r}")
    pairings = result.pairings
    labels = list(dict.fromkeys(t for p in pairings for t in p.teams))
    m = rating_model(model, tau)
    runs = []
    for k in range(orders):
        order = match_order(pairings, seed + k)
        runs.append((order, rate(pairings, labels, order, m)))
    order, ratings = runs[0]
    mus = np.array([[r[t].mu for t in labels] for _, r in runs])
    ords = np.array([[r[t].ordinal() for t in labels] for _, r in runs])
    places = np.argsort(np.argsort(-ords, axis=1, kind="stable"), axis=1, kind="stable") + 1  # 1 = best
    table = {row["team"]: row for row in result.standings()}
    gd_by_team: dict[str, list[np.ndarray]] = {t: [] for t in labels}
    for p in pairings:
        gd_by_team[p.teams[0]].append(p.goal_difference)
        gd_by_team[p.teams[1]].append(-p.goal_difference)
    specs = result.config.get("specs", {})
    rows = []
    for n, t in enumerate(labels):
        r, s = ratings[t], table[t]
        mean, lo, hi = interval95(np.concatenate(gd_by_team[t]))
        rows.append({"team": t, "mu": float(r.mu), "sigma": float(r.sigma), "ordinal": float(r.ordinal()),
                     "mu_order_sd": float(mus[:, n].std()), "rank_range": [int(places[:, n].min()),
                                                                           int(places[:, n].max())],
                     "matches": s["matches"], "wins": s["wins"], "draws": s["draws"], "losses": s["losses"],
                     "points": s["points"], "goals_for": s["goals_for"], "goals_against": s["goals_against"],
                     "goal_difference_per_match": mean, "gd_ci95_lo": lo, "gd_ci95_hi": hi,
                     "spec": specs.get(t, t)})
    rows.sort(key=lambda r: (-r["ordinal"], -r["mu"], r["team"]))
    teams = [r["team"] for r in rows]
    k = len(teams)
    wp = np.full((k, k), np.nan)
    for i, j in itertools.permutations(range(k), 2):
        wp[i, j] = m.predict_win([[ratings[teams[i]]], [ratings[teams[j]]]])[0]
    return LeagueResult(result, model, float(tau), seed, orders, rows, wp, Payoff.from_pairings(pairings, teams),
                        order)


def league(teams: Teams | None = None, opponents: Teams | None = None, matches: int = 20, duration: float = 180.0,
           team_size: int = 5, seed: int = 0, order_seed: int | None = None, model: str = "plackett-luce",
           tau: float = 0.0, orders: int = 16, bar: bool = False, note: Callable[[str], None] | None = None,
           **kwargs: Any) -> LeagueResult:
    """Play a league and rate it: the round robin over ``teams`` (default `default_teams`),
    and every team against each of ``opponents``, through `benchmarks.tournament.tournament`
    (``kwargs``: its ``fields``, ``nthread``, ``ray``, ``store``, env options, ...); then
    `rate_league` with ``order_seed`` (default ``seed``). ``bar``: a rich progress bar."""
    if teams is None:
        teams = default_teams(team_size, note)
    rating_model(model, tau)  # a bad model fails before any match
    play = tournament_with_bar if bar else tournament
    if bar:
        kwargs.setdefault("title", "league")
    result = play(teams, opponents, matches=matches, duration=duration, team_size=team_size, seed=seed,
                  round_robin=True, **kwargs)
    return rate_league(result, model, tau, seed if order_seed is None else order_seed, orders)


# ---------------------------------------------------------------------- output
COLOUR_LIMIT = 2.0
"""Goal difference per match at which the payoff heat map's colours saturate (so that the
close pairings stay readable next to a lopsided one; every cell has its number)."""

def plot_payoff(result: LeagueResult, path: str | pathlib.Path) -> None:
    """Heat map of the payoff matrix: the row's mean goal difference per match against the
    column, a diverging colour map centred at 0 (saturating at ±`COLOUR_LIMIT`), each cell
    with its value and W-D-L."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    p = result.payoff
    k = len(p.teams)
    gd = p.goal_difference
    finite = gd[np.isfinite(gd)]
    largest = float(np.abs(finite).max()) if finite.size else 1.0
    vmax = float(np.clip(largest, 0.5, COLOUR_LIMIT))  # beyond ±COLOUR_LIMIT the colour saturates, the number tells
    fig, ax = plt.subplots(figsize=(2.0 + 1.25 * k, 1.6 + 1.0 * k))
    cmap = matplotlib.colormaps["RdBu"].with_extremes(bad="#dddddd")  # grey: the diagonal, pairs not played
    im = ax.imshow(np.ma.masked_invalid(gd), cmap=cmap, vmin=-vmax, vmax=vmax)
    for i, j in itertools.product(range(k), range(k)):
        if i == j or not np.isfinite(gd[i, j]):
            continue
        dark = abs(gd[i, j]) > 0.6 * vmax
        ax.text(j, i, f"{gd[i, j]:+.2f}\n{p.wins[i, j]}-{p.draws[i, j]}-{p.losses[i, j]}", ha="center",
                va="center", fontsize=8, color="w" if dark else "k")
    labels = [f"{t} ({n + 1})" for n, t in enumerate(p.teams)]
    ax.set_xticks(range(k), labels, rotation=35, ha="right")
    ax.set_yticks(range(k), labels)
    ax.set_xlabel("column team")
    ax.set_ylabel("row team (rating order)")
    cfg = result.tournament.config
    size = cfg["team_size"]
    n = int(p.matches.max()) if k else 0
    ax.set_title(f"goal difference per match, row's view (W-D-L)\n{n} matches of {cfg['duration']:.0f} s per "
                 f"pairing, {size[0]}v{size[1]}, sides swapped", fontsize=10)
    fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04, label="mean goal difference per match",
                 extend="both" if largest > vmax else "neither")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def print_tables(result: LeagueResult, console: Any = None) -> None:
    """Rich tables: the ratings (with the goal-difference cross-check), the payoff matrix and
    the win probabilities."""
    from rich.console import Console
    from rich.table import Table

    console = console or Console()
    cfg = result.tournament.config
    size = cfg["team_size"]
    n = int(result.payoff.matches.max()) if result.teams else 0
    title = (f"league ratings: openskill {result.model} (tau {result.tau:g}), order seed {result.order_seed}; "
             f"{n} matches of {cfg['duration']:.0f} s per pairing, {size[0]}v{size[1]}")
    table = Table(title=title)
    for col in ("#", "team", "mu", "sigma", "ordinal", "mu sd (orders)", "rank range", "matches", "W-D-L", "points",
                "goal diff / match [95% CI]"):
        table.add_column(col, justify="left" if col == "team" else "right", no_wrap=True)
    for k, r in enumerate(result.ratings, 1):
        lo, hi = r["rank_range"]
        table.add_row(str(k), r["team"], f"{r['mu']:.2f}", f"{r['sigma']:.2f}", f"{r['ordinal']:.2f}",
                      f"{r['mu_order_sd']:.2f}", f"{lo}-{hi}" if lo != hi else str(lo), str(r["matches"]),
                      f"{r['wins']}-{r['draws']}-{r['losses']}", str(r["points"]),
                      f"{r['goal_difference_per_match']:+.2f} [{r['gd_ci95_lo']:+.2f}, {r['gd_ci95_hi']:+.2f}]")
    console.print(table)
    p = result.payoff
    teams = p.teams
    short = [f"{t[:14]} ({k})" for k, t in enumerate(teams, 1)]
    pay = Table(title="payoff: row's mean goal difference per match against the column [95% CI], W-D-L")
    pay.add_column("row \\ column", no_wrap=True)
    for s in short:
        pay.add_column(s, justify="right")
    for i, t in enumerate(teams):
        cells = []
        for j in range(len(teams)):
            if i == j:
                cells.append("")
            elif p.matches[i, j] == 0:
                cells.append("-")
            else:
                g = p.goal_difference[i, j]
                colour = "green" if p.ci95_lo[i, j] > 0 else "red" if p.ci95_hi[i, j] < 0 else "default"
                cells.append(f"[{colour}]{g:+.2f}[/{colour}]\n[{p.ci95_lo[i, j]:+.1f}, {p.ci95_hi[i, j]:+.1f}]\n"
                             f"{p.wins[i, j]}-{p.draws[i, j]}-{p.losses[i, j]}")
        pay.add_row(short[i], *cells)
    console.print(pay)
    wp = Table(title="win probability from the ratings (row beats column; observed score (W + D/2) / N)")
    wp.add_column("row \\ column", no_wrap=True)
    for s in short:
        wp.add_column(s, justify="right")
    score = p.score
    for i in range(len(teams)):
        cells = ["" if i == j else f"{result.win_probability[i, j]:.2f}"
                 + ("" if math.isnan(score[i, j]) else f" ({score[i, j]:.2f})") for j in range(len(teams))]
        wp.add_row(short[i], *cells)
    console.print(wp)
    console.print(f"wall time {result.tournament.wall_time:.1f} s")


def main(argv: list[str] | None = None) -> int:
    """Command line (see the module doc and ``--help``)."""
    parser = argparse.ArgumentParser(prog="soccer-env bench league", description=__doc__.split("\n")[0])
    parser.add_argument("--teams", nargs="+", metavar="SPEC",
                        help="entrants (make_team specs, optionally LABEL=SPEC; cambada:key=value,... for a CAMBADA "
                             "variant); default: " + " ".join(DEFAULT_TEAMS) + " (unregistered names left out)")
    parser.add_argument("--vs", nargs="+", metavar="SPEC",
                        help="fixed opponents: every entrant also plays each of these (they do not play each other)")
    parser.add_argument("--matches", type=int, default=20, help="matches per pairing (sides swapped in half)")
    parser.add_argument("--duration", type=float, default=180.0, help="simulated seconds per match")
    parser.add_argument("--team-size", type=int, default=5, help="robots per side")
    parser.add_argument("--fields", type=int, default=32, help="largest number of matches played at once")
    parser.add_argument("--seed", type=int, default=0, help="match seeds (batch j of a pairing: seed + j)")
    parser.add_argument("--order-seed", type=int, default=None,
                        help="seed of the order the matches are rated in (default: --seed)")
    parser.add_argument("--orders", type=int, default=16,
                        help="orders rated to measure the order's effect (mu sd, rank range); the first is reported")
    parser.add_argument("--model", default="plackett-luce", choices=sorted(MODELS), help="openskill model")
    parser.add_argument("--tau", type=float, default=0.0,
                        help="openskill's dynamics (sigma added before every match; 0: fixed skills)")
    from benchmarks.tournament import add_run_options

    add_run_options(parser, "out/league", "2 matches of 10 s per pairing (a smoke run)")
    args = parser.parse_args(argv)
    if args.quick:
        args.matches, args.duration = 2, 10.0

    def note(text: str) -> None:
        print(text, file=sys.stderr)

    try:
        env_options = parse_overrides(args.env)
        teams = args.teams if args.teams else default_teams(args.team_size, note)
        ts = entrants(teams)
        os_ = entrants(args.vs) if args.vs else None
        schedule(ts, os_, round_robin=True)
        rating_model(args.model, args.tau)
        if args.orders < 1:
            raise ValueError(f"--orders must be >= 1, got {args.orders}")
    except (ValueError, TypeError) as err:
        parser.exit(2, f"soccer-env bench league: error: {err}\n")
    try:
        result = league(ts, os_, matches=args.matches, duration=args.duration, team_size=args.team_size,
                        seed=args.seed, order_seed=args.order_seed, model=args.model, tau=args.tau,
                        orders=args.orders, bar=True, fields=args.fields,
                        nthread=(0 if args.ray is None else 1) if args.threads is None else args.threads,
                        ray=args.ray, store=args.store, **env_options)
    except (ValueError, TypeError, ImportError) as err:  # e.g. a learned team trained for other team sizes
        parser.exit(2, f"soccer-env bench league: error: {err}\n")
    from benchmarks.tournament import report

    return report(result, args, print_tables, width=200)  # the matrix wants room


__all__ = ["DEFAULT_TEAMS", "MODELS", "LeagueResult", "Payoff", "default_teams", "league", "main", "match_order",
           "plot_payoff", "print_tables", "rate", "rate_league", "rating_model"]


if __name__ == "__main__":
    raise SystemExit(main())
