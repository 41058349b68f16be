"""Stability margins, the sampled autopilot loop and the analysis over points."""

from __future__ import annotations

import math

import numpy as np
import pytest

from engine.linearization import (
    Actuator,
    AutopilotPoint,
    AxisAutopilot,
    AxisGains,
    BendingMode,
    DiscreteFilter,
    Effects,
    GainSchedule,
    LoopSystem,
    PlantPoint,
    TvcEngine,
    analyze_point,
    analyze_points,
    build_linear_model,
    closed_loop,
    loop_margins,
    open_loop,
)
from engine.linearization.loop import controller, discretize, measured_plant


def pd_loop(b, kp, kd, a2=0.0, lag=None) -> LoopSystem:
    """L(s) = b (kp + kd s) / (s^2 - a2) [* (lag/(s + lag))^2], as a continuous state space."""
    if lag is None:
        A = np.array([[0.0, 1.0], [a2, 0.0]])
        B = np.array([[0.0], [b]])
        C = np.array([[kp, kd]])
    else:
        A = np.array([[0.0, 1.0, 0.0, 0.0], [a2, 0.0, b, 0.0], [0.0, 0.0, -lag, lag],
                      [0.0, 0.0, 0.0, -lag]])
        B = np.array([[0.0], [0.0], [0.0], [lag]])
        C = np.array([[kp, kd, 0.0, 0.0]])
    return LoopSystem(A, B, C, np.zeros((1, 1)), None)


def test_pd_on_double_integrator_closed_form():
    """L = b (kp + kd s)/s^2 (rigid vehicle without aerodynamics, e.g. Wie, Space Vehicle
    Dynamics and Control, 2008, §2): |L(jw)| = 1 at w_c^2 = (b^2 kd^2 + sqrt(b^4 kd^4 +
    4 b^2 kp^2))/2, PM = atan(kd w_c / kp), delay margin PM/w_c, no gain limits."""
    b, kp, kd = 2.0, 1.5, 0.8
    m = loop_margins(pd_loop(b, kp, kd))
    wc = math.sqrt((b**2 * kd**2 + math.sqrt(b**4 * kd**4 + 4 * b**2 * kp**2)) / 2)
    pm = math.atan(kd * wc / kp)
    assert m.gain_crossover_rad_s == pytest.approx(wc, rel=1e-9)
    assert m.phase_margin_deg == pytest.approx(math.degrees(pm), rel=1e-9)
    assert m.delay_margin_s == pytest.approx(pm / wc, rel=1e-9)
    assert m.gain_margin_low_db == -math.inf and m.gain_margin_high_db == math.inf


def test_pd_on_unstable_vehicle_low_gain_margin_closed_form():
    """L = b (kp + kd s)/(s^2 - a^2) (statically unstable vehicle, mu_a = a^2): the closed loop
    s^2 + k b kd s + k b kp - a^2 is stable iff k > a^2/(b kp), the low gain margin; the gain
    crossover solves w^4 + (2a^2 - b^2 kd^2) w^2 + a^4 - b^2 kp^2 = 0, PM = atan(kd w/kp)."""
    b, kp, kd, a2 = 3.0, 2.0, 0.9, 1.2
    m = loop_margins(pd_loop(b, kp, kd, a2))
    assert m.gain_margin_low_db == pytest.approx(20 * math.log10(a2 / (b * kp)), rel=1e-9)
    assert m.gain_margin_high_db == math.inf
    p = 2 * a2 - b**2 * kd**2
    w2 = (-p + math.sqrt(p * p - 4 * (a2**2 - b**2 * kp**2))) / 2
    wc = math.sqrt(w2)
    assert m.gain_crossover_rad_s == pytest.approx(wc, rel=1e-9)
    assert m.phase_margin_deg == pytest.approx(math.degrees(math.atan(kd * wc / kp)), rel=1e-9)


def test_margins_match_python_control_with_actuator_lag():
    """With a double actuator lag the unstable vehicle also has a high gain margin; compared
    with python-control's stability_margins(returnall=True) and the low one with a^2/(b kp)."""
    ct = pytest.importorskip("control")
    sys = pd_loop(3.0, 2.0, 0.9, 1.2, lag=8.0)
    m = loop_margins(sys)
    gm, pm, _, wpc, wgc, _ = ct.stability_margins(sys.to_control(), returnall=True)
    low = max(g for g in gm if g < 1)
    high = min(g for g in gm if g > 1)
    assert m.gain_margin_low_db == pytest.approx(20 * math.log10(low), rel=1e-6)
    assert m.gain_margin_low_db == pytest.approx(20 * math.log10(1.2 / 6.0), rel=1e-9)
    assert m.gain_margin_high_db == pytest.approx(20 * math.log10(high), rel=1e-6)
    assert m.phase_margin_deg == pytest.approx(pm[0], rel=1e-6)
    assert m.gain_crossover_rad_s == pytest.approx(wgc[0], rel=1e-6)


