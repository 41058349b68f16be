"""First-party imports of a source tree, read with ``ast`` (nothing is imported): the module
graph with module- and function-level imports alike, its cycles, and private names taken
from another module.

An edge ``a -> b`` means module ``a`` imports module ``b`` anywhere in its body (top level,
inside a function, under ``TYPE_CHECKING``): ``import b``, ``from b import name``, ``from
pkg import b`` (a submodule), and ``from pkg import name`` where ``pkg/__init__.py`` serves
``name`` lazily from ``b`` through a ``_LAZY`` table (the facades' PEP 562 ``__getattr__``).
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Import:
    """One imported name: module ``source`` imports ``name`` (None: the whole module) of
    module ``target`` at ``line``, bound to ``alias`` there (None: the name itself, or for
    ``import a.b``, ``a``)."""

    source: str
    target: str
    name: str | None
    line: int
    alias: str | None = None


def module_files(root: Path, package: str) -> dict[str, Path]:
    """Dotted module name -> file, for every ``.py`` file of ``root/package``."""
    out = {}
    for path in sorted((root / package).rglob("*.py")):
        parts = list(path.relative_to(root).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _absolute(module: str, is_package: bool, level: int, name: str | None) -> str:
    if not level:
        return name or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[:len(base) - (level - 1)]
    return ".".join(base + ([name] if name else []))


def imports(files: dict[str, Path]) -> list[Import]:
    """Every import statement of the files, relative imports made absolute."""
    out = []
    for module, path in files.items():
        is_package = path.name == "__init__.py"
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                out += [Import(module, a.name, None, node.lineno, a.asname) for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                target = _absolute(module, is_package, node.level, node.module)
                out += [Import(module, target, a.name, node.lineno, a.asname)
                        for a in node.names]
    return out


def lazy_tables(files: dict[str, Path]) -> dict[str, dict[str, str]]:
    """Package -> {name: module} of each package's ``_LAZY`` table (values: a submodule's
    name, or a ``(module, attribute)`` pair)."""
    out: dict[str, dict[str, str]] = {}
    for module, path in files.items():
        if path.name != "__init__.py":
            continue
        for node in ast.parse(path.read_text()).body:
            if (isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == "_LAZY"
                                                     for t in node.targets)):
                table = ast.literal_eval(node.value)
                out[module] = {k: (f"{module}.{v}" if isinstance(v, str) else v[0])
                               for k, v in table.items()}
    return out


def graph(files: dict[str, Path]) -> dict[str, set[str]]:
    """Module -> the modules of ``files`` it imports (module docstring)."""
    lazy = lazy_tables(files)

    def owner(name: str) -> str | None:  # the module of files that ``name`` lies in
        while name and name not in files:
            name = name.rpartition(".")[0]
        return name or None

    edges: dict[str, set[str]] = {m: set() for m in files}
    for imp in imports(files):
        full = f"{imp.target}.{imp.name}" if imp.name else imp.target
        targets = {owner(full) if full in files else owner(imp.target)}
        if imp.name and imp.name in lazy.get(imp.target, {}):
            targets.add(owner(lazy[imp.target][imp.name]))
        edges[imp.source] |= {t for t in targets if t and t != imp.source}
    return edges


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []
    for root in sorted(edges):
        if root in index:
            continue
        work = [(root, iter(sorted(edges[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            v, children = work[-1]
            w = next(children, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(edges[w]))))
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1:
                    out.append(sorted(comp))
    return out


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def private_crossings(files: dict[str, Path]) -> list[str]:
    """``file:line: module.name`` for every private name (one leading underscore) that a
    module takes from another module of ``files``: ``from m import _x``, or ``m._x`` on a
    name bound to module ``m`` by an import."""
    out = [f"{i.source}:{i.line}: {i.target}.{i.name}" for i in imports(files)
           if i.name and _private(i.name) and i.target in files and i.target != i.source]
    for module, path in files.items():
        tree = ast.parse(path.read_text())
        bound = {}
        for imp in imports({module: path}):
            if imp.name is None:
                top = imp.target.split(".")[0]
                bound[imp.alias or top] = imp.target if imp.alias else top
            elif f"{imp.target}.{imp.name}" in files:
                bound[imp.alias or imp.name] = f"{imp.target}.{imp.name}"
        for node in ast.walk(tree):
            if not (isinstance(node, ast.Attribute) and _private(node.attr)):
                continue
            dotted, value = [], node.value
            while isinstance(value, ast.Attribute):
                dotted.insert(0, value.attr)
                value = value.value
            if isinstance(value, ast.Name) and value.id in bound:
                target = ".".join([bound[value.id], *dotted])
                if target in files and target != module:
                    out.append(f"{module}:{node.lineno}: {target}.{node.attr}")
    return out
