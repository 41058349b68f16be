"""Generate C for CasADi functions, compile it with the machine's C compiler, cache by hash.

The cache directory is ``$ASCENT_CACHE_DIR`` or ``~/.cache/ascent/codegen``. A library is named
by the sha256 of its generated source, so the same functions are compiled once per machine.
If no compiler is found or compilation fails, the interpreted functions are returned and a
warning is logged.
"""

from __future__ import annotations

import hashlib
import logging
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import casadi as ca

log = logging.getLogger(__name__)

CFLAGS = ("-O1", "-fPIC", "-shared", "-fno-math-errno")


def cache_dir() -> Path:
    root = os.environ.get("ASCENT_CACHE_DIR")
    base = Path(root) if root else Path.home() / ".cache" / "ascent" / "codegen"
    base.mkdir(parents=True, exist_ok=True)
    return base


def compiler() -> str | None:
    for name in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if name and shutil.which(name):
            return name
    return None


def generate_source(funcs: list[ca.Function], options: dict | None = None) -> str:
    """CasADi's generated C of ``funcs`` (one translation unit, no header)."""
    with tempfile.TemporaryDirectory() as tmp:
        cg = ca.CodeGenerator("ascent_gen.c", {"with_header": False, **(options or {})})
        for f in funcs:
            cg.add(f)
        cg.generate(tmp + os.sep)
        return (Path(tmp) / "ascent_gen.c").read_text()


def compile_functions(funcs: list[ca.Function]) -> tuple[dict[str, ca.Function], bool]:
    """Compiled versions of ``funcs`` by name, and whether compilation succeeded."""
    interpreted = {f.name(): f for f in funcs}
    cc = compiler()
    if cc is None:
        log.warning("no C compiler found; using interpreted CasADi functions")
        return interpreted, False
    source = generate_source(funcs)
    digest = hashlib.sha256((source + " ".join(CFLAGS)).encode()).hexdigest()[:24]
    lib = cache_dir() / f"ascent_{digest}.so"
    if not lib.exists():
        try:
            build_library(cc, source, lib, CFLAGS)
        except (OSError, subprocess.CalledProcessError) as err:
            log.warning("C compilation failed (%s); using interpreted functions", err)
            return interpreted, False
    return {name: ca.external(name, str(lib)) for name in interpreted}, True


def build_library(cc: str, source: str, lib: Path, flags: tuple[str, ...],
                  libs: tuple[str, ...] = ("-lm",)) -> None:
    """Compile C source into the shared library ``lib``."""
    with tempfile.TemporaryDirectory(dir=lib.parent) as tmp:
        src = Path(tmp) / "gen.c"
        src.write_text(source)
        out = Path(tmp) / lib.name
        log.info("compiling %s", lib.name)
        subprocess.run([cc, *flags, str(src), "-o", str(out), *libs], check=True,
                       capture_output=True)
        os.replace(out, lib)  # atomic, safe with concurrent builders
