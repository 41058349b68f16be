"""The linear models of a scenario at its points of interest, as functions of the uncertain
fields: the model family the robust analysis samples and searches.

The reference stays the nominal one. Each point's state is the nominal 6-DoF trajectory's
at the exact time (``states_at``); an uncertain field changes the plant's coefficients there,
not the reference the guidance flies (a linear model describes perturbations about the
reference trajectory, reference 000 section 4.1). A parameter vector theta therefore gives:

1. the scenario with the fields written in (``with_values``: validated as any scenario; fast
   fields inside a box whose corners validate by ``with_box_values``, without a validation
   per vector, since their constraints are each field's own bounds);
2. the reference rebound to it (``rebind``): the same states, the parameter vector p with
   the entries those fields set (``engine.montecarlo.parameters.P_FIELDS``) taken from the new
   scenario (``VehicleModel.nominal_params``);
3. at each point, the steps of ``linearize``: the plant data (``PointBuilder``), the effects
   the point has (``effects_at``), the analytic model (``build_linear_model``) and the
   autopilot (``autopilot_point``).

When every uncertain field is *fast* (``Uncertain.fast``: an entry of p, the actuator or an
autopilot gain), step 3 evaluates the nominal scenario's plant functions with the sample's p,
mapped over every (point, sample) of a phase in one call (``casadi.Function.map``); otherwise
each sample builds its own plant functions (correct, about 60 ms per phase and sample).
The points are those of ``linearize`` (every 5 s and the events over the gimballed burns), or
the given times alone. Coasts (reaction control, Jacobian models) are left out with a note:
the analytic model has no reaction-control torque.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from engine.linearization.autopilot import AutopilotPoint
from engine.linearization.builder import build_linear_model, model_from_parts, plant_parts
from engine.linearization.from_trajectory import (
    PointBuilder,
    autopilot_point,
    effects_at,
    effects_for,
    is_coast,
    poi_requests,
)
from engine.linearization.linear_model import LinearModel
from engine.linearization.point import Actuator
from engine.linearization.trajectory import Trajectory6, fly, states_at
from engine.montecarlo.parameters import p_entries
from engine.spec import Scenario

from .parameters import Uncertain, with_box_values, with_values

Model = tuple[LinearModel, AutopilotPoint]
CACHE = 4096  #: parameter vectors whose scenario and reference a Family keeps
#: the actuator's fields the point reads (``PlantPoint.actuator``), and nothing else does
ACTUATOR = ("gnc.actuator.natural_frequency_rad_s", "gnc.actuator.damping")


def rebind(pts: Trajectory6, scenario: Scenario, paths: Sequence[str],
           idx: list[int] | None = None) -> Trajectory6:
    """``pts`` (the nominal reference) for ``scenario``: the same states; the entries of p
    that ``paths`` set taken from ``scenario`` (module docstring, step 2; ``idx``: their
    indices in p, ``p_index``, if already found)."""
    from engine.vehicle.model import VehicleModel

    vm = VehicleModel(scenario)
    new = np.asarray(vm.nominal_params(), float).ravel()
    idx = p_index(vm, paths) if idx is None else idx
    params = {}
    for i, p in pts.params.items():
        q = np.asarray(p, float).copy()
        shape = q.shape
        q = q.ravel()
        q[idx] = new[idx]
        params[i] = q.reshape(shape)
    return replace(pts, scenario=scenario, params=params)


def p_index(vm, paths: Sequence[str]) -> list[int]:
    """The indices in p of the entries ``paths`` set (``p_entries``)."""
    names = vm.layout.names()
    return [names.index(e) for p in paths for e in (p_entries(p) or ())]


def point_model(scenario: Scenario, builder: PointBuilder, n: int, axes: Sequence[str],
                values: np.ndarray | None = None) -> Model:
    """The analytic model and autopilot at point n of ``builder.traj``, as ``linearize``
    makes them (``values``: the plant function's output, if already evaluated)."""
    pt = builder.point_from(n, values) if values is not None else builder.point(n)
    eff, why = effects_at(effects_for(scenario), pt)
    m = build_linear_model(pt, eff, axes, path=f"points[{n}]")
    m.info["notes"] = why
    m.info["phase"] = scenario.mission.phases[int(builder.traj.phase[n])].name
    return m, autopilot_point(scenario, pt.time_s, pt.dynamic_pressure_pa)


class ValuesBuilder(PointBuilder):
    """A PointBuilder that can take the plant function's values from outside (a mapped call)."""

    def point_from(self, k: int, values: np.ndarray):
        self._given = values
        try:
            return self.point(k)
        finally:
            self._given = None

    def values(self, k: int) -> np.ndarray:
        given = getattr(self, "_given", None)
        return given if given is not None else super().values(k)


@dataclass
class Family:
    """The model family of a scenario (module docstring)."""

    scenario: Scenario
    params: list[Uncertain]
    reference: Trajectory6  #: the nominal states at the points (one sample per point)
    trajectory: Trajectory6  #: the nominal 6-DoF flight
    axes: tuple[str, ...]
    notes: list[str]
    _cache: dict = field(default_factory=dict, repr=False)
    _nominal: PointBuilder | None = field(default=None, repr=False)  #: its plant functions
    _box: bool | None = field(default=None, repr=False)  #: the box's corners validate
    _fast: bool | None = field(default=None, repr=False)
    _p_index: list[int] | None = field(default=None, repr=False)  #: p entries of the fields
    _plants: dict = field(default_factory=dict, repr=False)  #: analytic models by plant key
    _frames: dict = field(default_factory=dict, repr=False)  #: planes by frame key
    _last_ref: tuple | None = field(default=None, repr=False)  #: the vector rebound last, its p
    _has_p: np.ndarray | None = field(default=None, repr=False)  #: the fields with entries of p
    _maps: dict = field(default_factory=dict, repr=False)  #: mapped plant functions by size
    _autopilots: dict = field(default_factory=dict, repr=False)  #: by point, fields and q
    _ap_mask: np.ndarray | None = field(default=None, repr=False)  #: the autopilot's fields
    _last: tuple | None = field(default=None, repr=False)  #: the vector written last, its scenario

    @classmethod
    def of(cls, scenario: Scenario, params: list[Uncertain], times: Sequence[float] | None = None,
           trajectory: Trajectory6 | None = None,
           progress: Callable[[float, str], None] | None = None) -> Family:
        traj = trajectory or fly(scenario, progress=progress)
        requests, notes = poi_requests(traj, times, 5.0, times is None)
        powered = [(t, i) for t, i in requests if not is_coast(scenario, int(i))]
        if len(powered) < len(requests):
            notes.append(f"{len(requests) - len(powered)} point(s) in coasts left out: the "
                         "analytic model has no reaction-control torque")
        if not powered:
            raise ValueError("times: no point of interest in a gimballed burn")
        eff = effects_for(scenario)
        axes = ("pitch", "yaw") if eff.pitch_yaw_coupling else ("pitch",)
        return cls(scenario, params, states_at(traj, powered), traj, axes, notes)

    @property
    def times_s(self) -> np.ndarray:
        return np.asarray(self.reference.time_s, float)

    @property
    def paths(self) -> list[str]:
        return [p.path for p in self.params]

    @property
    def fast(self) -> bool:
        if self._fast is None:
            self._fast = all(p.fast for p in self.params)
        return self._fast

    def scenario_at(self, theta: np.ndarray) -> Scenario:
        return with_values(self.scenario, dict(zip(self.paths, map(float, theta), strict=True)))

    def models(self, thetas: np.ndarray, points: Sequence[int] | None = None) -> list[list[Model]]:
        """models[j][s]: the model of point ``points[j]`` at sample ``thetas[s]``."""
        thetas = np.atleast_2d(np.asarray(thetas, float))
        points = list(range(len(self.times_s))) if points is None else list(points)
        scns, refs = zip(*[self._bound(th) for th in thetas], strict=True)
        if not self.fast:
            out = [[None] * len(scns) for _ in points]
            for s, (scn, ref) in enumerate(zip(scns, refs, strict=True)):
                b = ValuesBuilder(ref)
                for j, n in enumerate(points):
                    out[j][s] = point_model(scn, b, n, self.axes)
            return out
        values = self._values(refs, points)
        plant = self._plant_keys(thetas)
        out = []
        for j, n in enumerate(points):
            row = []
            for s, (scn, ref) in enumerate(zip(scns, refs, strict=True)):
                row.append(self._fast_model(scn, ref, n, values[j][:, s], plant[s],
                                            thetas[s]))
            out.append(row)
        return out

    def _plant_keys(self, thetas: np.ndarray) -> list[bytes]:
        """theta without the autopilot's fields (gains, latency): the plant's own key."""
        return [np.where(self.autopilot_mask, 0.0, th).tobytes() for th in thetas]

    @property
    def autopilot_mask(self) -> np.ndarray:
        """The fields of the autopilot (``gnc.autopilot``: gains, latency)."""
        if self._ap_mask is None:
            self._ap_mask = np.array([p.path.startswith("gnc.autopilot.") for p in self.params])
        return self._ap_mask

    def _fast_model(self, scn: Scenario, ref: Trajectory6, n: int, values: np.ndarray,
                    plant: bytes, theta: np.ndarray) -> Model:
        """``point_model`` on the fast path; the analytic model is the same for vectors that
        differ only in the autopilot's fields (gains, latency: the autopilot reads them, the
        plant does not), so it is made once per plant key (a copy of ``info`` each); the
        autopilot (frozen) once per point, autopilot fields and dynamic pressure, which are
        all it reads besides the nominal scenario."""
        key = (n, plant)
        if key not in self._plants:
            if len(self._plants) >= CACHE:
                self._plants.pop(next(iter(self._plants)))
            self._plants[key] = self._plant_model(scn, ref, n, values, plant)
        m = self._plants[key]
        m = replace(m, info=dict(m.info))
        q = m.info["dynamic_pressure_pa"]
        ak = (n, np.where(self.autopilot_mask, theta, 0.0).tobytes(), m.time_s, q)
        if ak not in self._autopilots:
            if len(self._autopilots) >= CACHE:
                self._autopilots.pop(next(iter(self._autopilots)))
            self._autopilots[ak] = autopilot_point(scn, m.time_s, q)
        return m, self._autopilots[ak]

    def _plant_model(self, scn: Scenario, ref: Trajectory6, n: int, values: np.ndarray,
                     plant: bytes) -> LinearModel:
        """``point_model``'s analytic model; the point's planes (``plant_parts``) made once
        per frame key (the plant key without the actuator's fields: the actuator enters the
        point and the first-order form alone, not the plant functions' values or the
        planes), so a step in the actuator's bandwidth assembles only the first-order form."""
        frame = (n, self._frame_key(plant))
        if frame not in self._frames:
            if len(self._frames) >= CACHE:
                self._frames.pop(next(iter(self._frames)))
            pt = ValuesBuilder(ref).point_from(n, values)
            eff, why = effects_at(effects_for(scn), pt)
            parts = plant_parts(pt, eff, self.axes, path=f"points[{n}]")
            self._frames[frame] = (pt, parts, why)
        pt, parts, why = self._frames[frame]
        act = scn.gnc.actuator
        m = model_from_parts(parts, replace(pt, actuator=Actuator(act.natural_frequency_rad_s,
                                                                  act.damping)))
        m.info["notes"] = why
        m.info["phase"] = scn.mission.phases[int(ref.phase[n])].name
        return m

    def _frame_key(self, plant: bytes) -> bytes:
        mask = np.array([p.path not in ACTUATOR for p in self.params])
        return np.where(mask, np.frombuffer(plant), 0.0).tobytes()

    def _bound(self, theta: np.ndarray) -> tuple[Scenario, Trajectory6]:
        """The scenario of theta and the reference rebound to it, kept for the next points
        (``CACHE`` of them). Fast fields inside the box, once its two corners validate, are
        written without a validation per vector (``with_box_values``)."""
        key = theta.tobytes()
        if key not in self._cache:
            if len(self._cache) >= CACHE:
                self._cache.pop(next(iter(self._cache)))
            scn = self._unvalidated(theta) if self._in_box(theta) else None
            scn = scn if scn is not None else self.scenario_at(theta)
            if self._p_index is None:
                from engine.vehicle.model import VehicleModel

                self._p_index = p_index(VehicleModel(self.scenario), self.paths)
            self._cache[key] = (scn, self._rebound(theta, scn))
        return self._cache[key]

    def _rebound(self, theta: np.ndarray, scn: Scenario) -> Trajectory6:
        """``rebind``; with fast fields alone, a vector that differs from the last one rebound
        only in fields without an entry of p (the actuator, the autopilot's gains and
        latency: the vehicle's nominal p does not read them) takes the last one's p."""
        last = self._last_ref
        if self.fast and last is not None:
            if self._has_p is None:
                self._has_p = np.array([bool(p_entries(p.path)) for p in self.params])
            if not np.any((theta != last[0]) & self._has_p):
                return replace(last[1], scenario=scn)
        ref = rebind(self.reference, scn, self.paths, self._p_index)
        self._last_ref = (theta.copy(), ref)
        return ref

    def _in_box(self, theta: np.ndarray) -> bool:
        lo = np.array([p.low for p in self.params])
        hi = np.array([p.high for p in self.params])
        if not (self.fast and np.all(theta >= lo) and np.all(theta <= hi)):
            return False
        if self._box is None:  # the corners, validated once (ScenarioError: no direct path)
            from engine.spec import ScenarioError

            try:
                self.scenario_at(lo), self.scenario_at(hi)
                self._box = True
            except (ScenarioError, ValueError):
                self._box = False
        return self._box

    def _unvalidated(self, theta: np.ndarray) -> Scenario | None:
        """``with_box_values`` of theta; only the fields that differ from a vector written
        before are written into its scenario, the same values either way. That vector is the
        last one that differed in more than one field from its own: a gradient's steps then
        differ from their base vector in one field each."""
        base, last = self.scenario, self._last
        changed = range(len(self.paths))
        if last is not None:
            base, changed = last[1], np.nonzero(theta != last[0])[0]
        scn = with_box_values(base, {self.paths[i]: float(theta[i]) for i in changed})
        if scn is not None and len(changed) > 1:
            self._last = (theta.copy(), scn)
        return scn

    def _values(self, refs: list[Trajectory6], points: list[int]) -> list[np.ndarray]:
        """The nominal plant functions at every (point, sample): one mapped call per phase."""
        if self._nominal is None:
            self._nominal = ValuesBuilder(self.reference)
        nominal = self._nominal
        out: list[np.ndarray] = [None] * len(points)  # type: ignore[list-item]
        ref = self.reference
        by_phase: dict[int, list[int]] = {}
        for j, n in enumerate(points):
            by_phase.setdefault(int(ref.phase[n]), []).append(j)
        for i, js in by_phase.items():
            nominal.values(points[js[0]])  # makes the phase's function
            f = nominal._functions[i]
            ns = len(refs)
            t = np.repeat([ref.time_s[points[j]] for j in js], ns)
            x = np.repeat(np.stack([ref.x[points[j]] for j in js]), ns, axis=0)
            p = np.tile(np.stack([np.asarray(r.params[i], float).ravel() for r in refs]),
                        (len(js), 1))
            if (i, t.size) not in self._maps:
                self._maps[(i, t.size)] = f.map(t.size)
            res = np.asarray(self._maps[(i, t.size)](t[None, :], x.T, p.T))
            for a, j in enumerate(js):
                out[j] = res[:, a * ns:(a + 1) * ns]
        return out
