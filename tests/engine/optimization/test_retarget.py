"""The re-targeting solver (``retarget.correct``): Gauss-Newton with Broyden updates, on
systems whose solutions are known in closed form."""

from __future__ import annotations

import numpy as np
import pytest

from engine.optimization.retarget import correct


class Counted:
    def __init__(self, fn):
        self.fn, self.calls = fn, 0

    def __call__(self, delta):
        self.calls += 1
        e = np.asarray(self.fn(delta), dtype=float)
        return e, {"delta": delta.copy()}


def test_a_linear_system_is_solved_in_one_step():
    A = np.array([[2.0, 1.0, 0.0], [0.5, 3.0, -1.0], [0.0, 1.0, 4.0]])
    b = np.array([40.0, -25.0, 60.0])
    f = Counted(lambda d: A @ d + b)
    delta, e, out, count = correct(f, np.full(3, 0.1), f(np.zeros(3)))
    assert np.all(np.abs(e) < 1e-9)
    np.testing.assert_allclose(delta, np.linalg.solve(A, -b), rtol=1e-10)
    assert count == 3 + 1 == f.calls - 1  # one Jacobian (3 evaluations) and one step
    np.testing.assert_array_equal(out["delta"], delta)


def test_himmelblau_root_with_fewer_evaluations_than_a_jacobian_per_step():
    """Himmelblau's system x^2 + y - 11 = 0, x + y^2 - 7 = 0 has the root (3, 2) (Himmelblau,
    Applied Nonlinear Programming, 1972). Errors are scaled so that "within 1" is 1e-3."""
    x0 = np.array([3.4, 1.5])

    def residual(d):
        x, y = x0 + d
        return np.array([x * x + y - 11.0, x + y * y - 7.0]) / 1e-3

    f = Counted(residual)
    delta, e, _, count = correct(f, np.full(2, 1e-4), f(np.zeros(2)))
    np.testing.assert_allclose(x0 + delta, [3.0, 2.0], atol=1e-3)
    assert np.all(np.abs(e) < 1.0)
    iterations_with_fresh_jacobians = 4 * (2 + 1)
    assert count < iterations_with_fresh_jacobians, count


def test_it_stops_when_the_knobs_can_do_no_better():
    """One knob against two errors, one of which no knob moves: the least-squares point is
    x = 1, and the solver stops near it (the movable error within 1) instead of iterating to
    its limit."""
    f = Counted(lambda d: np.array([10.0 * (d[0] - 1.0) + (d[0] - 1.0) ** 3, 5.0]))
    delta, e, _, count = correct(f, np.array([1e-3]), f(np.zeros(1)), max_iter=20)
    assert abs(e[0]) < 1.0 and abs(delta[0] - 1.0) < 0.1
    assert e[1] == 5.0
    assert count <= 6, count


def test_a_mass_correction_is_written_as_the_element_mass_it_was_flown_with():
    """The replay corrects an element's whole mass (count units together); the scenario it
    writes spreads that over the units, so the written vehicle carries the same mass."""
    import json
    from pathlib import Path

    from engine.optimization.retarget import _apply
    from engine.spec import scenario_from_dict
    from engine.vehicle.model import VehicleModel

    data = json.loads((Path(__file__).resolve().parents[3] / "examples"
                       / "boosted_3stage.json").read_text())
    k = [e["name"] for e in data["vehicle"]["elements"]].index("ground-lit boosters")
    assert data["vehicle"]["elements"][k]["count"] == 6
    model = VehicleModel(scenario_from_dict(data))
    slot = model.layout.e(k, "dry_mass_kg")
    before = model.nominal_params()[slot]
    after = VehicleModel(scenario_from_dict(_apply(data, [("mass", k, "payload")],
                                                   np.array([12.0])))).nominal_params()[slot]
    assert abs(after - before - 12.0) < 1e-9


def test_the_eccentricity_errors_measure_the_apsides_of_a_simulated_orbit():
    """A cut on the semi-major axis of a circular target leaves the eccentricity vector to
    null (``retarget._keys``). Its in-plane components, a e (cos, sin) of the longitude of
    periapsis, have the length (r_a - r_p) / 2 by the definition of the apsides,
    r_a,p = a (1 +- e) (Vallado, Fundamentals of Astrodynamics and Applications, 4th ed.,
    ch. 2, conic sections), which the simulator computes from the semi-latus rectum instead."""
    from pathlib import Path

    from engine.optimization.retarget import SCALE, _errors, _keys
    from engine.simulation.run import simulate
    from engine.spec import load_scenario

    scn = load_scenario(Path(__file__).resolve().parents[3] / "examples"
                        / "small_launcher_2stage.json")
    assert _keys(scn, "sma_m") == ["ecc_x_m", "ecc_y_m", "inclination_deg"]
    assert _keys(scn, "apogee_alt_m") == ["perigee_alt_m", "inclination_deg"]
    res = simulate(scn, compiled=False)
    inj = res.summary["injection"]
    ex, ey = _errors(res, ["ecc_x_m", "ecc_y_m"]) * np.array([SCALE["ecc_x_m"], SCALE["ecc_y_m"]])
    assert inj["apogee_alt_m"] - inj["perigee_alt_m"] > 1e4  # a far from circular orbit
    assert np.hypot(ex, ey) == pytest.approx(
        (inj["apogee_alt_m"] - inj["perigee_alt_m"]) / 2, rel=1e-9)
