"""Generate C for CasADi functions, compile it with the machine's C compiler, cache by hash.

The cache directory is ``$ASCENT_CACHE_DIR`` or ``~/.cache/ascent/codegen``. A library is named
by the sha256 of its generated source, so the same functions are compiled once per machine.
If no compiler is found or compilation fails, the interpreted functions are returned and a
warning is logged.

Two choices make the generated C faster (benchmarks/simulate_6dof.py) at the same compile time,
with the same results to the bit:
- only the functions' entry points are exported (``-fvisibility=hidden`` with CasADi's
  ``GCC_HASCLASSVISIBILITY``): in a shared library an exported helper (``casadi_sq``,
  ``casadi_copy``, ...) may be replaced at load time, so the compiler called each through the
  procedure linkage table and inlined none;
- min and max are written as comparisons (``fast_min_max``), as the SIMD lane code writes
  them, instead of calls of the C library's fmin and fmax.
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

CFLAGS = ("-O1", "-fPIC", "-shared", "-fno-math-errno", "-fvisibility=hidden",
          "-DGCC_HASCLASSVISIBILITY")
# CasADi's runtime helpers for min and max, and the comparisons that replace them
_MIN_MAX = (("return fmin(x, y);", "return x<y ? x : y;"),
            ("return fmax(x, y);", "return x>y ? x : y;"))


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


def fast_min_max(source: str) -> str:
    """The source with CasADi's fmin/fmax helpers as comparisons (x < y ? x : y), which the
    compiler turns into single instructions; C's fmin and fmax are library calls. The two
    differ only where the second argument is NaN (fmin returns the first) and in the sign of
    a zero, and they are what ``engine.simulation.lanes`` computes. Source without these
    helpers is returned as is."""
    for old, new in _MIN_MAX:
        source = source.replace(old, new)
    return source


def compile_functions(funcs: list[ca.Function]) -> tuple[dict[str, ca.Function], bool]:
    """Compiled versions of ``funcs`` by name, and whether compilation succeeded."""
    interpreted = {f.name(): f for f in funcs}
    cc = compiler()
    if cc is None:
        log.warning("no C compiler found; using interpreted CasADi functions")
        return interpreted, False
    source = fast_min_max(generate_source(funcs))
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
