"""PettingZoo parallel wrappers over `soccer_env.perception` and `soccer_env.comms`.

    env = Communication(FieldOfView(soccer_env.parallel_env(team_size=3), fov=120.0, seed=0),
                        quality=0.8, seed=0)

`FieldOfView` limits what each robot perceives and adds "age since seen" columns;
`Communication` adds what teammates last said over the team radio. Every added column is
documented by the wrapper's ``observation_features(agent)`` (name, frame, unit, range).
"""

from soccer_env.wrappers.communication import Communication
from soccer_env.wrappers.field_of_view import FieldOfView

__all__ = ["FieldOfView", "Communication"]
