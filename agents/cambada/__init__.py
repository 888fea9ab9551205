"""The CAMBADA team (University of Aveiro): implicit coordination as the baseline.

Modules mirror the seed's layers: `worldmodel` (beliefs, ball integration), `formation`
(strategic positioning, data files in ``formations/``), `positioning` (coach's greedy
assignment), `prediction` (time to the ball), `roles` (implicit coordination),
`behaviours`, `passing` (pass protocol), `setplays` (Toucher-Replacer, Barrier) and
`team` (the TeamPolicy).
"""

from agents.cambada.params import CambadaParams
from agents.cambada.roles import ROLES
from agents.cambada.team import CambadaTeam

__all__ = ["CambadaParams", "CambadaTeam", "ROLES"]
