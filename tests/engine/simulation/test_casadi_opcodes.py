"""CasADi's instruction set as ``engine.simulation.lanes`` reads it, pinned.

lanes.py writes C from a function's SX instruction list, one case per ``OP_*`` code, and reads
each instruction's operands by CasADi's layout. pyproject.toml pins casadi to the tested minor
release; this test fails loudly when the installed CasADi's opcode table or that layout is not
the one lanes.py was written against, so an upgrade is a reviewed change, not silent C.
"""

from __future__ import annotations

import re
from pathlib import Path

import casadi as ca

import engine.simulation.lanes as lanes

# Every OP_* of casadi 3.8.2 (``{n[3:]: getattr(casadi, n) for n in dir(casadi) if
# n.startswith("OP_")}``), which lanes.py was written and tested against.
OPCODES_3_8_2 = {
    "ASSIGN": 0, "ADD": 1, "SUB": 2, "MUL": 3, "DIV": 4, "NEG": 5, "EXP": 6, "LOG": 7, "POW": 8,
    "CONSTPOW": 9, "SQRT": 10, "SQ": 11, "TWICE": 12, "SIN": 13, "COS": 14, "TAN": 15, "ASIN": 16,
    "ACOS": 17, "ATAN": 18, "LT": 19, "LE": 20, "EQ": 21, "NE": 22, "NOT": 23, "AND": 24, "OR": 25,
    "FLOOR": 26, "CEIL": 27, "FMOD": 28, "FABS": 29, "SIGN": 30, "COPYSIGN": 31,
    "IF_ELSE_ZERO": 32, "ERF": 33, "FMIN": 34, "FMAX": 35, "INV": 36, "SINH": 37, "COSH": 38,
    "TANH": 39, "ASINH": 40, "ACOSH": 41, "ATANH": 42, "ATAN2": 43, "CONST": 44, "INPUT": 45,
    "OUTPUT": 46, "PARAMETER": 47, "CALL": 48, "FIND": 49, "LOW": 50, "MAP": 51, "MTIMES": 52,
    "SOLVE": 53, "TRANSPOSE": 54, "DETERMINANT": 55, "INVERSE": 56, "DOT": 57, "BILIN": 58,
    "RANK1": 59, "HORZCAT": 60, "VERTCAT": 61, "DIAGCAT": 62, "HORZSPLIT": 63, "VERTSPLIT": 64,
    "DIAGSPLIT": 65, "RESHAPE": 66, "SUBREF": 67, "SUBASSIGN": 68, "GETNONZEROS": 69,
    "GETNONZEROS_PARAM": 70, "ADDNONZEROS": 71, "ADDNONZEROS_PARAM": 72, "SETNONZEROS": 73,
    "SETNONZEROS_PARAM": 74, "PROJECT": 75, "ASSERTION": 76, "MONITOR": 77, "NORM2": 78,
    "NORM1": 79, "NORMINF": 80, "NORMF": 81, "MMIN": 82, "MMAX": 83, "HORZREPMAT": 84,
    "HORZREPSUM": 85, "ERFINV": 86, "PRINTME": 87, "LIFT": 88, "EINSTEIN": 89, "BSPLINE": 90,
    "CONVEXIFY": 91, "SPARSITY_CAST": 92, "LOG1P": 93, "EXPM1": 94, "HYPOT": 95, "LOGSUMEXP": 96,
    "REMAINDER": 97, "DUMP": 98, "KRON": 99, "KRON_CONTRACT": 100,
}


def _installed() -> dict[str, int]:
    return {n[3:]: getattr(ca, n) for n in dir(ca) if n.startswith("OP_")}


def _used_by_lanes() -> set[str]:
    return set(re.findall(r"\bca\.OP_([A-Z0-9_]+)", Path(lanes.__file__).read_text()))


def test_the_opcode_table_is_the_one_lanes_was_written_against():
    installed = _installed()
    assert installed == OPCODES_3_8_2, (
        f"casadi {ca.__version__} changed its OP_* table (lanes.py was written against "
        f"3.8.2): added {sorted(installed.keys() - OPCODES_3_8_2.keys())}, removed "
        f"{sorted(OPCODES_3_8_2.keys() - installed.keys())}, renumbered "
        f"{sorted(k for k in installed.keys() & OPCODES_3_8_2.keys() if installed[k] != OPCODES_3_8_2[k])}"
        "; review engine/simulation/lanes.py before widening the pin")


def test_every_opcode_lanes_names_is_in_the_table():
    used = _used_by_lanes()
    assert len(used) >= 40  # the scan found lanes.py's tables
    assert used <= OPCODES_3_8_2.keys(), sorted(used - OPCODES_3_8_2.keys())


def test_instruction_operands_are_laid_out_as_lanes_reads_them():
    """INPUT reads (input index, nonzero), OUTPUT writes (output index, nonzero), a binary
    operation reads two work slots and writes one, CONST carries its value."""
    x, y = ca.SX.sym("x", 2), ca.SX.sym("y")
    f = ca.Function("f", [x, y], [x[1] * y + 2.5])
    ops = [f.instruction_id(k) for k in range(f.n_instructions())]
    assert ops == [ca.OP_INPUT, ca.OP_INPUT, ca.OP_MUL, ca.OP_CONST, ca.OP_ADD, ca.OP_OUTPUT]
    assert [list(f.instruction_input(k)) for k in (0, 1)] == [[0, 1], [1, 0]]
    mul, const, add, out = 2, 3, 4, 5
    assert len(f.instruction_input(mul)) == 2 and len(f.instruction_output(mul)) == 1
    assert f.instruction_constant(const) == 2.5
    assert list(f.instruction_output(out)) == [0, 0]
    assert list(f.instruction_input(out)) == list(f.instruction_output(add))
    assert len(ca.vertsplit(f.instructions_sx())) == f.n_instructions()
