"""What a result page shows, read back from the page and compared with the result's files.

Each value is compared at the precision the page prints it (``fmtNumber`` of
frontend/js/dom.js: a number of significant digits, at most six decimals): the shown text must
be the file's value rounded, never another number.
"""

from __future__ import annotations

import math
import re

KM = 1e-3
ORBIT = (("Perigee altitude", "perigee_alt_m", KM), ("Apogee altitude", "apogee_alt_m", KM),
         ("Semi-major axis", "sma_m", KM), ("Eccentricity", "ecc", 1.0),
         ("Inclination", "inclination_deg", 1.0), ("Altitude", "alt_m", KM),
         ("Inertial speed", "speed_I_m_s", 1.0), ("Mass", "mass_kg", 1.0), ("Time", "time_s", 1.0))
_NUMBER = re.compile(r"[-+]?(\d[\d,]*\.?\d*|\.\d+)(e[-+]?\d+)?", re.IGNORECASE)


def rows(page, selector: str) -> list[list[str]]:
    """The text of each cell of each body row of the table at ``selector``."""
    return page.evaluate("""(sel) => [...document.querySelectorAll(`${sel} tbody tr`)].map(
        (tr) => [...tr.children].map((td) => td.innerText.trim()))""", selector)


def number(text: str) -> tuple[float, int | None]:
    """The first number in ``text`` and its decimals as printed (None in exponent form)."""
    m = _NUMBER.search(text.replace("−", "-"))
    assert m, f"no number in {text!r}"
    digits = m.group(0).replace(",", "")
    if m.group(2):
        return float(digits), None
    return float(digits), len(digits.split(".")[1]) if "." in digits else 0


def same(text: str, value: float | None, digits: int, what: str) -> None:
    """``text`` shows ``value`` to ``digits`` significant digits (or its printed decimals)."""
    if value is None:
        assert text.strip() in ("–", ""), f"{what}: shows {text!r} for no value"
        return
    shown, decimals = number(text)
    place = 10 ** (math.floor(math.log10(abs(value))) - digits + 1) if value else 0.0
    if decimals is not None:
        place = max(place, 10.0 ** -decimals)
    assert abs(shown - value) <= 0.51 * place + 1e-12, f"{what}: shows {text!r}, file {value!r}"


def _table(page, selector: str) -> dict[str, list[str]]:
    return {r[0]: r[1:] for r in rows(page, selector) if r}


def check_orbit(page, flight: dict) -> None:
    inj = flight.get("injection")
    if not inj:
        assert page.locator("#orbit-table").count() == 0
        return
    table = _table(page, "#orbit-table")
    for label, key, scale in ORBIT:
        value = inj.get(key)
        same(table[label][0], None if value is None else value * scale, 6, f"orbit {label}")


def check_peaks(page, flight: dict) -> None:
    table = _table(page, "#peaks")
    q, qa = flight.get("max_q") or {}, flight.get("max_qalpha") or {}
    for label, value in (("Max q", q.get("value_Pa")), ("Max Qα", qa.get("value_Pa_deg"))):
        same(table[label][0], None if value is None else value * KM, 4, label)
    same(table["Max axial load"][0], flight.get("max_axial_load_g"), 4, "max axial load")
    for element, kg in (flight.get("propellant_remaining_kg") or {}).items():
        same(table[f"Propellant left: {element}"][0], round(kg, 3), 4, f"propellant {element}")


def check_events(page, events: list[dict]) -> None:
    shown = rows(page, "#events")
    assert [r[1] for r in shown] == [e["name"] for e in events], shown
    for r, e in zip(shown, events, strict=True):
        same(r[0], e["time_s"], 6, f"event {e['name']}")


def check_verdicts(page, selector: str, verdicts: list[dict]) -> None:
    """Each verdict's name, value, limit, margin and pass/fail as the table shows them."""
    shown = rows(page, selector)
    assert len(shown) == len(verdicts), (shown, verdicts)
    for r, v in zip(shown, verdicts, strict=True):
        assert r[0].splitlines()[0] == v["name"], (r, v)
        for cell, key in ((r[1], "value"), (r[2], "limit"), (r[3], "margin")):
            value = v.get(key)
            if isinstance(value, list):  # a window: its lower end is printed first
                value = value[0]
            same(cell, value, 4, f"{v['name']} {key}")
        word = "error" if v.get("verdict") == "error" else ("pass" if v["passed"] else "fail")
        assert r[4] == word, (r, v)


