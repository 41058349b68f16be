"""Quasi-static station loads against closed-form beam solutions and statics.

Closed forms: a free-free beam loaded by forces and its own d'Alembert inertia (rigid-body
translation a = F/m and rotation = M_cg/I_cg), integrated with dV/dx = w and dM/dx = V from the
free nose (Timoshenko and Gere, Mechanics of Materials, ch. 4, shear and moment from the load
intensity; inertia relief of a free-free body as in Bruhn, Analysis and Design of Flight
Vehicle Structures, A4). The derivations are written out in each docstring.
"""

from __future__ import annotations

import numpy as np
import pytest

from engine.loads.distribution import MassDistribution, StationGrid
from engine.loads.quasi_static import axial_loads, lateral_loads, rigid_body

L, MU, N = 10.0, 50.0, 400  # beam length (m), mass per length (kg/m), cells


def _beam(n: int = N):
    x = np.linspace(0.0, L, n + 1)
    grid = StationGrid(x_m=x)
    mass = MassDistribution(cell_kg=np.full((1, n), MU * L / n), node_kg=np.zeros((1, n + 1)))
    return grid, mass


def test_uniform_load_balanced_by_inertia_leaves_no_shear_or_moment():
    """Uniform beam, uniform lateral load w0 over its length: a = w0/mu, no rotation, so the
    net load w0 - mu a vanishes everywhere and V(x) = M(x) = 0 (closed form)."""
    grid, mass = _beam()
    w0 = 120.0
    lat = lateral_loads(grid, mass, np.full((1, N), w0 * L / N), np.zeros((1, N + 1)))
    assert lat.accel_m_s2[0] == pytest.approx(w0 / MU)
    assert abs(lat.angular_accel_rad_s2[0]) < 1e-12
    assert np.max(np.abs(lat.shear_N)) < 1e-9 * w0 * L
    assert np.max(np.abs(lat.moment_Nm)) < 1e-9 * w0 * L * L


def test_half_span_load_balanced_by_translation_and_rotation():
    """Uniform beam, load w0 on the forward half [0, L/2]. Resultant F = w0 L/2 at L/4, CG at
    L/2: a = w0/(2 mu), rotation = (-F L/4)/(mu L^3/12) = -3 w0/(2 mu L). Net load intensity
    w0 [x < L/2] + w0 (3x/(2L) - 5/4). Integrating from the free nose:
      x <= L/2: V = w0 (3x^2/(4L) - x/4),  M = w0 (x^3/(4L) - x^2/8);
      x >= L/2: V = w0 L/16 + w0 (3(x^2 - L^2/4)/(4L) - 5(x - L/2)/4),
                M = w0 [L x/16 - L^2/32 + (x^3 - L^3/8)/(4L) - 3L(x - L/2)/16 - 5(x - L/2)^2/8],
    with V(L) = M(L) = 0."""
    grid, mass = _beam()
    w0 = 80.0
    cells = np.where(grid.centre_m < L / 2, w0 * L / N, 0.0)[None, :]
    lat = lateral_loads(grid, mass, cells, np.zeros((1, N + 1)))
    x = grid.x_m
    h = L / 2
    v = np.where(x <= h, w0 * (3 * x**2 / (4 * L) - x / 4),
                 w0 * L / 16 + w0 * (3 * (x**2 - h**2) / (4 * L) - 5 * (x - h) / 4))
    m_fwd = w0 * (x**3 / (4 * L) - x**2 / 8)
    m_aft = w0 * (L * x / 16 - L**2 / 32 + (x**3 - h**3) / (4 * L) - 3 * L * (x - h) / 16
                  - 5 * (x - h) ** 2 / 8)
    m = np.where(x <= h, m_fwd, m_aft)
    assert lat.accel_m_s2[0] == pytest.approx(w0 / (2 * MU))
    assert lat.angular_accel_rad_s2[0] == pytest.approx(-3 * w0 / (2 * MU * L), rel=1e-4)
    assert np.max(np.abs(lat.shear_N[0] - v)) < 1e-3 * w0 * L
    assert np.max(np.abs(lat.moment_Nm[0] - m)) < 1e-3 * w0 * L**2


