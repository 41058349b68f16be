"""``optimize(scenario)``: build the problem, transcribe, solve with IPOPT, re-simulate."""

from __future__ import annotations

import dataclasses
import logging
import math
import time
from collections.abc import Callable

import numpy as np

from engine.simulation.channels import NAMES
from engine.simulation.run import Simulator
from engine.spec import Scenario
from engine.spec.optimization import Optimization
from engine.summary import summarize
from engine.vehicle.model import VehicleModel

from . import air, screening
from . import transcription as tr
from .guide import guide_to_replay
from .problem import LauncherProblem, build_problem
from .program import optimal_scenario
from .result import OptimizationResult
from .retarget import retarget
from .solve import solve
from .targets import objective_value

log = logging.getLogger(__name__)

_DEFECTS = ("collocation", "continuity", "linkage", "initial_state", "control_rate",
            "copy")  # "copy" also covers the lifting's "copy_chain"
# how far the re-simulated orbit may miss its target before the result says so
REPLAY_TOLERANCE = {"perigee_alt_m": 1000.0, "apogee_alt_m": 1000.0, "inclination_deg": 0.01}


def _constraint_table(built, wopt: np.ndarray, report) -> list[dict]:
    """Boundary and path constraints: worst value, bounds, active or not."""
    import casadi as ca

    nlp = built.nlp
    arrays = nlp.arrays()
    g = np.array(ca.Function("g", [ca.vertcat(*nlp.w)], [ca.vertcat(*nlp.g)])(wopt)).ravel()
    rows = []
    for b in nlp.blocks:
        if b.name.split(".")[-1].startswith(_DEFECTS) or b.name.endswith(_DEFECTS):
            continue
        sl = slice(b.start, b.stop)
        val, lb, ub = g[sl] * b.scale, arrays["lbg"][sl] * b.scale, arrays["ubg"][sl] * b.scale
        margin = np.minimum(val - lb, ub - val)
        j = int(np.argmin(margin))
        tol = 1e-6 * float(b.scale[j])
        rows.append({"name": b.name, "value": float(val[j]),
                     "lower": float(lb[j]) if np.isfinite(lb[j]) else None,
                     "upper": float(ub[j]) if np.isfinite(ub[j]) else None,
                     "active": bool(margin[j] <= tol), "satisfied": bool(margin[j] >= -10 * tol)})
    return rows


def _parameters(prob: LauncherProblem, phases, p_ext: np.ndarray) -> dict[str, float]:
    model = VehicleModel(prob.scenario)
    L = model.layout
    out = {f"{prob.scenario.mission.phases[mi].name}.kick_deg": math.degrees(float(p_ext[s]))
           for mi, s in prob.kick_slot.items()}
    out["launch_azimuth_deg"] = math.degrees(float(p_ext[L.g("launch_azimuth_rad")]))
    for sol in phases:
        out[f"{sol.name}.duration_s"] = float(sol.t[-1] - sol.t[0])
    opt = prob.scenario.optimization
    if opt is not None and opt.objective == "max_payload":
        k = model.index(opt.payload_element)
        out["payload_mass_kg"] = float(p_ext[L.e(k, "dry_mass_kg")])
    return out


def _phase_params(prob: LauncherProblem, built, wopt: np.ndarray, phases) -> list[np.ndarray]:
    """Numeric p of each OCP phase at the solution."""
    import casadi as ca

    p_ext = ca.DM(built.params(wopt))
    starts = [ca.DM(s.t[0]) for s in phases]
    return [np.array(prob.ocp.params(j, p_ext, starts[: j + 1])).ravel()
            for j in range(len(phases))]


def _channel_reader(prob: LauncherProblem, phases, p_of_phase: list[np.ndarray]):
    """values(sol, idx): all output channels of a phase solution at node idx."""
    index = {s.name: j for j, s in enumerate(phases)}

    def values(sol, idx):
        j = index[sol.name]
        u = sol.u[idx] if sol.u.shape[1] else np.zeros(0)
        y = np.array(prob.channels[j](sol.t[idx], sol.x[idx], u, p_of_phase[j])).ravel()
        return dict(zip(NAMES, y, strict=True))

    return values


def _transcribe_and_solve(scenario: Scenario, prob: LauncherProblem, method: str, t_start: float,
                          progress, should_cancel):
    opt = scenario.optimization or Optimization()
    setting = opt.transcription
    trans = tr.make(method, **({"degree": setting.degree} if method == "collocation"
                               else {"steps": setting.steps}))
    built = trans.build(prob.ocp)
    wopt, report = solve(built, {**trans.ipopt_defaults, **opt.ipopt}, progress, should_cancel,
                         setup_s=time.perf_counter() - t_start)
    phases = built.phases(wopt)
    return built, wopt, report, phases, _phase_params(prob, built, wopt, phases)


