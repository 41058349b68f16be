"""Atmosphere models, written once as CasADi expressions.

Three models share one output, :class:`AtmosphereState` ``(T, p, rho, a, mu)``:

* :func:`us76_symbolic`: U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562, NASA-TM-X-74335),
  geometric altitude -5 km to 1000 km (and extrapolated beyond, see below);
* :func:`exponential_symbolic`: isothermal, exponentially decaying density;
* :func:`table_symbolic`: user table of temperature, pressure and density against altitude.

The expressions use only operations that CasADi can differentiate and generate C code for
(``if_else``, ``fmin``/``fmax``, ``exp``, ``log``, ``sqrt``, clipped ramps and ``'linear'``
interpolants), so the same function serves the simulator, the optimizer and the linearizer.
:func:`us76`, :func:`exponential`, :func:`tabulated` and :func:`atmosphere` evaluate them on
numpy arrays.

Scale factors (Monte Carlo dispersions), for every model: density is multiplied by
``density_scale`` and temperature by ``temperature_scale``; the speed of sound and viscosity
follow the scaled temperature; pressure is left unscaled (p = rho R T is not kept).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NamedTuple

import casadi as ca
import numpy as np

from engine.environment import us76_upper_table as _up
from engine.environment.us76_upper_table import G0, M0, R0, R_STAR
from engine.tables import table

GAMMA = 1.40  # ratio of specific heats of air (NOAA-S/T 76-1562, Table 2)
SUTHERLAND_BETA = 1.458e-6  # kg / (s m K^1/2), eq. 51
SUTHERLAND_S = 110.4  # K, Sutherland's constant, eq. 51
P_SEA_LEVEL, T_SEA_LEVEL = 101325.0, 288.15  # Pa, K

# Geopotential layers below 86 km (Table 4): base altitude (m') and molecular-scale gradient
# (K/m'); the 8th base is the geopotential altitude of 86 km geometric (84.8520 km').
_LAYER_BASES_M = (0.0, 11e3, 20e3, 32e3, 47e3, 51e3, 71e3, R0 * _up.Z7 / (R0 + _up.Z7))
_LAYER_GRADIENTS = (-6.5e-3, 0.0, 1.0e-3, 2.8e-3, 0.0, -2.8e-3, -2.0e-3)
# Molecular-weight ratio M/M0 from 80 to 86 km geometric, every 0.5 km (Table 8).
_MW_RATIO_Z0, _MW_RATIO_DZ = 80e3, 500.0
_MW_RATIO = (1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870,
             0.999829, 0.999786, 0.999741, 0.999694, 0.999641, 0.999579)
Z_86KM = _up.Z7
FIELDS = ("temperature_K", "pressure_Pa", "density_kg_m3", "speed_of_sound_m_s",
          "viscosity_Pa_s")


class AtmosphereState(NamedTuple):
    """Symbolic (or numeric) atmosphere: T (K), p (Pa), rho (kg/m^3), a (m/s), mu (Pa s)."""

    T: Any
    p: Any
    rho: Any
    a: Any
    mu: Any


@dataclass(frozen=True)
class AtmosphereProperties:
    """Numeric atmosphere: arrays of the input's shape, or floats for a scalar input."""

    temperature_K: np.ndarray | float
    pressure_Pa: np.ndarray | float
    density_kg_m3: np.ndarray | float
    speed_of_sound_m_s: np.ndarray | float
    viscosity_Pa_s: np.ndarray | float


def sutherland_viscosity(T):
    """Dynamic viscosity (Pa s) of air at kinetic temperature T (K), NOAA-S/T 76-1562 eq. 51."""
    return SUTHERLAND_BETA * T * ca.sqrt(T) / (T + SUTHERLAND_S)


def geopotential_altitude(z):
    """Geopotential altitude H (m') of the geometric altitude z (m), NOAA-S/T 76-1562 eq. 18."""
    return R0 * z / (R0 + z)


