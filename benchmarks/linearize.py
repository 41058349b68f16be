"""Analytic linearization speed: 100 points of the analytic model, and margins at 100 points.

Target (issue 7): 100 points of the analytic model <= 0.5 s. Prints the median over a few
repeats for the rigid model of equations (1)-(9), for every effect of Table 1 on both axes,
and the cost of the control analysis (closed-loop poles + margins) per point.

The nonlinear part (``jacobian_figures``, on 40 s of the two-stage example in 6-DoF):
100 Jacobian linearizations (target <= 2 s; CasADi ``df/dx, df/du`` of the 6-DoF rhs plus
the projection onto the analytic coordinates) with the ratio against 100 analytic models of
the same points in the same process, and the whole ``linearize`` pipeline (6-DoF flight,
points, models, margins, verification) split by stage.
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
    from engine.linearization.pipeline import linearize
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


if __name__ == "__main__":
    main()
    jacobian_figures()
