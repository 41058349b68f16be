"""The optimizer with a pad hold-down (``engine.optimization.pad``): the OCP starts at the
release, from the state the simulator's own pad segment reaches."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from engine.optimization.run import optimize
from engine.spec import scenario_from_dict
from engine.vehicle.model import N_KINEMATIC

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "small_launcher_2stage.json"
G0 = 9.80665  # standard gravity (CGPM 1901), the specific impulse's reference
HOLD_S = 0.3


def _small(**site) -> dict:
    data = json.loads(EXAMPLE.read_text())
    data["mission"]["launch_site"].update(site)
    return data


@pytest.fixture(scope="module")
def pair():
    free = optimize(scenario_from_dict(_small()))
    held = optimize(scenario_from_dict(_small(hold_down={"release": "time",
                                                         "time_s": HOLD_S})))
    return free, held


def test_the_optimum_starts_at_the_release_with_the_pad_burn_spent(pair):
    """Held HOLD_S s at ignition, the first stage burns at its constant mass flow
    mdot = n F_vac / (Isp_vac g0) (the definition of the specific impulse, Sutton & Biblarz,
    Rocket Propulsion Elements, 9th ed., sec. 2.1) without moving: the OCP's first node is at
    the release, at the pad (the site turning with the Earth), its propellant less mdot
    HOLD_S; its re-simulation (which flies the pad itself) meets the target as the example's
    does; the optimum's shape is the same (its stage-2 steering within 0.5 deg), its final
    mass lower, by less than the propellant left on the pad."""
    free, held = pair
    data = _small()
    stage1 = data["vehicle"]["elements"][0]
    eng = stage1["engines"][0]
    mdot = eng["count"] * eng["thrust_vac_N"] / (eng["isp_vac_s"] * G0)
    for res in pair:
        assert res.converged and res.accepted, res.summary()
        err = res.trajectory.summary["target_errors"]
        assert abs(err["perigee_alt_m"]) < 1000.0 and abs(err["apogee_alt_m"]) < 1000.0
        assert abs(err["inclination_deg"]) < 0.01
    first = held.phases[0]
    assert first.t[0] == pytest.approx(HOLD_S, abs=1e-12)
    k = 0  # stage1
    assert first.x[0, N_KINEMATIC + k] == pytest.approx(
        stage1["propellant_mass_kg"] - mdot * HOLD_S, rel=1e-9)
    r0 = free.phases[0].x[0, 0:3]
    w = scenario_from_dict(data).environment.planet.rotation_rate_rad_s
    c, s = np.cos(w * HOLD_S), np.sin(w * HOLD_S)
    np.testing.assert_allclose(first.x[0, 0:3], [c * r0[0] - s * r0[1], s * r0[0] + c * r0[1],
                                                 r0[2]], atol=1e-6)
    tr = held.trajectory
    assert tr.summary["pad"]["lift_off_time_s"] == HOLD_S
    # the re-simulation's vertical rise ends at 10 s after ignition, as the scenario's
    assert next(e["time_s"] for e in tr.events if e["name"] == "end of vertical rise") == \
        pytest.approx(10.0, abs=1e-9)
    m_free, m_held = free.objective["value"], held.objective["value"]
    assert 0 < m_free - m_held < mdot * HOLD_S
    for a, b in zip(free.phases, held.phases, strict=True):
        if a.u.size and b.u.size:
            grid = np.linspace(max(a.u_t[0], b.u_t[0]), min(a.u_t[-1], b.u_t[-1]), 20)
            pa, pb = (np.interp(grid, sol.u_t, sol.u[:, 0]) for sol in (a, b))
            assert np.max(np.abs(np.degrees(pa - pb))) < 0.5


def test_the_optimum_starts_at_the_rail_exit_and_its_replay_flies_the_same_rail():
    """Held HOLD_S s, then up an 88 deg, 30 m rail: the OCP starts at the rail's exit, from
    the state the simulator's rail segment reaches (the same pad code and parameters, so the
    re-simulation's exit state equals it to its integration's error), and the re-simulation
    meets the target. With the rail in the OCP's dynamics instead (a state-dependent switch
    inside a collocation interval) the optimum was 5 kg lighter and its replay missed the
    perigee by 2,100 km."""
    res = optimize(scenario_from_dict(_small(
        hold_down={"release": "time", "time_s": HOLD_S},
        rail={"length_m": 30.0, "elevation_deg": 88.0})))
    assert res.converged and res.accepted, res.summary()
    err = res.trajectory.summary["target_errors"]
    assert abs(err["perigee_alt_m"]) < 1000.0 and abs(err["apogee_alt_m"]) < 1000.0
    tr = res.trajectory
    t_exit = tr.summary["pad"]["rail_exit_time_s"]
    first = res.phases[0]
    assert first.t[0] == pytest.approx(t_exit, abs=1e-9)
    j = int(np.nonzero(np.abs(tr.time_s - t_exit) < 1e-9)[0][-1])
    np.testing.assert_allclose(first.x[0, 0:3], tr.states[j, 0:3], rtol=0, atol=1e-6)
    np.testing.assert_allclose(first.x[0, 3:6], tr.states[j, 3:6], rtol=0, atol=1e-8)


def test_what_would_move_the_rails_flight_is_refused_with_its_field():
    """The rail's exit state is fixed data of the OCP: a rail along a free launch azimuth,
    or a free payload mass (the boosted example's objective), would move it."""
    data = _small(rail={"length_m": 10.0})
    data["optimization"]["free_launch_azimuth"] = True
    with pytest.raises(ValueError, match=r"mission\.launch_site\.rail\.azimuth_deg"):
        optimize(scenario_from_dict(data))
    boosted = json.loads((EXAMPLE.parent / "boosted_3stage.json").read_text())
    assert boosted["optimization"]["objective"] == "max_payload"
    boosted["mission"]["launch_site"]["rail"] = {"length_m": 10.0, "azimuth_deg": 90.0}
    with pytest.raises(ValueError, match=r"mission\.launch_site\.rail: .*max_payload"):
        optimize(scenario_from_dict(boosted))
