"""The app's view of the job-type table (``contract.jobtypes``): the names a request may give,
and what ``GET /jobs/types`` serves of each type."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict
from typing import Any, Literal

from contract.jobtypes import JOB_TYPES, JobType

JOB_TYPE_NAMES = tuple(JOB_TYPES)
# The name of a job type, one of the table's (a request naming another is a 422 at its path)
JobTypeName = Literal[JOB_TYPE_NAMES]


def type_schemas(types: Mapping[str, JobType] = JOB_TYPES) -> dict[str, dict[str, Any]]:
    """Each job type's description, the JSON Schema of its options (the run dialog), whether
    it fans out, its dashboard figures, its files and its Run menu entries."""
    return {t.name: {"description": t.description, "options": t.options.model_json_schema(),
                     "fan_out": t.fan_out, "figures": list(t.figures),
                     "artifacts": list(t.artifacts),
                     "menu": [asdict(m) for m in t.menu_entries()]}
            for t in types.values()}


def sample_estimate(scenario: Any) -> int:
    """Upper bound on the output samples a scenario can produce."""
    return int(scenario.mission.max_duration_s / scenario.simulation.output_step_s) + 1