def check_optimization(page, summary: dict) -> None:
    params = _table(page, "#optimization-parameters")
    assert set(params) == set(summary["parameters"]), params
    for name, value in summary["parameters"].items():
        same(params[name][0], value, 7, f"parameter {name}")
    shown = rows(page, "#optimization-constraints")
    assert [r[0] for r in shown] == [c["name"] for c in summary["constraints"]]
    for r, c in zip(shown, summary["constraints"], strict=True):
        same(r[1], c["value"], 6, f"constraint {c['name']}")


def check_loads(page, summary: dict) -> None:
    facts = _table(page, "#loads-facts")
    same(facts["Peak load indicator"][0], summary["max_indicator"], 6, "peak indicator")
    same(facts["Least margin of safety"][0], summary["min_margin_of_safety"], 6, "least MoS")
    same(facts["Critical station"][0], summary["critical"]["station_m"], 6, "critical station")
    same(facts["Time of the peak"][0], summary["critical"]["time_s"], 6, "time of the peak")
    check_verdicts(page, "#loads-verdicts", summary["verdicts"])


def _below_margins(axis: dict) -> bool:
    low, high = (axis.get("gain_margin_db") or [None, None])[:2]
    pm = axis.get("phase_margin_deg")
    return ((low is not None and low > -6.0) or (high is not None and high < 6.0)
            or (pm is not None and pm < 30.0))


def check_linearization(page, summary: dict) -> None:
    """The facts table and the margins figure: the points of summary.json."""
    points = summary["points"]
    facts = _table(page, "#linearization-facts")
    same(facts["Points"][0], len(points), 6, "points")
    margins = [p["phase_margin_deg"] for p in points if p["phase_margin_deg"] is not None]
    same(facts["Least rigid-body phase margin"][0], min(margins) if margins else None, 6,
         "least phase margin")
    assert facts["Stable (closed loop) at every point"][0] == (
        "yes" if all(p["stable"] for p in points) else "no")
    # stable is not "meets the margin requirement" (6 dB, 30 deg): the points below its lines,
    # from summary.json's own margins
    below = [p["time_s"] for p in points if _below_margins(p["axes"].get("pitch", {}))]
    row = next(v for k, v in facts.items() if k.startswith("Meets the margin requirement"))
    assert row[0].startswith("no: below at t = " if below else "yes"), (row, below)
    if below:
        shown = [float(t.replace(",", "")) for t in
                 row[0].removeprefix("no: below at t = ").removesuffix(" s").split(", ")]
        assert len(shown) == len(below) and all(
            math.isclose(a, b, rel_tol=1e-3) for a, b in zip(shown, below, strict=True)), (
            shown, below)
    drawn = page.evaluate("""() => {
        const d = [...document.querySelectorAll('#plots .plot')].find((e) =>
          (e.getAttribute('aria-label') || '').startsWith('Rigid-body stability margins'));
        return d ? d.data.filter((t) => t.name === 'phase margin (deg)').map((t) => [t.x, t.y]) : [];
    }""")
    assert len(drawn) == 1, drawn
    pitch = [p["axes"].get("pitch", {}).get("phase_margin_deg") for p in points]
    assert drawn[0][0] == [p["time_s"] for p in points]
    assert all((a is None and b is None) or math.isclose(a, b, rel_tol=1e-12)
               for a, b in zip(drawn[0][1], pitch, strict=True)), (drawn[0][1], pitch)


