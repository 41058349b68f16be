"""C for a scalar CasADi function evaluated on L trajectories at once (SIMD lanes).

CasADi's code generator writes one scalar operation per line; a batch of trajectories then
repeats every operation once per trajectory. Here the same algorithm (the function's SX
instruction list: ``instruction_id``, ``instruction_input``, ``instruction_output``,
``instruction_constant``) is written on GCC/Clang vector types of L doubles, so that each
operation is one vector instruction over L trajectories (L = 4: one AVX2 register; the
compiler splits it on narrower machines). Four lanes are the fastest per trajectory: fewer
leave vector width unused, and eight or more make the work array of a call outgrow the
first-level cache (benchmarks/README.md). Arithmetic, comparisons, min/max and selects
are vector operations (sqrt too, once the compiler vectorizes its lane loop); transcendental
functions run lane by lane on the C library's scalar functions, and calls of other functions
(interpolant tables) run lane by lane through CasADi's own generated C. Every lane therefore
computes, bit for bit, what CasADi's generated C computes for one trajectory: a batch equals
its samples run one at a time, and a Monte Carlo sample re-run alone reproduces its row
exactly. (glibc's vector math library would make a batch faster, but its last-bit
differences grow, over a whole mission's coasts and attitude-control pulses, into
percent-level differences of the attitude states, so it is not used.)

The emitted ``<name>_block`` applies a period function ``(a, g, p) -> (a_next, y)`` K times,
``a`` carried from one period to the next, inputs and outputs laid out lane-minor: entry i of
lane l at ``[i * L + l]``, period k's outputs after those of period k - 1.
"""

from __future__ import annotations

import casadi as ca

from .compiled import generate_source

LANES = 4

_BINARY = {ca.OP_ADD: "{a} + {b}", ca.OP_SUB: "{a} - {b}", ca.OP_MUL: "{a} * {b}",
           ca.OP_DIV: "{a} / {b}",
           ca.OP_LT: "B2D({a} < {b})", ca.OP_LE: "B2D({a} <= {b})",
           ca.OP_EQ: "B2D({a} == {b})", ca.OP_NE: "B2D({a} != {b})",
           ca.OP_AND: "B2D(({a} != ZERO) & ({b} != ZERO))", ca.OP_OR: "B2D(({a} != ZERO) | ({b} != ZERO))",
           ca.OP_FMIN: "SEL({a} < {b}, {a}, {b})", ca.OP_FMAX: "SEL({a} > {b}, {a}, {b})",
           ca.OP_IF_ELSE_ZERO: "(vd)(({a} != ZERO) & (vl){b})"}
_UNARY = {ca.OP_NEG: "-{a}", ca.OP_SQ: "{a} * {a}", ca.OP_TWICE: "{a} + {a}",
          ca.OP_NOT: "B2D({a} == ZERO)", ca.OP_FABS: "(vd)((vl){a} & ABSMASK)",
          # sign as CasADi's C: -1, 1, or x itself (0, -0, NaN)
          ca.OP_SIGN: "SEL({a} > ZERO, ZERO + 1.0, SEL({a} < ZERO, ZERO - 1.0, {a}))",
          ca.OP_ASSIGN: "{a}"}
_LANEWISE1 = {ca.OP_SQRT: "sqrt", ca.OP_EXP: "exp", ca.OP_LOG: "log", ca.OP_SIN: "sin",
              ca.OP_COS: "cos", ca.OP_TAN: "tan", ca.OP_ASIN: "asin", ca.OP_ACOS: "acos",
              ca.OP_ATAN: "atan", ca.OP_SINH: "sinh", ca.OP_COSH: "cosh", ca.OP_TANH: "tanh",
              ca.OP_FLOOR: "floor", ca.OP_CEIL: "ceil", ca.OP_ERF: "erf", ca.OP_LOG1P: "log1p",
              ca.OP_EXPM1: "expm1"}
_LANEWISE2 = {ca.OP_ATAN2: "atan2", ca.OP_POW: "pow", ca.OP_CONSTPOW: "pow",
              ca.OP_FMOD: "fmod", ca.OP_HYPOT: "hypot", ca.OP_COPYSIGN: "copysign"}