def _finish(T, p, rho, molar_mass, density_scale, temperature_scale) -> AtmosphereState:
    """Apply the scale factors and derive a = sqrt(gamma R* T / M) and mu(T)."""
    t_s = T * temperature_scale
    a = ca.sqrt(GAMMA * R_STAR * t_s / molar_mass)
    return AtmosphereState(t_s, p, rho * density_scale, a, sutherland_viscosity(t_s))


# --------------------------------------------------------------------------------------------
# Interpolation in logarithms, with explicit straight-line tails
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Table1D:
    """Piecewise-linear table of m columns on a grid (``engine.tables``: ramps for a short grid,
    CasADi's ``'linear'`` interpolant for a long one), with per-column tail slopes outside it:
    below (above) the grid each column continues along ``slope_lo`` (``slope_hi``), 0 meaning
    held."""

    look: Callable[[object], list]
    lo: float
    hi: float
    slope_lo: tuple[float, ...]
    slope_hi: tuple[float, ...]

    def __call__(self, x):
        y = self.look(x)
        below, above = ca.fmin(x - self.lo, 0.0), ca.fmax(x - self.hi, 0.0)
        return [y[j] + s_lo * below + s_hi * above
                for j, (s_lo, s_hi) in enumerate(zip(self.slope_lo, self.slope_hi, strict=True))]


def _table_1d(name, grid, columns, extrapolate_lo, extrapolate_hi) -> _Table1D:
    """Build a :class:`_Table1D`; ``extrapolate_*`` say per column whether the tail slopes."""
    grid = np.asarray(grid, dtype=float)
    cols = np.column_stack([np.asarray(c, dtype=float) for c in columns])
    d_lo = (cols[1] - cols[0]) / (grid[1] - grid[0])
    d_hi = (cols[-1] - cols[-2]) / (grid[-1] - grid[-2])
    slope_lo = tuple(float(s) if e else 0.0 for s, e in zip(d_lo, extrapolate_lo, strict=True))
    slope_hi = tuple(float(s) if e else 0.0 for s, e in zip(d_hi, extrapolate_hi, strict=True))
    return _Table1D(table(name, grid, cols.T), float(grid[0]), float(grid[-1]), slope_lo,
                    slope_hi)


# --------------------------------------------------------------------------------------------
# US Standard Atmosphere 1976
# --------------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=1)
def _us76_layers() -> tuple[tuple[float, float, float, float], ...]:
    """(H_b m', T_M,b K, L_M,b K/m', p_b Pa) of the 7 layers, NOAA-S/T 76-1562 eqs. 23, 33a-b."""
    k = G0 * M0 / R_STAR
    rows, t_b, p_b = [], T_SEA_LEVEL, P_SEA_LEVEL
    for i, grad in enumerate(_LAYER_GRADIENTS):
        rows.append((_LAYER_BASES_M[i], t_b, grad, p_b))
        dh = _LAYER_BASES_M[i + 1] - _LAYER_BASES_M[i]
        t_top = t_b + grad * dh
        p_b = p_b * (math.exp(-k * dh / t_b) if grad == 0.0 else (t_b / t_top) ** (k / grad))
        t_b = t_top
    return tuple(rows)


@functools.lru_cache(maxsize=1)
def _us76_tables() -> tuple[_Table1D, _Table1D]:
    """Interpolants: M/M0 at 80-86 km, and (ln p, ln rho, M) at 86-1000 km from the CSV."""
    n = len(_MW_RATIO)
    z_mw = _MW_RATIO_Z0 + _MW_RATIO_DZ * np.arange(n)
    mw = _table_1d("us76_mw_ratio", z_mw, [_MW_RATIO], [False], [False])
    data = np.loadtxt(_up.CSV_PATH, delimiter=",", comments="#", ndmin=2)
    upper = _table_1d("us76_upper", data[:, 0], data[:, 1:4].T, [False] * 3, [True, True, False])
    return mw, upper