def check_campaign(page, summary: dict) -> None:
    """The statistics and requirement probabilities of the campaign's summary.json."""
    stats = _table(page, "#mc-stats")
    assert set(stats) == set(summary["outputs"]), stats
    for name, s in summary["outputs"].items():
        cells = stats[name]  # unit, n, mean, σ, P1, P50, P99, min, max
        same(cells[1], s["n"], 6, f"{name} n")
        same(cells[2], s["mean"], 6, f"{name} mean")
        same(cells[3], s["std"], 4, f"{name} std")
        for cell, key in zip(cells[4:7], ("p1", "p50", "p99"), strict=True):
            same(cell, (s.get("percentiles") or {}).get(key), 6, f"{name} {key}")
        same(cells[7], s["min"], 6, f"{name} min")
        same(cells[8], s["max"], 6, f"{name} max")
    orbit = summary.get("orbit")
    if orbit:  # the probability of reaching orbit, its samples and its 95 % interval
        facts = {r[0].split(" (")[0]: r[1] for r in rows(page, "#mc-orbit")}
        assert facts["Samples that reached orbit"] == f"{orbit['reached']} of {orbit['n']}"
        same(facts["P(orbit)"], 100 * orbit["probability"], 3, "P(orbit)")
        low, high = facts["95 % interval"].split("–")
        same(low, 100 * orbit["interval_95"][0], 3, "P(orbit) low")
        same(high, 100 * orbit["interval_95"][1], 3, "P(orbit) high")
    else:
        assert page.locator("#mc-orbit").count() == 0
    shown = rows(page, "#mc-requirements")
    assert [r[0] for r in shown] == [r["name"] for r in summary["requirements"]]
    for r, req in zip(shown, summary["requirements"], strict=True):
        assert r[1] == req["expression"], (r, req)
        same(r[3], 100 * req["probability"], 3, f"P({req['name']})")
        assert r[5] == req["verdict"], (r, req)


def check_robust(page, summary: dict, result: dict) -> None:
    """The robust facts and worst cases of the result row, the verdicts of summary.json (the
    worst case's value, limit and margin, the probability over the samples); the header names
    the scenario and the 6-DoF models, and no flight of its own."""
    row = result["summary"]
    facts = _table(page, "#robust-facts")
    same(facts["Points"][0], summary["points"], 6, "points")
    same(facts["Samples per point"][0], summary["samples"], 6, "samples")
    shown = rows(page, "#robust-worst")
    assert len(shown) == len(row["worst"]), (shown, row["worst"])
    for r, w in zip(shown, row["worst"], strict=True):
        same(r[1], w["time_s"], 6, f"worst {w['margin']} time")
        same(r[2], w["value"], 6, f"worst {w['margin']}")
        same(r[3], w["nominal"], 6, f"nominal {w['margin']}")
        assert all(path in r[5] for path in w["parameters"]), (r, w)
    badges = page.evaluate("""() => [...document.querySelectorAll('.editor-head .badge')]
        .map((b) => b.innerText.trim())""")
    assert badges[:2] == [summary["scenario"], "6-DoF"], badges
    from presentation.report_robust import verdict_rows

    # the worst case's value and limit, the probability over the samples beside them
    assert result["verdicts"] == verdict_rows(summary["requirements"]), result["verdicts"]
    check_verdicts(page, "#requirements", result["verdicts"])
    for r, v in zip(rows(page, "#requirements"), result["verdicts"], strict=True):
        same(r[5], 100 * v["probability"], 4, f"P({v['name']})")
        assert r[7].startswith(v["probability_verdict"]), (r, v)
        assert r[8] == ("met" if v["worst_case"]["passed"] else "not met"), (r, v)


def check_header(page, flight: dict) -> None:
    """The scenario's name, the DoF, the status and the scenario hash of the flight."""
    badges = page.evaluate("""() => [...document.querySelectorAll('.editor-head .badge')]
        .map((b) => b.innerText.trim())""")
    assert badges[:3] == [flight["scenario"], f"{flight.get('dof', 3)}-DoF", flight["status"]], badges
    hashes = page.locator("p.muted.small", has_text="Scenario hash").inner_text()
    assert flight["scenario_hash"] in hashes, hashes


def check_shown(page, label: str, summary: dict, result: dict) -> None:
    """Every value the result page of a ``label`` job shows equals its ``summary`` (the
    summary.json file) and ``result`` (the result row: verdicts)."""
    if label == "montecarlo":
        check_campaign(page, summary)
        return
    if label == "robust":
        check_robust(page, summary, result)
        return
    row = result["summary"]
    if label == "linearize":
        check_linearization(page, summary)
        flight = row["trajectory"]  # summary.json is the linearization's own
    else:
        flight = summary.get("trajectory", summary)
    check_header(page, flight)
    check_orbit(page, flight)
    check_peaks(page, flight)
    check_events(page, row.get("events") or [])
    checked = summary.get("requirements", row.get("requirements"))
    assert result["verdicts"] == checked, (result["verdicts"], checked)
    check_verdicts(page, "#requirements", result["verdicts"])
    if label == "optimize":
        check_optimization(page, summary)
    if label == "loads":
        check_loads(page, summary)
