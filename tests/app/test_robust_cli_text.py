"""The robust command's requirement lines: the combined verdict first (a worst case that passes
bounds every sample of the box, so the row is met however few the samples), then the worst
case's margin and the samples' probability with its own verdict."""

from app.cli.robust import _verdict_line


def _row(passed_worst: bool, sample_verdict: str, passed: bool) -> dict:
    return {"name": "phase margin", "expression": "min(pm_deg) >= 30 deg", "required": 0.95,
            "probability": 1.0, "interval_95": [0.8389, 1.0], "verdict": sample_verdict,
            "worst_case": {"passed": passed_worst, "margin": 4.5, "unit": "deg"},
            "passed": passed}


def test_a_passing_worst_case_reads_met_with_the_samples_still_undetermined():
    line = _verdict_line(_row(True, "undetermined", True))
    assert line.startswith("requirement phase margin: min(pm_deg) >= 30 deg: met (")
    assert "worst case met, margin 4.5 deg" in line
    assert "samples P = 1.000 [0.839, 1.000] (95 %), undetermined at P >= 0.95" in line


def test_a_failing_worst_case_reads_not_met_and_an_error_says_why():
    assert ": not met (worst case not met" in _verdict_line(_row(False, "met", False))
    err = {"name": "x", "expression": "min(nope) >= 1", "verdict": "error",
           "message": "unknown channel 'nope'"}
    assert _verdict_line(err).endswith("error: unknown channel 'nope'")
