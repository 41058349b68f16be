"""Sampled distributions match their specification; LHS strata; correlations; seeds; paths."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest
from scipy import special, stats

from engine.montecarlo.parameters import P_FIELDS, apply, p_entries, targets
from engine.montecarlo.sampling import Sampler, sample_generator
from engine.spec import ScenarioError, scenario_from_dict
from engine.vehicle.model import VehicleModel

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
N = 2000
SEED = 12345


def base() -> dict:
    data = json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
    data["simulation"] = {"compiled": False}
    return data


def with_dispersions(params, sampling="random", correlations=(), samples=N) -> dict:
    data = base()
    data["dispersions"] = {"samples": samples, "seed": SEED, "sampling": sampling,
                           "parameters": list(params), "correlations": list(correlations)}
    return data


PARAMS = [
    {"name": "normal", "path": "vehicle.elements[0].dry_mass_kg", "mode": "absolute",
     "distribution": {"kind": "normal", "three_sigma": 30.0}},
    {"name": "truncnorm", "path": "vehicle.elements[1].dry_mass_kg", "mode": "delta",
     "distribution": {"kind": "truncated_normal", "sigma": 10.0, "low": -5.0, "high": 20.0}},
    {"name": "uniform", "path": "environment.wind.scale", "mode": "absolute",
     "distribution": {"kind": "uniform", "low": 0.0, "high": 1.0}},
    {"name": "lognormal", "path": "environment.atmosphere.density_scale", "mode": "scale",
     "distribution": {"kind": "lognormal", "sigma_log": 0.1}},
    {"name": "discrete", "path": "mission.launch_azimuth_deg", "mode": "absolute",
     "distribution": {"kind": "discrete", "values": [190.0, 191.0, 192.0],
                      "weights": [1.0, 2.0, 1.0]}},
]


def draws(data: dict) -> np.ndarray:
    scn = scenario_from_dict(data)
    s = Sampler(targets(scn), scn.dispersions, SEED, scn.dispersions.samples)
    return np.array([s.draws(k) for k in range(scn.dispersions.samples)])


def test_marginals_match_their_distributions():
    x = draws(with_dispersions(PARAMS))
    alpha = 0.01
    assert stats.kstest(x[:, 0], "norm", args=(950.0, 10.0)).pvalue > alpha
    a, b = -5.0 / 10.0, 20.0 / 10.0
    assert stats.kstest(x[:, 1], "truncnorm", args=(a, b, 0.0, 10.0)).pvalue > alpha
    assert x[:, 1].min() >= -5.0 and x[:, 1].max() <= 20.0
    assert stats.kstest(x[:, 2], "uniform", args=(0.0, 1.0)).pvalue > alpha
    assert stats.kstest(x[:, 3], "lognorm", args=(0.1, 0.0, 1.0)).pvalue > alpha
    counts = [np.sum(x[:, 4] == v) for v in (190.0, 191.0, 192.0)]
    assert sum(counts) == N
    assert stats.chisquare(counts, [N / 4, N / 2, N / 4]).pvalue > alpha


def test_latin_hypercube_fills_every_stratum_once():
    n = 200
    data = with_dispersions(PARAMS, sampling="lhs", samples=n)
    scn = scenario_from_dict(data)
    s = Sampler(targets(scn), scn.dispersions, SEED, n)
    u = np.array([special.ndtr(s.scores(k)) for k in range(n)])
    for j in range(u.shape[1]):
        assert sorted(np.floor(u[:, j] * n).astype(int)) == list(range(n))
    x = np.array([s.draws(k) for k in range(n)])
    assert stats.kstest(x[:, 2], "uniform", args=(0.0, 1.0)).pvalue > 0.5  # far better than random


def test_correlated_group_reaches_its_target():
    rho = 0.8
    corr = [{"parameters": ["normal", "uniform"], "matrix": [[1.0, rho], [rho, 1.0]]}]
    scn = scenario_from_dict(with_dispersions(PARAMS, correlations=corr))
    s = Sampler(targets(scn), scn.dispersions, SEED, N)
    z = np.array([s.scores(k) for k in range(N)])
    assert np.corrcoef(z[:, 0], z[:, 2])[0, 1] == pytest.approx(rho, abs=0.03)
    x = np.array([s.draws(k) for k in range(N)])
    # Gaussian copula: Spearman rho_s = 6/pi asin(rho/2)
    rho_s = stats.spearmanr(x[:, 0], x[:, 2]).statistic
    assert rho_s == pytest.approx(6 / np.pi * np.arcsin(rho / 2), abs=0.03)
    assert abs(np.corrcoef(z[:, 0], z[:, 1])[0, 1]) < 0.06  # others stay independent
    assert stats.kstest(x[:, 2], "uniform").pvalue > 0.01  # marginals unchanged


def test_sample_k_is_drawn_alone_from_its_own_seed():
    scn = scenario_from_dict(with_dispersions(PARAMS, sampling="lhs", samples=50))
    a = Sampler(targets(scn), scn.dispersions, SEED, 50)
    b = Sampler(targets(scn), scn.dispersions, SEED, 50)
    all_a = [a.values(k) for k in range(50)]
    assert np.array_equal(b.values(37), all_a[37])
    ref = np.random.default_rng(np.random.SeedSequence(SEED, spawn_key=(37,)))
    assert sample_generator(SEED, 37).random() == ref.random()
    with pytest.raises(ValueError, match="sample"):
        a.values(50)


@pytest.mark.parametrize("mutate, path, fragment", [
    (lambda d: d["dispersions"]["parameters"][0].update(path="vehicle.elements[9].dry_mass_kg"),
     "dispersions.parameters[0].path", "has 5 entries, no [9]"),
    (lambda d: d["dispersions"]["parameters"][0].update(path="vehicle.elements[0].mass"),
     "dispersions.parameters[0].path", "no field 'mass'"),
    (lambda d: d["dispersions"]["parameters"][0].update(path="vehicle.elements[0].name"),
     "dispersions.parameters[0].path", "is not a number"),
    (lambda d: d["dispersions"]["parameters"][0].update(path="vehicle.elements[0].engines[0].count"),
     "dispersions.parameters[0].path", "integer; use a discrete"),
    (lambda d: d["dispersions"]["parameters"][0].update(path="vehicle..x"),
     "dispersions.parameters[0].path", "malformed path"),
    (lambda d: d["dispersions"]["parameters"][0]["distribution"].update(sigma=1.0),
     "dispersions.parameters[0].distribution.sigma", "exactly one"),
    (lambda d: d["dispersions"]["correlations"].append(
        {"parameters": ["normal", "nobody"], "matrix": [[1, 0], [0, 1]]}),
     "dispersions.correlations[0].parameters[1]", "no dispersion 'nobody'"),
    (lambda d: d["dispersions"]["correlations"].append(
        {"parameters": ["normal", "uniform", "discrete"],
         "matrix": [[1, 0.9, -0.9], [0.9, 1, 0.9], [-0.9, 0.9, 1]]}),
     "dispersions.correlations[0].matrix", "positive definite"),
])
def test_invalid_dispersions_name_their_field(mutate, path, fragment):
    data = with_dispersions(copy.deepcopy(PARAMS))
    mutate(data)
    with pytest.raises(ScenarioError) as err:
        scenario_from_dict(data)
    assert any(p.path == path and fragment in p.message for p in err.value.problems), \
        err.value.problems


FAST_CASES = [
    ("environment.atmosphere.density_scale", 1.1),
    ("environment.atmosphere.temperature_scale", 1.02),
    ("environment.wind.scale", 0.5),
    ("vehicle.ca_scale", 1.05),
    ("vehicle.cn_scale", 0.95),
    ("mission.launch_site.latitude_deg", -39.0),
    ("mission.launch_site.longitude_deg", 177.0),
    ("mission.launch_site.altitude_m", 10.0),
    ("mission.launch_azimuth_deg", 190.0),
    ("vehicle.elements[1].dry_mass_kg", 250.0),
    ("vehicle.elements[0].engines[0].thrust_vac_N", 25000.0),
    ("vehicle.elements[0].engines[0].isp_vac_s", 321.0),
    ("vehicle.elements[3].engines[0].exit_area_m2", 0.006),
]


@pytest.mark.parametrize("path, value", FAST_CASES)
def test_fast_path_fields_change_exactly_their_p_entries(path, value):
    nominal = scenario_from_dict(base())
    data = with_dispersions([{"path": path, "mode": "absolute",
                              "distribution": {"kind": "uniform", "low": value - 1e-3,
                                               "high": value + 1e-3}}])
    scn = scenario_from_dict(data)
    tgt = targets(scn)
    assert tgt[0].fast
    modified = apply(scn.model_dump(mode="json"), tgt, [value])
    model = VehicleModel(nominal)
    p0, p1 = model.nominal_params(), VehicleModel(modified).nominal_params()
    changed = {model.layout.names()[i] for i in np.nonzero(p0 != p1)[0]}
    assert changed <= set(p_entries(path)) and changed


def test_p_fields_cover_what_nominal_params_reads():
    patterns = " ".join(p for p, _ in P_FIELDS)
    for name in ("density_scale", "temperature_scale", "wind", "ca_scale", "cn_scale",
                 "latitude_deg", "longitude_deg", "altitude_m", "launch_azimuth_deg",
                 "dry_mass_kg", "thrust_vac_N", "isp_vac_s", "exit_area_m2"):
        assert name in patterns
    assert p_entries("vehicle.aerodynamics[0].slope.ca[3]") is None
    assert p_entries("vehicle.elements[0].propellant_mass_kg") is None
