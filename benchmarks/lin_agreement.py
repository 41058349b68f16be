"""Agreement of the Jacobian (CasADi of the nonlinear 6-DoF) and analytic linear models.

Flies the whole small two-stage example in 6-DoF (bending off), then at points across both
stages builds the analytic model (reference 000 eqs. (1)-(10) with slosh and jet damping;
tail-wags-dog and the actuator with ``--twd``) and the Jacobian model in the same
coordinates, and prints per block the largest difference relative to the largest entry of
the analytic block. Blocks: A rows x columns of the rigid and slosh groups, B control column.

    python benchmarks/lin_agreement.py [example.json] [--twd]

Measured on the small example (points every 20 s, 20-412 s, both stages), worst over points:
- before the slosh coupling (full inertia, spring force only, first-order window, the tank
  index mapped right): A rigid<-slosh 19 %, A slosh<-rigid 5.3 %, A slosh<-slosh 4.6 %,
  B slosh 4.5 %, B rigid 0.53 %, A rigid<-rigid 0.31 %;
- after: every block below 5e-5 (A slosh<-rigid 4.6e-5, the rest 1e-6 to 6e-6), with
  tail-wags-dog and the actuator as well;
- boosted example with --twd: below 0.3 % except at 330 s (stage-2 start, the actuator at its
  rate limit on the reference: its Jacobian column is zero there).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

from engine.linearization import Effects, build_linear_model
from engine.linearization.from_trajectory import PointBuilder, effects_for, poi_indices
from engine.linearization.jacobian import JacobianLinearizer, coordinate_map, project
from engine.linearization.trajectory import fly
from engine.spec import scenario_from_dict

ROOT = Path(__file__).resolve().parents[1]


def blocks(m, mj, groups=("rigid", "slosh", "actuator")):
    out = {}
    g = np.array([s.group for s in m.states])
    for r in groups:
        for c in groups:
            rows, cols = g == r, g == c
            if not rows.any() or not cols.any():
                continue
            a, aj = m.A[np.ix_(rows, cols)], mj.A[np.ix_(rows, cols)]
            scale = np.abs(a).max()
            if scale > 0:
                out[f"A {r}<-{c}"] = np.abs(a - aj).max() / scale
        ctrl = [i for i, s in enumerate(m.inputs) if s.group == "control"]
        rows = g == r
        if rows.any():
            b, bj = m.B[np.ix_(rows, ctrl)], mj.B[np.ix_(rows, ctrl)]
            scale = np.abs(b).max()
            if scale > 0:
                out[f"B {r}<-ctrl"] = np.abs(b - bj).max() / scale
    return out


def main(argv):
    path = Path(argv[0]) if argv and not argv[0].startswith("--") else \
        ROOT / "examples" / "small_launcher_2stage.json"
    twd = "--twd" in argv
    data = json.loads(path.read_text())
    blocks_on = {"bending": False, "actuator": twd, "tail_wags_dog": twd}
    data.setdefault("gnc", {}).setdefault("sixdof", {})["blocks"] = blocks_on
    scn = scenario_from_dict(data)
    t0 = time.perf_counter()
    tr = fly(scn)
    print(f"flown in {time.perf_counter() - t0:.1f} s, {len(tr.time_s)} samples")
    pb, jl = PointBuilder(tr), JacobianLinearizer(tr)
    idx = poi_indices(tr, step_s=20.0)
    worst = {}
    for k in idx:
        pt = pb.point(k)
        eff = effects_for(scn)
        eff = Effects(**{**{f: getattr(eff, f) for f in eff.enabled()}, "sensor": False})
        eff = Effects(slosh=eff.slosh and bool(pt.slosh), jet_damping=eff.jet_damping,
                      tail_wags_dog=eff.tail_wags_dog, actuator=eff.actuator,
                      aero_damping=effects_for(scn).aero_damping)
        m = build_linear_model(pt, eff, ("pitch",))
        _, jx, ju = jl.jacobians(k)
        cmap = coordinate_map(m, scn, tr.x[k], [s.mass_kg for s in pt.slosh], pt.mass_kg,
                              [s.tank_index for s in pt.slosh])
        mj = project(jx, ju, cmap, m)
        res = blocks(m, mj)
        print(f"t={tr.time_s[k]:7.1f} s phase {tr.phase[k]} tanks {len(pt.slosh)}: " + ", ".join(
            f"{n} {v * 100:.2g}%" for n, v in res.items()))
        for n, v in res.items():
            worst[n] = max(worst.get(n, 0.0), v)
    print("worst: " + ", ".join(f"{n} {v * 100:.2g}%" for n, v in worst.items()))


if __name__ == "__main__":
    main(sys.argv[1:])
