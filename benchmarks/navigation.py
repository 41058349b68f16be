"""Time per strapdown INS update and per EKF cycle (issue 6), with ratios in the same process.

Prints, per IMU period: the INS update with the fast gravity call against a baseline that
evaluates gravity through ``gravity_accel_np`` (the generic wrapper); the full navigator
(IMU model + INS) in mode "ins"; the navigator in mode "ins_gnss" (+ covariance propagation
every period, and every 10 periods); and the cost of one GNSS measurement update. Timing is
printed, never asserted.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from engine.environment.gravity import gravity_accel_np
from engine.gnc.navigation import (
    AscentProfile,
    NavState,
    Strapdown,
    ascent_truth,
    create_navigator,
    gravity_function,
)
from engine.gnc.navigation.gnss import GnssFix
from engine.spec.environment import Planet
from engine.spec.sensors import Sensors


def _per_call(fn, n: int, repeats: int = 5) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(n)
        times.append((time.perf_counter() - t0) / n)
    return statistics.median(times)


def _ins_loop(truth, gravity):
    def run(n):
        ins = Strapdown(truth.r_I[0], truth.v_I[0], truth.q_BI[0], gravity)
        for k in range(n):
            ins.update(truth.dtheta_B[k], truth.dv_B[k], 0.01)
    return run


def _nav_loop(truth, spec, with_gnss: bool):
    def run(n):
        init = NavState(truth.r_I[0], truth.v_I[0], truth.q_BI[0])
        nav = create_navigator(spec, init, np.random.default_rng(0))
        for k in range(n):
            fix = GnssFix(truth.r_I[k + 1], truth.v_I[k + 1]) if with_gnss and k % 10 == 9 else None
            nav.update(truth.dtheta_B[k], truth.dv_B[k], 0.01, fix)
    return run


def _spec(mode: str, periods: int = 1) -> Sensors:
    return Sensors.model_validate({
        "imu": {"gyro": {"bias_sigma_rad_s": 1e-5, "angle_random_walk_rad_sqrt_s": 1e-5},
                "accel": {"bias_sigma_m_s2": 1e-3, "velocity_random_walk_m_s_sqrt_s": 1e-3}},
        "gnss": {"rate_hz": 10.0},
        "navigation": {"mode": mode, "ekf": {"covariance_periods": periods}},
    })


def main(n: int = 4000) -> None:
    truth = ascent_truth(AscentProfile(duration_s=n / 100.0 + 1.0, rate_hz=100.0))
    planet = Planet()
    slow_g = lambda r: gravity_accel_np(r, planet.mu_m3_s2, planet.equatorial_radius_m,  # noqa: E731
                                        planet.j2, planet.j3, planet.j4, "j2")[0]
    fast = _per_call(_ins_loop(truth, gravity_function(planet, "j2")), n)
    base = _per_call(_ins_loop(truth, slow_g), n)
    print(f"INS update (fast gravity)          {1e6 * fast:7.1f} us")
    print(f"INS update (gravity_accel_np)      {1e6 * base:7.1f} us   ratio {base / fast:5.2f}x")
    ins = _per_call(_nav_loop(truth, _spec("ins"), False), n)
    ekf1 = _per_call(_nav_loop(truth, _spec("ins_gnss"), False), n)
    ekf10 = _per_call(_nav_loop(truth, _spec("ins_gnss", 10), False), n)
    gnss = _per_call(_nav_loop(truth, _spec("ins_gnss"), True), n)
    print(f"navigator, mode ins                {1e6 * ins:7.1f} us per IMU period")
    print(f"navigator, ins_gnss, P every 1     {1e6 * ekf1:7.1f} us   ratio to ins {ekf1 / ins:5.2f}x")
    print(f"navigator, ins_gnss, P every 10    {1e6 * ekf10:7.1f} us   ratio to ins {ekf10 / ins:5.2f}x")
    print(f"GNSS measurement update (10 Hz)    {1e6 * (gnss - ekf1) * 10:7.1f} us per fix")
    print(f"600 s ascent at 100 Hz, ins_gnss:  {60000 * ekf1:7.2f} s (P every 1), "
          f"{60000 * ekf10:5.2f} s (P every 10)")


if __name__ == "__main__":
    main()
