"""Time per batched Powered Explicit Guidance update, N = 1, 100, 1000, against N single calls.

A dispersed batch of upper stages one second into a 200 x 500 km insertion burn (after a cold
start at ignition) is updated warm, as the simulator does at its guidance rate. Printed per N
and per configuration: the median time of one batched update, the mean number of passes, the
time of the same N samples updated one at a time in a loop, and their ratio. Target (issue 6):
< 1 ms per update for N = 1000. Timing is printed, never asserted.
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np

from engine.gnc.peg import PegConfig, peg_update
from engine.gnc.peg_target import PegTarget, target_from_orbit
from engine.gnc.peg_vehicle import G0_M_S2, PegStage, PegVehicle
from engine.spec.environment import WGS84_MU as MU
from engine.spec.environment import WGS84_RE as RE

CONFIGS = {
    "default": PegConfig(),
    "1 pass/update": PegConfig(max_iterations=1),
    "1 pass, 6 nodes": PegConfig(max_iterations=1, segments=1),
}


def batch(n: int, seed: int = 1):
    """States (N, 3) after first-stage burnout, dispersed; thrust 25 kN, Isp 343 s, 3 t."""
    rng = np.random.default_rng(seed)
    lat = np.radians(5 + rng.normal(0, 0.2, n))
    up = np.stack([np.cos(lat), np.zeros(n), np.sin(lat)], axis=1)
    north = np.stack([-np.sin(lat), np.zeros(n), np.cos(lat)], axis=1)
    az, fpa = np.radians(-7 + rng.normal(0, 0.3, n)), np.radians(15 + rng.normal(0, 0.5, n))
    heading = np.cos(az)[:, None] * north + np.sin(az)[:, None] * np.array([0.0, 1.0, 0.0])
    speed = 2500 + rng.normal(0, 30, n)
    r = (RE + 120e3 + rng.normal(0, 3e3, n))[:, None] * up
    v = speed[:, None] * (np.sin(fpa)[:, None] * up + np.cos(fpa)[:, None] * heading)
    thrust = 25e3 * (1 + rng.normal(0, 0.03, n))
    return r, v, thrust


def vehicle(thrust, mass, prop):
    ve = 343.0 * G0_M_S2
    return PegVehicle.from_stages([PegStage(thrust, ve, mass, prop * ve / thrust)], len(thrust))


def warm_case(n: int, cfg: PegConfig):
    """(arguments of a warm update one second after ignition, previous solution, ignition)."""
    r, v, thrust = batch(n)
    nominal = target_from_orbit(200e3, 500e3, 97.4, MU, RE, r[0], v[0])
    target = PegTarget(nominal.radius_m, nominal.speed_m_s, 0.0, nominal.normal_I)
    mass, prop = np.full(n, 3000.0), np.full(n, 2800.0)
    veh0 = vehicle(thrust, mass, prop)
    sol = peg_update(r, v, 0.0, veh0, target, cfg)
    g = -MU * r / np.linalg.norm(r, axis=1)[:, None] ** 3
    accel = (thrust / mass)[:, None] * sol.thrust_dir_I + g
    r1, v1 = r + v + 0.5 * accel, v + accel
    burned = thrust / (343.0 * G0_M_S2)
    args = (r1, v1, 1.0, vehicle(thrust, mass - burned, prop - burned), target, cfg, 1.0)
    return args, sol, (r, v, veh0)


def timed(fn, repeats: int) -> float:
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def _row(veh: PegVehicle, k: int) -> PegVehicle:
    return PegVehicle(*(getattr(veh, f)[k:k + 1] for f in
                        ("thrust_N", "exhaust_velocity_m_s", "mass_kg", "burn_time_s")))


def one_at_a_time(args, ignition):
    """The same warm updates, one sample per call (each after its own cold start)."""
    r, v, t, veh, target, cfg, dt = args
    r0, v0, veh0 = ignition
    singles = [(r[k:k + 1], v[k:k + 1], _row(veh, k),
                peg_update(r0[k:k + 1], v0[k:k + 1], 0.0, _row(veh0, k), target, cfg))
               for k in range(r.shape[0])]

    def run():
        for rk, vk, veh_k, first in singles:
            peg_update(rk, vk, t, veh_k, target, cfg, dt, first)

    return run


def main(sizes=(1, 100, 1000)) -> None:
    print(f"{'config':16s} {'N':>5s} {'batched [ms]':>13s} {'passes':>7s} "
          f"{'looped [ms]':>12s} {'ratio':>7s} {'us/sample':>10s}")
    for label, cfg in CONFIGS.items():
        for n in sizes:
            args, prev, ignition = warm_case(n, cfg)
            batched = timed(lambda args=args, prev=prev: peg_update(*args, prev), 7)
            passes = float(np.mean(peg_update(*args, prev).iterations))
            looped = timed(one_at_a_time(args, ignition), 1 if n >= 1000 else 3)
            print(f"{label:16s} {n:5d} {1e3 * batched:13.3f} {passes:7.2f} {1e3 * looped:12.2f} "
                  f"{looped / batched:7.1f} {1e6 * batched / n:10.2f}")
    n_max = max(sizes)
    args, prev, _ = warm_case(n_max, CONFIGS["1 pass, 6 nodes"])
    best = timed(lambda: peg_update(*args, prev), 7)
    verdict = "met" if best < 1e-3 else "NOT met"
    print(f"target < 1 ms per update at N = {n_max}: fastest configuration {1e3 * best:.2f} ms "
          f"({verdict})")


if __name__ == "__main__":
    main(tuple(int(a) for a in sys.argv[1:]) or (1, 100, 1000))
