"""Tests of engine.environment.atmosphere.

Reference values: U.S. Standard Atmosphere, 1976, NOAA-S/T 76-1562, Table I (geometric
altitude): kinetic temperature, pressure and density, as printed (5 significant figures below
86 km, 4-5 above); speed of sound and viscosity from the same table's columns.
"""

from __future__ import annotations

import math
import shutil
import subprocess

import casadi as ca
import numpy as np
import pytest

from engine.environment import us76_upper_table
from engine.environment.atmosphere import (
    AtmosphereProperties,
    atmosphere,
    atmosphere_function,
    atmosphere_symbolic,
    exponential,
    exponential_symbolic,
    sutherland_viscosity,
    table_symbolic,
    tabulated,
    us76,
    us76_kinetic_temperature_upper,
    us76_symbolic,
)
from engine.spec.environment import Atmosphere, AtmosphereTable

# Geometric altitude (km): T (K), p (Pa), rho (kg/m^3). NOAA-S/T 76-1562, Table I.
US76_TABLE_LOWER = {
    -5: (320.676, 1.7776e5, 1.9311),
    0: (288.150, 1.01325e5, 1.2250),
    1: (281.651, 8.9876e4, 1.1117),
    2: (275.154, 7.9501e4, 1.0066),
    3: (268.659, 7.0121e4, 9.0925e-1),
    5: (255.676, 5.4048e4, 7.3643e-1),
    8: (236.215, 3.5651e4, 5.2579e-1),
    10: (223.252, 2.6500e4, 4.1351e-1),
    11: (216.774, 2.2700e4, 3.6480e-1),
    12: (216.650, 1.9399e4, 3.1194e-1),
    15: (216.650, 1.2111e4, 1.9476e-1),
    20: (216.650, 5.5293e3, 8.8910e-2),
    25: (221.552, 2.5492e3, 4.0084e-2),
    30: (226.509, 1.1970e3, 1.8410e-2),
    32: (228.490, 8.8906e2, 1.3555e-2),
    35: (236.513, 5.7459e2, 8.4634e-3),
    40: (250.350, 2.8714e2, 3.9957e-3),
    45: (264.164, 1.4910e2, 1.9663e-3),
    47: (269.684, 1.1585e2, 1.4965e-3),
    50: (270.650, 7.9779e1, 1.0269e-3),
    51: (270.650, 7.0458e1, 9.0690e-4),
    60: (247.021, 2.1958e1, 3.0968e-4),
    70: (219.585, 5.2209e0, 8.2829e-5),
    71: (216.846, 4.4796e0, 7.1965e-5),
    80: (198.639, 1.0524e0, 1.8458e-5),
}
US76_TABLE_UPPER = {
    86: (186.87, 3.7338e-1, 6.958e-6),
    90: (186.87, 1.8359e-1, 3.416e-6),
    100: (195.08, 3.2011e-2, 5.604e-7),
    110: (240.00, 7.1042e-3, 9.708e-8),
    120: (360.00, 2.5382e-3, 2.222e-8),
    130: (469.27, 1.2505e-3, 8.152e-9),
    150: (634.39, 4.5422e-4, 2.076e-9),
    200: (854.56, 8.4736e-5, 2.541e-10),
    250: (941.33, 2.4767e-5, 6.073e-11),
    300: (976.01, 8.7704e-6, 1.916e-11),
    400: (995.83, 1.4518e-6, 2.803e-12),
    500: (999.24, 3.0236e-7, 5.215e-13),
    600: (999.85, 8.2130e-8, 1.137e-13),
    700: (999.97, 3.1908e-8, 3.070e-14),
    800: (999.99, 1.7036e-8, 1.136e-14),
    900: (1000.00, 1.0873e-8, 5.759e-15),
    1000: (1000.00, 7.5138e-9, 3.561e-15),
}
# Geometric altitude (km): speed of sound (m/s), dynamic viscosity (Pa s). Same table.
US76_TABLE_SOUND_VISCOSITY = {
    0: (340.29, 1.7894e-5),
    20: (295.07, 1.4216e-5),
    50: (329.80, 1.7037e-5),
    80: (282.54, 1.3208e-5),
    86: (274.10, None),
}


def _rel(a: float, b: float) -> float:
    return abs(a / b - 1.0)


