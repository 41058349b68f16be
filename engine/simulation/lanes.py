"""C for a scalar CasADi function evaluated on L trajectories at once (SIMD lanes).

CasADi's code generator writes one scalar operation per line; a batch of trajectories then
repeats every operation once per trajectory. Here the same algorithm (the function's SX
instruction list: ``instruction_id``, ``instruction_input``, ``instruction_output``,
``instruction_constant``) is written on GCC/Clang vector types of L doubles, so that each
operation is one vector instruction over L trajectories (8 with AVX-512, split by the compiler
into narrower instructions on smaller machines). Arithmetic, comparisons, min/max and selects
are vector operations; transcendental functions and calls of other functions (the large
interpolant tables) run lane by lane, the callees through CasADi's own generated C.

The emitted ``<name>_block`` applies a period function ``(a, g, p) -> (a_next, y)`` K times,
``a`` carried from one period to the next, inputs and outputs laid out lane-minor: entry i of
lane l at ``[i * L + l]``, period k's outputs after those of period k - 1.
"""

from __future__ import annotations

import casadi as ca

LANES = 8

_BINARY = {ca.OP_ADD: "{a} + {b}", ca.OP_SUB: "{a} - {b}", ca.OP_MUL: "{a} * {b}",
           ca.OP_DIV: "{a} / {b}",
           ca.OP_LT: "B2D({a} < {b})", ca.OP_LE: "B2D({a} <= {b})",
           ca.OP_EQ: "B2D({a} == {b})", ca.OP_NE: "B2D({a} != {b})",
           ca.OP_AND: "B2D(({a} != ZERO) & ({b} != ZERO))", ca.OP_OR: "B2D(({a} != ZERO) | ({b} != ZERO))",
           ca.OP_FMIN: "SEL({a} < {b}, {a}, {b})", ca.OP_FMAX: "SEL({a} > {b}, {a}, {b})",
           ca.OP_IF_ELSE_ZERO: "(vd)(({a} != ZERO) & (vl){b})"}
_UNARY = {ca.OP_NEG: "-{a}", ca.OP_SQ: "{a} * {a}", ca.OP_TWICE: "{a} + {a}",
          ca.OP_NOT: "B2D({a} == ZERO)", ca.OP_FABS: "(vd)((vl){a} & ABSMASK)",
          ca.OP_SIGN: "B2D({a} > ZERO) - B2D({a} < ZERO)", ca.OP_ASSIGN: "{a}"}
_VMATH1 = {ca.OP_EXP: "exp", ca.OP_LOG: "log", ca.OP_SIN: "sin", ca.OP_COS: "cos"}
_VMATH2 = {ca.OP_ATAN2: "atan2", ca.OP_POW: "pow", ca.OP_CONSTPOW: "pow"}
_LANEWISE1 = {ca.OP_SQRT: "sqrt", ca.OP_TAN: "tan", ca.OP_ASIN: "asin", ca.OP_ACOS: "acos",
              ca.OP_ATAN: "atan", ca.OP_SINH: "sinh", ca.OP_COSH: "cosh", ca.OP_TANH: "tanh",
              ca.OP_FLOOR: "floor", ca.OP_CEIL: "ceil", ca.OP_ERF: "erf", ca.OP_LOG1P: "log1p",
              ca.OP_EXPM1: "expm1"}
_LANEWISE2 = {ca.OP_FMOD: "fmod", ca.OP_HYPOT: "hypot", ca.OP_COPYSIGN: "copysign"}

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
#define LANEWISE2(r, f, x, y) do {{ vd t_ = (x), u_ = (y); for (int l_ = 0; l_ < L; ++l_) \\
    (r)[l_] = f(t_[l_], u_[l_]); }} while (0)
#if defined(ASCENT_MVEC) && defined(__AVX512F__) && L == 8
vd _ZGVeN8v_exp(vd); vd _ZGVeN8v_log(vd); vd _ZGVeN8v_sin(vd); vd _ZGVeN8v_cos(vd);
vd _ZGVeN8vv_atan2(vd, vd); vd _ZGVeN8vv_pow(vd, vd);
#define VMATH1(r, f, x) ((r) = _ZGVeN8v_##f(x))
#define VMATH2(r, f, x, y) ((r) = _ZGVeN8vv_##f(x, y))
#elif defined(ASCENT_MVEC) && defined(__AVX2__) && L == 8
typedef double vd4 __attribute__((vector_size(32)));
vd4 _ZGVdN4v_exp(vd4); vd4 _ZGVdN4v_log(vd4); vd4 _ZGVdN4v_sin(vd4); vd4 _ZGVdN4v_cos(vd4);
vd4 _ZGVdN4vv_atan2(vd4, vd4); vd4 _ZGVdN4vv_pow(vd4, vd4);
#define HALF(v, h) (*((vd4*) &(v) + (h)))
#define VMATH1(r, f, x) do {{ vd t_ = (x); HALF(r, 0) = _ZGVdN4v_##f(HALF(t_, 0)); \\
    HALF(r, 1) = _ZGVdN4v_##f(HALF(t_, 1)); }} while (0)
