"""Records of the navigation: the truth it is fed and the result it produces.

Sample i is at time t_s[i]; IMU period k spans [t_s[k], t_s[k+1]] (K periods, K + 1 samples).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .rotations import attitude_error_I


@dataclass(frozen=True)
class TruthRecord:
    """True motion of the centre of mass, sampled at IMU period boundaries.

    t_s (K+1,) [s]; r_I, v_I (K+1, 3) [m, m/s] in frame I; q_BI (K+1, 4) body from inertial,
    scalar first; dtheta_B (K, 3) [rad] = integral of omega_B over period k; dv_B (K, 3) [m/s]
    = integral of the specific force f_B (non-gravitational acceleration) over period k;
    omega_B, omegadot_B (K, 3) [rad/s, rad/s^2] at mid-period (for the lever arm; may be None);
    x_cg_m (K+1,) [m] CG station from the nose (None: lever arms are ignored).
    """

    t_s: np.ndarray
    r_I: np.ndarray
    v_I: np.ndarray
    q_BI: np.ndarray
    dtheta_B: np.ndarray
    dv_B: np.ndarray
    omega_B: np.ndarray | None = None
    omegadot_B: np.ndarray | None = None
    x_cg_m: np.ndarray | None = None

    def __post_init__(self) -> None:
        n = len(self.t_s)
        for name in ("r_I", "v_I", "q_BI"):
            if len(getattr(self, name)) != n:
                raise ValueError(f"{name}: must have {n} samples like t_s")
        for name in ("dtheta_B", "dv_B"):
            if len(getattr(self, name)) != n - 1:
                raise ValueError(f"{name}: must have {n - 1} periods (one fewer than t_s)")


# State vector of the error-state filter, built in ekf.py (order, frame, units):
STATE_NAMES = (
    "dr_x_I", "dr_y_I", "dr_z_I",  # position error [m], I
    "dv_x_I", "dv_y_I", "dv_z_I",  # velocity error [m/s], I
    "dpsi_x_I", "dpsi_y_I", "dpsi_z_I",  # attitude error [rad], I
    "dbg_x_B", "dbg_y_B", "dbg_z_B",  # gyro-bias error [rad/s], B
    "dba_x_B", "dba_y_B", "dba_z_B",  # accelerometer-bias error [m/s^2], B
)


@dataclass(frozen=True)
class NavigationResult:
    """Navigated states and errors (navigated minus true) over a truth record.

    t_s (N,) [s]; r_I, v_I (N, 3) and q_BI (N, 4) navigated (CG); dr_I [m], dv_I [m/s] and
    dpsi_I [rad] (N, 3) errors in I (dpsi: C_IB_nav = exp([dpsi x]) C_IB_true); error_state
    (N, 15) the true value of the filter state (``STATE_NAMES``: the IMU point, bias
    estimate minus true bias); covariance (N, 15, 15) or None (no filter); nees (N,) or None.
    """

    t_s: np.ndarray
    r_I: np.ndarray
    v_I: np.ndarray
    q_BI: np.ndarray
    dr_I: np.ndarray
    dv_I: np.ndarray
    dpsi_I: np.ndarray
    error_state: np.ndarray
    covariance: np.ndarray | None
    mode: str
    seed: int | None

    @property
    def nees(self) -> np.ndarray | None:
        """Normalised estimation error squared e^T P^-1 e at each sample (None without filter)."""
        if self.covariance is None:
            return None
        e = self.error_state[..., None]
        return (e.transpose(0, 2, 1) @ np.linalg.solve(self.covariance, e))[:, 0, 0]

    def to_pandas(self):
        """A DataFrame of time, navigated states and errors, units in ``df.attrs['units']``."""
        import pandas as pd

        cols = {"time_s": self.t_s}
        units = {"time_s": "s"}
        for name, arr, unit in (("r", self.r_I, "m"), ("v", self.v_I, "m/s"),
                                ("dr", self.dr_I, "m"), ("dv", self.dv_I, "m/s"),
                                ("dpsi", self.dpsi_I, "rad")):
            for j, ax in enumerate("xyz"):
                cols[f"{name}_{ax}_I"] = arr[:, j]
                units[f"{name}_{ax}_I"] = unit
        for j, c in enumerate("wxyz"):
            cols[f"q_BI_{c}"] = self.q_BI[:, j]
            units[f"q_BI_{c}"] = "1"
        if self.covariance is not None:
            cols["nees"] = self.nees
            units["nees"] = "1"
        df = pd.DataFrame(cols)
        df.attrs["units"] = units
        return df


def navigation_errors(r_I, v_I, q_BI, truth: TruthRecord, index: np.ndarray):
    """(dr_I, dv_I, dpsi_I): navigated minus true at the truth samples ``index``."""
    return (r_I - truth.r_I[index], v_I - truth.v_I[index],
            attitude_error_I(q_BI, truth.q_BI[index]))
