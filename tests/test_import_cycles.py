"""No import cycles among the first-party modules, at module or function level.

The graph is read from the source with ``ast`` (``support.imports``): a function-level import
closes a cycle as surely as one at the top, it only runs later. A cycle is a strongly
connected component of more than one module; each part of the code is its own test, so a
known cycle elsewhere does not hide a new one here (the engine's own rules, cycles included,
are ``tests/engine/test_imports.py``'s).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from support.imports import cycles, graph, module_files

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("app", "contract", "engine", "presentation", "storage", "worker")
SCOPES = ["app", "app.cli", "contract", "presentation", "presentation.figures", "storage",
          "worker"]


def scope_of(name: str) -> str | None:
    """The most specific scope holding module ``name``."""
    held = [s for s in SCOPES if name == s or name.startswith(s + ".")]
    return max(held, key=len) if held else None


@pytest.fixture(scope="module")
def first_party_cycles() -> list[list[str]]:
    files = {}
    for package in PACKAGES:
        files.update(module_files(ROOT, package))
    return cycles(graph(files))


@pytest.mark.parametrize("scope", SCOPES)
def test_no_import_cycle(scope, first_party_cycles):
    mine = [c for c in first_party_cycles if any(scope_of(m) == scope for m in c)]
    assert not mine, f"import cycles in {scope}: {mine}"


def test_a_function_level_import_closes_a_cycle(tmp_path):
    """The check sees a cycle closed inside a function, through ``from pkg import module``
    and a relative import; the same modules without the function's import have none."""
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("from pkg.a import x\n")
    (pkg / "a.py").write_text("from . import b\nx = 1\n")
    (pkg / "b.py").write_text("def f():\n    from pkg import c\n    return c\n")
    (pkg / "c.py").write_text("import pkg.a\n")
    edges = graph(module_files(tmp_path, "pkg"))
    assert edges["pkg.b"] == {"pkg.c"} and edges["pkg.a"] == {"pkg.b"}
    assert cycles(edges) == [["pkg.a", "pkg.b", "pkg.c"]]
    (pkg / "b.py").write_text("def f():\n    return 1\n")
    assert cycles(graph(module_files(tmp_path, "pkg"))) == []
