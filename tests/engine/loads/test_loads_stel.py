"""Static aeroelastic (STEL) correction through the first bending mode against closed forms.

Closed form (Bisplinghoff, Ashley and Halfman, Aeroelasticity, ch. 8, static aeroelasticity and
divergence, one generalized coordinate): with phi(x) a free-free mode (mass-orthogonal to the
rigid-body motion), M its generalized mass and w its frequency, a steady lateral load f(x) on
the elastic vehicle deflects the mode by eta with M w^2 eta = Q = int f phi dx. The section
rotation -phi'(x) eta (the flight is toward -x) adds the normal load q S c(x) (-phi'(x) eta),
c = dC_N/dx, so

    eta = Q0 / (M w^2 - K_a),   K_a = -q S int c phi phi' dx,

and eta / eta0 = 1 / (1 - q / q_div), eta0 = Q0 / (M w^2), q_div = M w^2 / (K_a / q).

Uniform free-free beam (length L, mass mu per length): first mode
phi = cosh u + cos u - s (sinh u + sin u), u = beta x / L, beta = 4.730040745,
s = (cosh beta - cos beta) / (sinh beta - sin beta) = 0.982502215, with phi(0) = phi(L) = 2,
int phi dx = int phi x dx = 0 (orthogonal to translation and rotation) and int phi^2 dx = L, so
M = mu L (Blevins, Formulas for Natural Frequency and Mode Shape, table 8-1, free-free beam).
Aero: uniform c over the nose region [0, a] only (a uniform c over the whole beam gives
K_a = -q S c (phi(L)^2 - phi(0)^2)/2 = 0 for this symmetric mode), at angle of attack alpha:
    Q0 = q S alpha c int_0^a phi dx = q S alpha c (L / beta) [sinh u + sin u - s (cosh u - cos u)]
         at u = beta a / L,
    K_a = -q S c int_0^a phi phi' dx = q S c (phi(0)^2 - phi(a)^2) / 2   (> 0: nose lift is
    destabilizing).
"""

from __future__ import annotations

import copy
import json
from types import SimpleNamespace

import numpy as np
import pytest
from loads_examples import example

from engine.loads.aeroelastic import mode_shape, stel_correction
from engine.loads.distribution import MassDistribution, StationGrid
from engine.loads.flight import choose_times, flight_at
from engine.loads.quasi_static import lateral_loads
from engine.loads.run import compute_loads
from engine.loads.stel import Model, build_model, steady_loads
from engine.spec import ScenarioError, scenario_from_dict
from engine.spec.loadcases import Bending

BETA, SB = 4.730040745, 0.982502215
L, MU, N = 10.0, 50.0, 400
A_NOSE, C_PER_M, S_REF, ALPHA = 2.5, 0.4, 1.2, 0.05  # m, 1/(rad m), m^2, rad
F_HZ = 2.0


def _phi(x, length=L):
    u = BETA * np.asarray(x) / length
    return np.cosh(u) + np.cos(u) - SB * (np.sinh(u) + np.sin(u))


def _int_phi(a, length=L):
    u = BETA * a / length
    return length / BETA * (np.sinh(u) + np.sin(u) - SB * (np.cosh(u) - np.cos(u)))


def _beam_case(q_pa: float, frequency_hz: float = F_HZ):
    """(scenario stand-in, Model, Flight stand-in) of the uniform beam, untrimmed."""
    x = np.linspace(0.0, L, N + 1)
    grid = StationGrid(x_m=x)
    mass = MassDistribution(cell_kg=np.full((1, N), MU * L / N), node_kg=np.zeros((1, N + 1)))
    cna_cell = np.where(grid.centre_m < A_NOSE, C_PER_M * L / N, 0.0)
    total = cna_cell.sum()
    xs = np.linspace(0.0, L, 2001)
    bending = Bending(frequency_hz=frequency_hz, shape_x_m=xs.tolist(), shape=_phi(xs).tolist())
    scn = SimpleNamespace(
        loads=SimpleNamespace(bending=bending, length_m=L, tanks=[], structure=[
            SimpleNamespace(element="beam", x_start_m=0.0, x_end_m=L)]),
        vehicle=SimpleNamespace(elements=[SimpleNamespace(name="beam")]))
    model = Model(grid=grid, attached=np.ones((1, 1), bool), mass=mass,
                  shape=(cna_cell / total)[None], cn_alpha_per_rad=np.array([total]),
                  reference_area_m2=np.array([S_REF]),
                  normal_cell_N=(q_pa * S_REF * ALPHA * cna_cell)[None],
                  gimbal_weights=np.zeros((1, N + 1)), gimbal_thrust_N=np.zeros(1))
    flight = SimpleNamespace(n=1, time_s=np.zeros(1), q_Pa=np.array([q_pa]))
    return scn, model, flight


