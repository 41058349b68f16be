"""The direction of imports between the parts (DESIGN.md, "The parts"), read from the source.

Every ``import`` and ``from ... import`` of a package's files counts, at module level and
inside functions (a deferred import is still a dependency), relative ones resolved.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# part -> top-level packages it must not import
RULES = {
    "engine": {"app", "worker", "contract", "storage", "presentation", "fastapi", "starlette",
               "sqlmodel", "sqlalchemy", "celery", "kombu", "plotly", "httpx", "requests"},
    "worker": {"app"},
    "storage": {"app", "worker", "presentation"},
    "presentation": {"app", "worker"},
    "contract": {"app", "worker"},
    "app": {"worker"},
}
# (file, imported module) edges that break a rule and are removed on their own branches: the
# job-type table moves to the contract (``with_cases`` with it) and the API sends by task
# name through the contract. An entry whose import is gone fails the test: delete it then, so
# that the edge cannot come back unseen.
PENDING = {
    ("app/services/dispatch.py", "worker.celery_app"),
}


def module_of(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_of(source: str, module: str, is_package: bool = False) -> set[str]:
    """The modules that ``source`` (the text of ``module``) imports, anywhere in it."""
    here = module.split(".") if is_package else module.split(".")[:-1]
    found = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here[:len(here) - node.level + 1]
                found.add(".".join([*base, *([node.module] if node.module else [])]))
            else:
                found.add(node.module)
    return found


def edges(part: str) -> set[tuple[str, str]]:
    """(file, imported module) of every import in ``part`` that its rule forbids."""
    out = set()
    for path in sorted((ROOT / part).rglob("*.py")):
        rel = path.relative_to(ROOT).as_posix()
        for name in imports_of(path.read_text(), module_of(path), path.name == "__init__.py"):
            if name.split(".")[0] in RULES[part]:
                out.add((rel, name))
    return out


@pytest.mark.parametrize("part", sorted(RULES))
def test_part_imports_only_downward(part):
    assert (ROOT / part / "__init__.py").is_file()
    assert sorted(edges(part) - PENDING) == []


def test_pending_edges_are_still_there():
    found = set().union(*(edges(part) for part in RULES))
    assert sorted(PENDING - found) == [], "gone: delete these from PENDING"


def test_deferred_and_relative_imports_are_seen():
    source = ("import os\n"
              "from . import sibling\n"
              "from ..other import thing\n"
              "def f():\n"
              "    from app.services import dashboard\n"
              "    import worker.tasks\n")
    assert imports_of(source, "presentation.figures.web") == {
        "os", "presentation.figures", "presentation.other", "app.services", "worker.tasks"}
    assert imports_of("from .web import x\n", "presentation.figures", is_package=True) == {
        "presentation.figures.web"}
