"""Phases whose configuration has no aerodynamics stay out of the air.

A configuration without an aerodynamic model flies drag-free and lift-free, in the simulator
and in the optimizer alike (they share the dynamics). That is right above the sensible
atmosphere and false inside it. Left free, an optimum exploits it: a long burn of a
low-thrust stage loses least to gravity by falling while it accelerates, and nothing stops it,
so the boosted example's optimum dived drag-free after its second stage's first burn to 22 km
at 8.7 km/s, at 2.2 MPa of dynamic pressure (issue 18).

Two rules follow:

- a path limit, ``optimization.path.max_q_no_aero_Pa`` (1 Pa by default), in every OCP phase
  whose configuration has no aerodynamics. It is screened as the other limits are
  (``screening``): left out where the guess stays below a tenth of it, checked at the
  solution's nodes, and imposed in a second solve if the solution comes within half of it.
  Imposed where it cannot bind, it still bends IPOPT's path (more iterations, and a worse
  local optimum at worst), hence the screening;
- an error threshold, ``NO_AERO_Q_PA`` (10 Pa, or the limit if that is larger): a nominal
  flight (the initial guess) above it in such a phase is a scenario error, raised with the
  phase's and the configuration's paths; a replay of the optimum above it is not accepted
  (``OptimizationResult.accepted``), and its note says where.

The simulator does not raise: it records the flight as it is, and the flight audit reads the
configuration of each phase from the scenario and flags the same threshold.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from engine.results import SimulationResult
from engine.simulation.channels import NAMES
from engine.spec import Scenario
from engine.spec.optimization import Optimization

NO_AERO_Q_PA = 10.0
"""Dynamic pressure above which a phase flown without aerodynamics is physically false. At
10 Pa a 3 m upper stage (C_D A about 14 m^2 in free-molecular flow, 5 t) decelerates by
0.03 m/s^2, 1.6 m/s per minute; the optimizer's grid takes the air as sensible above the same
10 Pa (``mesh``), as does the flight audit."""


LOG_Q_SCALE = 100.0
"""NLP scale of ln(q / limit). The logarithm is close to linear in altitude (q grows e-fold
every density scale height, 6-8 km at 100-150 km), where q itself spans six decades across a
phase, and its curvature made IPOPT's step computation fail. Positions are scaled by the
planet radius, so the row's gradient is about R / H = 900; divided by 100 it is about 9, which
IPOPT's gradient-based scaling (rows above 100) leaves alone, and an e-fold excess weighs 0.01
in the infeasibility while the iterates approach the bound from a guess far above it."""


FLOOR = 1e-3
"""The logarithm's floor, as a fraction of the limit: the constraint is ln q near the limit
and flat far below it (q under a thousandth of the limit), so that its barrier term does not
pull on phases that fly far above the air, such as the two-stage example's coasts at
220-520 km; a floor that is too high (1e-2) flattens it where the boosted example's guess flies,
and IPOPT's way from the guess to the limit turned erratic."""


def has_aero(scn: Scenario, i: int) -> bool:
    """Whether mission phase i flies a configuration with an aerodynamic model."""
    return scn.vehicle.configuration(scn.mission.phases[i].configuration).aerodynamics is not None


def error_threshold(opt: Optimization) -> float:
    """q above which a phase without aerodynamics is an error: NO_AERO_Q_PA, or the scenario's
    own limit when it allows more."""
    return max(NO_AERO_Q_PA, opt.path.max_q_no_aero_Pa)


def excesses(scn: Scenario, res: SimulationResult, threshold: float) -> list[str]:
    """Where a flight exceeds ``threshold`` of dynamic pressure in a phase without
    aerodynamics: one message per phase, with the phase's and the configuration's paths."""
    q, out = res.channel("q_Pa"), []
    names = [c.name for c in scn.vehicle.configurations]
    for i, ph in enumerate(scn.mission.phases):
        rows = np.nonzero(res.phase_index == i)[0]
        if has_aero(scn, i) or rows.size == 0 or float(np.max(q[rows])) <= threshold:
            continue
        j = rows[int(np.argmax(q[rows]))]
        k = names.index(ph.configuration)
        out.append(
            f"mission.phases[{i}] ('{ph.name}') flies vehicle.configurations[{k}] "
            f"('{ph.configuration}'), which has no aerodynamics, at q = {q[j]:.4g} Pa "
            f"(t = {res.time_s[j]:.1f} s, altitude {res.channel('alt_m')[j] / 1e3:.1f} km; "
            f"> {threshold:g} Pa): drag is missing there")
    return out


def check_nominal(scn: Scenario, guess: SimulationResult) -> None:
    """Raise when the scenario's own program (the initial guess) flies a configuration without
    aerodynamics in the air: the optimizer would start from, and could keep, a drag-free flight
    through it. Give the configuration aerodynamics, or a program that stays above the air."""
    opt = scn.optimization or Optimization()
    found = excesses(scn, guess, error_threshold(opt))
    if found:
        raise ValueError(
            "; ".join(found) + ". The nominal flight is the optimizer's initial guess: give "
            "the configuration an aerodynamic model (vehicle.configurations[].aerodynamics) or "
            "a program that stays out of the air (optimization.path.max_q_no_aero_Pa bounds q "
            "there)")


def log_q_function(ch, limit: float) -> ca.Function:
    """ln((q + FLOOR limit) / ((1 + FLOOR) limit)) of a phase's channels function, as
    f(t, x, u, p): <= 0 where q is within the limit (``FLOOR``)."""
    t, x, u, p = (ca.SX.sym("t"), ca.SX.sym("x", ch.size1_in(1)), ca.SX.sym("u", ch.size1_in(2)),
                  ca.SX.sym("p", ch.size1_in(3)))
    q = ch(t, x, u, p)[NAMES.index("q_Pa")]
    return ca.Function("max_q_no_aero", [t, x, u, p],
                       [ca.log((q / limit + FLOOR) / (1 + FLOOR))])


def table_rows(rows: list[dict], limit: float) -> list[dict]:
    """The constraint table's ``max_q_no_aero`` rows in pascals (the NLP holds ln(q / limit)):
    the largest q at the phase's nodes against the limit."""
    out = []
    for r in rows:
        if r["name"].endswith(".max_q_no_aero"):
            q = r["value"] if r.get("screened") else \
                limit * (float(np.exp(r["value"])) * (1 + FLOOR) - FLOOR)
            r = {**r, "value": q, "lower": None, "upper": limit, "unit": "Pa"}
        out.append(r)
    return out