def test_tail_force_untrimmed_gives_the_4PL_over_27_moment():
    """Point force P at the tail of a free uniform beam, reacted by inertia alone:
    a = P/(mu L), rotation = 6P/(mu L^2); net load -P/L (6x/L - 2); V = P(2x/L - 3x^2/L^2),
    M = P x^2 (L - x)/L^2, peak 4PL/27 at x = 2L/3."""
    grid, mass = _beam()
    P = 1000.0
    nodes = np.zeros((1, N + 1))
    nodes[0, -1] = P
    lat = lateral_loads(grid, mass, np.zeros((1, N)), nodes)
    x = grid.x_m
    assert np.max(np.abs(lat.moment_Nm[0] - P * x**2 * (L - x) / L**2)) < 1e-3 * P * L
    assert np.max(lat.moment_Nm) == pytest.approx(4 * P * L / 27, rel=1e-4)
    assert x[np.argmax(lat.moment_Nm)] == pytest.approx(2 * L / 3, abs=L / N)
    inner = slice(1, -1)
    assert np.allclose(lat.shear_N[0, inner], P * (2 * x / L - 3 * x**2 / L**2)[inner],
                       atol=1e-4 * P)  # O(1/n^2) from the cell-centred inertia


def test_tail_force_trimmed_by_a_nose_force():
    """P at the tail trimmed by a force at the nose (the 'gimbal' at x = 0): zero moment about
    the CG (L/2) needs the same P at the nose, so 2P accelerates the beam without rotation;
    V = P(1 - 2x/L), M = P x (1 - x/L), peak PL/4 at mid-length."""
    grid, mass = _beam()
    P = 500.0
    nodes = np.zeros((1, N + 1))
    nodes[0, -1] = P
    gimbal = np.zeros((1, N + 1))
    gimbal[0, 0] = 1.0
    lat = lateral_loads(grid, mass, np.zeros((1, N)), nodes, gimbal_weights=gimbal)
    x = grid.x_m
    assert lat.tvc_force_N[0] == pytest.approx(P)
    assert abs(lat.angular_accel_rad_s2[0]) < 1e-12
    assert np.allclose(lat.moment_Nm[0], P * x * (1 - x / L), atol=1e-9 * P * L)
    assert np.allclose(lat.shear_N[0, 1:-1], (P * (1 - 2 * x / L))[1:-1], atol=1e-9 * P)
    assert abs(lat.tail_shear_N[0]) < 1e-9 * P and abs(lat.tail_moment_Nm[0]) < 1e-9 * P * L


def test_axial_force_under_thrust_and_uniform_inertia_is_linear():
    """Thrust T at the tail of a uniform beam: a = T/(mu L); the part ahead of x is pushed by
    N(x) = mu x a = T x/L (compression), linear from 0 at the nose to T at the tail."""
    grid, mass = _beam()
    T = 2.0e5
    nodes = np.zeros((1, N + 1))
    nodes[0, -1] = T
    ax = axial_loads(grid, mass, nodes)
    assert ax.accel_m_s2[0] == pytest.approx(T / (MU * L))
    assert np.allclose(ax.compression_N[0], T * grid.x_m / L, atol=1e-9 * T)
    assert abs(ax.tail_N[0]) < 1e-9 * T


def test_rigid_body_of_a_uniform_beam():
    """m = mu L, x_cg = L/2, I_cg = mu L^3/12 (to O(1/n^2) with each cell's mass at its centre:
    I_n = mu L^3/12 (1 - 1/n^2))."""
    grid, mass = _beam()
    rb = rigid_body(grid, mass)
    assert rb.mass_kg[0] == pytest.approx(MU * L)
    assert rb.x_cg_m[0] == pytest.approx(L / 2)
    assert rb.inertia_kg_m2[0] == pytest.approx(MU * L**3 / 12 * (1 - 1 / N**2), rel=1e-12)


def _weight_above(scn, x: np.ndarray) -> np.ndarray:
    """Mass ahead of each station with full tanks, summed straight from the spec (segments
    uniform, propellant filling its tanks)."""
    loads, els = scn.loads, {e.name: e for e in scn.vehicle.elements}
    out = np.zeros_like(x)
    for s in loads.structure:
        if s.x_end_m > s.x_start_m:
            out += s.mass_kg * np.clip((x - s.x_start_m) / (s.x_end_m - s.x_start_m), 0, 1)
        else:
            out += s.mass_kg * (x > s.x_start_m)
    for t in loads.tanks:
        el = els[t.element]
        full = el.propellant_mass_kg * el.count * t.share
        out += full * np.clip((x - t.x_start_m) / (t.x_end_m - t.x_start_m), 0, 1)
    return out