@pytest.mark.parametrize("z_km", sorted(US76_TABLE_LOWER))
def test_us76_below_86_km_matches_the_published_table(z_km: int) -> None:
    t, p, rho = US76_TABLE_LOWER[z_km]
    atm = us76(z_km * 1e3)
    assert _rel(atm.temperature_K, t) < 1e-3
    assert _rel(atm.pressure_Pa, p) < 1e-3
    assert _rel(atm.density_kg_m3, rho) < 1e-3


@pytest.mark.parametrize("z_km", sorted(US76_TABLE_UPPER))
def test_us76_above_86_km_matches_the_published_table(z_km: int) -> None:
    t, p, rho = US76_TABLE_UPPER[z_km]
    atm = us76(z_km * 1e3)
    assert atm.temperature_K == pytest.approx(t, abs=0.02)
    assert _rel(atm.pressure_Pa, p) < 1e-2
    assert _rel(atm.density_kg_m3, rho) < 1e-2


def test_us76_table_agreement_is_much_better_than_the_tolerance() -> None:
    """Measured: below 86 km within the 5-digit rounding, above within 0.1 %."""
    for table, tol in ((US76_TABLE_LOWER, 1e-4), (US76_TABLE_UPPER, 1e-3)):
        z = np.array(sorted(table), dtype=float) * 1e3
        ref = np.array([table[k] for k in sorted(table)])
        atm = us76(z)
        assert np.max(np.abs(atm.pressure_Pa / ref[:, 1] - 1)) < tol
        assert np.max(np.abs(atm.density_kg_m3 / ref[:, 2] - 1)) < tol


@pytest.mark.parametrize("z_km", sorted(US76_TABLE_SOUND_VISCOSITY))
def test_us76_speed_of_sound_and_viscosity(z_km: int) -> None:
    a, mu = US76_TABLE_SOUND_VISCOSITY[z_km]
    atm = us76(z_km * 1e3)
    assert atm.speed_of_sound_m_s == pytest.approx(a, abs=0.01)
    if mu is not None:
        assert _rel(atm.viscosity_Pa_s, mu) < 1e-4


def test_us76_layer_base_pressures() -> None:
    """Table 4 of NOAA-S/T 76-1562: pressure at the geopotential layer bases."""
    h_geop = np.array([11e3, 20e3, 32e3, 47e3, 51e3, 71e3])
    p_b = np.array([22632.06, 5474.889, 868.0187, 110.9063, 66.93887, 3.956420])
    z = us76_upper_table.R0 * h_geop / (us76_upper_table.R0 - h_geop)
    assert np.allclose(us76(z).pressure_Pa, p_b, rtol=2e-7)


def test_us76_molecular_weight_ratio_80_to_86_km() -> None:
    """Table 8: T = T_M M/M0; at 86 km M/M0 = 0.999579 and T_M = 186.946 K."""
    below = us76(86e3 - 1e-6)
    assert below.temperature_K == pytest.approx(186.8673, abs=1e-3)
    assert below.temperature_K / 0.999579 == pytest.approx(186.946, abs=1e-3)
    assert us76(80e3).temperature_K == pytest.approx(198.639, abs=1e-3)


def test_us76_is_continuous_at_86_km_and_layer_boundaries() -> None:
    r0 = us76_upper_table.R0
    for h_geop in (11e3, 20e3, 32e3, 47e3, 51e3, 71e3):
        z = r0 * h_geop / (r0 - h_geop)
        lo, hi = us76(z - 1e-6), us76(z + 1e-6)
        assert _rel(lo.pressure_Pa, hi.pressure_Pa) < 1e-9
        assert _rel(lo.density_kg_m3, hi.density_kg_m3) < 1e-9
    lo, hi = us76(86e3 - 1e-6), us76(86e3)
    assert _rel(lo.pressure_Pa, hi.pressure_Pa) < 1e-4
    assert _rel(lo.density_kg_m3, hi.density_kg_m3) < 1e-4
    assert lo.temperature_K == pytest.approx(hi.temperature_K, abs=1e-3)
    assert _rel(lo.speed_of_sound_m_s, hi.speed_of_sound_m_s) < 1e-5