def rigid_point(**kw) -> PlantPoint:
    base = dict(
        time_s=40.0, mass_kg=40_000.0, pitch_inertia_kg_m2=1.5e6, yaw_inertia_kg_m2=1.6e6,
        cg_station_m=18.0, thrust_n=8.0e5, hinge_station_m=28.0, dynamic_pressure_pa=20_000.0,
        speed_m_s=300.0, reference_area_m2=3.0, cn_alpha_per_rad=2.8, cp_station_m=12.0,
        axial_force_n=5.0e4, actuator=Actuator(60.0, 0.7),
    )
    base.update(kw)
    return PlantPoint(**base)


AP = AutopilotPoint(0.01, AxisAutopilot(AxisGains(kp=2.0, kd=0.5, ki=0.5)))


def test_discrete_loop_matches_python_control():
    """The sampled loop (ZOH plant, discrete PID) against python-control's discrete
    stability_margins on the same L(z). python-control falls back to interpolating its
    frequency response here (about 1e-4 accurate, and it lists some crossings where L is not
    negative real or |L| is not 1; those are dropped by evaluating L there)."""
    ct = pytest.importorskip("control")
    model = build_linear_model(rigid_point(), Effects(actuator=True))
    L = open_loop(model, AP)
    m = loop_margins(L)
    sys = L.to_control()
    with pytest.warns(UserWarning):
        gm, pm, _, wpc, wgc, _ = ct.stability_margins(sys, returnall=True)
    real_neg = [g for g, w in zip(gm, wpc, strict=True)
                if w > 0 and complex(sys(np.exp(1j * w * L.dt))).real < 0]
    assert m.gain_margin_low_db == pytest.approx(
        20 * math.log10(max(g for g in real_neg if g < 1)), rel=1e-3)
    assert m.gain_margin_high_db == pytest.approx(
        20 * math.log10(min(g for g in real_neg if g > 1)), rel=1e-3)
    unit = [(w, p) for w, p in zip(wgc, pm, strict=True)
            if abs(abs(complex(sys(np.exp(1j * w * L.dt)))) - 1) < 1e-3]
    assert len(unit) == 1
    assert m.gain_crossover_rad_s == pytest.approx(unit[0][0], rel=1e-3)
    assert m.phase_margin_deg == pytest.approx(unit[0][1], rel=1e-3)


def test_zoh_half_sample_delay_approximation():
    """Franklin, Powell & Workman, Digital Control of Dynamic Systems (1998) §6.2: sampling
    with a zero-order hold costs about w_c Ts / 2 of phase; with static gains (the rate is a
    measured state) the discrete PM approaches PM_continuous - w_c Ts/2."""
    model = build_linear_model(rigid_point(), Effects(actuator=True))
    ts = 0.002
    ap = AutopilotPoint(ts, AxisAutopilot(AxisGains(kp=2.0, kd=0.5)))
    (a, b, c, _), _ = measured_plant(model, ("pitch",))
    k = np.array([[2.0, 0.5]])
    cont = loop_margins(LoopSystem(a, b, -k @ c, np.zeros((1, 1)), None))
    disc = loop_margins(open_loop(model, ap))
    approx = cont.phase_margin_deg - math.degrees(cont.gain_crossover_rad_s * ts / 2)
    assert disc.phase_margin_deg == pytest.approx(approx, abs=0.05)
    assert disc.phase_margin_deg < cont.phase_margin_deg


def test_one_sample_delay_costs_exactly_w_ts():
    """z^-1 on the command multiplies L(e^{jwT}) by e^{-jwT}: same gain crossover, phase
    margin lower by exactly w_c T (deg)."""
    model = build_linear_model(rigid_point(), Effects(actuator=True))
    base = loop_margins(open_loop(model, AP))
    ap = AutopilotPoint(AP.sample_time_s, AP.pitch, delay_s=AP.sample_time_s)
    late = loop_margins(open_loop(model, ap))
    assert late.gain_crossover_rad_s == pytest.approx(base.gain_crossover_rad_s, rel=1e-9)
    drop = math.degrees(base.gain_crossover_rad_s * AP.sample_time_s)
    assert late.phase_margin_deg == pytest.approx(base.phase_margin_deg - drop, rel=1e-8)


