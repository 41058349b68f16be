"""PlantPoints and AutopilotPoints built from a 6-DoF trajectory carry the 6-DoF's own values."""

from __future__ import annotations

import numpy as np
import pytest
from lin_cases import short_example, trajectory

from engine.linearization import build_linear_model
from engine.linearization.from_trajectory import (
    PointBuilder,
    autopilot_point,
    effects_for,
    poi_indices,
)


def test_points_of_interest_every_5_s_on_the_powered_trajectory():
    """Reference 000 §3.4: one point every 5 s by default (lift-off excluded: no airspeed)."""
    tr = trajectory()
    idx = poi_indices(tr)
    assert np.allclose(tr.time_s[idx], np.arange(5.0, 40.1, 5.0), atol=1e-6)
    named = poi_indices(tr, times=[12.34, 33.0])
    assert np.allclose(tr.time_s[named], [12.3, 33.0], atol=0.051)  # nearest 0.1 s sample


def test_plant_point_matches_the_6dof_channels_and_the_aero_table():
    """Mass, CG station, inertia and dynamic pressure equal the 6-DoF output channels at the
    same sample; N_z / (Q S) equals the example's C_N_alpha table (numpy interpolation at the
    Mach channel) times cn_scale, and x_cp its centre-of-pressure table."""
    tr = trajectory()
    res = tr.result
    k = poi_indices(tr)[-2]
    pt = PointBuilder(tr).point(k)
    j = int(np.argmin(np.abs(res.time_s - tr.time_s[k])))
    assert pt.mass_kg == pytest.approx(res.channel("mass_kg")[j], rel=1e-9)
    assert pt.cg_station_m == pytest.approx(res.channel("x_cg_m")[j], rel=1e-9)
    assert pt.pitch_inertia_kg_m2 == pytest.approx(res.channel("iyy_kg_m2")[j], rel=1e-9)
    assert pt.dynamic_pressure_pa == pytest.approx(res.channel("q_Pa")[j], rel=1e-9)
    aero = short_example()["vehicle"]["aerodynamics"][0]
    mach = res.channel("mach")[j]
    slope = np.interp(mach, aero["slope"]["mach"], aero["slope"]["cn_alpha_per_rad"])
    n_z = pt.normal_force_slope_n_per_rad
    assert n_z / (pt.dynamic_pressure_pa * aero["reference_area_m2"]) == pytest.approx(slope, 1e-9)
    assert pt.cp_station_m == pytest.approx(np.interp(mach, aero["moments"]["mach"],
                                                      aero["moments"]["x_cp_m"]), 1e-9)
    assert pt.thrust_n > pt.axial_force_n > 0
    assert len(pt.slosh) == 2 and len(pt.bending) == 1


def test_models_build_with_the_effects_of_the_6dof_blocks():
    tr = trajectory()
    scn = tr.scenario
    eff = effects_for(scn)
    assert eff.bending and eff.slosh and eff.actuator and eff.tail_wags_dog
    assert eff.aero_damping  # the 6-DoF normal force sees the CP velocity (block rate_alpha)
    m = build_linear_model(PointBuilder(tr).point(poi_indices(tr)[3]), eff, ("pitch", "yaw"))
    groups = {s.group for s in m.states}
    assert groups == {"actuator", "rigid", "bending", "slosh"}


def test_autopilot_point_follows_the_spec_gains():
    """The default pitch gains (kp 2, kd 0.6, engine.spec.gnc) at 100 Hz, same sign."""
    tr = trajectory()
    ap = autopilot_point(tr.scenario, 20.0, 3e4)
    assert ap.sample_time_s == pytest.approx(0.01)
    assert (ap.pitch.gains.kp, ap.pitch.gains.kd) == (2.0, 0.6)