def test_us76_upper_temperature_matches_the_generator() -> None:
    z = np.linspace(86e3, 1000e3, 2001)
    t_ref, _ = us76_upper_table.kinetic_temperature(z)
    assert np.allclose(us76(z).temperature_K, t_ref, rtol=0, atol=1e-9)
    assert float(us76_kinetic_temperature_upper(110e3)) == pytest.approx(240.0, abs=1e-9)
    assert float(us76_kinetic_temperature_upper(120e3)) == pytest.approx(360.0, abs=1e-9)


def test_shipped_table_is_reproduced_by_the_generator() -> None:
    rows = np.loadtxt(us76_upper_table.CSV_PATH, delimiter=",", comments="#")
    assert rows[0, 0] == 86e3 and rows[-1, 0] == 1000e3
    fresh = us76_upper_table.generate_table(rows[:, 0])
    assert np.allclose(fresh[:, 1:], rows[:, 1:], rtol=0, atol=1e-8)


def test_us76_interpolation_error_between_table_rows() -> None:
    """Midway between table rows, the interpolated p, rho are within 0.05 % of the integration."""
    rows = np.loadtxt(us76_upper_table.CSV_PATH, delimiter=",", comments="#")
    mid = 0.5 * (rows[1:, 0] + rows[:-1, 0])[::7]
    _, p, rho, _ = us76_upper_table.state(mid)
    atm = us76(mid)
    assert np.max(np.abs(atm.pressure_Pa / p - 1)) < 5e-4
    assert np.max(np.abs(atm.density_kg_m3 / rho - 1)) < 5e-4


def test_us76_extrapolation_below_0_and_above_1000_km() -> None:
    z = np.array([-20e3, -5e3, 0.0, 1000e3, 1200e3, 2000e3])
    atm = us76(z)
    for field in ("temperature_K", "pressure_Pa", "density_kg_m3", "speed_of_sound_m_s"):
        assert np.all(np.isfinite(getattr(atm, field))) and np.all(getattr(atm, field) > 0)
    assert np.all(np.diff(atm.density_kg_m3) < 0) and np.all(np.diff(atm.pressure_Pa) < 0)
    # Exponential decay: equal steps in altitude, equal ratios of density.
    r1 = atm.density_kg_m3[4] / atm.density_kg_m3[3]
    r2 = atm.density_kg_m3[5] / atm.density_kg_m3[4]
    assert math.log(r2) == pytest.approx(4 * math.log(r1), rel=1e-9)
    assert atm.temperature_K[-1] == pytest.approx(1000.0, abs=1e-6)


def test_numpy_wrapper_shapes() -> None:
    scalar = us76(5e3)
    assert isinstance(scalar, AtmosphereProperties)
    assert isinstance(scalar.density_kg_m3, float)
    grid = us76(np.array([[0.0, 1e3, 2e3], [50e3, 90e3, 500e3]]))
    assert grid.pressure_Pa.shape == (2, 3)
    assert grid.density_kg_m3[1, 1] == pytest.approx(us76(90e3).density_kg_m3, rel=1e-14)
    assert us76(np.array([])).temperature_K.shape == (0,)
    with pytest.raises(AttributeError):
        scalar.temperature_K = 0.0  # type: ignore[misc]


@pytest.mark.parametrize("sym", [ca.SX, ca.MX])
def test_symbolic_equals_numpy_wrapper(sym) -> None:
    h = sym.sym("h")
    f = ca.Function("f", [h], list(us76_symbolic(h)))
    z = np.array([-3e3, 0.0, 11e3, 33.3e3, 84.5e3, 86e3, 97.3e3, 150e3, 777e3, 1000e3, 1.5e6])
    atm = us76(z)
    for out, field in zip(f.map(z.size)(z.reshape(1, -1)), atm.__dataclass_fields__, strict=True):
        assert np.allclose(np.asarray(out).ravel(), getattr(atm, field), rtol=1e-14, atol=0)


def test_codegen(tmp_path) -> None:
    f = atmosphere_function("us76")
    gen = ca.CodeGenerator("us76_atm.c")
    gen.add(f)
    gen.generate(f"{tmp_path}/")
    src = tmp_path / "us76_atm.c"
    assert src.stat().st_size > 0
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no C compiler: generation checked, compilation skipped")
    lib = tmp_path / "us76_atm.so"
    subprocess.run([cc, "-shared", "-fPIC", "-O1", str(src), "-o", str(lib)], check=True)
    g = ca.external(f.name(), str(lib))
    z = np.array([[0.0, 20e3, 50e3, 85.9e3, 86e3, 123.4e3, 999e3, 1.2e6]])
    ds, ts = 1.1 * np.ones_like(z), 0.95 * np.ones_like(z)
    for a, b in zip(g.map(z.size)(z, ds, ts), f.map(z.size)(z, ds, ts), strict=True):
        assert np.allclose(np.asarray(a), np.asarray(b), rtol=1e-13, atol=0)


