"""Reference 000 eq. (3)'s rate term of the angle of attack in the 6-DoF, and C_mq as a
separate effect (blocks ``rate_alpha`` and ``aero_damping``)."""

from __future__ import annotations

import dataclasses

import pytest
from lin_cases import trajectory

from engine.linearization import Effects, build_linear_model
from engine.linearization.from_trajectory import PointBuilder, poi_indices
from engine.linearization.jacobian import JacobianLinearizer


def _pitch_rate_column(tr, k, **blocks):
    """d theta''/d theta' of the 6-DoF at sample k with the given blocks switched."""
    b = tr.scenario.gnc.sixdof.blocks.model_copy(update=blocks)
    scn = tr.scenario.model_copy(update={"gnc": tr.scenario.gnc.model_copy(update={
        "sixdof": tr.scenario.gnc.sixdof.model_copy(update={"blocks": b})})})
    tr2 = dataclasses.replace(tr, scenario=scn)
    pt = PointBuilder(tr2).point(k)
    m = build_linear_model(pt, Effects(), ("pitch",))
    mj = JacobianLinearizer(tr2).model(k, m, [], pt.mass_kg)
    return mj.A[m.index("state", "theta_dot"), m.index("state", "theta_dot")], pt


@pytest.mark.parametrize("position", [3, 6])
def test_rate_term_of_the_angle_of_attack_is_eq5s_damping(position):
    """Reference 000 eqs. (3) and (5): alpha gains -l_CP theta'/V, so theta'' gains
    -N_z l_CP^2 / (I_yy V) theta'. The 6-DoF normal force sees the structure's velocity at
    the centre of pressure (``rate_alpha``); its Jacobian column must move by exactly that,
    and the C_mq moment (``aero_damping``) by q S L^2 C_mq / (2 V I_yy), separately."""
    tr = trajectory(rigid=True)
    k = poi_indices(tr)[position]
    base, pt = _pitch_rate_column(tr, k, rate_alpha=False, aero_damping=False)
    rate, _ = _pitch_rate_column(tr, k, rate_alpha=True, aero_damping=False)
    cmq, pt_cmq = _pitch_rate_column(tr, k, rate_alpha=False, aero_damping=True)
    both, _ = _pitch_rate_column(tr, k, rate_alpha=True, aero_damping=True)
    n_z, l_cp, iyy, v = (pt.normal_force_slope_n_per_rad, pt.cp_lever_arm_m,
                         pt.pitch_inertia_kg_m2, pt.speed_m_s)
    eq5 = -n_z * l_cp**2 / (iyy * v)
    assert abs(eq5) > 0.3 * abs(base)  # in the atmosphere a real term (36-73 % of jet damping)
    assert rate - base == pytest.approx(eq5, rel=1e-5)  # measured 4e-7 and 6e-7
    assert pt.pitch_damping_n_m_s == 0.0 and pt_cmq.pitch_damping_n_m_s < 0.0
    assert cmq - base == pytest.approx(pt_cmq.pitch_damping_n_m_s / iyy, rel=1e-6)
    assert both - base == pytest.approx((rate - base) + (cmq - base), rel=1e-6)
