"""Generator of ``data/us76_upper.csv``: the U.S. Standard Atmosphere 1976 above 86 km.

Above 86 km the standard (U.S. Standard Atmosphere, 1976, NOAA-S/T 76-1562 = NASA-TM-X-74335,
Part 1, sections 1.3.3 to 1.3.6) defines pressure and density through the number densities of
N2, O, O2, Ar, He and H, obtained by integrating upward from 86 km the diffusion equation with
molecular diffusion, eddy diffusion and vertical-flux terms (equations 33 to 39, coefficients of
Tables 6 and 7). That integration is done here once, in numpy/scipy, and its result is shipped
as a table that :mod:`engine.environment.atmosphere` interpolates symbolically.

Formulation (Z geometric altitude, n_i number density of species i):

* N2, O, O2, Ar, He (eq. 33), with F_i integrated from 86 km::

      n_i(Z) = n_i(86 km) * T(86 km) / T(Z) * exp(-F_i(Z)),   dF_i/dZ = f_i(Z)

  N2: f = M g / (R* T) with M = M0 below 100 km and M = M(N2) above (fully mixed, then
  diffusive equilibrium). O, O2, Ar, He below 115 km::

      f_i = g / (R* T) * D_i / (D_i + K) * (M_i + M K / D_i + alpha_i R* (dT/dZ) / g)
            + nu_i / (D_i + K)

  with D_i = a_i (T / 273.15)^b_i / n the molecular-diffusion coefficient (eq. 8), K the eddy
  coefficient (eqs. 7a-7c) and nu_i / (D_i + K) the flux term (eq. 36). As in the standard, the
  n and M in D_i and in the eddy term are those of N2 alone for O and O2, and of N2 + O + O2 for
  Ar and He; below 100 km M is M0. Above 115 km K = 0 and the formula reduces to diffusive
  equilibrium.
* H, from 150 km (eq. 39), with tau(Z) = int_500km^Z g M_H / (R* T) dZ' and T11 = T(500 km)::

      n_H(Z) = (T11 / T)^(1 + alpha_H) exp(-tau(Z))
               * [n_H(500 km) + int_Z^500km phi / D_H (T / T11)^(1 + alpha_H) exp(tau) dZ']

  with the flux phi applied from 150 to 500 km only and D_H built on N2 + O + O2 + Ar + He.

Pressure is p = n k T (eq. 33c) and density rho = sum(n_i M_i) / N_A (eq. 42b), both from all
six species. The integration uses scipy's DOP853 with tight tolerances, restarted at each break
of the temperature, eddy and flux profiles. Run ``python -m engine.environment.us76_upper_table``
to rewrite the CSV.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

log = logging.getLogger(__name__)

CSV_PATH = Path(__file__).resolve().parent / "data" / "us76_upper.csv"
COLUMNS = ("altitude_m", "ln_pressure_Pa", "ln_density_kg_m3", "molecular_weight_kg_kmol")

# Constants of Table 2 (NOAA-S/T 76-1562).
K_BOLTZMANN = 1.380622e-23  # N m / K
N_AVOGADRO = 6.022169e26  # 1 / kmol
R_STAR = 8314.32  # J / (kmol K)
G0 = 9.80665  # m / s^2
R0 = 6356766.0  # m, effective Earth radius
M0 = 28.9644  # kg / kmol, sea-level mean molecular weight

# Species N2, O, O2, Ar, He, H: molecular weight (kg/kmol), thermal-diffusion factor alpha,
# number density at 86 km (H: at 500 km), 1/m^3 (Tables 3, 6 and 9).
SPECIES = ("N2", "O", "O2", "Ar", "He", "H")
M_I = np.array([28.0134, 15.9994, 31.9988, 39.948, 4.0026, 1.00797])
ALPHA = np.array([0.0, 0.0, 0.0, 0.0, -0.40, -0.25])
N_86 = np.array([1.129794e20, 8.6e16, 3.030898e19, 1.3514e18, 7.58173e14])
N_H_500 = 8.0e10
PHI_H = 7.2e11  # 1 / (m^2 s), vertical flux of H

# Molecular-diffusion coefficients a_i (1/(m s)) and b_i for O, O2, Ar, He, H (Table 6).
A_DIFF = np.array([6.986e20, 4.863e20, 4.487e20, 1.700e21, 3.305e21])
B_DIFF = np.array([0.750, 0.750, 0.870, 0.691, 0.500])

# Flux-term coefficients for O, O2, Ar, He (Table 7), converted from km to m.
Q_FLUX = np.array([-5.809644e-4, 1.366212e-4, 9.434079e-5, -2.457369e-4]) * 1e-9
U_FLUX = np.array([56.90311, 86.0, 86.0, 86.0]) * 1e3
W_FLUX = np.array([2.706240e-5, 8.333333e-5, 8.333333e-5, 6.666667e-4]) * 1e-9
Q_O, U_O, W_O = -3.416248e-3 * 1e-9, 97.0e3, 5.008765e-4 * 1e-9

# Kinetic-temperature profile (section 1.2.5) and eddy diffusion (eq. 7).
Z7, Z8, Z9, Z10, Z12 = 86e3, 91e3, 110e3, 120e3, 1000e3
T7, T9, T10, T_INF = 186.8673, 240.0, 360.0, 1000.0
T_C, A_ELL, a_ELL = 263.1905, -76.3232, -19942.9  # K, K, m
L_K9 = 0.012  # K/m
LAMBDA = L_K9 / (T_INF - T10)  # 1/m (0.01875 /km)
K7, Z_EDDY, Z_EDDY_END = 120.0, 95e3, 115e3  # m^2/s, m, m
Z_N2_MIX, Z_H, Z11 = 100e3, 150e3, 500e3

BREAKS = (Z7, Z8, Z_EDDY, U_O, Z_N2_MIX, Z9, Z_EDDY_END, Z10, Z_H, Z11, Z12)


def kinetic_temperature(z):
    """Kinetic temperature T (K) and dT/dZ (K/m) at geometric altitudes z >= 86 km (m)."""
    z = np.asarray(z, dtype=float)
    b = np.clip((z - Z8) / a_ELL, -1.0 + 1e-15, 1.0 - 1e-15)
    root = np.sqrt(1.0 - b * b)
    xi = (z - Z10) * (R0 + Z10) / (R0 + z)
    decay = (T_INF - T10) * np.exp(-LAMBDA * xi)
    conds = [z < Z8, z < Z9, z < Z10]
    t = np.select(conds, [np.full_like(z, T7), T_C + A_ELL * root, T9 + L_K9 * (z - Z9)],
                  T_INF - decay)
    dt = np.select(conds, [np.zeros_like(z), -A_ELL * b / (a_ELL * root),
                           np.full_like(z, L_K9)],
                   LAMBDA * ((R0 + Z10) / (R0 + z)) ** 2 * decay)
    return t, dt


def gravity(z):
    """Acceleration of gravity (m/s^2) at geometric altitude z (m), eq. 17."""
    return G0 * (R0 / (R0 + z)) ** 2


def eddy_diffusion(z):
    """Eddy-diffusion coefficient K (m^2/s) at the altitude z (m, scalar), eqs. 7a-7c."""
    if z < Z_EDDY:
        return K7
    if z >= Z_EDDY_END:
        return 0.0
    return K7 * float(np.exp(1.0 - 4e8 / (4e8 - (z - Z_EDDY) ** 2)))


def flux_term(z):
    """nu_i / (D_i + K) (1/m) for O, O2, Ar, He at the altitude z (m, scalar), eq. 36."""
    d = z - U_FLUX
    out = Q_FLUX * d**2 * np.exp(-W_FLUX * d**3)
    if z < U_O:
        out[0] += Q_O * (U_O - z) ** 2 * np.exp(-W_O * (U_O - z) ** 3)
    return out


def _major_f(z, t, dt, g, n, mixed):
    """Integrands f_i (1/m) of N2, O, O2, Ar, He for the number densities n (5,)."""
    f = np.empty(5)
    f[0] = (M0 if mixed else M_I[0]) * g / (R_STAR * t)
    k = eddy_diffusion(z)
    flux = flux_term(z)
    for j, last in ((1, 1), (2, 1), (3, 3), (4, 3)):  # O, O2 over N2; Ar, He over N2..O2
        n_bg = n[:last].sum()
        m_bg = M0 if mixed else float(n[:last] @ M_I[:last]) / n_bg
        d = A_DIFF[j - 1] * (t / 273.15) ** B_DIFF[j - 1] / n_bg
        core = M_I[j] + m_bg * k / d + ALPHA[j] * R_STAR * dt / g
        f[j] = g / (R_STAR * t) * d / (d + k) * core + flux[j - 1]
    return f


def _rhs(z, y, t11, zc):
    """State y = [F_N2, F_O, F_O2, F_Ar, F_He, sigma, J] (see module docstring).

    The switches at 100, 150 and 500 km are decided on zc, the middle of the current
    integration segment, so that the integrator never sees them.
    """
    t, dt = (float(v) for v in kinetic_temperature(z))
    g = gravity(z)
    n = N_86 * T7 / t * np.exp(-y[:5])
    dy = np.zeros(7)
    dy[:5] = _major_f(z, t, dt, g, n, zc < Z_N2_MIX)
    if zc > Z_H:
        dy[5] = g * M_I[5] / (R_STAR * t)
        if zc < Z11:
            d_h = A_DIFF[4] * (t / 273.15) ** B_DIFF[4] / n.sum()
            dy[6] = PHI_H / d_h * (t / t11) ** (1.0 + ALPHA[5]) * np.exp(y[5])
    return dy


def _integrate(z_out):
    """States y (7, len(z_out)) at the sorted altitudes z_out in [86, 1000] km."""
    from scipy.integrate import solve_ivp

    t11 = float(kinetic_temperature(Z11)[0])
    y0 = np.zeros(7)
    out = np.empty((7, z_out.size))
    for a, b in zip(BREAKS[:-1], BREAKS[1:], strict=True):
        sol = solve_ivp(_rhs, (a, b), y0, method="DOP853", rtol=1e-11, atol=1e-12,
                        dense_output=True, args=(t11, 0.5 * (a + b)))
        if not sol.success:
            raise RuntimeError(f"US76 integration failed on [{a}, {b}] m: {sol.message}")
        sel = (z_out >= a) & (z_out <= b)
        if sel.any():
            out[:, sel] = sol.sol(z_out[sel])
        y0 = sol.y[:, -1]
    return out, t11


def number_densities(z_m):
    """Number densities (6, N) of N2, O, O2, Ar, He, H (1/m^3) at altitudes 86-1000 km (m)."""
    z = np.atleast_1d(np.asarray(z_m, dtype=float))
    if np.any(z < Z7) or np.any(z > Z12):
        raise ValueError("number_densities: altitudes must lie in [86, 1000] km")
    grid, inverse = np.unique(np.append(z, Z11), return_inverse=True)
    y, t11 = _integrate(grid)
    t = kinetic_temperature(grid)[0]
    n = np.empty((6, grid.size))
    n[:5] = N_86[:, None] * T7 / t * np.exp(-y[:5])
    sigma500, j500 = y[5:, np.searchsorted(grid, Z11)]
    n_h = (t11 / t) ** (1.0 + ALPHA[5]) * (
        N_H_500 * np.exp(sigma500 - y[5]) + (j500 - y[6]) * np.exp(-y[5])
    )
    n[5] = np.where(grid >= Z_H, n_h, 0.0)
    return n[:, inverse[:-1]]


def state(z_m):
    """Kinetic temperature (K), pressure (Pa), density (kg/m^3), mean molecular weight."""
    z = np.atleast_1d(np.asarray(z_m, dtype=float))
    n = number_densities(z)
    t = kinetic_temperature(z)[0]
    n_tot = n.sum(axis=0)
    mass = M_I @ n
    return t, n_tot * K_BOLTZMANN * t, mass / N_AVOGADRO, mass / n_tot


# Table spacing: (start, end, step) in m, fine where the scale height changes fastest. Linear
# interpolation of ln p and ln rho on this grid is within 1e-4 (relative) of the integration.
GRID_SEGMENTS = ((Z7, 150e3, 250.0), (150e3, 300e3, 1000.0), (300e3, 500e3, 2000.0),
                 (500e3, Z12, 5000.0))


def default_grid(segments=GRID_SEGMENTS):
    """Table altitudes (m) from 86 km to 1000 km, both included, spaced as in ``segments``."""
    parts = [np.arange(a, b, step) for a, b, step in segments]
    return np.concatenate(parts + [np.array([Z12])])


def generate_table(z_m=None):
    """Rows (N, 4) of altitude (m), ln p (Pa), ln rho (kg/m^3), M (kg/kmol), from 86 km."""
    z = default_grid() if z_m is None else np.asarray(z_m, dtype=float)
    _, p, rho, m = state(z)
    return np.column_stack([z, np.log(p), np.log(rho), m])


def write_table(path=CSV_PATH, z_m=None):
    """Write :func:`generate_table` to ``path`` as CSV with a provenance header."""
    rows = generate_table(z_m)
    header = (
        "U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), 86-1000 km geometric altitude.\n"
        "Generated by engine/environment/us76_upper_table.py (number-density integration).\n"
        + ",".join(COLUMNS)
    )
    np.savetxt(path, rows, delimiter=",", header=header, fmt=["%.1f", "%.12e", "%.12e", "%.9f"])
    log.info("wrote %d rows to %s", rows.shape[0], path)
    return Path(path)


if __name__ == "__main__":
    logging.basicConfig(level=logging.INFO)
    write_table()
