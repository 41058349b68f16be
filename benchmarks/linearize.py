"""Analytic linearization speed: 100 points of the analytic model, and margins at 100 points.

Target (issue 7): 100 points of the analytic model <= 0.5 s. Prints the median over a few
repeats for the rigid model of equations (1)-(9), for every effect of Table 1 on both axes,
and the cost of the control analysis (closed-loop poles + margins) per point. The Jacobian
linearization of the nonlinear model is measured separately once it exists.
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


if __name__ == "__main__":
    main()
