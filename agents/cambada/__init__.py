"""The CAMBADA team (University of Aveiro): implicit coordination as the baseline.

Modules mirror the seed's layers (docs/domain.md §3, docs/cambada.md):

* perception and belief: `worldmodel` (own belief fused with the radio, ball integration),
  `prediction` (time to the ball), `coordination` (who knows whose time);
* coordination: `positioning` (the coach: formation positionings assigned every second;
  `formation`, data files in ``formations/``), `roles` (implicit Striker choice),
  `passing` (the pass protocol and its Passer/Receiver behaviours), `setplay` (the set-play
  state machine: Toucher, Replacer, lay-off and volley; pure geometry in `setplays`);
* behaviours: `behaviours` (motion primitives), `striker`, `support` (Supporter, Barrier),
  `goalie`;
* `params` (`CambadaParams`, every tunable), `cycle` (one cycle's shared inputs), `team`
  (`CambadaTeam`, the TeamPolicy), `role_layer` (the role action level: a policy picks the
  roles, CAMBADA plays them).
"""

from agents.cambada.params import CambadaParams
from agents.cambada.roles import ROLES
from agents.cambada.team import CambadaTeam

__all__ = ["CambadaParams", "CambadaTeam", "ROLES"]
