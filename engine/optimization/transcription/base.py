"""What transcriptions share: scaled decision variables, constraint blocks, the NLP."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from ..ocp import OCP, Endpoint, Phase


@dataclass
class Block:
    """A named run of constraints in g, for reporting violations by name."""

    name: str
    start: int
    stop: int
    scale: np.ndarray


@dataclass
class NodeTerm:
    """The nonlinear part of a constraint block, one node at a time: node j adds
    ``fn(w[idx[:, j]], data[:, j])`` (already divided by the block's scale) to the block's rows
    ``rows[:, j]``. Its inputs are decision variables as they are, so its derivatives with
    respect to w are those of ``fn``, scattered (``derivatives``)."""

    fn: ca.Function
    idx: np.ndarray
    data: np.ndarray
    rows: np.ndarray


def columns(v: ca.MX, idx: np.ndarray) -> ca.MX:
    """The entries idx[:, j] of the column v, as column j of a matrix (one gather)."""
    return ca.reshape(v[idx.ravel(order="F").tolist()], idx.shape[0], idx.shape[1])


@dataclass
class NLP:
    """Decision variables (scaled), constraints (scaled), objective and their bounds. ``g_rest``
    is g without the node terms' contributions; ``terms`` are those (``NodeTerm``)."""

    w: list = field(default_factory=list)
    lbw: list = field(default_factory=list)
    ubw: list = field(default_factory=list)
    w0: list = field(default_factory=list)
    g: list = field(default_factory=list)
    lbg: list = field(default_factory=list)
    ubg: list = field(default_factory=list)
    blocks: list[Block] = field(default_factory=list)
    g_rest: list = field(default_factory=list)
    terms: list[NodeTerm] = field(default_factory=list)
    f: ca.MX | None = None
    _n_w: int = 0
    _n_g: int = 0

    def var(self, name: str, n: int, lb, ub, guess, scale) -> tuple[ca.MX, slice]:
        """A variable of n entries, stored scaled: value = scale * w. Returns (value, slice)."""
        scale = np.broadcast_to(np.asarray(scale, dtype=float), (n,)).copy()
        sym = ca.MX.sym(name, n)
        self.w.append(sym)
        self.lbw.append(np.broadcast_to(lb, (n,)) / scale)
        self.ubw.append(np.broadcast_to(ub, (n,)) / scale)
        self.w0.append(np.broadcast_to(guess, (n,)) / scale)
        sl = slice(self._n_w, self._n_w + n)
        self._n_w += n
        return sym * scale, sl

    def con(self, name: str, expr: ca.MX, lb, ub, scale=1.0) -> None:
        """Constraint lb <= expr <= ub, stored divided by scale."""
        n = expr.numel()
        scale = np.broadcast_to(np.asarray(scale, dtype=float), (n,)).copy()
        g = ca.vec(expr) / scale
        self._block(name, g, g, lb, ub, scale)

    def _block(self, name: str, g, g_rest, lb, ub, scale: np.ndarray) -> None:
        n = g.numel()
        self.g.append(g)
        self.g_rest.append(g_rest)
        self.lbg.append(np.broadcast_to(lb, (n,)) / scale)
        self.ubg.append(np.broadcast_to(ub, (n,)) / scale)
        self.blocks.append(Block(name, self._n_g, self._n_g + n, scale))
        self._n_g += n

    def node_con(self, name: str, expr, fn: ca.Function, idx: np.ndarray, data: np.ndarray,
                 lb, ub, scale) -> None:
        """Constraint lb <= expr + [fn(w[idx[:, j]], data[:, j]) for each node j] <= ub, the
        nodes' outputs stacked as the columns of ``expr``; ``scale`` per node row (ny,). ``expr``
        is the block's smooth remainder (zero, or linear in w)."""
        ny, n = fn.size1_out(0), idx.shape[1]
        scale = np.broadcast_to(np.asarray(scale, dtype=float), (ny,)).copy()
        z, d = ca.SX.sym("z", idx.shape[0]), ca.SX.sym("d", data.shape[0])
        scaled = ca.Function("node_term", [z, d], [fn(z, d) / scale])
        inputs = columns(ca.vertcat(*self.w), idx)
        rest = ca.vec(expr) / np.tile(scale, n)
        rows = self._n_g + np.arange(ny * n).reshape(n, ny).T
        self._block(name, rest + ca.vec(scaled.map(n)(inputs, ca.DM(data))), rest,
                    np.tile(np.broadcast_to(lb, (ny,)), n), np.tile(np.broadcast_to(ub, (ny,)), n),
                    np.tile(scale, n))
        self.terms.append(NodeTerm(scaled, np.asarray(idx), np.asarray(data, dtype=float), rows))

    def arrays(self) -> dict[str, np.ndarray]:
        cat = lambda parts: np.concatenate([np.ravel(p) for p in parts]) if parts else np.zeros(0)  # noqa: E731
        return {"lbx": cat(self.lbw), "ubx": cat(self.ubw), "x0": cat(self.w0),
                "lbg": cat(self.lbg), "ubg": cat(self.ubg)}


@dataclass
class PhaseSolution:
    """Numeric solution of one phase on its transcription grid."""

    name: str
    t: np.ndarray
    x: np.ndarray
    u_t: np.ndarray
    u: np.ndarray


@dataclass
class Built:
    """A transcribed problem and the functions that read a solution back."""

    nlp: NLP
    readers: list
    p_fn: ca.Function
    times_fn: ca.Function

    def phases(self, w: np.ndarray) -> list[PhaseSolution]:
        tt = np.array(self.times_fn(w)).ravel()
        return [read(w, (tt[2 * i], tt[2 * i + 1])) for i, read in enumerate(self.readers)]

    def params(self, w: np.ndarray) -> np.ndarray:
        return np.array(self.p_fn(w)).ravel()


class Transcription:
    """Common driver: free parameters, phase times, linkage, boundary constraints, objective."""

    name = "base"
    ipopt_defaults: dict = {}  # IPOPT options this transcription solves best with

    def build(self, ocp: OCP) -> Built:
        nlp = NLP()
        p = ca.MX(ocp.p_nominal)
        for fp in ocp.free:
            val, _ = nlp.var(fp.name, 1, fp.lb, fp.ub, fp.guess, fp.scale)
            p[fp.index] = val
        t0 = ca.MX(ocp.t_initial)
        ends: list[Endpoint] = []
        readers = []
        times = []
        starts: list = []
        for i, ph in enumerate(ocp.phases):
            lo, hi = ph.duration_bounds
            guess_T = float(np.clip(ph.guess.t[-1] - ph.guess.t[0], lo, hi))
            if ph.fixed_duration:
                T = ca.MX(lo)
            else:
                T, _ = nlp.var(f"{ph.name}.duration", 1, lo, hi, guess_T,
                               self.duration_scale(guess_T, ocp.t_scale))
            starts.append(t0)
            p_i = ocp.params(i, p, starts)
            ph_r, pv = specialize(ph, p_i, ca.vertcat(*nlp.w))
            end, read = self.phase(nlp, ocp, ph_r, t0, T, p_i, pv)
            if i == 0 and ocp.x_initial is not None:
                nlp.con(f"{ph.name}.initial_state", end.x0 - ocp.x_initial, 0, 0, ocp.x_scale)
            if i > 0:
                nlp.con(f"{ph.name}.linkage", end.x0 - ends[-1].xf, 0, 0, ocp.x_scale)
            ends.append(end)
            readers.append(read)
            times += [t0, t0 + T]
            t0 = t0 + T
        for bc in ocp.boundary:
            nlp.con(bc.name, bc.expr(ends, p), bc.lb, bc.ub, bc.scale)
        nlp.f = ocp.objective(ends, p) / ocp.objective_scale
        w = ca.vertcat(*nlp.w)
        return Built(nlp, readers, ca.Function("p_of_w", [w], [p]),
                     ca.Function("times_of_w", [w], [ca.vertcat(*times)]))

    def duration_scale(self, guess_s: float, t_scale: float) -> float:
        """The scale of a phase's free duration: the problem's time unit."""
        return t_scale

    def phase(self, nlp: NLP, ocp: OCP, ph: Phase, t0, T, p, pv) -> tuple[Endpoint, callable]:
        """Transcribe phase ``ph`` (its functions take ``pv``, see ``specialize``); ``p`` is the
        full parameter vector, for the end points."""
        raise NotImplementedError


def _bind(fn: ca.Function, p_const: np.ndarray, var: np.ndarray) -> ca.Function:
    """fn(t, x, u, p) as fn(t, x, u, pv): p's constant entries folded into the expression
    graph, the others (indices ``var``) taken from pv."""
    t, x, u = (ca.SX.sym(n, fn.size1_in(k)) for k, n in enumerate("txu"))
    pv = ca.SX.sym("pv", len(var))
    p = ca.SX(ca.DM(p_const))
    for j, k in enumerate(var):
        p[int(k)] = pv[j]
    return ca.Function(fn.name() + "_bound", [t, x, u, pv], fn.call([t, x, u, p]))


def specialize(ph: Phase, p: ca.MX, w: ca.MX) -> tuple[Phase, ca.MX]:
    """The phase with its functions bound to p (partial evaluation): most of a
    launcher's parameters are constants in an optimization, and folding them into the
    functions shrinks both the functions and the mapped inputs their derivatives carry. Returns
    the phase and the entries of p that depend on the decision variables."""
    rows = ca.jacobian_sparsity(p, w).get_triplet()[0] if w.numel() else []
    var = np.unique(np.asarray(rows, dtype=int))
    p_const = np.array(ca.Function("p_const", [w], [p])(np.zeros(w.numel()))).ravel()
    p_const[var] = 0.0
    bound = replace(ph, dynamics=_bind(ph.dynamics, p_const, var),
                    path=[replace(pc, fn=_bind(pc.fn, p_const, var)) for pc in ph.path])
    pv = ca.vertcat(*[p[int(k)] for k in var]) if len(var) else ca.MX(0, 1)
    return bound, pv


def path_constraints(nlp: NLP, ph, t, X, U, p) -> None:
    """Path constraints of a phase at the given node times/states/controls/parameters
    (a column per node)."""
    n = X.shape[1]
    for pc in ph.path:
        g = pc.fn.map(n)(t, X, U, p)
        nlp.con(f"{ph.name}.{pc.name}", g, np.tile(pc.lb, n), np.tile(pc.ub, n), np.tile(pc.scale, n))


def rate_constraints(nlp: NLP, ph, t, U) -> None:
    """|du/dt| <= rate between consecutive control nodes."""
    if ph.u_rate_max is None or U.shape[1] < 2:
        return
    du = U[:, 1:] - U[:, :-1]
    dt = t[1:] - t[:-1]
    for j, rate in enumerate(ph.u_rate_max):
        if np.isfinite(rate):
            lim = rate * dt
            nlp.con(f"{ph.name}.control_rate[{j}]", ca.vertcat(du[j, :] - lim, -du[j, :] - lim).T,
                    -np.inf, 0, float(np.mean(ph.u_scale)))