#define VMATH2(r, f, x, y) do {{ vd t_ = (x), u_ = (y); \\
    HALF(r, 0) = _ZGVdN4vv_##f(HALF(t_, 0), HALF(u_, 0)); \\
    HALF(r, 1) = _ZGVdN4vv_##f(HALF(t_, 1), HALF(u_, 1)); }} while (0)
#else
#define VMATH1(r, f, x) LANEWISE1(r, f, x)
#define VMATH2(r, f, x, y) LANEWISE2(r, f, x, y)
#endif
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


def _body(f: ca.Function, callees: _Callees, inputs: list[str], outputs: list[str]) -> list[str]:
    """One evaluation of f on vectors: ``inputs[j][nz]`` read, ``outputs[j][nz]`` written."""
    calls = {k: e.which_function() for k, e in enumerate(ca.vertsplit(f.instructions_sx()))
             if e.is_call()}
    lines = []
    for k in range(f.n_instructions()):
        op, ins, outs = f.instruction_id(k), f.instruction_input(k), f.instruction_output(k)
        w = [f"w[{i}]" for i in ins]
        if op == ca.OP_INPUT:
            lines.append(f"w[{outs[0]}] = {inputs[ins[0]]}[{ins[1]}];")
        elif op == ca.OP_OUTPUT:
            lines.append(f"{outputs[outs[0]]}[{outs[1]}] = w[{ins[0]}];")
        elif op == ca.OP_CONST:
            lines.append(f"w[{outs[0]}] = ZERO + {f.instruction_constant(k)!r};")
        elif op in _BINARY:
            lines.append(f"w[{outs[0]}] = " + _BINARY[op].format(a=w[0], b=w[1]) + ";")
        elif op in _UNARY:
            lines.append(f"w[{outs[0]}] = " + _UNARY[op].format(a=w[0]) + ";")
        elif op in _VMATH1:
            lines.append(f"VMATH1(w[{outs[0]}], {_VMATH1[op]}, {w[0]});")
        elif op in _VMATH2:
            lines.append(f"VMATH2(w[{outs[0]}], {_VMATH2[op]}, {w[0]}, {w[1]});")
        elif op in _LANEWISE1:
            lines.append(f"LANEWISE1(w[{outs[0]}], {_LANEWISE1[op]}, {w[0]});")
        elif op in _LANEWISE2:
            lines.append(f"LANEWISE2(w[{outs[0]}], {_LANEWISE2[op]}, {w[0]}, {w[1]});")
        elif op == ca.OP_CALL:
            c = callees.index(calls[k])
            lines.append(_call(callees.wrapped[c], ins, outs))
        else:
            raise Unsupported(f"{f.name()}: operation {op} has no lane code")
    return lines


def block_source(period: ca.Function, name: str) -> str:
    """C source of ``<name>_block(a0, g, p, a_all, y_all, K)`` for an (a, g, p) -> (a_next, y)
    period function (expanded to SX here); ``a_all``/``y_all`` hold K periods."""
    f = period.expand() if period.is_a("MXFunction") else period
    n_a, n_y = f.nnz_out(0), f.nnz_out(1)
    callees = _Callees()
    body = _body(f, callees, ["a", "g", "p"], ["an", "yo"])
    lines = [_callee_source(callees), _PRELUDE.format(lanes=LANES), _bits_constants()]
    sizes = ", ".join(f"const double* {n}_in" for n in ("a0", "g", "p"))
    lines += [f"int {name}_block({sizes}, double* a_all, double* y_all, int K) {{",
              "  const vd ZERO = {0};",
              f"  vd w[{max(f.sz_w(), 1)}], a[{n_a}], an[{n_a}], yo[{n_y}];",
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
    import os
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as tmp:
        cg = ca.CodeGenerator("lane_callees.c", {"with_header": False, "casadi_int": "long long"})
        for f in callees.wrapped:
            cg.add(f)
        cg.generate(tmp + os.sep)
        return (Path(tmp) / "lane_callees.c").read_text()