def test_closed_loop_poles_are_eigenvalues_of_the_assembly():
    """The assembled closed-loop matrix against python-control's feedback of the same
    discrete plant and controller (u = +K y)."""
    ct = pytest.importorskip("control")
    model = build_linear_model(rigid_point(), Effects(actuator=True))
    cl = closed_loop(model, AP)
    plant, _ = measured_plant(model, ("pitch",))
    gd = ct.ss(*discretize(plant, AP.sample_time_s), dt=AP.sample_time_s)
    kd = ct.ss(*controller(AP.pitch, AP.sample_time_s), dt=AP.sample_time_s)
    ref = ct.feedback(gd, kd, sign=1).poles()
    np.testing.assert_allclose(np.sort_complex(cl.poles()), np.sort_complex(ref), atol=1e-9)
    res = analyze_point(model, AP)
    np.testing.assert_allclose(np.sort_complex(res.poles_z), np.sort_complex(cl.poles()))


def test_gain_margins_bound_closed_loop_stability():
    """Scaling the loop gain just inside the low/high margins keeps every closed-loop pole
    inside the unit circle; just outside, one leaves it (the definition of a gain margin)."""
    model = build_linear_model(rigid_point(), Effects(actuator=True))
    m = loop_margins(open_loop(model, AP))
    assert math.isfinite(m.gain_margin_low_db) and math.isfinite(m.gain_margin_high_db)
    for db, inside in ((m.gain_margin_low_db, 1e-3), (m.gain_margin_high_db, -1e-3)):
        for eps, stable in ((inside, True), (-inside, False)):
            k = 10 ** ((db + eps) / 20)
            g = AP.pitch.gains
            ap = AutopilotPoint(AP.sample_time_s, AxisAutopilot(AxisGains(k * g.kp, k * g.kd,
                                                                          k * g.ki)))
            assert analyze_point(model, ap).stable is stable


def test_bending_gain_and_phase_stabilization_against_direct_evaluation():
    """Bending margins against a direct polynomial evaluation of the same continuous loop
    L = (kp + kd s) [b/s^2 + c/(s^2 + 2 zeta w s + w^2)] (rigid + one mode seen by the
    sensor): the gain-stabilization margin is -20 log10 max|L| near w; with a larger modal
    gain the mode is phase stabilized and the margin is |phase + 180| where |L| = 1."""
    kp, kd, b, w, zeta = 1.0, 0.3, 1.0, 20.0, 0.01
    s = 1j * np.linspace(w / 1.3, w * 1.3, 400_001)
    for c, gain_stab in ((0.5, True), (20.0, False)):
        A = np.array([[0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1], [0, 0, -w * w, -2 * zeta * w]])
        B = np.array([[0.0], [b], [0.0], [c]])
        C = np.array([[kp, kd, kp, kd]])
        m = loop_margins(LoopSystem(A, B, C, np.zeros((1, 1)), None), [("mode1", w)])
        L = (kp + kd * s) * (b / s**2 + c / (s**2 + 2 * zeta * w * s + w**2))
        bend = m.bending[0]
        assert bend.gain_margin_db == pytest.approx(-20 * np.log10(np.abs(L).max()), abs=1e-4)
        assert (bend.gain_margin_db > 0) is gain_stab
        if gain_stab:
            assert math.isnan(bend.phase_margin_deg)
        else:
            cross = np.nonzero(np.diff(np.sign(np.abs(L) - 1)))[0]
            ph = [abs((np.degrees(np.angle(L[i])) + 180 + 180) % 360 - 180) for i in cross]
            assert bend.phase_margin_deg == pytest.approx(min(ph), abs=1e-2)


@pytest.mark.parametrize("c", [20.0, -20.0])
def test_phase_stabilization_margin_is_negative_when_the_mode_holds_minus_one(c):
    """The loop of the test above with the mode seen with either sign: at the peak L is about
    kd c / (2 zeta w) (+15 or -15). The sign of the phase-stabilization margin follows the
    closed loop's stability, from the eigenvalues of A - B C (Nyquist criterion); its size
    is the smallest |phase + 180| at the |L| = 1 crossings either way."""
    kp, kd, b, w, zeta = 1.0, 0.3, 1.0, 20.0, 0.01
    A = np.array([[0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1], [0, 0, -w * w, -2 * zeta * w]])
    B = np.array([[0.0], [b], [0.0], [c]])
    C = np.array([[kp, kd, kp, kd]])
    bend = loop_margins(LoopSystem(A, B, C, np.zeros((1, 1)), None), [("mode1", w)]).bending[0]
    stable = bool(np.all(np.linalg.eigvals(A - B @ C).real < 0))
    assert stable is (c > 0)
    assert (bend.phase_margin_deg > 0) is stable
    s = 1j * np.linspace(w / 1.3, w * 1.3, 400_001)
    L = (kp + kd * s) * (b / s**2 + c / (s**2 + 2 * zeta * w * s + w**2))
    cross = np.nonzero(np.diff(np.sign(np.abs(L) - 1)))[0]
    ph = [abs((np.degrees(np.angle(L[i])) + 180 + 180) % 360 - 180) for i in cross]
    assert abs(bend.phase_margin_deg) == pytest.approx(min(ph), abs=1e-2)


