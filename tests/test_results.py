"""docs/results.md: its generated tables come from the stored benchmark records."""

from __future__ import annotations

import json

import pytest

from benchmarks import results


def test_results_page_tables_are_rendered_from_the_stored_records():
    page = results.PAGE.read_text()
    assert "<!-- BEGIN results:" in page
    assert results.render(page) == page, "docs/results.md is stale: run python -m benchmarks.results render"
    for name in results.RENDERERS:
        if f"BEGIN results:{name} " in page:
            rec = results.load(name)
            assert rec["name"] == name and rec["date"] in page and rec["command"] in page


def test_a_measured_tournament_renders_its_figures(tmp_path):
    """A real (tiny) tournament record renders into a table that carries its W-D-L, its
    date and its command; a block without a renderer is an error."""
    from benchmarks.tournament import tournament

    data = tournament(["chase"], ["static"], matches=2, duration=4.0, team_size=1, fields=2).to_dict()
    rec = {"name": "shipped_5v5", "date": "2026-01-02", "command": "a command", "seconds": 1.0,
           "machine": "test", "data": data}
    (tmp_path / "shipped_5v5.json").write_text(json.dumps(rec, default=float))
    page = "x\n<!-- BEGIN results:shipped_5v5 -->\nold\n<!-- END results:shipped_5v5 -->\ny\n"
    out = results.render(page, tmp_path)
    f = data["pairings"][0]
    assert f"| chase vs static | {f['wins']}-{f['draws']}-{f['losses']} |" in out
    assert "2026-01-02" in out and "a command" in out and "old" not in out
    assert out.startswith("x\n") and out.endswith("y\n")
    with pytest.raises(ValueError, match="no renderer"):
        results.render("<!-- BEGIN results:nope -->\n<!-- END results:nope -->", tmp_path)


def test_peers_record_refuses_to_run_without_the_peers():
    import importlib.util

    from benchmarks import results

    if importlib.util.find_spec("vmas") and importlib.util.find_spec("dm_control"):
        pytest.skip("the peers are installed here")
    with pytest.raises(SystemExit, match="venv-peers"):
        results._peers()
