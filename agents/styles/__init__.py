"""Opponent styles nobody has tuned against (issue 18): "keeper" (a goalkeeper, a sweeper,
the rest on the ball and ahead of it) and "zonal" (a goalkeeper and a zonal defence that
plays forward). See docs/styles.md."""

from agents.styles.keeper import KeeperTeam
from agents.styles.zonal import ZonalTeam

__all__ = ["KeeperTeam", "ZonalTeam"]
