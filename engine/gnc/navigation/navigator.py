"""The on-board navigation: IMU model -> strapdown INS (-> GNSS-aided error-state EKF).

Step-wise use by a simulator, once per IMU period::

    nav = create_navigator(sensors, initial_true_state, rng, planet, gravity_model)
    if nav is None: ...  # mode "ideal": use the true state
    fix = antenna_truth(...) if nav.gnss_due(t_end) else None
    state = nav.update(dtheta_B, dv_B, dt, gnss=fix, omega_B=..., omegadot_B=..., x_cg_m=...)

The INS navigates the IMU point; ``update`` returns the navigated centre of mass (rigid-body
lever arm, with the navigated attitude and the compensated rate dtheta/dt). Stations are
measured from the nose, aft positive, so a point at station s is at x = x_cg - s on body x.
"""

from __future__ import annotations

import numpy as np

from engine.spec.environment import Planet
from engine.spec.sensors import Sensors

from .ekf import DBA, DBG, DPSI, DR, DV, N_STATES, ErrorStateEkf, gnss_jacobian
from .gnss import GnssFix, GnssModel
from .imu import ImuModel
from .rotations import attitude_error_I, quat_conj, quat_from_rotvec, quat_mul
from .strapdown import NavState, Strapdown, cross3, dcm_of, gravity_function

# Floors of the initial standard deviations (keep P0 invertible when an error is off).
_P0_FLOOR = np.array([1e-3] * 3 + [1e-4] * 3 + [1e-7] * 3 + [1e-10] * 3 + [1e-8] * 3)


def _station_lever(station_m: float | None, x_cg_m: float | None) -> np.ndarray | None:
    if station_m is None or x_cg_m is None:
        return None
    return np.array([x_cg_m - station_m, 0.0, 0.0])


