"""IMU error model: true body increments in, measured (pulse-quantised) increments out.

Per IMU period of length dt, for each triad (gyro: angle increment dtheta_B [rad];
accelerometer: velocity increment dv_B [m/s], the integral of the specific force):

1. lever arm (accelerometers only): the IMU sits at r_B from the centre of mass, so it senses
   f_imu = f_cg + omegadot x r + omega x (omega x r) (rigid body; the slow motion of the CG
   along the body as propellant burns is neglected). The term is added once per period with
   the omega, omegadot the caller gives (mid-period values are best);
2. scale factor and misalignment: y = (I + diag(s)) (I - [mu x]) x, s in ppm * 1e-6, mu the
   small rotation of the triad from the body axes (Titterton & Weston, "Strapdown Inertial
   Navigation Technology", 2nd ed., 2004, sec. 4.3 and 8.4, gyro/accelerometer error models);
3. bias: + b dt, with b = fixed + turn-on draw and an optional random walk between periods;
4. white noise: + sqrt(dt) N * (angle / velocity random walk density);
5. pulse quantisation (reference 001, sec. 5): only whole pulse counts leave the unit; the
   fraction is carried to the next period, so the accumulated output never differs from the
   accumulated input by more than half a pulse (rounding to the nearest count).

Randomness comes only from the numpy Generator given to the constructor.
"""

from __future__ import annotations

import math

import numpy as np

from engine.spec.sensors import Accelerometer, Gyro, Imu

from .rotations import skew


class PulseQuantiser:
    """Whole pulse counts of weight ``pulse`` per call, with the residual carried over.

    ``pulse == 0`` passes the input through. The output of each call is ``counts * pulse``
    (``counts`` integer per axis, nearest to input + carried residual); the new residual is
    what was not output, so |sum(output) - sum(input)| <= pulse / 2 at every call.
    """

    def __init__(self, pulse: float, n: int = 3):
        self.pulse = float(pulse)
        self.residual = np.zeros(n)
        self.counts = np.zeros(n)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        if self.pulse == 0.0:
            return x
        total = x + self.residual
        self.counts = np.rint(total / self.pulse)
        out = self.counts * self.pulse
        self.residual = total - out
        return out


class _Triad:
    """Error model of one sensor triad (gyro or accelerometer)."""

    def __init__(self, fixed_bias, sigma, walk, white, sf_ppm, mis_deg, pulse, rng):
        self.rng = rng
        self.bias = np.asarray(fixed_bias, float) + (
            sigma * rng.standard_normal(3) if sigma > 0 else 0.0
        )
        mis = skew(np.radians(np.asarray(mis_deg, float)))
        self.matrix = (np.eye(3) + np.diag(1e-6 * np.asarray(sf_ppm, float))) @ (np.eye(3) - mis)
        self.ideal_matrix = not np.any(self.matrix != np.eye(3))
        self.walk = float(walk)
        self.white = float(white)
        self.quantiser = PulseQuantiser(pulse)

    def measure(self, x: np.ndarray, dt: float) -> np.ndarray:
        y = x if self.ideal_matrix else self.matrix @ x
        y = y + self.bias * dt
        if self.white > 0.0:
            y = y + (self.white * math.sqrt(dt)) * self.rng.standard_normal(3)
        if self.walk > 0.0:
            self.bias = self.bias + (self.walk * math.sqrt(dt)) * self.rng.standard_normal(3)
        return self.quantiser(y)


def lever_arm_dv_B(omega_B, omegadot_B, r_B, dt: float) -> np.ndarray:
    """Velocity increment [m/s] added by the lever arm r_B [m] over dt [s] (rigid body).

    (omegadot x r + omega x (omega x r)) dt, with omega [rad/s] and omegadot [rad/s^2] in B.
    """
    w = np.asarray(omega_B, float)
    wd = np.zeros(3) if omegadot_B is None else np.asarray(omegadot_B, float)
    return (np.cross(wd, r_B) + np.cross(w, np.cross(w, r_B))) * dt


class ImuModel:
    """The IMU of an ``engine.spec.sensors.Imu``, drawing from ``rng``.

    ``measure`` turns the true increments of one period into the sensor output. The true
    current biases (``gyro_bias_rad_s``, ``accel_bias_m_s2``, body axes) are exposed for
    computing estimation errors.
    """

    def __init__(self, spec: Imu, rng: np.random.Generator):
        self.spec = spec
        g: Gyro = spec.gyro
        a: Accelerometer = spec.accel
        self.gyro = _Triad(g.bias_rad_s, g.bias_sigma_rad_s, g.bias_walk_rad_s_sqrt_s,
                           g.angle_random_walk_rad_sqrt_s, g.scale_factor_ppm,
                           g.misalignment_deg, g.pulse_rad, rng)
        self.accel = _Triad(a.bias_m_s2, a.bias_sigma_m_s2, a.bias_walk_m_s2_sqrt_s,
                            a.velocity_random_walk_m_s_sqrt_s, a.scale_factor_ppm,
                            a.misalignment_deg, a.pulse_m_s, rng)

    @property
    def gyro_bias_rad_s(self) -> np.ndarray:
        return self.gyro.bias

    @property
    def accel_bias_m_s2(self) -> np.ndarray:
        return self.accel.bias

    def measure(self, dtheta_B, dv_B, dt: float, omega_B=None, omegadot_B=None, lever_B=None):
        """(dtheta_B [rad], dv_B [m/s]) measured over one period from the true CG increments.

        ``lever_B`` [m] is the IMU position relative to the CG in body axes (None: at the CG);
        it needs ``omega_B`` [rad/s] (and ``omegadot_B`` [rad/s^2], default zero).
        """
        dv = np.asarray(dv_B, float)
        if lever_B is not None:
            if omega_B is None:
                raise ValueError("omega_B: required with a lever arm")
            dv = dv + lever_arm_dv_B(omega_B, omegadot_B, lever_B, dt)
        return self.gyro.measure(np.asarray(dtheta_B, float), dt), self.accel.measure(dv, dt)
