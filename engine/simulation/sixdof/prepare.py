"""Build (and compile) the 6-DoF phase functions of a scenario once."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import casadi as ca

from engine.dynamics.tvc import phase_tvc
from engine.simulation.compiled import compile_functions
from engine.simulation.fastcall import FastCall
from engine.simulation.phase_functions import conditions_function
from engine.spec import Scenario
from engine.vehicle.model import VehicleModel

from .functions import (
    Rates,
    Sizes,
    block_function,
    controller_function,
    outputs_function,
    period_function,
    period_summary_function,
    period_with_conditions,
    release_index,
    rhs_function,
    step_function,
)

OUTPUT_CHUNK = 128  # samples per call of a mapped output function (``Prepared6.outputs``)


@dataclass
class PhaseSet:
    """The functions of one phase (compiled or interpreted)."""

    block: ca.Function
    step: ca.Function
    ctrl: ca.Function
    cond: ca.Function
    out: ca.Function
    summ: ca.Function


@dataclass
class Prepared6:
    scenario: Scenario
    phases: list[PhaseSet]
    sizes: Sizes
    rates: Rates
    compiled: bool
    build_s: float
    periods: list[ca.Function] = field(default_factory=list, repr=False)  # with conditions
    use_lanes: bool = True
    _lanes: list | None = field(default=None, init=False, repr=False)
    _outputs: dict = field(default_factory=dict, init=False, repr=False)

    def outputs(self, i: int) -> FastCall:
        """Phase i's output function mapped over ``OUTPUT_CHUNK`` samples (built on first
        use), on buffers of its own: a run's recorded samples are evaluated in chunks, one
        call of Python each."""
        if i not in self._outputs:
            self._outputs[i] = self.phases[i].out.map(OUTPUT_CHUNK)
        return FastCall(self._outputs[i])

    def lanes(self, waiting=None) -> list:
        """Per phase the compiled lane block (``engine.simulation.lane_blocks``) or None;
        built on first use, for batches, only when the phase functions are compiled
        (``waiting()`` is called while compilers run)."""
        if self._lanes is None:
            if self.compiled and self.use_lanes:
                from engine.simulation.lane_blocks import lane_blocks

                per_block = [self.rates.per_block(self.scenario, i)
                             for i in range(len(self.periods))]
                self._lanes = lane_blocks(self.periods, per_block, waiting)
            else:
                self._lanes = [None] * len(self.periods)
        return self._lanes


def build(scn: Scenario, compiled: bool, lanes: bool = True) -> Prepared6:
    t0 = time.perf_counter()
    model = VehicleModel(scn)
    sizes, rates = Sizes.of(scn, model), Rates.of(scn)
    funcs: list[ca.Function] = []
    periods: list[ca.Function] = []
    for i in range(len(scn.mission.phases)):
        rhs = rhs_function(scn, model, i)
        ctrl = controller_function(scn, model, i)
        period = period_function(scn, model, i, rhs, ctrl)
        cond = conditions_function(scn, model, i)
        periods.append(period_with_conditions(period, cond, sizes.lay.n3))
        funcs += [block_function(periods[-1], rates.per_block(scn, i), i),
                  step_function(rhs, sizes.lay, sizes.n_p, i, phase_tvc(model, model.phase(i)),
                                release_index(scn, model)), ctrl,
                  cond, outputs_function(scn, model, i),
                  period_summary_function(scn, model, i)]
    by_name, ok = compile_functions(funcs) if compiled else ({f.name(): f for f in funcs}, False)
    phases = [PhaseSet(by_name[f"block6_{i}"], by_name[f"rk6_{i}"], by_name[f"ctrl6_{i}"],
                       by_name[f"cond_{i}"], by_name[f"out6_{i}"], by_name[f"psum6_{i}"])
              for i in range(len(scn.mission.phases))]
    return Prepared6(scn, phases, sizes, rates, ok, time.perf_counter() - t0, periods, lanes)