def _closed_form(q_pa: float, frequency_hz: float = F_HZ):
    """(eta, eta0, amplification, q_div) of the module docstring."""
    k_modal = MU * L * (2 * np.pi * frequency_hz) ** 2
    k_per_q = S_REF * C_PER_M * (_phi(0.0) ** 2 - _phi(A_NOSE) ** 2) / 2
    q0 = q_pa * S_REF * ALPHA * C_PER_M * _int_phi(A_NOSE)
    q_div = k_modal / k_per_q
    return q0 / (k_modal - q_pa * k_per_q), q0 / k_modal, 1 / (1 - q_pa / q_div), q_div


def test_beam_mode_is_free_free_with_the_closed_form_generalized_mass():
    scn, model, _ = _beam_case(1.0)
    mode = mode_shape(scn.loads.bending, model.grid, model.mass)
    assert mode.generalized_mass_kg[0] == pytest.approx(MU * L, rel=1e-4)  # midpoint rule, O(dx^2)
    m = model.mass.cell_kg[0]
    assert abs(np.sum(m * mode.cell[0])) < 1e-12 * MU * L
    assert abs(np.sum(m * mode.cell[0] * (model.grid.centre_m - L / 2))) < 1e-12 * MU * L**2


@pytest.mark.parametrize("ratio", [0.0, 0.25, 0.5, 0.9])
def test_beam_deflection_and_amplification_match_the_closed_form(ratio):
    """eta = Q0 / (M w^2 - K_a) and eta / eta0 = 1 / (1 - q / q_div) at q = ratio * q_div."""
    q_div = _closed_form(1.0)[3]
    q = max(ratio * q_div, 1.0)
    scn, model, flight = _beam_case(q)
    corr = stel_correction(scn, model, flight, None, None)
    eta, eta0, amp, _ = _closed_form(q)
    # O(dx^2) quadrature error (about 4e-5 on M), magnified 1 / (1 - q / q_div) near divergence
    rel = 1e-4 / (1.0 - ratio)
    assert corr.eta_rigid_m[0] == pytest.approx(eta0, rel=1e-4)
    assert corr.eta_m[0] == pytest.approx(eta, rel=rel)
    assert corr.amplification[0] == pytest.approx(amp, rel=rel)
    assert corr.divergence_margin[0] == pytest.approx(1 - q / q_div, abs=1e-4)
    assert corr.divergence_q_Pa[0] == pytest.approx(q_div, rel=1e-4)
    assert corr.aero_stiffness_N_m[0] > 0  # nose lift destabilizes


def test_beam_past_divergence_is_a_field_path_error():
    q_div = _closed_form(1.0)[3]
    scn, model, flight = _beam_case(1.01 * q_div)
    with pytest.raises(ValueError, match=r"loads\.stel_aeroelastic: static divergence"):
        stel_correction(scn, model, flight, None, None)


def test_beam_equilibrium_closes_with_the_correction():
    """V = M = 0 at both free ends with f + Delta f, and the elastic load adds Delta Q = K_a eta."""
    q = 0.5 * _closed_form(1.0)[3]
    scn, model, flight = _beam_case(q)
    corr = stel_correction(scn, model, flight, None, None)
    zero = np.zeros((1, N + 1))
    lat = lateral_loads(model.grid, model.mass, model.normal_cell_N + corr.increment_cell_N, zero)
    peak_v, peak_m = np.abs(lat.shear_N).max(), np.abs(lat.moment_Nm).max()
    assert abs(lat.tail_shear_N[0]) < 1e-9 * peak_v
    assert abs(lat.tail_moment_Nm[0]) < 1e-9 * peak_m
    mode = mode_shape(scn.loads.bending, model.grid, model.mass)
    dq = np.sum(corr.increment_cell_N[0] * mode.cell[0])
    assert dq == pytest.approx(corr.aero_stiffness_N_m[0] * corr.eta_m[0], rel=1e-12)


def test_very_stiff_mode_gives_the_beam_rigid_loads():
    scn, model, flight = _beam_case(2000.0, frequency_hz=1e6)
    corr = stel_correction(scn, model, flight, None, None)
    zero = np.zeros((1, N + 1))
    rigid = lateral_loads(model.grid, model.mass, model.normal_cell_N, zero)
    flex = lateral_loads(model.grid, model.mass, model.normal_cell_N + corr.increment_cell_N, zero)
    peak = np.abs(rigid.moment_Nm).max()
    assert peak > 0
    assert np.max(np.abs(flex.moment_Nm - rigid.moment_Nm)) < 1e-9 * peak


# ---- the bundled example --------------------------------------------------------------------

def _example_on(frequency_hz: float | None = None) -> dict:
    data = example("small_launcher_2stage.json")
    data["loads"]["stel_aeroelastic"] = True
    if frequency_hz is not None:
        data["loads"]["bending"]["frequency_hz"] = frequency_hz
    return data


def _steady(scn, traj):
    idx, labels = choose_times(traj, scn.loads.times)
    flight = flight_at(traj, idx, labels)
    return steady_loads(scn, build_model(scn, flight), flight)


