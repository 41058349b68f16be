"""Analytic linearization speed: 100 points of the analytic model, and margins at 100 points.

Target (issue 7): 100 points of the analytic model <= 0.5 s. Prints the median over a few
repeats for the rigid model of equations (1)-(9), for every effect of Table 1 on both axes,
and the cost of the control analysis (closed-loop poles + margins) per point.

The nonlinear part (``jacobian_figures``, on 40 s of the two-stage example in 6-DoF):
100 Jacobian linearizations (target <= 2 s; CasADi ``df/dx, df/du`` of the 6-DoF rhs plus
the projection onto the analytic coordinates) with the ratio against 100 analytic models of
the same points in the same process, and the whole ``linearize`` pipeline (6-DoF flight,
points, models, margins, verification) split by stage.

The whole flight (``whole_flight_figures``, issue 18): the small example as shipped,
linearized on its default grid (a point every 5 s from lift-off to the end of the last
gimballed burn, and the events), verification on; target <= 10 s. Printed: the 6-DoF
flight, the linearization of the flown trajectory (wall and CPU time, which the shared
machine's load does not inflate), and the ratio to one point linearized the same way in the
same process; then the frozen-point errors at the stage 1 separation, taken as before (stage
1 at its burnout, checked across the burnout) and as now (the stage that ignites there).
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from engine.linearization import (
    Actuator,
    AeroStation,
    AutopilotPoint,
    AxisAutopilot,
    AxisGains,
    BendingMode,
    Effects,
    PlantPoint,
    SloshMass,
    TvcEngine,
    analyze_points,
    linearize_points,
)


def make_points(n: int) -> list[PlantPoint]:
    x = np.linspace(0.0, 30.0, 16)
    modes = tuple(
        BendingMode(w, 0.01, 2000.0, tuple(x), tuple(np.cos(k * np.pi * x / 30)),
                    tuple(-k * np.pi / 30 * np.sin(k * np.pi * x / 30)))
        for k, w in ((1, 30.0), (2, 75.0))
    )
    out = []
    for t in np.linspace(0.0, 120.0, n):
        q = 35_000.0 * np.exp(-(((t - 60.0) / 30.0) ** 2))
        out.append(PlantPoint(
            time_s=float(t), mass_kg=90_000.0 - 500.0 * t, pitch_inertia_kg_m2=5e6,
            yaw_inertia_kg_m2=5e6, cg_station_m=17.0 + 0.02 * t, thrust_n=1.6e6,
            hinge_station_m=29.0, dynamic_pressure_pa=float(q), speed_m_s=50.0 + 15.0 * t,
            reference_area_m2=7.0, cn_alpha_per_rad=3.0, cp_station_m=10.0, axial_force_n=5e4,
            roll_inertia_kg_m2=3e5, roll_rate_rad_s=0.05, bending=modes,
            slosh=(SloshMass(3000.0, 12.0, 6.0, 0.01), SloshMass(2000.0, 22.0, 7.0, 0.01)),
            engine=TvcEngine(1000.0, 800.0, 1000.0), mass_flow_kg_s=500.0,
            nozzle_exit_station_m=30.0, sensor_station_m=8.0, actuator=Actuator(60.0, 0.7),
            aero_stations=(AeroStation(5.0, 0.2, 10.0), AeroStation(20.0, 0.05, 20.0)),
        ))
    return out


def median_time(fn, repeats: int = 5) -> float:
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    points = make_points(100)
    rigid = median_time(lambda: linearize_points(points))
    full = median_time(lambda: linearize_points(points, Effects.all(), axes=("pitch", "yaw")))
    models = linearize_points(points, Effects.all(), axes=("pitch", "yaw"))
    print(f"100 analytic models, rigid pitch (4 states):        {rigid * 1e3:7.1f} ms")
    print(f"100 analytic models, all effects, both axes ({models[0].A.shape[0]} states): "
          f"{full * 1e3:7.1f} ms   (target <= 500 ms)")
    ap = AutopilotPoint(0.01, AxisAutopilot(AxisGains(3.0, 0.6, 0.3)))
    pitch = linearize_points(points, Effects(bending=True, slosh=True, actuator=True,
                                             sensor=True, tail_wags_dog=True))
    t0 = time.perf_counter()
    res = analyze_points(pitch, ap)
    dt = time.perf_counter() - t0
    print(f"margins + closed-loop poles at 100 points (pitch, {pitch[0].A.shape[0]} states): "
          f"{dt * 1e3:7.1f} ms")
    df = res.to_pandas()
    print(df[["time_s", "gain_margin_low_db", "gain_margin_high_db", "phase_margin_deg",
              "delay_margin_s"]].iloc[::20].to_string(index=False))


def jacobian_figures() -> None:
    import json
    from pathlib import Path

    from engine.linearization.from_trajectory import PointBuilder, effects_for
    from engine.linearization.jacobian import JacobianLinearizer
    from engine.linearization.run import linearize
    from engine.linearization.trajectory import fly
    from engine.spec import scenario_from_dict

    data = json.loads((Path(__file__).resolve().parents[1] / "examples"
                       / "small_launcher_2stage.json").read_text())
    data["mission"]["max_duration_s"] = 40.0
    data["simulation"] = {"compiled": False}
    scn = scenario_from_dict(data)
    t0 = time.perf_counter()
    traj = fly(scn)
    t_fly = time.perf_counter() - t0
    ks = np.linspace(20, len(traj.time_s) - 1, 100).astype(int)
    pb, jl, eff = PointBuilder(traj), JacobianLinearizer(traj), effects_for(scn)
    t0 = time.perf_counter()
    pts = [pb.point(int(k)) for k in ks]
    t_points = time.perf_counter() - t0
    from engine.linearization import build_linear_model

    analytic = median_time(lambda: [build_linear_model(p, eff, ("pitch", "yaw")) for p in pts], 3)
    models = [build_linear_model(p, eff, ("pitch", "yaw")) for p in pts]
    jl.function(int(traj.phase[ks[0]]))  # build the CasADi Jacobian once
    jac = median_time(lambda: [jl.model(int(k), m, [s.mass_kg for s in p.slosh], p.mass_kg)
                               for k, m, p in zip(ks, models, pts, strict=True)], 3)
    print(f"6-DoF flight, 40 s interpreted:                     {t_fly * 1e3:7.1f} ms")
    print(f"100 PlantPoints from the trajectory:               {t_points * 1e3:7.1f} ms")
    print(f"100 analytic models (all 6-DoF effects, both axes): {analytic * 1e3:7.1f} ms")
    print(f"100 Jacobian models (same points and signals):      {jac * 1e3:7.1f} ms   "
          f"(target <= 2000 ms; ratio to analytic {jac / analytic:.1f}x)")
    t0 = time.perf_counter()
    res = linearize(scn, trajectory=traj)
    t_pipe = time.perf_counter() - t0
    print(f"linearize pipeline on the recorded flight ({len(res.analytic)} points, margins, "
          f"frozen-point and LTV checks): {t_pipe * 1e3:7.1f} ms")


def _timed(fn):
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w, time.process_time() - c


def whole_flight_figures() -> None:
    import json
    from pathlib import Path

    from engine.linearization.run import linearize
    from engine.linearization.trajectory import fly
    from engine.spec import scenario_from_dict

    scn = scenario_from_dict(json.loads((Path(__file__).resolve().parents[1] / "examples"
                                         / "small_launcher_2stage.json").read_text()))
    traj, w_fly, c_fly = _timed(lambda: fly(scn))
    linearize(scn, trajectory=traj, times=[60.0], events=False)  # CasADi functions built
    one, w_one, c_one = _timed(lambda: linearize(scn, trajectory=traj, times=[60.0],
                                                 events=False))
    res, w_all, c_all = _timed(lambda: linearize(scn, trajectory=traj))
    n = len(res.analytic)
    print(f"6-DoF flight of the whole mission ({traj.time_s[-1]:.0f} s):  "
          f"{w_fly:6.2f} s wall, {c_fly:6.2f} s CPU")
    print(f"one point, verification on (baseline):        {w_one:6.2f} s wall, "
          f"{c_one:6.2f} s CPU")
    print(f"whole flight, {n} points, verification on:   {w_all:6.2f} s wall, {c_all:6.2f} s "
          f"CPU  (ratio to one point {w_all / w_one:.1f}x wall, {c_all / c_one:.1f}x CPU; "
          f"{c_all / n * 1e3:.0f} ms CPU per point)")
    print(f"whole flight including the 6-DoF flight:      {w_fly + w_all:6.2f} s wall, "
          f"{c_fly + c_all:6.2f} s CPU   (target <= 10 s)")
    _separation_check(scn, traj)


def _separation_check(scn, traj) -> None:
    """Frozen-point errors at the stage 1 separation, before (stage 1 at its burnout, the
    check flown across the burnout) and now (the stage that ignites there)."""
    from engine.linearization.builder import build_linear_model
    from engine.linearization.from_trajectory import PointBuilder, effects_at, effects_for
    from engine.linearization.jacobian import JacobianLinearizer, coordinate_map
    from engine.linearization.trajectory import states_at
    from engine.linearization.verify import frozen_points

    t_sep = traj.event_times()["stage 1 separation"]
    spans = traj.spans()
    old, new = next(i for i, s in spans.items() if abs(s[1] - t_sep) < 1e-6), \
        next(i for i, s in spans.items() if abs(s[0] - t_sep) < 1e-6)
    for label, phase, t, limit in (
            ("before: stage 1 at burnout", old, t_sep, None),
            ("now: stage 2 at ignition", new, t_sep, spans[new][1]),
            ("now: stage 2, 1.5 s after ignition", new, t_sep + 1.5, spans[new][1])):
        pts = states_at(traj, [(t, phase)])
        pt = PointBuilder(pts).point(0)
        m = build_linear_model(pt, effects_at(effects_for(scn), pt)[0], ("pitch", "yaw"))
        masses = [s.mass_kg for s in pt.slosh] if "slosh" in m.effects else []
        cm = coordinate_map(m, scn, pts.x[0], masses, pt.mass_kg)
        xi0 = np.zeros(len(m.states))
        xi0[m.index("state", "theta")] = 1e-3
        step = np.zeros(len(m.inputs))
        step[m.index("input", "delta_theta_cmd")] = 1e-3
        jac = JacobianLinearizer(pts).model(0, m, masses, pt.mass_kg, cmap=cm)
        for model, r in zip(("analytic", "Jacobian"),
                            frozen_points(pts, 0, [m, jac], cm, xi0, lambda t, s=step: s,
                                          t_limit=limit), strict=True):
            errs = ", ".join(f"dt {d:g} s: " + ("-" if not np.isfinite(e) else f"{e:.1%}")
                             for d, e in zip(r.dt_s, r.error, strict=True))
            print(f"frozen point at {t:.2f} s, {label} ({model}): {errs}"
                  + (f" ({r.note})" if r.note else ""))


if __name__ == "__main__":
    main()
    jacobian_figures()
    whole_flight_figures()
