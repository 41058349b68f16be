"""The dashboard endpoints: figures of a result, example templates, and the UI's static files."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from app.web import plotly_js
from presentation.figures import dashboard_figures
from presentation.figures.web import FIGURE_CHANNELS, tag_channels, web_figures
from support.jobs import DONE, make_job
from support.scenarios import small
from worker.execute import execute_job


def _series(n: int = 200) -> tuple[dict, dict]:
    t = np.linspace(0.0, 600.0, n)
    names = ["alt_m", "speed_I_m_s", "speed_E_m_s", "downrange_m", "lat_deg", "lon_deg",
             "q_Pa", "qalpha_Pa_deg", "mach", "pitch_deg", "yaw_deg", "alpha_deg",
             "flight_path_angle_deg", "n_axial_g", "n_normal_g", "mass_kg", "thrust_N", "drag_N",
             "perigee_alt_m", "apogee_alt_m", "inc_deg", "sma_m", "heat_flux_W_m2"]
    series = {"time_s": t.tolist()}
    for i, name in enumerate(names):
        series[name] = (1000.0 * (i + 1) + t * (i + 2) + np.sin(t / (i + 3))).tolist()
    return series, {}


def test_figure_channels_cover_every_builder():
    series, units = _series()
    reduced = {k: v for k, v in series.items() if k == "time_s" or k in FIGURE_CHANNELS}
    full = dashboard_figures(series, units, [])
    assert [len(f["data"]) for _, f in dashboard_figures(reduced, units, [])] == \
        [len(f["data"]) for _, f in full]


def test_time_traces_carry_channel_and_scale():
    series, units = _series()
    figures = dict(web_figures(series, units, [{"name": "lift-off", "time_s": 0.0}]))
    altitude = figures["Altitude and velocity"]["data"][0]
    assert altitude["meta"]["channel"] == "alt_m" and altitude["meta"]["scale"] == 1e-3
    pitch = next(tr for tr in figures["Attitude and flight-path angles"]["data"]
                 if tr["name"] == "Pitch")
    assert pitch["meta"] == {"unit": "deg", "channel": "pitch_deg", "scale": 1.0}
    path = figures["Altitude vs downrange"]["data"][0]  # x is downrange, not time: no tag
    assert "channel" not in (path.get("meta") or {})


def test_tag_channels_skips_gaps_and_foreign_traces():
    series = {"time_s": [0.0, 1.0, 2.0], "alt_m": [0.0, None, 2000.0]}
    fig = {"data": [{"x": [0.0, 1.0, 2.0], "y": [0.0, None, 2.0]},
                    {"x": [0.0, 1.0, 2.0], "y": [5.0, 6.0, 7.0]}, {"x": [1.0], "y": [1.0]}]}
    tag_channels(fig, series)
    assert fig["data"][0]["meta"] == {"channel": "alt_m", "scale": 1e-3}
    assert "meta" not in fig["data"][1] and "meta" not in fig["data"][2]


def _simulated_job(engine, settings, team_id: int, job_type: str = "simulate",
                   options: dict | None = None, content: dict | None = None) -> int:
    if content is None:
        content = small()
        content.setdefault("optimization", {})["path"] = {"max_q_Pa": 45000.0}
    job_id = make_job(engine, team_id, content, job_type, options, name="figures")
    assert execute_job(engine, settings, job_id) in DONE
    return job_id


def test_figures_endpoint(client, settings, db_engine, member):
    m = member()
    job_id = _simulated_job(db_engine, settings, m.team_id)
    r = client.get(f"/api/v1/results/{job_id}/figures", headers=m.headers)
    assert r.status_code == 200, r.text
    figures = {f["title"]: f["figure"] for f in r.json()}
    assert len(figures) >= 6
    for fig in figures.values():
        assert all(len(tr["x"]) > 10 for tr in fig["data"] if tr.get("mode") == "lines")
    q = figures["Dynamic pressure and Q\u03b1"]
    assert "limit 45 kPa" in json.dumps(q)  # the scenario's max_q_Pa path limit is drawn
    window = client.get(f"/api/v1/results/{job_id}/figures", params={"t0": 100, "t1": 200},
                        headers=m.headers).json()
    xs = window[0]["figure"]["data"][0]["x"]
    assert 100 <= min(xs) and max(xs) <= 200
    other = member()  # another team sees nothing
    assert client.get(f"/api/v1/results/{job_id}/figures",
                      headers=other.headers).status_code == 404
    too_many = client.get(f"/api/v1/results/{job_id}/figures", params={"n": 10**7},
                          headers=m.headers)
    assert too_many.status_code == 422 and too_many.json()["errors"][0]["path"] == "n"


def test_sixdof_and_loads_results_get_their_own_figures(client, settings, db_engine, member):
    """A 6-DoF result adds its attitude, TVC, slosh and bending figures to the time figures;
    a loads result leads with its envelopes and load indicators (built from its own files)."""
    m = member()
    short = small()
    short["mission"]["max_duration_s"] = 40.0
    six = _simulated_job(db_engine, settings, m.team_id, options={"dof": 6}, content=short)
    titles = [f["title"] for f in client.get(f"/api/v1/results/{six}/figures",
                                             headers=m.headers).json()]
    for title in ("TVC", "Slosh", "Bending", "Body rates and attitude errors"):
        assert title in titles, titles
    loads = _simulated_job(db_engine, settings, m.team_id, job_type="loads", content=small())
    r = client.get(f"/api/v1/results/{loads}/figures", headers=m.headers)
    assert r.status_code == 200, r.text
    titles = [f["title"] for f in r.json()]
    assert any("envelope" in t for t in titles) and "Altitude and velocity" in titles


def test_examples_need_sign_in(client, member):
    assert client.get("/api/v1/examples").status_code == 401
    rows = client.get("/api/v1/examples", headers=member("viewer").headers).json()
    assert "small_launcher_2stage.json" in {r["file"] for r in rows}
    assert all(r["content"]["vehicle"] for r in rows)


def test_ui_is_served_with_plotly_from_the_package(client):
    root = client.get("/", follow_redirects=False)
    assert root.status_code == 307 and root.headers["location"] == "/ui/"
    page = client.get("/ui/")
    assert page.status_code == 200 and '<script type="module" src="js/main.js">' in page.text
    assert "default-src 'self'" in page.headers["content-security-policy"]
    js = client.get("/ui/vendor/plotly.min.js")
    assert js.status_code == 200 and js.headers["content-type"].startswith("text/javascript")
    assert len(js.content) == Path(plotly_js()).stat().st_size
    assert client.get("/ui/js/nothing.js").status_code == 404


def test_figures_are_cached_gzipped_and_revalidated(client, settings, db_engine, member):
    """A result's figures are built once per window: the next request is a cache hit, sent
    gzipped when accepted, and a revalidation with the ETag answers 304."""
    m = member()
    job_id = _simulated_job(db_engine, settings, m.team_id)
    url = f"/api/v1/results/{job_id}/figures"
    first = client.get(url, params={"n": 500}, headers=m.headers)
    assert first.status_code == 200 and first.headers["content-encoding"] == "gzip"
    assert "build;dur=" in first.headers["server-timing"]
    again = client.get(url, params={"n": 500}, headers=m.headers)
    assert again.json() == first.json() and "cache;dur=" in again.headers["server-timing"]
    plain = client.get(url, params={"n": 500}, headers={**m.headers, "Accept-Encoding": "identity"})
    assert "content-encoding" not in plain.headers and plain.json() == first.json()
    etag = first.headers["etag"]
    assert client.get(url, params={"n": 500},
                      headers={**m.headers, "If-None-Match": etag}).status_code == 304
    other = client.get(url, params={"n": 400}, headers=m.headers)  # another window: another tag
    assert other.headers["etag"] != etag
    stranger = member()  # the cache never answers another team
    assert client.get(url, params={"n": 500}, headers={**stranger.headers,
                                                       "If-None-Match": etag}).status_code == 404


def test_plotly_is_sent_gzipped_with_an_etag(client):
    js = client.get("/ui/vendor/plotly.min.js")
    assert js.headers["content-encoding"] == "gzip" and js.headers["etag"]
    assert "max-age" in js.headers["cache-control"]
    again = client.get("/ui/vendor/plotly.min.js", headers={"If-None-Match": js.headers["etag"]})
    assert again.status_code == 304 and not again.content
