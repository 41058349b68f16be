"""The documentation site builds with ``mkdocs build --strict``: a broken link, a missing page
in the nav, a docstring mkdocstrings cannot render or a schema the reference hook cannot read
fails the build, and so this test (CI runs it; the docs extra is part of the test extra)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]



def require_docs_extra() -> None:
    """Skip without the docs extra on a laptop; fail under CI=true, which installs it."""
    try:
        import material  # noqa: F401
        import mkdocs  # noqa: F401
        import mkdocstrings  # noqa: F401
    except ImportError as err:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"the docs extra is not installed (CI=true): {err}")
        pytest.skip(f"the docs extra is not installed: {err}")


def test_docs_build_strict(tmp_path):
    require_docs_extra()
    site = tmp_path / "site"
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    proc = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site)],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=300,
    )
    log = proc.stdout + proc.stderr
    assert proc.returncode == 0, log
    warnings = [line for line in log.splitlines() if "WARNING" in line]
    assert not warnings, "\n".join(warnings)
    # the generated pages are there and hold what they are generated from
    scenario = (site / "reference" / "scenario" / "index.html").read_text()
    assert "thrust_vac_N" in scenario and "isp_vac_s" in scenario
    assert (site / "reference" / "scenario.schema.json").stat().st_size > 1000
    python = (site / "reference" / "python" / "index.html").read_text()
    assert 'id="engine.spec.load_scenario"' in python
    # nothing is fetched from the internet when the site is read: no web fonts, and the
    # equations' MathJax is the vendored copy
    page = (site / "engine" / "dynamics" / "index.html").read_text()
    assert 'class="arithmatex"' in page
    assert (site / "js" / "mathjax" / "tex-svg-full.js").stat().st_size > 1_000_000
    scripts = re.findall(r'<script[^>]+src="([^"]+)"', page)
    links = re.findall(r'<link[^>]+href="([^"]+)"', page)
    remote = [u for u in scripts + links if re.match(r"(https?:)?//", u)]
    assert not remote, remote


def code_blocks_after(text: str, heading: str) -> list[str]:
    """The fenced code blocks of one section of a Markdown text."""
    section = text.split(f"\n## {heading}\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```[a-z]*\n(.*?)```", section, flags=re.S)


def test_readme_commands_are_what_ci_runs():
    """The README's test command is the one .ci/run runs, character for character, and its
    run command installs the package and starts the embedded service; the README stays a
    user guide (the rest lives in docs/)."""
    readme = (ROOT / "README.md").read_text()
    ci = (ROOT / ".ci" / "run").read_text()
    (tests,) = code_blocks_after(readme, "Run the tests")
    command = tests.strip()
    assert command == 'python3 -m venv .venv && .venv/bin/pip install -q -e ".[test]" && .venv/bin/python -m pytest'
    assert command in ci.splitlines()
    assert '"Run the tests"' in ci  # .ci/run's comment names the README section
    (run,) = code_blocks_after(readme, "Run it")
    assert run.strip() == "python3 -m venv .venv && .venv/bin/pip install -e . && .venv/bin/ascent serve"
    assert len(readme.splitlines()) <= 200