class Navigator:
    """IMU + INS (+ EKF) of a ``Sensors`` spec in mode "ins" or "ins_gnss"."""

    def __init__(self, sensors: Sensors, initial: NavState, rng: np.random.Generator,
                 planet: Planet | None = None, gravity_model: str = "j2",
                 omega_B=None, x_cg_m: float | None = None):
        mode = sensors.navigation.mode
        if mode not in ("ins", "ins_gnss"):
            raise ValueError(f"navigation.mode: Navigator needs 'ins' or 'ins_gnss', got {mode!r}")
        planet = planet or Planet()
        self.spec = sensors
        rng_imu, rng_gnss, rng_init = rng.spawn(3)
        self.imu = ImuModel(sensors.imu, rng_imu)
        self.gnss = GnssModel(sensors.gnss, rng_gnss)
        self.x_cg_m = x_cg_m
        self.gnss_period_s = 1.0 / sensors.gnss.rate_hz
        self.time_s = 0.0
        self.next_gnss_s = self.gnss_period_s
        self.bias_gyro_rad_s = np.zeros(3)  # estimates, body axes
        self.bias_accel_m_s2 = np.zeros(3)
        self.omega_nav_B = np.zeros(3) if omega_B is None else np.asarray(omega_B, float)
        self.ins = Strapdown(*self._initial(initial, rng_init), gravity_function(planet, gravity_model))
        self.ekf = self._make_ekf(planet) if mode == "ins_gnss" else None
        # covariance propagation over several periods: summed dt and dv_I, C_IB at the start
        self._cov_n = sensors.navigation.ekf.covariance_periods
        self._cov_count, self._cov_dt, self._cov_dv_I, self._cov_C = 0, 0.0, np.zeros(3), None

    def _initial(self, true: NavState, rng: np.random.Generator):
        """IMU-point state at alignment: the true CG state moved to the IMU, plus draws."""
        nav = self.spec.navigation
        e = rng.standard_normal(9)
        dpsi = np.radians(nav.initial_attitude_sigma_deg) * e[6:]
        q_BI = quat_mul(np.asarray(true.q_BI, float), quat_conj(quat_from_rotvec(dpsi)))
        r, v = np.asarray(true.r_I, float), np.asarray(true.v_I, float)
        lever = _station_lever(self.spec.imu.station_m, self.x_cg_m)
        if lever is not None:
            c = dcm_of(quat_conj(np.asarray(true.q_BI, float)))
            r, v = r + c @ lever, v + c @ cross3(self.omega_nav_B, lever)
        return (r + nav.initial_position_sigma_m * e[:3],
                v + nav.initial_velocity_sigma_m_s * e[3:6], q_BI)

    def _make_ekf(self, planet: Planet) -> ErrorStateEkf:
        nav, g, a = self.spec.navigation, self.spec.imu.gyro, self.spec.imu.accel
        sig = np.concatenate([
            np.full(3, nav.initial_position_sigma_m), np.full(3, nav.initial_velocity_sigma_m_s),
            np.full(3, np.radians(nav.initial_attitude_sigma_deg)),
            np.hypot(g.bias_sigma_rad_s, g.bias_rad_s), np.hypot(a.bias_sigma_m_s2, a.bias_m_s2),
        ])
        k = nav.ekf.process_noise_scale
        return ErrorStateEkf(np.maximum(sig, _P0_FLOOR), k * g.angle_random_walk_rad_sqrt_s**2,
                             k * a.velocity_random_walk_m_s_sqrt_s**2,
                             k * g.bias_walk_rad_s_sqrt_s**2, k * a.bias_walk_m_s2_sqrt_s**2,
                             planet.mu_m3_s2)

    def imu_lever_B(self, x_cg_m: float | None) -> np.ndarray | None:
        """IMU position from the CG [m], body axes (None: IMU at the CG)."""
        return _station_lever(self.spec.imu.station_m, x_cg_m)

    def antenna_lever_B(self, x_cg_m: float | None) -> np.ndarray:
        """Antenna position from the IMU [m], body axes."""
        s_ant, s_imu = self.spec.gnss.antenna_station_m, self.spec.imu.station_m
        if s_ant is None:
            return np.zeros(3)
        s_imu = x_cg_m if s_imu is None else s_imu
        return np.zeros(3) if s_imu is None else np.array([s_imu - s_ant, 0.0, 0.0])

    def gnss_due(self, t_end_s: float) -> bool:
        """Whether a GNSS fix is due at the end of the coming period (mode ins_gnss)."""
        return self.ekf is not None and t_end_s >= self.next_gnss_s - 1e-9

    def update(self, dtheta_B, dv_B, dt: float, gnss: GnssFix | None = None, *,
               omega_B=None, omegadot_B=None, x_cg_m: float | None = None) -> NavState:
        """One IMU period: true CG increments in, navigated CG state at its end out.

        ``gnss`` is the true antenna fix at the end of the period when one is due (ignored
        in mode "ins"); ``omega_B``, ``omegadot_B`` (true, mid-period) and ``x_cg_m`` feed the
        lever arm of an IMU off the CG.
        """
        if x_cg_m is not None:
            self.x_cg_m = x_cg_m
        lever = self.imu_lever_B(self.x_cg_m)
        dth_m, dv_m = self.imu.measure(dtheta_B, dv_B, dt, omega_B, omegadot_B, lever)
        dth = dth_m - self.bias_gyro_rad_s * dt
        dv = dv_m - self.bias_accel_m_s2 * dt
        ins = self.ins
        ins.update(dth, dv, dt)
        self.omega_nav_B = dth / dt
        self.time_s += dt
        if self.ekf is not None:
            self._propagate_covariance(dt, force=gnss is not None)
            if gnss is not None:
                self._gnss_update(gnss)
        return self.state()

    def _propagate_covariance(self, dt: float, force: bool) -> None:
        ins = self.ins
        if self._cov_n == 1:
            self.ekf.propagate(ins.last_C_IB, ins.last_dv_I, ins.r_I, dt)
            return
        if self._cov_count == 0:
            self._cov_C = ins.last_C_IB
        self._cov_count += 1
        self._cov_dt += dt
        self._cov_dv_I = self._cov_dv_I + ins.last_dv_I
        if force or self._cov_count >= self._cov_n:
            self.ekf.propagate(self._cov_C, self._cov_dv_I, ins.r_I, self._cov_dt)
            self._cov_count, self._cov_dt, self._cov_dv_I = 0, 0.0, np.zeros(3)

    def _gnss_update(self, truth: GnssFix) -> None:
        fix = self.gnss.measure(truth)
        spec = self.spec.gnss
        ins = self.ins
        c_ib = ins.C_IB
        lever = self.antenna_lever_B(self.x_cg_m)
        H = gnss_jacobian(c_ib, lever, self.omega_nav_B, spec.use_velocity)
        y = ins.r_I + c_ib @ lever - fix.r_I
        var = [spec.position_sigma_m**2] * 3
        if spec.use_velocity:
            y = np.concatenate([y, ins.v_I + c_ib @ cross3(self.omega_nav_B, lever) - fix.v_I])
            var += [spec.velocity_sigma_m_s**2] * 3
        R = np.diag(var) * self.spec.navigation.ekf.measurement_noise_scale
        dx = self.ekf.update(y, H, R)
        ins.correct(dx[DR], dx[DV], dx[DPSI])
        self.bias_gyro_rad_s = self.bias_gyro_rad_s - dx[DBG]
        self.bias_accel_m_s2 = self.bias_accel_m_s2 - dx[DBA]
        self.next_gnss_s += self.gnss_period_s

    def state(self) -> NavState:
        """Navigated centre of mass (r_I, v_I, q_BI)."""
        ins = self.ins
        lever = self.imu_lever_B(self.x_cg_m)
        if lever is None:
            return ins.state()
        c = ins.C_IB
        return NavState(ins.r_I - c @ lever, ins.v_I - c @ cross3(self.omega_nav_B, lever),
                        ins.q_BI)

    @property
    def covariance(self) -> np.ndarray | None:
        """P (15 x 15) of the error state (``records.STATE_NAMES``), or None in mode "ins".

        With ``ekf.covariance_periods`` > 1, P is current only after a propagation (every
        that many periods, and at each GNSS fix).
        """
        return None if self.ekf is None else self.ekf.P

    def error_state(self, true: NavState, omega_B=None) -> np.ndarray:
        """The true error state (navigated minus true, IMU point; bias estimate minus true)."""
        r, v = np.asarray(true.r_I, float), np.asarray(true.v_I, float)
        lever = self.imu_lever_B(self.x_cg_m)
        if lever is not None:
            c = dcm_of(quat_conj(np.asarray(true.q_BI, float)))
            w = np.zeros(3) if omega_B is None else np.asarray(omega_B, float)
            r, v = r + c @ lever, v + c @ cross3(w, lever)
        e = np.empty(N_STATES)
        e[DR], e[DV] = self.ins.r_I - r, self.ins.v_I - v
        e[DPSI] = attitude_error_I(self.ins.q_BI, np.asarray(true.q_BI, float))
        e[DBG] = self.bias_gyro_rad_s - self.imu.gyro_bias_rad_s
        e[DBA] = self.bias_accel_m_s2 - self.imu.accel_bias_m_s2
        return e


def create_navigator(sensors: Sensors, initial: NavState, rng: np.random.Generator,
                     planet: Planet | None = None, gravity_model: str = "j2",
                     omega_B=None, x_cg_m: float | None = None) -> Navigator | None:
    """A Navigator for modes "ins"/"ins_gnss"; None for "ideal" (use the true state)."""
    if sensors.navigation.mode == "ideal":
        return None
    return Navigator(sensors, initial, rng, planet, gravity_model, omega_B, x_cg_m)