_PRELUDE = """
#include <math.h>
#include <string.h>
#define L {lanes}
typedef double vd __attribute__((vector_size(8 * L)));
typedef long vl __attribute__((vector_size(8 * L)));
#define B2D(m) ((vd)((m) & ONEBITS))
#define SEL(m, x, y) ((vd)(((m) & (vl)(x)) | (~(m) & (vl)(y))))
#define LANEWISE1(r, f, x) do {{ vd t_ = (x); for (int l_ = 0; l_ < L; ++l_) \\
    (r)[l_] = f(t_[l_]); }} while (0)
#define SINCOS(r, f, q, g, x) do {{ vd t_ = (x); for (int l_ = 0; l_ < L; ++l_) {{ \\
    (r)[l_] = f(t_[l_]); (q)[l_] = g(t_[l_]); }} }} while (0)
#define LANEWISE2(r, f, x, y) do {{ vd t_ = (x), u_ = (y); for (int l_ = 0; l_ < L; ++l_) \\
    (r)[l_] = f(t_[l_], u_[l_]); }} while (0)
"""


class Unsupported(ValueError):
    """The function uses an operation the lane code does not implement."""


def _bits_constants() -> str:
    return ("static const vl ONEBITS = {" + ", ".join(["0x3FF0000000000000L"] * LANES)
            + "};\nstatic const vl ABSMASK = {" + ", ".join(["0x7FFFFFFFFFFFFFFFL"] * LANES)
            + "};\n")


class _Callees:
    """Distinct called functions, each wrapped under a unique name for CasADi's generator."""

    def __init__(self):
        self.funcs: list[ca.Function] = []
        self.wrapped: list[ca.Function] = []

    def index(self, f: ca.Function) -> int:
        for k, g in enumerate(self.funcs):
            if g.__hash__() == f.__hash__():
                return k
        args = [ca.MX.sym(f"i{j}", f.sparsity_in(j)) for j in range(f.n_in())]
        self.funcs.append(f)
        self.wrapped.append(ca.Function(f"lane_callee_{len(self.funcs) - 1}", args, f.call(args)))
        return len(self.funcs) - 1


def _call(f: ca.Function, ins: list[int], outs: list[int]) -> str:
    """A lane-by-lane call of the (wrapped) callee f through CasADi's generated C."""
    n_in, n_out = sum(f.nnz_in(j) for j in range(f.n_in())), sum(
        f.nnz_out(j) for j in range(f.n_out()))
    lines = ["{", f"  double ci[{max(n_in, 1)}], co[{max(n_out, 1)}];",
             f"  const double* ca_[{max(f.sz_arg(), 1)}]; double* cr_[{max(f.sz_res(), 1)}];",
             f"  long long ciw[{max(f.sz_iw(), 1)}]; double cw[{max(f.sz_w(), 1)}];"]
    off = 0
    for j in range(f.n_in()):
        lines.append(f"  ca_[{j}] = ci + {off};")
        off += f.nnz_in(j)
    off = 0
    for j in range(f.n_out()):
        lines.append(f"  cr_[{j}] = co + {off};")
        off += f.nnz_out(j)
    lines.append("  for (int l = 0; l < L; ++l) {")
    lines += [f"    ci[{m}] = w[{a}][l];" for m, a in enumerate(ins)]
    lines.append(f"    {f.name()}(ca_, cr_, ciw, cw, 0);")
    lines += [f"    w[{o}][l] = co[{m}];" for m, o in enumerate(outs) if o >= 0]
    lines += ["  }", "}"]
    return "\n".join(lines)


def _sincos_pairs(f: ca.Function) -> dict[int, tuple[int, int]]:
    """Instruction k of a sin (cos) whose argument's cos (sin) is taken later, the argument's
    slot unchanged in between: k -> (the later instruction, pair number). Both are then
    evaluated in one lane loop, which the compiler turns into ``sincos`` calls (the same
    library code as sin and cos, so the same bits, at the cost of one call)."""
    pairs: dict[int, tuple[int, int]] = {}
    open_: dict[int, tuple[int, int]] = {}  # argument slot -> (instruction, op) waiting
    for k in range(f.n_instructions()):
        op, ins, outs = f.instruction_id(k), f.instruction_input(k), f.instruction_output(k)
        if op in (ca.OP_SIN, ca.OP_COS):
            first = open_.get(ins[0])
            if first is not None and first[1] != op:
                pairs[first[0]] = (k, len(pairs))
                del open_[ins[0]]
            elif first is None:
                open_[ins[0]] = (k, op)
        for o in outs:  # an overwritten slot closes what waits on it
            open_.pop(o, None)
    return pairs


