"""Translational dynamics: Jacobians vs finite differences, and force directions."""

from __future__ import annotations

import math
from pathlib import Path

import casadi as ca
import numpy as np

from engine.dynamics.translation import forces, translation_function
from engine.spec import load_scenario
from engine.vehicle.model import VehicleModel

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def _state_in_atmosphere(model: VehicleModel):
    """Climbing at 10 km altitude, 400 m/s, 60 deg flight-path angle over the equator."""
    R = 6378137.0 + 10e3
    gamma = math.radians(60)
    r = np.array([R, 0.0, 0.0])
    v = 400 * np.array([math.sin(gamma), math.cos(gamma), 0.0]) + np.cross([0, 0, 7.292115e-5], r)
    x = np.concatenate([r, v, [300.0], model.initial_propellant() * 0.7])
    return x


def test_jacobian_matches_central_differences():
    """CasADi's algorithmic Jacobian against central differences (second method)."""
    scn = load_scenario(EXAMPLES / "small_launcher_2stage.json")
    model = VehicleModel(scn)
    f = translation_function(scn, model, model.phase(2))
    x = _state_in_atmosphere(model)
    b = np.array([math.sin(math.radians(63)), math.cos(math.radians(63)), 0.0])
    u = np.concatenate([b, [1.0]])
    p = model.nominal_params()
    syms = [f.mx_in(i) for i in range(4)]
    jac = ca.Function("J", syms, [ca.jacobian(f(*syms), syms[1])])
    J = np.array(jac(12.0, x, u, p))
    n = len(x)
    fd = np.zeros_like(J)
    for k in range(n):
        h = 1e-6 * max(abs(x[k]), 1.0)
        xp, xm = x.copy(), x.copy()
        xp[k] += h
        xm[k] -= h
        fd[:, k] = (np.array(f(12.0, xp, u, p)).ravel() - np.array(f(12.0, xm, u, p)).ravel()) / (2 * h)
    # entry errors relative to the largest entry of their row (central differences carry
    # O(h^2) truncation and roundoff, so tiny entries are compared at the row's scale)
    row = np.max(np.abs(J), axis=1, keepdims=True) + 1e-300
    assert np.max(np.abs(J - fd) / row) < 1e-5


def test_normal_force_lifts_toward_the_nose():
    """With the nose above the air-relative velocity (alpha > 0), the normal force has a
    component along the nose side of the velocity normal, as for any slender body."""
    scn = load_scenario(EXAMPLES / "small_launcher_2stage.json")
    model = VehicleModel(scn)
    ph = model.phase(2)
    x = _state_in_atmosphere(model)
    p = model.nominal_params()
    v_air = x[3:6] - np.cross([0, 0, 7.292115e-5], x[0:3])
    v_hat = v_air / np.linalg.norm(v_air)
    up = np.cross(np.cross(v_hat, x[0:3] / np.linalg.norm(x[0:3])), v_hat)
    up = -up / np.linalg.norm(up)
    if np.dot(up, x[0:3]) < 0:
        up = -up
    alpha = math.radians(4)
    b = math.cos(alpha) * v_hat + math.sin(alpha) * up
    fr = forces(scn, model, ph, 12.0, ca.DM(x), ca.DM(np.concatenate([b, [0.0]])), ca.DM(p))
    a_ng = np.array(fr.a_ng_I).ravel()
    assert abs(float(fr.alpha) - alpha) < 1e-9
    assert np.dot(a_ng, up) > 0  # lift
    assert np.dot(a_ng, v_hat) < 0  # drag


def test_the_shared_air_state_follows_the_scenario_it_is_asked_for():
    """The air state is built once per vehicle model and environment (``VehicleModel.shared``):
    asked again with another atmosphere, the same model gives that atmosphere's density,
    rho0 exp(-h/H) for the exponential model (checked in closed form)."""
    from engine.dynamics.translation import air_state
    from engine.spec import scenario_from_dict

    scn = load_scenario(EXAMPLES / "small_launcher_2stage.json")
    model = VehicleModel(scn)
    x = _state_in_atmosphere(model)
    p = model.nominal_params()
    us76 = float(air_state(scn, model, 0.0, ca.DM(x), ca.DM(p)).density)
    data = scn.model_dump(mode="json")
    data["environment"]["atmosphere"] = {"model": "exponential", "surface_density_kg_m3": 1.0,
                                         "scale_height_m": 8000.0}
    other = scenario_from_dict(data)
    air = air_state(other, model, 0.0, ca.DM(x), ca.DM(p))
    assert abs(float(air.density) - math.exp(-float(air.alt) / 8000.0)) < 1e-12
    assert float(air_state(scn, model, 0.0, ca.DM(x), ca.DM(p)).density) == us76