def test_scale_factors_act_as_documented() -> None:
    z = np.array([0.0, 30e3, 70e3, 100e3, 400e3])
    nominal, scaled = us76(z), us76(z, density_scale=1.2, temperature_scale=0.9)
    assert np.allclose(scaled.density_kg_m3, 1.2 * nominal.density_kg_m3, rtol=1e-14)
    assert np.allclose(scaled.temperature_K, 0.9 * nominal.temperature_K, rtol=1e-14)
    assert np.allclose(scaled.pressure_Pa, nominal.pressure_Pa, rtol=1e-14)
    assert np.allclose(scaled.speed_of_sound_m_s, math.sqrt(0.9) * nominal.speed_of_sound_m_s)
    mu = np.asarray(ca.DM(sutherland_viscosity(ca.DM(0.9 * nominal.temperature_K)))).ravel()
    assert np.allclose(scaled.viscosity_Pa_s, mu, rtol=1e-14)
    # Per-element scale factors broadcast against the altitudes.
    per = us76(z, density_scale=np.linspace(0.8, 1.2, z.size))
    assert np.allclose(per.density_kg_m3, np.linspace(0.8, 1.2, z.size) * nominal.density_kg_m3)


def test_scale_factors_may_be_symbolic() -> None:
    h, ds, ts = ca.SX.sym("h"), ca.SX.sym("ds"), ca.SX.sym("ts")
    state = us76_symbolic(h, ds, ts)
    f = ca.Function("f", [h, ds, ts], [state.rho, state.T, ca.jacobian(state.rho, ds)])
    rho, t, drho_dds = (float(v) for v in f(40e3, 1.3, 1.1))
    ref = us76(40e3)
    assert rho == pytest.approx(1.3 * ref.density_kg_m3, rel=1e-14)
    assert t == pytest.approx(1.1 * ref.temperature_K, rel=1e-14)
    assert drho_dds == pytest.approx(ref.density_kg_m3, rel=1e-14)


@pytest.mark.parametrize("z", [50e3, 5e3, 25e3, 75e3, 83e3, 120.1e3, 350.3e3])
def test_density_is_differentiable(z: float) -> None:
    h = ca.SX.sym("h")
    rho = us76_symbolic(h).rho
    f = ca.Function("f", [h], [rho, ca.jacobian(rho, h)])
    drho = float(f(z)[1])
    dz = 1.0 if z < 86e3 else 1e-2  # above 86 km: stay inside one linear table interval
    fd = (float(f(z + dz)[0]) - float(f(z - dz)[0])) / (2 * dz)
    assert math.isfinite(drho) and drho < 0
    assert drho == pytest.approx(fd, rel=1e-4)


def test_derivatives_finite_everywhere() -> None:
    h = ca.SX.sym("h")
    s = us76_symbolic(h)
    out = ca.vertcat(*s)
    f = ca.Function("f", [h], [out, ca.jacobian(out, h)]).map(4001)
    z = np.linspace(-20e3, 2000e3, 4001).reshape(1, -1)
    values, jac = (np.asarray(v) for v in f(z))
    assert np.all(np.isfinite(values)) and np.all(np.isfinite(jac))


def test_exponential_model_reproduces_its_inputs() -> None:
    rho0, big_h, t0 = 1.225, 7200.0, 288.15
    atm = exponential(np.array([0.0, big_h, 3 * big_h]), rho0, big_h, t0)
    assert np.allclose(atm.density_kg_m3, rho0 * np.exp([0.0, -1.0, -3.0]), rtol=1e-14)
    assert np.allclose(atm.temperature_K, t0, rtol=1e-15)
    r_air = us76_upper_table.R_STAR / us76_upper_table.M0
    assert np.allclose(atm.pressure_Pa, atm.density_kg_m3 * r_air * t0, rtol=1e-14)
    assert np.allclose(atm.speed_of_sound_m_s, math.sqrt(1.4 * r_air * t0), rtol=1e-14)
    assert atm.speed_of_sound_m_s[0] == pytest.approx(340.29, abs=0.01)
    scaled = exponential(1e3, rho0, big_h, t0, density_scale=0.5, temperature_scale=1.1)
    assert scaled.density_kg_m3 == pytest.approx(0.5 * rho0 * math.exp(-1e3 / big_h))
    assert scaled.temperature_K == pytest.approx(1.1 * t0)
    h = ca.SX.sym("h")
    assert float(ca.Function("f", [h], [exponential_symbolic(h, rho0, big_h, t0).T])(5e3)) == t0