def _screened_rows(prob: LauncherProblem, phases, p_phase) -> list[dict]:
    """The screened path constraints at the solution's nodes (constraint-table rows)."""
    return screening.table_rows(prob.screened, phases, lambda s: screening.node_values(
        prob.channels[s.phase], phases[s.phase], p_phase[s.phase], NAMES.index(s.channel)))


def optimize(scenario: Scenario, *, method: str | None = None, progress: Callable | None = None,
             should_cancel: Callable | None = None, resimulate: bool = True) -> OptimizationResult:
    """Optimize the scenario's ascent; the result holds the optimal scenario re-simulated."""
    t_start = time.perf_counter()
    opt = scenario.optimization or Optimization()
    method = method or opt.transcription.method
    prob = build_problem(scenario)
    built, wopt, report, phases, p_phase = _transcribe_and_solve(
        scenario, prob, method, t_start, progress, should_cancel)
    screened = _screened_rows(prob, phases, p_phase)
    notes = list(prob.notes)
    for note in notes:
        log.info("%s", note)
    near = screening.near_bound(screened) if report.converged else []
    if near:
        names = ", ".join(near)
        log.info("screened path constraints came close at the solution (%s): solving again "
                 "with every path constraint", names)
        notes.append(f"solved again with every path constraint imposed ({names} came within "
                     f"{screening.VERIFY_FRACTION:.0%} of its bound)")
        t_again = time.perf_counter()
        prob = build_problem(scenario, prob.guess, screen_paths=False)
        built, wopt, report, phases, p_phase = _transcribe_and_solve(
            scenario, prob, method, t_again, progress, should_cancel)
        screened = []
    p_ext = built.params(wopt)
    optimal = optimal_scenario(prob, phases, p_ext, _channel_reader(prob, phases, p_phase),
                               piecewise_constant=method == "multiple_shooting")
    res = OptimizationResult(
        report=report, phases=phases, phase_index=prob.phase_index, controlled=prob.controlled,
        parameters=_parameters(prob, phases, p_ext),
        constraints=air.table_rows(_constraint_table(built, wopt, report) + screened,
                                   opt.path.max_q_no_aero_Pa),
        optimal=optimal, input_scenario=scenario, transcription=method, notes=notes,
        objective=objective_value(opt, report.objective, prob.ocp.objective_scale))
    if resimulate:
        _resimulate(res, prob)
        res.rejected = air.excesses(res.optimal, res.trajectory, air.error_threshold(opt))
        for reason in res.rejected:
            log.warning("optimum not accepted: %s", reason)
    if progress is not None:
        progress(1.0, f"optimization {report.status}")
    return res


def _cut_on(scn: Scenario, inj: int) -> str | None:
    cond = scn.mission.phases[inj].end.condition
    leaves = getattr(cond, "any", [cond])
    for leaf in leaves:
        kind = getattr(leaf, "kind", None)
        if kind in ("apogee_altitude", "perigee_altitude"):
            return kind.replace("_altitude", "_alt_m")
        if kind == "semi_major_axis":  # fixes the energy, not an apsis: both stay errors
            return "sma_m"
    return None


def _guide(res: OptimizationResult, replay) -> None:
    """Keep the open-loop replay; the optimal scenario carries the closed-loop targets taken
    from it (``guide``), and so does the replay's scenario (open loop, it flies the same);
    its summary is read again with them (the audit takes a cut in a guided burn for the
    guidance reserve it is, not for propellant thrown away), its requirements checked again."""
    res.optimal = guide_to_replay(replay.scenario, replay)
    res.trajectory = dataclasses.replace(replay, scenario=res.optimal)
    res.trajectory.summary = summarize(res.trajectory)
    res.trajectory.check_requirements()


def _resimulate(res: OptimizationResult, prob: LauncherProblem) -> None:
    """Fly the optimal scenario; re-target it when a target orbit is given and converged."""
    inj = prob.phase_index[-1]
    if res.input_scenario.mission.target_orbit is None or not res.converged:
        _guide(res, Simulator(res.optimal, compiled=False, guidance=False).run())
        return
    fixed, traj, info = retarget(res.optimal, inj, _cut_on(res.optimal, inj))
    res.retarget = info
    _guide(res, traj)
    res.notes.append(
        "re-targeted the open-loop replay: " + ", ".join(
            f"{k} {v:+.4g}" for k, v in zip(info.knobs, info.corrections, strict=True))
        + f" ({info.simulations} simulations)")
    missed = {k: v for k, v in info.errors_after.items()
              if v is not None and abs(v) > REPLAY_TOLERANCE.get(k, np.inf)}
    if missed:
        res.notes.append(
            "the re-simulated trajectory misses the target: " + ", ".join(
                f"{k} {v:+.4g}" for k, v in missed.items())
            + "; a finer grid (optimization.transcription.max_interval_burn_s) or a higher "
            "collocation degree brings the transcription closer to the simulator")
        log.warning("%s", res.notes[-1])
