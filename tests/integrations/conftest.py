"""Shared helpers of the third-party client tests (`make test-integrations`).

The examples of docs/integrations.md are the code under test: each ```python block there
that follows an ``<!-- example: NAME -->`` line is extracted and executed by `run_example`,
so the documentation cannot drift from what is tested.
"""

from __future__ import annotations

import re
from pathlib import Path

DOC = Path(__file__).resolve().parents[2] / "docs" / "integrations.md"
_BLOCK = re.compile(r"<!-- example: ([\w-]+) -->\s*```python\n(.*?)```", re.S)


def examples() -> dict[str, str]:
    """Name -> source of every tagged example of docs/integrations.md."""
    return {m.group(1): m.group(2) for m in _BLOCK.finditer(DOC.read_text())}


def run_example(*names: str, namespace: dict | None = None) -> dict:
    """Execute the named doc examples in order in one namespace and return it."""
    ns = {"__name__": "doc_example"} if namespace is None else namespace
    found = examples()
    for name in names:
        assert name in found, f"no example {name!r} in {DOC} (have {sorted(found)})"
        exec(compile(found[name], f"{DOC}:{name}", "exec"), ns)  # noqa: S102 - our own docs
    return ns