def _body(f: ca.Function, callees: _Callees, inputs: list[str], outputs: list[str]
          ) -> tuple[list[str], int]:
    """One evaluation of f on vectors: ``inputs[j][nz]`` read, ``outputs[j][nz]`` written;
    also the number of sin/cos pairs (``sc`` slots) it uses."""
    calls = {k: e.which_function() for k, e in enumerate(ca.vertsplit(f.instructions_sx()))
             if e.is_call()}
    pairs = _sincos_pairs(f)
    second = {k2: j for k2, j in pairs.values()}
    lines = []
    for k in range(f.n_instructions()):
        op, ins, outs = f.instruction_id(k), f.instruction_input(k), f.instruction_output(k)
        w = [f"w[{i}]" for i in ins]
        if k in pairs:
            one, other = ("sin", "cos") if op == ca.OP_SIN else ("cos", "sin")
            lines.append(f"SINCOS(w[{outs[0]}], {one}, sc[{pairs[k][1]}], {other}, {w[0]});")
        elif k in second:
            lines.append(f"w[{outs[0]}] = sc[{second[k]}];")
        elif op == ca.OP_INPUT:
            lines.append(f"w[{outs[0]}] = {inputs[ins[0]]}[{ins[1]}];")
        elif op == ca.OP_OUTPUT:
            lines.append(f"{outputs[outs[0]]}[{outs[1]}] = w[{ins[0]}];")
        elif op == ca.OP_CONST:
            lines.append(f"w[{outs[0]}] = ZERO + {f.instruction_constant(k)!r};")
        elif op in _BINARY:
            lines.append(f"w[{outs[0]}] = " + _BINARY[op].format(a=w[0], b=w[1]) + ";")
        elif op in _UNARY:
            lines.append(f"w[{outs[0]}] = " + _UNARY[op].format(a=w[0]) + ";")
        elif op in _LANEWISE1:
            lines.append(f"LANEWISE1(w[{outs[0]}], {_LANEWISE1[op]}, {w[0]});")
        elif op in _LANEWISE2:
            lines.append(f"LANEWISE2(w[{outs[0]}], {_LANEWISE2[op]}, {w[0]}, {w[1]});")
        elif op == ca.OP_CALL:
            c = callees.index(calls[k])
            lines.append(_call(callees.wrapped[c], ins, outs))
        else:
            raise Unsupported(f"{f.name()}: operation {op} has no lane code")
    return lines, len(pairs)


def block_source(period: ca.Function, name: str) -> str:
    """C source of ``<name>_block(a0, g, p, a_all, y_all, K)`` for an (a, g, p) -> (a_next, y)
    period function (expanded to SX here); ``a_all``/``y_all`` hold K periods."""
    f = period.expand() if period.is_a("MXFunction") else period
    n_a, n_y = f.nnz_out(0), f.nnz_out(1)
    callees = _Callees()
    body, n_sc = _body(f, callees, ["a", "g", "p"], ["an", "yo"])
    lines = [_callee_source(callees), _PRELUDE.format(lanes=LANES), _bits_constants()]
    sizes = ", ".join(f"const double* {n}_in" for n in ("a0", "g", "p"))
    lines += [f"int {name}_block({sizes}, double* a_all, double* y_all, int K) {{",
              "  const vd ZERO = {0};",
              f"  vd w[{max(f.sz_w(), 1)}], a[{n_a}], an[{n_a}], yo[{n_y}], sc[{max(n_sc, 1)}];",
              f"  vd g[{max(f.nnz_in(1), 1)}], p[{max(f.nnz_in(2), 1)}];",
              f"  memcpy(a, a0_in, sizeof(vd) * {n_a});",
              f"  memcpy(g, g_in, sizeof(vd) * {f.nnz_in(1)});",
              f"  memcpy(p, p_in, sizeof(vd) * {f.nnz_in(2)});",
              "  for (int k = 0; k < K; ++k) {"]
    lines += ["    " + s for b in body for s in b.split("\n")]
    lines += [f"    memcpy(a, an, sizeof(vd) * {n_a});",
              f"    memcpy(a_all + (long) k * {n_a} * L, an, sizeof(vd) * {n_a});",
              f"    memcpy(y_all + (long) k * {n_y} * L, yo, sizeof(vd) * {n_y});",
              "  }", "  return 0;", "}"]
    return "\n".join(lines) + "\n"


def _callee_source(callees: _Callees) -> str:
    if not callees.wrapped:
        return ""
    return generate_source(callees.wrapped, {"casadi_int": "long long"})