def _us76_lower(z):
    """Kinetic T, p, rho and M at geometric z < 86 km, NOAA-S/T 76-1562 eqs. 23, 33, 42.

    The constants of the layer holding H are picked first (``if_else``), then its formula is
    evaluated once: one exp and one log per evaluation instead of one per layer. The first
    layer extends below sea level; the altitude is clamped at the top of the last layer, so
    nothing is NaN above it (where the upper branch is used).
    """
    k = G0 * M0 / R_STAR
    H = geopotential_altitude(z)
    layers = _us76_layers()

    def pick(values):
        v = values[-1]
        for i in reversed(range(len(values) - 1)):
            v = ca.if_else(H < _LAYER_BASES_M[i + 1], values[i], v)
        return v

    h_b, t_b, grad, p_b = (pick([row[j] for row in layers]) for j in range(4))
    iso = pick([1.0 if row[2] == 0.0 else 0.0 for row in layers])
    k_grad = pick([0.0 if row[2] == 0.0 else k / row[2] for row in layers])
    dh = ca.fmin(H, _LAYER_BASES_M[len(layers)]) - h_b
    t_m = t_b + grad * dh
    p = p_b * ca.exp(ca.if_else(iso, -k * dh / t_b, k_grad * ca.log(t_b / t_m)))
    ratio = _us76_tables()[0](z)[0]
    return t_m * ratio, p, p * M0 / (R_STAR * t_m), M0 * ratio


def us76_kinetic_temperature_upper(z):
    """Kinetic temperature (K) at geometric z >= 86 km, NOAA-S/T 76-1562 eqs. 25-31.

    Isothermal 186.8673 K to 91 km, elliptical to 110 km, +12 K/km to 120 km, then the
    exponential approach to T_inf = 1000 K with lambda = 0.01875 /km (continued above 1000 km).
    """
    b = (ca.fmin(ca.fmax(z, _up.Z8), _up.Z9) - _up.Z8) / _up.a_ELL
    t_ellipse = _up.T_C + _up.A_ELL * ca.sqrt(1.0 - b * b)
    t_linear = _up.T9 + _up.L_K9 * (z - _up.Z9)
    z10 = ca.fmax(z, _up.Z10)
    xi = (z10 - _up.Z10) * (R0 + _up.Z10) / (R0 + z10)
    t_exp = _up.T_INF - (_up.T_INF - _up.T10) * ca.exp(-_up.LAMBDA * xi)
    return ca.if_else(z < _up.Z8, _up.T7,
                      ca.if_else(z < _up.Z9, t_ellipse, ca.if_else(z < _up.Z10, t_linear, t_exp)))


def us76_symbolic(h, density_scale=1.0, temperature_scale=1.0) -> AtmosphereState:
    """U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562) at geometric altitude h (m).

    * h < 86 km: the seven geopotential layers of molecular-scale temperature with the exact
      hydrostatic pressure (eqs. 33a-b), density from T_M (eq. 42), kinetic temperature
      T = T_M M/M0 with the 80-86 km M/M0 table (Table 8). Below 0 km the first layer is
      extrapolated (the standard tabulates it to -5 km).
    * 86 km <= h <= 1000 km: kinetic temperature from the four analytic segments (eqs. 25-31);
      ln p, ln rho and the mean molecular weight M interpolated linearly in the table made by
      :mod:`engine.environment.us76_upper_table` from the standard's number-density
      integration (eqs. 33-42).
    * h > 1000 km: ln p and ln rho continue along the slope of the last table interval (an
      exponential decay with the 1000 km scale height), M is held, T tends to 1000 K.

    The standard defines the speed of sound and viscosity only below 86 km. Here
    a = sqrt(gamma R* T / M) with gamma = 1.4 and the local M at every altitude (below 86 km
    this is the standard's sqrt(gamma R* T_M / M0), eq. 50), and mu is Sutherland's law
    (eq. 51) at every altitude.

    ``density_scale`` and ``temperature_scale`` (numbers or CasADi symbols) multiply rho and T;
    a and mu follow the scaled T, p is unscaled.
    """
    t_lo, p_lo, rho_lo, m_lo = _us76_lower(h)
    ln_p, ln_rho, m_up = _us76_tables()[1](h)
    t_up = us76_kinetic_temperature_upper(h)
    low = h < Z_86KM
    T = ca.if_else(low, t_lo, t_up)
    p = ca.if_else(low, p_lo, ca.exp(ln_p))
    rho = ca.if_else(low, rho_lo, ca.exp(ln_rho))
    molar_mass = ca.if_else(low, m_lo, m_up)
    return _finish(T, p, rho, molar_mass, density_scale, temperature_scale)


