"""A multi-phase optimal control problem, independent of any transcription.

The problem holds CasADi dynamics ``f(t, x, u, p) -> xdot`` per phase, bounds, path
constraints, boundary constraints over the phase end points, an objective, and scales.
Transcriptions (``transcription.collocation``, ``transcription.shooting``) turn it into an NLP;
``solve`` hands the NLP to IPOPT. Launcher problems are built from scenarios in ``problem``; the
same classes express textbook problems (Goddard rocket, linear-tangent steering) in the tests.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import casadi as ca
import numpy as np


@dataclass
class PathConstraint:
    """lb <= g(t, x, u, p) <= ub at every node of a phase. ``scale`` divides g in the NLP."""

    name: str
    fn: ca.Function
    lb: np.ndarray
    ub: np.ndarray
    scale: np.ndarray


@dataclass
class Guess:
    """Initial guess of a phase: sample times (absolute), states (n x nx), controls (n x nu)."""

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray

    def at(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """States and controls linearly interpolated at times t (held past the ends)."""
        tt = np.asarray(self.t, dtype=float)
        xs = np.column_stack([np.interp(t, tt, self.x[:, j]) for j in range(self.x.shape[1])])
        if self.u.shape[1] == 0:
            return xs, np.zeros((len(t), 0))
        us = np.column_stack([np.interp(t, tt, self.u[:, j]) for j in range(self.u.shape[1])])
        return xs, us


@dataclass
class Phase:
    """One phase: dynamics, grid, duration, bounds and guess."""

    name: str
    dynamics: ca.Function
    n_intervals: int
    duration_bounds: tuple[float, float]
    guess: Guess
    x_lb: np.ndarray
    x_ub: np.ndarray
    u_lb: np.ndarray
    u_ub: np.ndarray
    u_scale: np.ndarray
    u_rate_max: np.ndarray | None = None
    path: list[PathConstraint] = field(default_factory=list)
    mesh: np.ndarray | None = None  # interval boundaries in (0..1) of the duration; uniform if None
    # the control at the phase's last node has no effect (a solid motor's thrust ends at 0
    # there): collocation ties it to the node before, so that no direction of the NLP is flat
    idle_final_control: bool = False

    @property
    def boundaries(self) -> np.ndarray:
        """Interval boundaries as fractions of the phase duration (n_intervals + 1 of them)."""
        if self.mesh is None:
            return np.linspace(0.0, 1.0, self.n_intervals + 1)
        return np.asarray(self.mesh, dtype=float)

    @property
    def nx(self) -> int:
        return self.dynamics.size1_in(1)

    @property
    def nu(self) -> int:
        return self.dynamics.size1_in(2)

    @property
    def fixed_duration(self) -> bool:
        lo, hi = self.duration_bounds
        return abs(hi - lo) <= 1e-12 * max(1.0, abs(hi))


@dataclass
class FreeParameter:
    """A decision variable that sets entry ``index`` of the parameter vector p."""

    name: str
    index: int
    lb: float
    ub: float
    guess: float
    scale: float = 1.0


@dataclass
class Endpoint:
    """Symbolic start and end of a phase in the NLP."""

    t0: ca.MX
    tf: ca.MX
    x0: ca.MX
    xf: ca.MX
    uf: ca.MX
    p: ca.MX


@dataclass
class BoundaryConstraint:
    """lb <= expr(endpoints, p) <= ub, for example a terminal orbit or an event constraint."""

    name: str
    expr: Callable[[list[Endpoint], ca.MX], ca.MX]
    lb: np.ndarray
    ub: np.ndarray
    scale: float = 1.0


PhaseParams = Callable[[int, ca.MX, list], ca.MX]


@dataclass
class OCP:
    """A multi-phase problem. States are continuous across phases (same layout everywhere)."""

    phases: list[Phase]
    x_scale: np.ndarray
    t_scale: float
    p_nominal: np.ndarray
    objective: Callable[[list[Endpoint], ca.MX], ca.MX]
    objective_scale: float = 1.0
    free: list[FreeParameter] = field(default_factory=list)
    x_initial: np.ndarray | None = None
    boundary: list[BoundaryConstraint] = field(default_factory=list)
    phase_params: PhaseParams | None = None
    t_initial: float = 0.0

    def params(self, i: int, p: ca.MX, starts: list) -> ca.MX:
        """The parameter vector seen by phase i, given the start times of phases 0..i."""
        return p if self.phase_params is None else self.phase_params(i, p, starts)