def test_example_very_stiff_mode_gives_the_rigid_loads(example_runs):
    scn, traj = example_runs["small_launcher_2stage.json"]
    rigid = _steady(scn, traj).lateral
    stiff = _steady(scenario_from_dict(_example_on(1e6)), traj)
    assert np.nanmax(stiff.aeroelastic.amplification) - 1 < 1e-9
    for a, b in ((rigid.moment_Nm, stiff.lateral.moment_Nm),
                 (rigid.shear_N, stiff.lateral.shear_N)):
        assert np.max(np.abs(a - b)) < 1e-9 * np.max(np.abs(a))


def _modal_force(moment: np.ndarray, station_m: np.ndarray, bending) -> np.ndarray:
    """[T]: Q = int f phi dx = int M phi'' dx (free ends, mode orthogonal to the rigid-body
    inertia) of the linear interpolant of the shape on the stations: sum over the stations of
    M times the jump of the slope."""
    phi = np.interp(station_m, bending.shape_x_m, bending.shape)
    slope = np.diff(phi) / np.diff(station_m)
    return moment[:, 1:-1] @ np.diff(slope)


def test_example_loads_differ_from_rigid_by_the_recorded_amplification(example_runs):
    """Correction on (2 Hz to make it visible): loads finite, equilibrium closed, and the
    generalized force of the corrected loads, read back from M(x), is the rigid one times the
    recorded amplification (Q = M w^2 eta, Q0 = M w^2 eta0); loads stay rigid where the stack is
    not the lift-off stack."""
    scn, traj = example_runs["small_launcher_2stage.json"]
    flex_scn = scenario_from_dict(_example_on(2.0))
    rigid, flex = compute_loads(scn, traj), compute_loads(flex_scn, traj)
    assert np.all(np.isfinite(flex.bending_Nm)) and np.all(np.isfinite(flex.shear_N))
    assert np.max(flex.residual_shear) < 1e-9 and np.max(flex.residual_moment) < 1e-9
    on = np.isfinite(flex.stel_amplification)
    assert on.sum() >= 3 and not on.all()
    bending = flex_scn.loads.bending
    q_rigid = _modal_force(rigid.bending_Nm, rigid.station_m, bending)
    q_flex = _modal_force(flex.bending_Nm, flex.station_m, bending)
    big = on & (np.abs(q_rigid) > 1e-6 * np.max(np.abs(q_rigid)))
    assert big.sum() >= 3
    assert np.allclose(q_flex[big], flex.stel_amplification[big] * q_rigid[big], rtol=1e-6)
    assert np.nanmax(flex.stel_amplification) > 1.01
    assert np.allclose(flex.bending_Nm[~on], rigid.bending_Nm[~on], rtol=0, atol=1e-9 * np.max(
        np.abs(rigid.bending_Nm)))
    eta_ratio = flex.stel_eta_m[big] / flex.stel_amplification[big]
    assert np.all(np.isfinite(eta_ratio))
    s = flex.summary["stel_aeroelastic"]
    assert s["enabled"] and len(s["amplification"]) == flex.time_s.size
    assert s["max_amplification"] == pytest.approx(np.nanmax(flex.stel_amplification))
    json.dumps(flex.summary, allow_nan=False)
    assert rigid.summary["stel_aeroelastic"] == {"enabled": False}


def test_example_divergence_is_reported_with_its_field_path(example_runs):
    _, traj = example_runs["small_launcher_2stage.json"]
    with pytest.raises(ValueError, match=r"loads\.stel_aeroelastic: static divergence"):
        compute_loads(scenario_from_dict(_example_on(0.2)), traj)


@pytest.mark.parametrize("change, expected", [
    (lambda L: (L.update(stel_aeroelastic=True), L["bending"].pop("shape")),
     "loads.bending.shape_x_m: give it together with shape"),
    (lambda L: (L.update(stel_aeroelastic=True), L["bending"].pop("shape"),
                L["bending"].pop("shape_x_m")),
     "loads.stel_aeroelastic: needs a mode shape"),
    (lambda L: L["bending"].update(shape=[1.0, 0.0]), "loads.bending.shape: must have 19"),
    (lambda L: L["bending"].update(shape_x_m=list(range(1, 20))),
     "loads.bending.shape_x_m: must span the stations 0 to length_m"),
    (lambda L: L["bending"].update(generalized_mass_kg=-1.0), "loads.bending.generalized_mass_kg"),
])
def test_mode_shape_spec_errors_name_the_field(change, expected):
    data = copy.deepcopy(example("small_launcher_2stage.json"))
    change(data["loads"])
    with pytest.raises(ScenarioError) as err:
        scenario_from_dict(data)
    assert any(expected in str(p) for p in err.value.problems), err.value.problems


def test_example_keeps_the_correction_off_by_default():
    scn = scenario_from_dict(example("small_launcher_2stage.json"))
    assert scn.loads.stel_aeroelastic is False
    assert len(scn.loads.bending.shape) == len(scn.loads.bending.shape_x_m)