# --------------------------------------------------------------------------------------------
# Exponential and tabulated models
# --------------------------------------------------------------------------------------------


def exponential_symbolic(h, rho0, H, T0, density_scale=1.0, temperature_scale=1.0):
    """Isothermal exponential atmosphere at altitude h (m).

    rho = rho0 exp(-h / H), T = T0, p = rho R* T / M0 and a = sqrt(gamma R* T / M0) with air's
    M0 = 28.9644 kg/kmol and gamma = 1.4 (NOAA-S/T 76-1562, Table 2), mu by Sutherland's law
    (eq. 51). Scale factors as in :func:`us76_symbolic`.
    """
    rho = rho0 * ca.exp(-h / H)
    T = T0 + 0.0 * h
    return _finish(T, rho * R_STAR * T / M0, rho, M0, density_scale, temperature_scale)


@functools.lru_cache(maxsize=32)
def _user_table(alt_m: tuple, T_K: tuple, p_Pa: tuple, rho: tuple) -> _Table1D:
    alt = np.asarray(alt_m, dtype=float)
    if alt.ndim != 1 or alt.size < 2 or np.any(np.diff(alt) <= 0):
        raise ValueError("table: altitudes must be at least 2 and strictly increasing")
    values = [np.asarray(v, dtype=float) for v in (T_K, p_Pa, rho)]
    for name, v in zip(("temperature", "pressure", "density"), values, strict=True):
        if v.shape != alt.shape or np.any(v <= 0):
            raise ValueError(f"table: {name} must be positive, one value per altitude")
    cols = [values[0], np.log(values[1]), np.log(values[2])]
    return _table_1d("atmosphere_table", alt, cols, [False, True, True], [False, True, True])


def table_symbolic(h, alt_m, T_K, p_Pa, rho_kg_m3, density_scale=1.0, temperature_scale=1.0):
    """Tabulated atmosphere at altitude h (m).

    T is interpolated linearly and held beyond the ends; ln p and ln rho are interpolated
    linearly and continue along the first/last interval's slope beyond the ends (exponential
    extrapolation). a = sqrt(gamma R* T / M0) and mu by Sutherland's law as in
    :func:`exponential_symbolic`; scale factors as in :func:`us76_symbolic`.
    """
    tab = _user_table(*(tuple(float(x) for x in v) for v in (alt_m, T_K, p_Pa, rho_kg_m3)))
    T, ln_p, ln_rho = tab(h)
    return _finish(T, ca.exp(ln_p), ca.exp(ln_rho), M0, density_scale, temperature_scale)


def atmosphere_symbolic(h, spec, density_scale=1.0, temperature_scale=1.0) -> AtmosphereState:
    """The atmosphere of ``spec`` (:class:`engine.spec.environment.Atmosphere`) at altitude h.

    The scale factors are the arguments (possibly symbolic parameters); ``spec.density_scale``
    and ``spec.temperature_scale`` are not read here: the caller passes them in.
    """
    if spec.model == "us76":
        return us76_symbolic(h, density_scale, temperature_scale)
    if spec.model == "exponential":
        return exponential_symbolic(h, spec.surface_density_kg_m3, spec.scale_height_m,
                                    spec.surface_temperature_K, density_scale, temperature_scale)
    if spec.model == "table":
        t = spec.table
        return table_symbolic(h, t.altitude_m, t.temperature_K, t.pressure_Pa, t.density_kg_m3,
                              density_scale, temperature_scale)
    raise ValueError(f"atmosphere: unknown model {spec.model!r}")