@pytest.mark.parametrize("name", ["small_launcher_2stage.json", "boosted_3stage.json"])
def test_pad_check_axial_load_is_the_weight_above(example_runs, name):
    """On the pad at 1 g sensed acceleration with no aerodynamics (thrust = weight, the
    launcher held down), the axial load at a station ahead of every thrust point equals the
    weight of what is above it (statics)."""
    from engine.loads.distribution import attached_mask, mass_distribution, station_grid
    from engine.loads.stel import thrust_nodes

    scn, _ = example_runs[name]
    grid = station_grid(scn.loads)
    attached = attached_mask(scn, np.array([0]))
    els = scn.vehicle.elements
    full = np.array([[e.propellant_mass_kg * e.count for e in els]])
    mass = mass_distribution(scn, grid, attached, full)
    g0 = 9.80665
    weight = mass.total_kg[0] * g0
    burning = [k for k, e in enumerate(els) if e.name in scn.mission.phases[0].burning]
    thrust = np.zeros((1, len(els)))
    thrust[0, burning] = weight / len(burning)
    ax = axial_loads(grid, mass, thrust_nodes(scn, grid, thrust))
    assert ax.accel_m_s2[0] == pytest.approx(g0)
    first = min(tp.x_m for tp in scn.loads.thrust_points if tp.element in
                [els[k].name for k in burning])
    ahead = grid.x_m < first - 1e-9
    expected = _weight_above(scn, grid.x_m) * g0
    assert np.allclose(ax.compression_N[0, ahead], expected[ahead], rtol=1e-9, atol=1e-6)


@pytest.mark.parametrize("name", ["small_launcher_2stage.json", "boosted_3stage.json"])
def test_examples_close_free_free_equilibrium(example_runs, name):
    """V and M vanish at the free ends (relative to the peak) at every analysis time, the
    3-DoF trim leaves no angular acceleration where a gimbal steers, and the loads mass model
    carries the trajectory's mass (within the 1 % the spec allows)."""
    from engine.loads.flight import choose_times, flight_at
    from engine.loads.run import compute_loads
    from engine.loads.stel import build_model, steady_loads

    scn, traj = example_runs[name]
    res = compute_loads(scn, traj)
    assert res.summary["equilibrium_residual"]["shear"] < 1e-6
    assert res.summary["equilibrium_residual"]["moment"] < 1e-6
    assert np.all(res.residual_shear < 1e-6) and np.all(res.residual_moment < 1e-6)
    assert np.max(np.abs(res.bending_Nm)) > 0 and np.max(res.combined_bending_Nm) > 0
    idx, labels = choose_times(traj, scn.loads.times)
    fl = flight_at(traj, idx, labels)
    model = build_model(scn, fl)
    steady = steady_loads(scn, model, fl)
    steered = model.gimbal_weights.sum(axis=1) > 0
    scale = np.abs(steady.lateral.accel_m_s2).max() / (scn.loads.length_m)
    assert np.all(np.abs(steady.lateral.angular_accel_rad_s2[steered]) <= 1e-9 * scale + 1e-12)
    assert np.allclose(model.mass.total_kg, fl.mass_kg, rtol=0.011)


def test_untrimmed_and_imposed_side_force_paths(example_runs):
    """trim 'none' balances the aerodynamic moment by angular acceleration (still free-free);
    imposing the trim force as a side-force history (the 6-DoF hook) reproduces the trimmed
    loads exactly."""
    from engine.loads.run import compute_loads

    scn, traj = example_runs["small_launcher_2stage.json"]
    trimmed = compute_loads(scn, traj)
    loose = compute_loads(scn.model_copy(update={"loads": scn.loads.model_copy(
        update={"trim": "none"})}), traj)
    j = int(np.argmax(np.abs(trimmed.tvc_force_N)))
    assert abs(trimmed.tvc_force_N[j]) > 0 and np.all(loose.tvc_force_N == 0)
    assert not np.allclose(loose.bending_Nm[j], trimmed.bending_Nm[j])
    assert np.all(loose.residual_moment < 1e-6)
    imposed = compute_loads(scn, traj, tvc_force_N=trimmed.tvc_force_N)
    assert np.allclose(imposed.bending_Nm, trimmed.bending_Nm, rtol=0, atol=1e-9)
