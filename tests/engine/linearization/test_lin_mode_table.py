"""The bending mode the linearization builds from the 6-DoF's mode data (``from_trajectory._mode``)
carries the 6-DoF's values at their own stations, in either order of CP and hinge.

The 6-DoF (``engine.dynamics.bending``) has, per mode, the shape and slope at the gimbal hinge,
the shape at the centre of pressure and the slope at the rate sensor; the modal force of the
TVC side force F at the hinge is F phi(x_hinge) (virtual work, Bisplinghoff, Ashley & Halfman,
"Aeroelasticity", 1955, ch. 9). An upper stage can have its CP aft of the hinge (the small
example's second stage at 160 s: CP 6.6 m, hinge 4.4 m); the table then must still hold the
hinge's shape at the hinge, or the analytic model's engine drives the mode with the CP's shape
instead (there -0.22 for 1.0: a 25 Hz mode's loop gain of the wrong sign and a fifth of its
size, margins that called a latency of 15 ms stable while the 6-DoF grew a limit cycle).
"""

from __future__ import annotations

from dataclasses import replace

import casadi as ca
import numpy as np
import pytest

from engine.dynamics.bending import ModeData, modal_accelerations
from engine.linearization import Effects, PlantPoint, build_linear_model
from engine.linearization.from_trajectory import _mode

# frequency (rad/s), damping, generalized mass (kg), shape and slope (1/m) at the hinge,
# shape at the CP, slope at the sensor: the small example's first mode from 160 s
ROW = np.array([157.08, 0.01, 400.0, 1.0, -0.5, -0.6, 0.2])


@pytest.mark.parametrize("x_cp, x_hinge", [(6.6, 4.4), (12.0, 16.3)])
def test_table_holds_the_6dof_values_at_their_stations(x_cp, x_hinge):
    sensor = 0.5 * (x_cp + x_hinge)
    mode = _mode(ROW, x_cp, sensor, x_hinge)
    assert mode.at(x_hinge) == pytest.approx((1.0, -0.5), abs=1e-12)
    assert mode.at(sensor)[1] == pytest.approx(0.2, abs=1e-12)
    assert mode.at(x_cp)[0] == pytest.approx(-0.6, abs=1e-12)
    # the stations around the table are held: the slosh tanks' stations lie inside it
    assert mode.station_m[0] <= 0.0 and mode.station_m[-1] >= max(x_cp, x_hinge) + 5.0


def test_stations_that_coincide_are_refused():
    with pytest.raises(ValueError, match="between the CP"):
        _mode(ROW, 4.4, 4.4, 4.4)


def _modal_over_pitch_6dof(thrust, lever, inertia) -> float:
    """The 6-DoF's modal acceleration over its pitch acceleration for one unit of TVC side
    force at the hinge (``modal_accelerations``; the moment l F about the CG)."""
    md = ModeData(*(ca.DM(v) for v in ROW))
    eta_dd = modal_accelerations(md, ca.DM.zeros(4), ca.DM([0.0, 0.0, thrust]), ca.DM.zeros(3))
    return float(eta_dd[0]) / (lever * thrust / inertia)


@pytest.mark.parametrize("x_cp", [6.6, 2.0])
def test_modal_force_of_the_deflection_matches_the_6dof(x_cp):
    """Vacuum, bending only: the analytic model's eta'' per unit deflection over its theta''
    per unit deflection (sign convention-free) equals the 6-DoF's, CP aft of the hinge or not."""
    hinge, cg, thrust, inertia = 4.4, 3.44, 2.58e4, 1740.0
    pt = PlantPoint(
        time_s=160.0, mass_kg=2500.0, pitch_inertia_kg_m2=inertia, yaw_inertia_kg_m2=inertia,
        cg_station_m=cg, thrust_n=thrust, hinge_station_m=hinge, dynamic_pressure_pa=0.0,
        speed_m_s=3000.0, reference_area_m2=1.0, cn_alpha_per_rad=0.0, cp_station_m=x_cp,
        axial_force_n=0.0)
    pt = replace(pt, bending=(_mode(ROW, x_cp, 0.5 * (x_cp + hinge), hinge),))
    m = build_linear_model(pt, Effects(bending=True), ("pitch",))
    names = [s.name for s in m.states]
    u = m.index("input", "delta_theta")
    lin = m.B[names.index("eta1_dot"), u] / m.B[names.index("theta_dot"), u]
    assert lin == pytest.approx(_modal_over_pitch_6dof(thrust, hinge - cg, inertia), rel=1e-12)