TABLE = {
    "altitude_m": [0.0, 10e3, 20e3, 40e3],
    "temperature_K": [290.0, 225.0, 215.0, 250.0],
    "pressure_Pa": [1.0e5, 2.6e4, 5.5e3, 2.9e2],
    "density_kg_m3": [1.2, 0.41, 0.089, 0.004],
}


def test_table_model_reproduces_its_inputs_at_breakpoints() -> None:
    atm = tabulated(np.array(TABLE["altitude_m"]), **TABLE)
    assert np.allclose(atm.temperature_K, TABLE["temperature_K"], rtol=1e-14)
    assert np.allclose(atm.pressure_Pa, TABLE["pressure_Pa"], rtol=1e-14)
    assert np.allclose(atm.density_kg_m3, TABLE["density_kg_m3"], rtol=1e-14)


def test_table_model_interpolation_and_extrapolation() -> None:
    mid = tabulated(5e3, **TABLE)
    assert mid.temperature_K == pytest.approx(257.5)
    assert mid.density_kg_m3 == pytest.approx(math.sqrt(1.2 * 0.41), rel=1e-12)
    assert mid.pressure_Pa == pytest.approx(math.sqrt(1.0e5 * 2.6e4), rel=1e-12)
    above, below = tabulated(60e3, **TABLE), tabulated(-1e3, **TABLE)
    assert above.temperature_K == pytest.approx(250.0) and below.temperature_K == 290.0
    assert above.density_kg_m3 == pytest.approx(0.004 * (0.004 / 0.089), rel=1e-12)
    assert below.density_kg_m3 == pytest.approx(1.2 * (1.2 / 0.41) ** 0.1, rel=1e-12)
    h = ca.SX.sym("h")
    state = table_symbolic(h, *TABLE.values())
    f = ca.Function("f", [h], [state.rho])
    assert float(f(5e3)) == pytest.approx(mid.density_kg_m3, rel=1e-14)


def test_table_model_rejects_bad_tables() -> None:
    with pytest.raises(ValueError):
        tabulated(0.0, [0.0, 0.0], [1.0, 1.0], [1.0, 1.0], [1.0, 1.0])
    with pytest.raises(ValueError):
        tabulated(0.0, [0.0, 1.0], [1.0, -1.0], [1.0, 1.0], [1.0, 1.0])


def test_atmosphere_symbolic_dispatches_on_the_spec() -> None:
    h = ca.SX.sym("h")
    specs = {
        "us76": Atmosphere(density_scale=2.0),
        "exponential": Atmosphere(model="exponential", scale_height_m=8000.0),
        "table": Atmosphere(model="table", table=AtmosphereTable(**TABLE)),
    }
    expected = {
        "us76": us76(12e3),
        "exponential": exponential(12e3, 1.225, 8000.0, 288.15),
        "table": tabulated(12e3, **TABLE),
    }
    for name, spec in specs.items():
        state = atmosphere_symbolic(h, spec, 1.0, 1.0)  # spec.density_scale is not applied
        f = ca.Function("f", [h], list(state))
        values = [float(v) for v in f(12e3)]
        ref = expected[name]
        assert values == pytest.approx([getattr(ref, k) for k in ref.__dataclass_fields__])
        assert atmosphere(12e3, spec).density_kg_m3 == pytest.approx(ref.density_kg_m3)
    ds = ca.SX.sym("ds")
    state = atmosphere_symbolic(h, specs["us76"], ds, 1.0)
    f = ca.Function("f", [h, ds], [state.rho])
    assert float(f(12e3, 0.7)) == pytest.approx(0.7 * expected["us76"].density_kg_m3)
