"""Team policies: the TeamPolicy protocol and the built-in teams."""

from agents.base import TeamPolicy, TeamView, make_team

__all__ = ["TeamPolicy", "TeamView", "make_team"]
