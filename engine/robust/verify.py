"""The frozen-point check of a worst-case model against the nonlinear 6-DoF
(``engine.linearization.verify``, reference 000 section 4.2), on the vehicle with the worst
case written into the scenario: the check ``linearize`` runs, at one point."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from engine.linearization.from_trajectory import effects_at, effects_for
from engine.linearization.jacobian import coordinate_map
from engine.linearization.verify import frozen_points
from engine.montecarlo.parameters import p_entries

from .family import Family, ValuesBuilder, point_model, rebind


def frozen_check(fam: Family, n: int, margin: str, theta: np.ndarray,
                 simulators: dict | None = None) -> dict:
    """Errors of the worst-case model of ``margin`` at point n against the 6-DoF: theta0 =
    1 mrad and a 1 mrad step of the pitch command, as ``linearize`` checks its points
    (``simulators``: 6-DoF simulators already made, by parameter vector)."""
    scn = fam.scenario_at(theta)
    ref = rebind(fam.reference, scn, fam.paths)
    # the 6-DoF functions change too; not with the autopilot's fields: the check flies open loop
    if any(p_entries(p) is None and not p.startswith("gnc.autopilot.") for p in fam.paths):
        from engine.simulation.sixdof.run import Simulator6

        simulators = {} if simulators is None else simulators
        key = np.asarray(theta, float).tobytes()
        if key not in simulators:
            simulators[key] = Simulator6(scn, compiled=False)
        ref = replace(ref, simulator=simulators[key])
    builder = ValuesBuilder(ref)
    model, _ = point_model(scn, builder, n, ("pitch", "yaw"))
    pt = builder.point(n)
    eff, _ = effects_at(effects_for(scn), pt)
    masses = [s.mass_kg for s in pt.slosh] if eff.slosh else []
    tanks = [s.tank_index for s in pt.slosh] if eff.slosh else []
    cmap = coordinate_map(model, scn, ref.x[n], masses, pt.mass_kg, tanks)
    xi0 = np.zeros(len(model.states))
    xi0[model.index("state", "theta")] = 1e-3
    step = np.zeros(len(model.inputs))
    step[[j for j, s in enumerate(model.inputs)
          if s.group == "control" and s.axis == "pitch"]] = 1e-3
    limit = fam.trajectory.spans()[int(ref.phase[n])][1]
    res = frozen_points(ref, n, [model], cmap, xi0, lambda t: step, t_limit=limit)[0]
    return {"time_s": float(fam.times_s[n]), "margin": margin, "table": res.table(),
            "max_error": float(np.nanmax(res.error)) if np.isfinite(res.error).any() else None,
            "note": res.note}
