"""The engine's import rules (``engine/__init__.py``): no import cycle inside the engine, at
module or function level; no private name taken from another engine module; the app and the
worker reach the engine through ``engine`` (the lazy facade) and ``engine.spec`` only; and
``import engine`` stays cheap. The graph is read from the source with ``ast``
(``support.imports``); the checks are first run on a small tree with planted faults."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import engine
from support.imports import Import, cycles, graph, imports, module_files, private_crossings

ROOT = Path(__file__).resolve().parents[2]


def outside_facade(found: list[Import]) -> list[str]:
    """The imports of engine modules other than ``engine`` and ``engine.spec`` (with its
    modules), names taken from ``engine`` that the facade does not serve, and private names."""
    bad = []
    for i in found:
        if i.target.split(".")[0] != "engine":
            continue
        if i.name and i.name.startswith("_") and not i.name.startswith("__"):
            bad.append(f"{i.source}:{i.line}: {i.target}.{i.name} is private")
            continue
        if i.target.startswith("engine.spec."):
            continue
        if i.target == "engine":
            if i.name not in (None, "spec", *engine.__all__):
                bad.append(f"{i.source}:{i.line}: engine.{i.name} is not in engine.__all__")
        elif i.target != "engine.spec":
            bad.append(f"{i.source}:{i.line}: {i.target}")
    return bad


@pytest.fixture
def faulty(tmp_path):
    """pkg.a imports pkg.b in a function, pkg.b takes pkg.c's private ``_x`` and pkg.a's
    ``_y`` (through a module alias), pkg.c takes ``f`` from pkg, served lazily by pkg.b: one
    cycle of three modules, two private crossings. pkg.d only imports (no cycle)."""
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text('_LAZY = {"f": "b"}\n')
    (pkg / "a.py").write_text("_y = 1\n\n\ndef g():\n    from .b import h\n    return h\n")
    (pkg / "b.py").write_text("import pkg.a as m\nfrom pkg.c import _x\n\nh = m._y + _x\n")
    (pkg / "c.py").write_text("_x = 2\n\n\ndef k():\n    from pkg import f\n    return f\n")
    (pkg / "d.py").write_text("from . import a, c\nfrom .a import _y as y\n")
    return module_files(tmp_path, "pkg")


def test_the_checks_find_planted_faults(faulty):
    assert cycles(graph(faulty)) == [["pkg.a", "pkg.b", "pkg.c"]]
    assert sorted(private_crossings(faulty)) == ["pkg.b:2: pkg.c._x", "pkg.b:4: pkg.a._y",
                                                 "pkg.d:2: pkg.a._y"]
    planted = [Import("app.x", "engine.simulation.run", "simulate", 3),
               Import("app.x", "engine", "no_such_entry", 4),
               Import("app.x", "engine.results", None, 5),
               Import("app.x", "engine", "simulate", 6),
               Import("app.x", "engine.spec.structure", "default_gusts", 7),
               Import("app.x", "engines", None, 8),
               Import("app.x", "engine.spec.structure", "_default_gusts", 9)]
    assert outside_facade(planted) == ["app.x:3: engine.simulation.run",
                                       "app.x:4: engine.no_such_entry is not in engine.__all__",
                                       "app.x:5: engine.results",
                                       "app.x:9: engine.spec.structure._default_gusts is private"]


def test_the_engine_has_no_import_cycle():
    edges = graph(module_files(ROOT, "engine"))
    assert len(edges) > 100 and "engine.results" in edges["engine.summary"]
    found = cycles(edges)
    assert found == [], "import cycles (each a set of modules importing each other): " + "; ".join(
        ", ".join(c) for c in found)


def test_no_private_name_crosses_an_engine_module():
    assert private_crossings(module_files(ROOT, "engine")) == []


@pytest.mark.parametrize("package", ["app", "worker"])
def test_app_and_worker_reach_the_engine_through_its_face(package):
    found = imports(module_files(ROOT, package))
    assert any(i.target.startswith("engine") for i in found)
    assert outside_facade(found) == []


def test_every_facade_name_resolves():
    for name in engine.__all__:
        assert getattr(engine, name) is not None, name
    with pytest.raises(AttributeError):
        engine.no_such_entry  # noqa: B018


def test_import_engine_loads_no_numerics():
    code = ("import sys, engine; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in "
            "('engine', 'numpy', 'scipy', 'casadi', 'pydantic')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=ROOT).stdout
    assert out.strip() == "['engine']"
