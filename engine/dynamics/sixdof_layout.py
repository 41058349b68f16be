"""State layout of the 6-DoF model, documented once.

    x = [ x3 (7 + E)       translational state of engine.vehicle.model (r_I, v_I, v_ng, m_prop)
        | q_BI (4)         attitude quaternion, scalar first (engine.dynamics.rotation)
        | omega_B (3, rad/s) body rates
        | delta (3, rad)   TVC deflections: pitch, yaw, roll (differential)
        | delta_dot (3, rad/s)
        | slosh (4 S)      per tank: lambda_1, lambda_2 (m) along the free surface (the body's
                           y, z for the vertical model, nearly so for the inclined one), and
                           their rates (m/s)
        | surface (6 S)    per tank: averaged sensed acceleration a_s at the tank (m/s^2,
                           body), which orients the free surface of the inclined model, and
                           its rate a_s' (m/s^3; the averaging window's second state,
                           engine.dynamics.slosh)
        | bending (4 M)    per mode: eta_pitch, eta_yaw (1), and their rates (1/s) ]

The controller state z (engine.gnc.autopilot) and the guidance command g are separate vectors.
"""

from __future__ import annotations

from dataclasses import dataclass

from engine.vehicle.model import N_KINEMATIC


@dataclass(frozen=True)
class SixDofLayout:
    n_elements: int
    n_slosh: int
    n_modes: int

    @property
    def n3(self) -> int:
        return N_KINEMATIC + self.n_elements

    @property
    def q(self) -> slice:
        return slice(self.n3, self.n3 + 4)

    @property
    def omega(self) -> slice:
        return slice(self.n3 + 4, self.n3 + 7)

    @property
    def delta(self) -> slice:
        return slice(self.n3 + 7, self.n3 + 10)

    @property
    def delta_dot(self) -> slice:
        return slice(self.n3 + 10, self.n3 + 13)

    def slosh(self, s: int) -> slice:
        start = self.n3 + 13 + 4 * s
        return slice(start, start + 4)

    def surface(self, s: int) -> slice:
        start = self.n3 + 13 + 4 * self.n_slosh + 6 * s
        return slice(start, start + 3)

    def surface_rate(self, s: int) -> slice:
        start = self.n3 + 13 + 4 * self.n_slosh + 6 * s + 3
        return slice(start, start + 3)

    def mode(self, j: int) -> slice:
        start = self.n3 + 13 + 10 * self.n_slosh + 4 * j
        return slice(start, start + 4)

    @property
    def size(self) -> int:
        return self.n3 + 13 + 10 * self.n_slosh + 4 * self.n_modes

    def names(self) -> list[str]:
        out = ["r_I_x", "r_I_y", "r_I_z", "v_I_x", "v_I_y", "v_I_z", "v_ng"]
        out += [f"m_prop_{k}" for k in range(self.n_elements)]
        out += ["q_w", "q_x", "q_y", "q_z", "omega_x", "omega_y", "omega_z"]
        out += ["delta_pitch", "delta_yaw", "delta_roll"]
        out += ["delta_dot_pitch", "delta_dot_yaw", "delta_dot_roll"]
        for s in range(self.n_slosh):
            out += [f"slosh{s}_y", f"slosh{s}_z", f"slosh{s}_y_dot", f"slosh{s}_z_dot"]
        for s in range(self.n_slosh):
            out += [f"surface{s}_x", f"surface{s}_y", f"surface{s}_z"]
            out += [f"surface{s}_x_dot", f"surface{s}_y_dot", f"surface{s}_z_dot"]
        for j in range(self.n_modes):
            out += [f"mode{j}_pitch", f"mode{j}_yaw", f"mode{j}_pitch_dot", f"mode{j}_yaw_dot"]
        return out
