"""No import cycles among the first-party modules, at module or function level.

The graph is read from the source with ``ast``: an edge for every ``import`` and ``from ...
import`` of a first-party module, wherever it stands (a function-level import closes a cycle as
surely as one at the top, it only runs later). ``from pkg import name`` points at the module
``pkg.name`` when there is one, else at ``pkg``. A package's implicit import of its
``__init__`` is not an edge, or every package re-exporting a submodule would be a cycle.
A cycle is a strongly connected component of more than one module; each part of the code is
its own test, so a known cycle elsewhere does not hide a new one here.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator, Mapping
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("app", "contract", "engine", "presentation", "storage", "worker")

_ELSEWHERE = "being removed on another branch"
SCOPES = [
    "app", "contract", "presentation", "storage", "worker",
    pytest.param("presentation.figures", marks=pytest.mark.xfail(strict=True, reason=_ELSEWHERE)),
    pytest.param("app.cli", marks=pytest.mark.xfail(strict=True, reason=(
        "the subcommand modules import app.cli's helpers inside functions; the CLI is "
        "another branch's"))),
    pytest.param("engine", marks=pytest.mark.xfail(strict=True, reason=_ELSEWHERE)),
]
_NAMES = tuple(s if isinstance(s, str) else s.values[0] for s in SCOPES)


def modules(root: Path, packages: tuple[str, ...]) -> dict[str, Path]:
    """Dotted module name -> file, for every module of ``packages`` under ``root``."""
    out = {}
    for package in packages:
        for path in (root / package).rglob("*.py"):
            parts = path.relative_to(root).with_suffix("").parts
            out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def _imported(node: ast.AST, package: str) -> Iterator[str]:
    """The dotted names an import statement may name (a ``from`` import: ``base.name`` and
    ``base``, tried in that order by ``imports``)."""
    if isinstance(node, ast.Import):
        for alias in node.names:
            yield alias.name
    elif isinstance(node, ast.ImportFrom):
        base = node.module or ""
        if node.level:
            up = package.split(".")[:len(package.split(".")) - (node.level - 1)]
            base = ".".join([*up, base] if base else up)
        for alias in node.names:
            yield f"{base}.{alias.name}|{base}"


def imports(name: str, path: Path, known: Mapping[str, Path]) -> set[str]:
    """The first-party modules ``name`` imports anywhere in its source."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        for spec in _imported(node, package):
            for candidate in spec.split("|"):
                while candidate and candidate not in known:
                    candidate = candidate.rpartition(".")[0]
                if candidate:
                    out.add(candidate)
                    break
    out.discard(name)
    return out


def cycles(graph: Mapping[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one node (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found = []
    for start in graph:
        if start in index:
            continue
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, edges = work[-1]
            nxt = next(edges, None)
            if nxt is not None:
                if nxt not in index:
                    index[nxt] = low[nxt] = len(index)
                    stack.append(nxt)
                    on_stack.add(nxt)
                    work.append((nxt, iter(sorted(graph.get(nxt, ())))))
                elif nxt in on_stack:
                    low[node] = min(low[node], index[nxt])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return found


def scope_of(name: str) -> str | None:
    """The most specific scope holding module ``name``."""
    held = [s for s in _NAMES if name == s or name.startswith(s + ".")]
    return max(held, key=len) if held else None


@pytest.fixture(scope="module")
def first_party_cycles() -> list[list[str]]:
    known = modules(ROOT, PACKAGES)
    return cycles({name: imports(name, path, known) for name, path in known.items()})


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
    known = modules(tmp_path, ("pkg",))
    graph = {name: imports(name, path, known) for name, path in known.items()}
    assert graph["pkg.b"] == {"pkg.c"} and graph["pkg.a"] == {"pkg.b"}
    assert cycles(graph) == [["pkg.a", "pkg.b", "pkg.c"]]
    (pkg / "b.py").write_text("def f():\n    return 1\n")
    graph = {name: imports(name, path, known) for name, path in known.items()}
    assert cycles(graph) == []
