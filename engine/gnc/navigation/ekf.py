"""Error-state extended Kalman filter of the INS, aided by GNSS fixes (closed loop).

State vector (built here; ``records.STATE_NAMES``), each error = navigated minus true:

    x = [dr_I (3) m, dv_I (3) m/s, dpsi_I (3) rad, dbg_B (3) rad/s, dba_B (3) m/s^2]

of the IMU point, with C_IB_nav = (I + [dpsi x]) C_IB_true and db = bias estimate - true bias.
Error dynamics in the inertial frame (Groves, "Principles of GNSS, Inertial, and Multisensor
Integrated Navigation Systems", 2nd ed., 2013, sec. 14.2.1, ECI form, and 14.2.7 closed-loop
correction), discretised to match the strapdown's own steps over one IMU period dt with the
specific-force increment dv_I = C_IB f_B dt:

    dpsi+ = dpsi - C_IB dt dbg + w_psi                      w_psi ~ N(0, ARW^2 dt I)
    dv+   = dv + G dt dr - [dv_I x] dpsi - C_IB dt dba
            - 1/2 [dv_I x] w_psi + w_v                      w_v ~ N(0, VRW^2 dt I)
    dr+   = dr + dt (dv + dv+) / 2                           (the INS's trapezoidal rule)
    db+   = db + w_b                                         (bias random walks)

G = mu / r^3 (3 r_hat r_hat^T - I) is the point-mass gravity gradient (J2 part neglected).
The -1/2 [dv_I x] w_psi term is the rotation compensation acting on the gyro noise.
"""

from __future__ import annotations

import numpy as np

from .rotations import skew

N_STATES = 15
# the parts of the error state x (module docstring), shared with the navigator
DR, DV, DPSI, DBG, DBA = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12), slice(12, 15)


class ErrorStateEkf:
    """Covariance ``P`` (15 x 15) of the error state; the estimate is fed back and reset.

    ``arw2``, ``vrw2``: white-noise densities squared (rad^2/s, m^2/s^3); ``bgw2``, ``baw2``:
    bias random-walk densities squared; ``mu`` [m^3/s^2] for the gravity gradient.
    """

    def __init__(self, p0_sigma: np.ndarray, arw2: float, vrw2: float, bgw2: float,
                 baw2: float, mu: float):
        self.P = np.diag(np.asarray(p0_sigma, float) ** 2)
        self.arw2, self.vrw2, self.bgw2, self.baw2, self.mu = arw2, vrw2, bgw2, baw2, mu
        self._phi = np.eye(N_STATES)
        self._eye3 = np.eye(3)
        self._gn = np.zeros((9, 6))
        self._gn[3:6, 3:6] = np.eye(3)
        self._gn[6:9, 0:3] = np.eye(3)
        self._bias_diag = np.arange(9, 15) * (N_STATES + 1)
        self._bias_q = np.repeat([bgw2, baw2], 3)

    def propagate(self, C_IB: np.ndarray, dv_I: np.ndarray, r_I: np.ndarray, dt: float) -> None:
        """Advance P over one IMU period (attitude C_IB at its start, increment dv_I [m/s])."""
        x, y, z = r_I
        rn2 = x * x + y * y + z * z
        k = self.mu * dt / (rn2 * np.sqrt(rn2))
        gdt = (3.0 * k / rn2) * np.outer(r_I, r_I)  # gravity gradient times dt
        gdt.flat[::4] -= k
        sdv = skew(dv_I)
        cdt = C_IB * dt
        phi = self._phi
        phi[3:6, 0:3] = gdt
        phi[3:6, 6:9] = -sdv
        phi[3:6, 12:15] = -cdt
        phi[6:9, 9:12] = -cdt
        # position row: dr + dt/2 (dv + dv+), with the dv+ row built above
        phi[0:3, 3:15] = (0.5 * dt) * phi[3:6, 3:15]
        phi[0:3, 3:6] += (0.5 * dt) * self._eye3
        phi[0:3, 0:3] = self._eye3 + (0.5 * dt) * gdt
        P = phi @ self.P @ phi.T
        # noise [dr; dv; dpsi] = gn [w_psi; w_v], w_psi ~ N(0, ARW^2 dt), w_v ~ N(0, VRW^2 dt)
        gn = self._gn
        gn[3:6, 0:3] = -0.5 * sdv
        gn[0:3, 0:3] = (-0.25 * dt) * sdv
        gn[0:3, 3:6] = (0.5 * dt) * self._eye3
        P[0:9, 0:9] += (gn * self._wvar(dt)) @ gn.T
        P.flat[self._bias_diag] += self._bias_q * dt
        self.P = P

    def _wvar(self, dt: float) -> np.ndarray:
        return np.repeat([self.arw2 * dt, self.vrw2 * dt], 3)

    def update(self, y: np.ndarray, H: np.ndarray, R: np.ndarray) -> np.ndarray:
        """Measurement update with innovation y = predicted - measured = H x + noise (cov R).

        Returns the estimated error state (to be fed back); P becomes that of the corrected
        solution (Joseph form).
        """
        self.P = 0.5 * (self.P + self.P.T)
        PHt = self.P @ H.T
        S = H @ PHt + R
        K = np.linalg.solve(S, PHt.T).T
        dx = K @ y
        ikh = np.eye(N_STATES) - K @ H
        P = ikh @ self.P @ ikh.T + K @ R @ K.T
        self.P = 0.5 * (P + P.T)
        return dx


def gnss_jacobian(C_IB: np.ndarray, lever_B: np.ndarray, omega_B: np.ndarray,
                  use_velocity: bool) -> np.ndarray:
    """H of the GNSS antenna position (and velocity) fix.

    Antenna at lever_B [m] from the IMU (body): r_ant = r + C l, v_ant = v + C (omega x l).
    Position rows [I, 0, -[(C l) x], 0, 0]; velocity rows [0, I, -[(C (omega x l)) x],
    C [l x], 0] (omega_nav = omega - dbg). Groves (2013) sec. 14.3.1, lever-arm terms.
    """
    n = 6 if use_velocity else 3
    H = np.zeros((n, N_STATES))
    H[0:3, DR] = np.eye(3)
    cl = C_IB @ lever_B
    H[0:3, DPSI] = -skew(cl)
    if use_velocity:
        H[3:6, DV] = np.eye(3)
        H[3:6, DPSI] = -skew(C_IB @ np.cross(omega_B, lever_B))
        H[3:6, DBG] = C_IB @ skew(lever_B)
    return H
