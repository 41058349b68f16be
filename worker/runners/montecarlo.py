"""Monte Carlo files: a chunk's part (exact arrays, re-loadable for ``merge``) and the merged
campaign's artifacts (samples.parquet, samples.csv, envelopes, summary.json, report.html)."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from engine import CampaignInfo, CampaignResult
from engine.spec import Scenario
from worker.runners.output import RunOutput

_ARRAYS = ("sample", "inputs", "outputs", "passed", "margins", "grid_s")


def chunk_dir(job_dir: Path, a: int, b: int) -> Path:
    return job_dir / "chunks" / f"{int(a)}-{int(b)}"


def save_part(res: CampaignResult, directory: Path) -> Path:
    """The chunk's own files (``save``) plus part.npz/part.json, which ``load_part`` reads
    back bit for bit (the envelopes' raw curves are not in the parquet files)."""
    directory.mkdir(parents=True, exist_ok=True)
    res.save(directory)
    arrays = {k: np.asarray(getattr(res, k)) for k in _ARRAYS}
    arrays |= {f"env_{i}": np.asarray(e) for i, e in enumerate(res.envelopes)}
    if res.station_indicator is not None:  # a campaign with loads
        arrays |= {"station_m": np.asarray(res.station_m),
                   "station_indicator": np.asarray(res.station_indicator)}
    tmp = directory / "part.tmp.npz"
    with tmp.open("wb") as f:
        np.savez(f, **arrays)
    os.replace(tmp, directory / "part.npz")
    meta = {"info": res.info.as_dict(), "input_names": res.input_names,
            "input_units": res.input_units, "output_names": res.output_names,
            "status": list(res.status), "messages": list(res.messages),
            "envelope_channels": res.envelope_channels, "stop_reason": res.stop_reason,
            "stats": res.stats}
    (directory / "part.json").write_text(json.dumps(meta))
    return directory


def load_part(directory: Path, scenario: Scenario) -> CampaignResult:
    meta = json.loads((directory / "part.json").read_text())
    with np.load(directory / "part.npz", allow_pickle=False) as z:
        arr = {k: z[k] for k in z.files}
    return CampaignResult(
        scenario=scenario, info=CampaignInfo(**meta["info"]), sample=arr["sample"],
        input_names=meta["input_names"], input_units=meta["input_units"], inputs=arr["inputs"],
        output_names=meta["output_names"], outputs=arr["outputs"], status=meta["status"],
        messages=meta["messages"], passed=arr["passed"], margins=arr["margins"],
        grid_s=arr["grid_s"], envelope_channels=meta["envelope_channels"],
        envelopes=[arr[f"env_{i}"] for i in range(len(meta["envelope_channels"]))],
        stop_reason=meta["stop_reason"], stats=meta["stats"], station_m=arr.get("station_m"),
        station_indicator=arr.get("station_indicator"))


def partial_stats(res: CampaignResult) -> dict[str, dict[str, Any]]:
    """Per output over the chunk's completed samples: n, mean and the sum of squared
    deviations (``storage.models.montecarlo.pooled`` combines chunks)."""
    ok = np.array([s == "completed" for s in res.status], dtype=bool)
    out: dict[str, dict[str, Any]] = {}
    for j, name in enumerate(res.output_names):
        x = res.outputs[ok, j] if ok.any() else np.empty(0)
        x = x[np.isfinite(x)]
        mean = float(x.mean()) if x.size else None
        out[name] = {"n": int(x.size), "mean": mean,
                     "m2": float(((x - mean) ** 2).sum()) if x.size else None}
    return out


def write_campaign(res: CampaignResult, out_dir: Path) -> RunOutput:
    """The merged campaign's artifacts and its summary."""
    paths = res.save(out_dir)
    csv = out_dir / "samples.csv"
    res.to_pandas().to_csv(csv, index=False)
    files = [(paths["samples"], "table"), (csv, "table"), (paths["envelopes"], "envelopes"),
             (paths["summary"], "summary"), (paths["campaign"], "campaign"),
             (paths["scenario"], "scenario"), *_report(out_dir, res.scenario)]
    if "loads_envelope" in paths:
        files.append((paths["loads_envelope"], "envelopes"))
    return RunOutput(summary=json.loads(paths["summary"].read_text()), files=files)


def _report(out: Path, scn: Scenario) -> list[tuple[Path, str]]:
    """report.html and the dashboard's figures (the same, built once)."""
    from presentation.campaign_figures import write_campaign_figures, write_report

    outputs = scn.dispersions.report_outputs if scn.dispersions else None
    report, figures = write_report(out, f"{scn.name}: Monte Carlo campaign", outputs)
    return [(report, "report"), (write_campaign_figures(out, figures), "figures")]
