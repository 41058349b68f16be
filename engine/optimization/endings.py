"""How each phase ends in the OCP: fixed or free duration, and end-point constraints.

Mission end conditions become equalities at the phase end (altitude = value, propellant = 0,
...). A coast to apoapsis becomes a free coast length. A cutoff that races a burnout ('any' with a liquid burnout) becomes a
free duration bounded by the propellant, as does the injection phase, whose end is given by the
terminal targets instead. A back-up timer bounds its phase's duration (the optimal scenario keeps
it, so the flown program would be cut by it); it is no end condition of the optimum.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from engine.simulation.channels import NAMES
from engine.spec import Scenario
from engine.spec.mission import AnyOf, Condition
from engine.spec.optimization import Optimization, PhaseFreedom
from engine.vehicle.model import N_KINEMATIC, VehicleModel
from engine.vehicle.propulsion import burn_time

from .guide import cut_burns, reserve_kg
from .ocp import BoundaryConstraint, Guess

_CHANNEL = {
    "altitude": ("alt_m", 1e4),
    "velocity_inertial": ("speed_I_m_s", 1e3),
    "velocity_relative": ("speed_E_m_s", 1e3),
    "dynamic_pressure": ("q_Pa", 1e4),
    "apogee_altitude": ("apogee_alt_m", 1e5),
    "perigee_altitude": ("perigee_alt_m", 1e5),
    "semi_major_axis": ("sma_m", 1e5),
}


def single_channel(ch, name: str, channel: str) -> ca.Function:
    """One channel of a phase's channels function, as a function of (t, x, u, p): the SX
    graph of that channel alone (the altitude needs the geodetic position, not the orbit or
    the aerodynamics), whose derivatives CasADi builds for the NLP in a fraction of the time
    those of all the channels take."""
    t, x, u, p = (ca.SX.sym("t"), ca.SX.sym("x", ch.size1_in(1)), ca.SX.sym("u", ch.size1_in(2)),
                  ca.SX.sym("p", ch.size1_in(3)))
    return ca.Function(name, [t, x, u, p], [ch(t, x, u, p)[NAMES.index(channel)]])


def end_channel(ch, j: int, channel: str):
    """boundary expression (ends, p) -> the channel at the end of OCP phase j."""
    def expr(ends, p):
        fn = single_channel(ch, f"end_{channel}", channel)
        return fn(ends[j].tf, ends[j].xf, ends[j].uf, ends[j].p)

    return expr


def _leaf(model: VehicleModel, c: Condition, j: int, ch, fixed: list, name: str) -> list[BoundaryConstraint]:
    tag = f"{name}.end.{c.kind}"
    if c.kind == "time":
        fixed.append(float(c.value))
        return []
    if c.kind == "mission_time":
        return [BoundaryConstraint(tag, lambda e, p: e[j].tf, c.value, c.value, 100.0)]
    if c.kind == "burnout":
        k = model.index(c.element)
        bt = burn_time(model.elements[k])
        if bt is None:
            scale = max(model.initial_propellant()[k], 1.0)
            return [BoundaryConstraint(tag, lambda e, p: e[j].xf[N_KINEMATIC + k], 0, 0, scale)]
        ign = model.layout.e(k, "t_ignition_s")
        return [BoundaryConstraint(tag, lambda e, p: e[j].tf - e[j].p[ign], bt, bt, 10.0)]
    if c.kind == "apoapsis":
        # Near-circular orbits make the apoapsis ill-conditioned; the optimizer picks the coast
        # length freely instead (the optimum burns near the apsis anyway).
        return []
    name, scale = _CHANNEL[c.kind]
    return [BoundaryConstraint(tag, end_channel(ch, j, name), c.value, c.value, scale)]


def has_liquid_burnout(model: VehicleModel, c) -> bool:
    """Whether the phase-end condition ``c`` holds a burnout of a liquid element."""
    if isinstance(c, Condition):
        return c.kind == "burnout" and burn_time(model.elements[model.index(c.element)]) is None
    kids = c.any if isinstance(c, AnyOf) else c.all
    return any(has_liquid_burnout(model, k) for k in kids)


def _condition(model: VehicleModel, c, j: int, ch, fixed: list, name: str) -> list[BoundaryConstraint]:
    if isinstance(c, Condition):
        return _leaf(model, c, j, ch, fixed, name)
    if isinstance(c, AnyOf):
        if has_liquid_burnout(model, c):
            return []  # a cutoff racing a burnout: free duration, propellant >= 0
        return _condition(model, c.any[0], j, ch, fixed, name)
    out = []
    for kid in c.all:  # 'all': every child holds at the end
        out += _condition(model, kid, j, ch, fixed, name)
    return out


def solid_burnout(model: VehicleModel, c) -> bool:
    """The condition is the burnout of a solid motor (an element with a thrust table)."""
    return (isinstance(c, Condition) and c.kind == "burnout"
            and burn_time(model.elements[model.index(c.element)]) is not None)


def _solid_limit(scn: Scenario, model: VehicleModel, mi: int, j: int) -> list[BoundaryConstraint]:
    """A solid motor cannot burn past its table."""
    out = []
    for k in model.phase(mi).burning:
        bt = burn_time(model.elements[k])
        if bt is not None:
            ign = model.layout.e(k, "t_ignition_s")
            out.append(BoundaryConstraint(f"{scn.mission.phases[mi].name}.solid_burn", lambda e, p, ign=ign: e[j].tf - e[j].p[ign],
                                          -np.inf, bt, 10.0))
    return out


def _guidance_reserve(scn: Scenario, model: VehicleModel, mi: int,
                      j: int) -> list[BoundaryConstraint]:
    """A burn the optimal scenario guides keeps its reserve (``guide``): propellant >= the
    reserve at the phase end."""
    if mi not in cut_burns(scn):
        return []
    name = scn.mission.phases[mi].name
    prop = model.initial_propellant()
    return [BoundaryConstraint(f"{name}.guidance_reserve",
                               lambda e, p, k=k: e[j].xf[N_KINEMATIC + k], kg, np.inf,
                               max(float(prop[k]), 1.0))
            for k, kg in reserve_kg(scn, model, mi).items()]


def phase_ending(scn: Scenario, model: VehicleModel, opt: Optimization, fr: PhaseFreedom, mi: int,
                 j: int, injection: bool, guess: Guess, ch: ca.Function, elapsed: float = 0.0):
    """(duration bounds, end-point constraints) of mission phase mi (OCP phase j). ``elapsed``
    is how long the phase has run when the OCP phase starts (a first phase started after its
    own start: at the pad's release, or from a recorded sample): its timers count from the
    phase's start, as the simulator's do."""
    ph = scn.mission.phases[mi]
    T_guess = float(guess.t[-1] - guess.t[0])
    fixed: list[float] = []
    cons: list[BoundaryConstraint] = []
    if not injection:
        cons = _condition(model, ph.end.condition, j, ch, fixed, ph.name)
        cons += _solid_limit(scn, model, mi, j)
    elif solid_burnout(model, ph.end.condition):
        # a solid injection stage burns to its end (it cannot be cut off): as a bound, the
        # burn time would be active with a zero multiplier (the thrust tails off to 0 there),
        # a degenerate constraint on which IPOPT converges slowly
        cons = _leaf(model, ph.end.condition, j, ch, fixed, ph.name)
    else:
        cons = _solid_limit(scn, model, mi, j)
    cons += _guidance_reserve(scn, model, mi, j)
    if fixed and not fr.free_duration:
        return (fixed[0] - elapsed, fixed[0] - elapsed), cons
    lo = fr.duration_min_s if fr.duration_min_s is not None else max(0.5, 0.2 * T_guess)
    hi = fr.duration_max_s if fr.duration_max_s is not None else 3.0 * T_guess + 60.0
    if ph.end.backup_time_s is not None and not injection:
        # the optimal scenario keeps the phase's back-up timer: a longer phase would be cut
        # short by it when the program is flown (1 ms inside it, more than IPOPT's bound
        # relaxation, so that the end condition fires first)
        hi = min(hi, ph.end.backup_time_s - elapsed - min(1e-3, 0.5 * ph.end.backup_time_s))
        lo = min(lo, hi)
    return (lo, hi), cons
