"""Flight software between compiled blocks: navigation and closed-loop guidance (PEG).

Runs in Python at the guidance rate, for the whole batch (DESIGN.md: Python between blocks):
- before a block, PEG (``engine.gnc.peg``) updates the steering law of the samples in a PEG
  phase from the navigated state and writes it into their guidance vector g; a predicted
  cutoff inside the next block ends the phase at that time ("guidance cutoff");
- after a block, the navigator of each sample (``engine.gnc.navigation``) takes the IMU
  increments of every control period of the block (the rotation vector between the period's
  attitudes, and the velocity change less the trapezoidal gravity impulse, in mid-period body
  axes), and its errors (navigated minus true) go into g, where the autopilot senses the
  navigated attitude and the output channels report them.
With ideal navigation and no PEG phase there is nothing to do.
"""

from __future__ import annotations

import logging

import numpy as np

from engine.gnc.autopilot import NAV_ATTITUDE, NAV_POSITION, NAV_VELOCITY
from engine.gnc.navigation.rotations import quat_conj, quat_mul, quat_to_dcm, rotvec_from_quat
from engine.gnc.peg_onboard import PhasePeg, peg_phases
from engine.spec import Scenario
from engine.vehicle.model import VehicleModel

from .phase_loop import BatchState
from .prepare import Prepared6

log = logging.getLogger(__name__)


class Onboard:
    """Guidance and navigation of one batch (state per sample; nothing global)."""

    def __init__(self, scn: Scenario, prep: Prepared6, st: BatchState, seed: int = 0):
        self.scn, self.prep, self.model = scn, prep, VehicleModel(scn)
        self.lay = prep.sizes.lay
        self.peg = peg_phases(scn)
        self._guides: dict[int, PhasePeg] = {}  # the guidance of each PEG phase (peg_onboard)
        self._members: dict[int, np.ndarray] = {}
        self.margins: dict[int, dict[str, np.ndarray]] = {}
        self._g_fn = None
        self.navigators = self._navigators(st, seed)

    @property
    def active(self) -> bool:
        return bool(self.peg) or self.navigators is not None

    # ------------------------------------------------------------------ navigation
    def _navigators(self, st: BatchState, seed: int):
        from engine.gnc.navigation.navigator import create_navigator
        from engine.gnc.navigation.strapdown import NavState

        sensors = self.scn.gnc.sensors
        if sensors.navigation.mode == "ideal":
            return None
        out = []
        for s in range(st.a.shape[1]):
            x = st.a[1:1 + self.lay.size, s]
            true = NavState(x[0:3].copy(), x[3:6].copy(), x[self.lay.q].copy())
            rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(s,)))
            out.append(create_navigator(sensors, true, rng, planet=self.scn.environment.planet,
                                        gravity_model=self.scn.environment.gravity.model))
        return out

    def _gravity(self, r):
        if self._g_fn is None:
            from engine.gnc.navigation.strapdown import gravity_function

            env = self.scn.environment
            self._g_fn = gravity_function(env.planet, env.gravity.model)
        return self._g_fn(r)

    def after_block(self, i: int, samples: np.ndarray, a_start: np.ndarray,
                    a_cols: np.ndarray, periods: np.ndarray, st: BatchState) -> None:
        """Feed each sample's navigator the periods [0, periods[j]) of its block."""
        if self.navigators is None:
            return
        from engine.gnc.navigation.gnss import antenna_truth
        from engine.gnc.navigation.rotations import attitude_error_I

        lay = self.lay
        for j, s in enumerate(samples):
            nav = self.navigators[s]
            prev = a_start[:, j]
            for k in range(int(periods[j])):
                cur = a_cols[:, j, k]
                self._feed(nav, prev, cur, antenna_truth)
                prev = cur
            x = prev[1:1 + lay.size]
            q_true = x[lay.q]
            ins = nav.ins
            st.g[NAV_POSITION, s] = ins.r_I - x[0:3]
            st.g[NAV_VELOCITY, s] = ins.v_I - x[3:6]
            st.g[NAV_ATTITUDE, s] = quat_to_dcm(q_true) @ attitude_error_I(ins.q_BI, q_true)

    def _feed(self, nav, prev, cur, antenna_truth) -> None:
        lay = self.lay
        dt = cur[0] - prev[0]
        if dt <= 0:
            return
        x0, x1 = prev[1:1 + lay.size], cur[1:1 + lay.size]
        q0, q1 = x0[lay.q], x1[lay.q]
        # q_BI: the body turns by C_B1B0; its rotation vector in body axes is the increment
        dtheta = -rotvec_from_quat(quat_mul(q1, quat_conj(q0)))
        g = 0.5 * (self._gravity(x0[0:3]) + self._gravity(x1[0:3]))
        dv_I = x1[3:6] - x0[3:6] - g * dt
        q_mid = q0 + q1
        dv_B = quat_to_dcm(q_mid / np.linalg.norm(q_mid)) @ dv_I
        fix = None
        if nav.gnss_due(cur[0]):
            fix = antenna_truth(x1[0:3], x1[3:6], q1, x1[lay.omega], nav.antenna_lever_B(None))
        nav.update(dtheta, dv_B, dt, fix)

    # ------------------------------------------------------------------ guidance
    def before_block(self, i: int, active: np.ndarray, st: BatchState) -> np.ndarray:
        """Update PEG for the samples in phase i; their cutoff times (inf if none)."""
        cut = np.full(active.size, np.inf)
        pg = self.peg.get(i)
        if pg is None:
            return cut
        members = self._members.setdefault(i, active.copy())
        r, v, t, x, p = self._peg_inputs(members, st)
        if i not in self._guides:
            self._guides[i] = PhasePeg(self.scn, self.model, i, pg)
        dt = self.prep.rates.dt_ctrl * self.prep.rates.per_block(self.scn, i)
        sol = self._guides[i].update(r, v, t, x, p, dt)
        where = {s: j for j, s in enumerate(members)}
        for c, s in enumerate(active):
            j = where[s]
            st.g[0:3, s], st.g[3:6, s] = sol.lambda_I[j], sol.lambda_dot_I[j]
            st.g[6, s], st.g[7, s] = sol.t_ref_s[j], 1.0
            if sol.cutoff[j] and sol.converged[j]:
                cut[c] = sol.t_cutoff_s[j]
        return cut

    def _peg_inputs(self, members: np.ndarray, st: BatchState):
        """Navigated (or true) r, v; time; the 3-DoF states and parameters of the members."""
        x = st.a[1:1 + self.lay.n3, members]
        r, v = x[0:3].T.copy(), x[3:6].T.copy()
        if self.navigators is not None:
            for j, s in enumerate(members):
                r[j], v[j] = self.navigators[s].ins.r_I, self.navigators[s].ins.v_I
        return r, v, st.a[0, members], x, st.p[:, members]
