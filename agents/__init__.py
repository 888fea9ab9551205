"""Team policies: the built-in teams (`simple`, `mix`, `cambada`, `learned`).

The contracts they implement (`TeamPolicy`, `TeamView`, `ActionLayer`) and the team-name
registry belong to the environment: `soccer_env.teams`.
"""