def flexible_point(t: float, q: float) -> PlantPoint:
    x = (0.0, 15.0, 30.0)
    mode = BendingMode(35.0, 0.01, 3000.0, x, (1.0, -0.6, 1.0), (-0.12, 0.0, 0.12))
    return rigid_point(time_s=t, dynamic_pressure_pa=q, bending=(mode,), sensor_station_m=8.0)


def test_analyze_points_tables_and_schedule():
    sched = GainSchedule("dynamic_pressure_pa", (0.0, 30_000.0), kp=(1.5, 3.0), kd=(0.4, 0.7))
    points = [flexible_point(t, q) for t, q in ((20.0, 10_000.0), (40.0, 25_000.0))]
    eff = Effects(actuator=True, bending=True, sensor=True)
    models = [build_linear_model(p, eff) for p in points]
    lowpass = DiscreteFilter((0.3, 0.3), (1.0, -0.4))
    aps = [AutopilotPoint(0.01, AxisAutopilot(sched.at(p.time_s, p.dynamic_pressure_pa),
                                              rate_filter=lowpass, bending_filter=lowpass))
           for p in points]
    assert aps[0].pitch.gains.kp == pytest.approx(2.0)
    res = analyze_points(models, aps)
    df = res.to_pandas()
    assert list(df["time_s"]) == [20.0, 40.0]
    assert {"gain_margin_low_db", "gain_margin_high_db", "phase_margin_deg",
            "delay_margin_s"} <= set(df.columns)
    one = analyze_point(models[1], aps[1])
    assert df["phase_margin_deg"].iloc[1] == pytest.approx(one.margins["pitch"].phase_margin_deg)
    bend = res.bending_to_pandas()
    assert list(bend["mode"]) == ["pitch_mode1"] * 2
    assert len(res.poles_to_pandas()) == 2 * one.poles_z.size
    fr = res.frequency_response(0)
    assert fr.frequency_rad_s.shape == fr.gain_db.shape == fr.phase_deg.shape
    assert fr.frequency_rad_s.max() <= math.pi / 0.01


def test_tail_wags_dog_without_actuator_cannot_close_the_loop():
    eng = TvcEngine(800.0, 800.0, 1200.0)
    model = build_linear_model(rigid_point(engine=eng), Effects(tail_wags_dog=True))
    with pytest.raises(ValueError, match="actuator"):
        analyze_point(model, AP)


def test_both_axes_loop_at_a_time():
    pt = rigid_point(roll_inertia_kg_m2=2e5, roll_rate_rad_s=0.5)
    model = build_linear_model(pt, Effects(actuator=True, pitch_yaw_coupling=True),
                               axes=("pitch", "yaw"))
    res = analyze_point(model, AP)
    assert set(res.margins) == {"pitch", "yaw"} and res.stable
    uncoupled = analyze_point(build_linear_model(rigid_point(), Effects(actuator=True)), AP)
    assert res.margins["pitch"].phase_margin_deg != pytest.approx(
        uncoupled.margins["pitch"].phase_margin_deg, abs=1e-6)


def test_a_slow_lateral_position_drift_is_neutral_a_fast_one_is_not():
    """The autopilot feeds back attitude only, so the lateral position z is an integrator
    (pole z = 1). A drift of 1e-6 per second in z alone leaves the point stable (the mode is
    flagged as drift); 0.1 per second does not. Instabilities of the attitude loop, however
    slow, are never drift (``test_gain_margins_bound_closed_loop_stability``, 1e-3 dB past a
    margin)."""
    from dataclasses import replace as _replace

    base = build_linear_model(rigid_point(), Effects(actuator=True))
    iz = base.index("state", "z")
    for rate, stable in ((1e-6, True), (0.1, False)):
        a = base.A.copy()
        a[iz, :] = 0.0
        a[iz, iz] = rate  # z' = rate z: z decoupled from z_dot, growing at rate
        res = analyze_point(_replace(base, A=a), AP)
        assert res.stable is stable, rate
        assert res.drift.sum() == (1 if stable else 0)