# --------------------------------------------------------------------------------------------
# numpy wrappers
# --------------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=64)
def atmosphere_function(model: str, params: tuple = ()) -> ca.Function:
    """CasADi Function (h, density_scale, temperature_scale) -> (T, p, rho, a, mu).

    ``params``: () for "us76", (rho0, H, T0) for "exponential", and the four tuples
    (altitude, temperature, pressure, density) for "table".
    """
    h, ds, ts = ca.SX.sym("h"), ca.SX.sym("density_scale"), ca.SX.sym("temperature_scale")
    if model == "us76":
        state = us76_symbolic(h, ds, ts)
    elif model == "exponential":
        state = exponential_symbolic(h, *params, ds, ts)
    elif model == "table":
        state = table_symbolic(h, *params, ds, ts)
    else:
        raise ValueError(f"atmosphere: unknown model {model!r}")
    return ca.Function(f"atmosphere_{model}", [h, ds, ts], list(state),
                       ["h", "density_scale", "temperature_scale"], list(FIELDS))


def _evaluate(fn: ca.Function, h_m, density_scale, temperature_scale) -> AtmosphereProperties:
    """Evaluate ``fn`` element-wise on broadcast numpy inputs (through ``fn.map(N)``)."""
    h, ds, ts = np.broadcast_arrays(*(np.asarray(v, dtype=float)
                                      for v in (h_m, density_scale, temperature_scale)))
    if h.size == 0:
        outs = [np.empty(h.shape) for _ in FIELDS]
    else:
        res = fn.map(h.size)(*(v.reshape(1, -1) for v in (h, ds, ts)))
        outs = [np.asarray(r.full()).reshape(h.shape) for r in res]
    if h.ndim == 0:
        outs = [float(o) for o in outs]
    return AtmosphereProperties(*outs)


def us76(h_m, density_scale=1.0, temperature_scale=1.0) -> AtmosphereProperties:
    """U.S. Standard Atmosphere 1976 at geometric altitude(s) h_m (m); see :func:`us76_symbolic`."""
    return _evaluate(atmosphere_function("us76"), h_m, density_scale, temperature_scale)


def exponential(h_m, surface_density_kg_m3=1.225, scale_height_m=7200.0,
                surface_temperature_K=288.15, density_scale=1.0,
                temperature_scale=1.0) -> AtmosphereProperties:
    """Exponential atmosphere at altitude(s) h_m (m); see :func:`exponential_symbolic`."""
    params = (float(surface_density_kg_m3), float(scale_height_m), float(surface_temperature_K))
    return _evaluate(atmosphere_function("exponential", params), h_m, density_scale,
                     temperature_scale)


def tabulated(h_m, altitude_m, temperature_K, pressure_Pa, density_kg_m3, density_scale=1.0,
              temperature_scale=1.0) -> AtmosphereProperties:
    """Tabulated atmosphere at altitude(s) h_m (m); see :func:`table_symbolic`."""
    params = tuple(tuple(float(x) for x in v)
                   for v in (altitude_m, temperature_K, pressure_Pa, density_kg_m3))
    return _evaluate(atmosphere_function("table", params), h_m, density_scale, temperature_scale)


def atmosphere(h_m, spec, density_scale=1.0, temperature_scale=1.0) -> AtmosphereProperties:
    """The atmosphere of ``spec`` at altitude(s) h_m (m); see :func:`atmosphere_symbolic`."""
    if spec.model == "exponential":
        return exponential(h_m, spec.surface_density_kg_m3, spec.scale_height_m,
                           spec.surface_temperature_K, density_scale, temperature_scale)
    if spec.model == "table":
        t = spec.table
        return tabulated(h_m, t.altitude_m, t.temperature_K, t.pressure_Pa, t.density_kg_m3,
                         density_scale, temperature_scale)
    if spec.model == "us76":
        return us76(h_m, density_scale, temperature_scale)
    raise ValueError(f"atmosphere: unknown model {spec.model!r}")
