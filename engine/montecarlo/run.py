"""Public entry points: run a campaign (whole, in batches, in chunks, on processes), re-run a
sample alone."""

from __future__ import annotations

import logging
import multiprocessing
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Any

import numpy as np

from engine.requirements.evaluate import evaluate_all, namespace_from_result
from engine.requirements.probability import wilson_interval
from engine.results import SimulationResult
from engine.spec import Scenario
from engine.spec.dispersions import Stopping

from .result import CampaignResult, merge
from .runner import Cancel, Progress, SampleRunner

log = logging.getLogger(__name__)

RangeRunner = Callable[[int, int], Any]


def run_campaign(scenario: Scenario, samples: int | None = None, seed: int | None = None,
                 progress: Progress | None = None, should_cancel: Cancel | None = None,
                 chunk: tuple[int, int] | None = None, *, workers: int = 1,
                 compiled: bool | None = None, dof: int = 3,
                 loads: bool | None = None) -> CampaignResult:
    """Run the Monte Carlo campaign of ``scenario.dispersions`` in 3-DoF or 6-DoF (``dof``).

    ``samples`` and ``seed`` override the section's. ``chunk=(a, b)`` runs samples [a, b) only
    (a service fans chunks out and merges them with ``merge``); otherwise the stopping rule
    applies: every sample, or batches until every requirement's 95 % Wilson interval is
    narrower than ``stopping.width``. ``workers > 1`` runs chunks on that many processes; the
    result is the same as with one. ``compiled`` overrides ``simulation.compiled``. ``loads``
    (default: when the scenario has a ``loads`` section) computes every sample's loads and the
    per-station percentile envelope of its peak load indicator (``engine.montecarlo.loads``).
    """
    runner = SampleRunner(scenario, samples, seed, compiled, dof, loads)
    if chunk is not None:
        return runner.run_range(int(chunk[0]), int(chunk[1]), progress, should_cancel)
    runner.grid  # noqa: B018 -- fixes the grid and builds the simulator once, before fan-out
    runner.info()
    run_range = _range_runner(runner, workers, progress, should_cancel)
    stopping = runner.spec.stopping
    if stopping.rule == "fixed":
        return merge([run_range(0, runner.n_strata)], "fixed")
    parts, reason = run_in_batches(run_range, stopping, runner.n_strata)
    return merge(parts, reason)


def run_in_batches(run_range: RangeRunner, stopping: Stopping, n_max: int) -> tuple[list, str]:
    """Run [0, min_samples), then batches, until every requirement's 95 % Wilson interval is
    narrower than ``stopping.width`` ("wilson") or n_max is reached ("max_samples").

    ``run_range(a, b)`` returns an object whose ``passed`` is a (b - a) x R boolean array.
    """
    parts: list = []
    n = 0
    while n < n_max:
        b = min(n_max, max(stopping.min_samples, 1) if n == 0 else n + stopping.batch)
        parts.append(run_range(n, b))
        n = b
        passed = np.concatenate([np.asarray(p.passed, dtype=bool) for p in parts])
        if passed.shape[1] and all(_width(int(c.sum()), n) < stopping.width for c in passed.T):
            log.info("stopping at %d samples: every interval narrower than %g", n, stopping.width)
            return parts, "wilson"
    return parts, "max_samples"


def _width(successes: int, n: int) -> float:
    low, high = wilson_interval(successes, n)
    return high - low


def split(a: int, b: int, parts: int) -> list[tuple[int, int]]:
    """[a, b) cut into ``parts`` contiguous ranges of nearly equal size (empty ones dropped)."""
    edges = np.linspace(a, b, max(parts, 1) + 1).round().astype(int)
    return [(int(x), int(y)) for x, y in zip(edges, edges[1:], strict=False) if y > x]


def _range_runner(runner: SampleRunner, workers: int, progress: Progress | None,
                  should_cancel: Cancel | None) -> RangeRunner:
    total = runner.n_strata

    def local(a: int, b: int) -> CampaignResult:
        def chunk_progress(f: float, msg: str) -> None:
            if progress is not None:
                progress((a + f * (b - a)) / total, f"sample {a + round(f * (b - a))} of {total}")
        return runner.run_range(a, b, chunk_progress, should_cancel)

    if workers <= 1:
        return local

    def parallel(a: int, b: int) -> CampaignResult:
        return merge(_run_processes(runner, split(a, b, workers), workers, progress,
                                    should_cancel, total))
    return parallel


def _chunk_in_process(scenario_json: str, samples: int, seed: int, compiled: bool | None,
                      a: int, b: int, dof: int = 3, loads: bool | None = None
                      ) -> CampaignResult:
    scn = Scenario.model_validate_json(scenario_json)
    return SampleRunner(scn, samples, seed, compiled, dof, loads).run_range(a, b)


def _forked_chunk(runner: SampleRunner, a: int, b: int, queue) -> None:
    """Body of a forked process: the prepared runner is inherited, not rebuilt."""
    try:
        queue.put((a, runner.run_range(a, b), None))
    except BaseException as err:  # reported to the parent, which re-raises
        queue.put((a, None, f"{type(err).__name__}: {err}"))


def _run_processes(runner: SampleRunner, ranges: list[tuple[int, int]], workers: int,
                   progress: Progress | None, should_cancel: Cancel | None,
                   total: int) -> list[CampaignResult]:
    """Each range on its own process: forked where the platform allows it (the prepared,
    compiled Simulator is inherited), else spawned (each process rebuilds it)."""
    if "fork" not in multiprocessing.get_all_start_methods():
        return _run_spawned(runner, ranges, workers, progress, should_cancel, total)
    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    todo, running, done = list(ranges), {}, []
    try:
        while len(done) < len(ranges):
            while todo and len(running) < workers:
                a, b = todo.pop(0)
                running[a] = ctx.Process(target=_forked_chunk, args=(runner, a, b, queue),
                                         daemon=True)
                running[a].start()
            a, result = _next_result(queue, list(running.values()), should_cancel)
            running.pop(a).join()
            done.append(result)
            if progress is not None:
                n = sum(r.n for r in done)
                progress(n / total, f"{n} of {total} samples done")
    finally:
        for proc in running.values():
            proc.terminate()
    return done


def _next_result(queue, running: list, should_cancel: Cancel | None
                 ) -> tuple[int, CampaignResult]:
    import queue as queue_mod

    while True:
        if should_cancel is not None and should_cancel():
            raise InterruptedError("cancelled")
        try:
            a, result, error = queue.get(timeout=0.5)
        except queue_mod.Empty:
            if any(p.exitcode not in (None, 0) for p in running):
                raise RuntimeError("a campaign worker process died") from None
            continue
        if error is not None:
            raise RuntimeError(f"campaign worker failed: {error}")
        return a, result


def _run_spawned(runner: SampleRunner, ranges: list[tuple[int, int]], workers: int,
                 progress: Progress | None, should_cancel: Cancel | None,
                 total: int) -> list[CampaignResult]:
    blob = runner.scenario.model_dump_json()
    ctx = multiprocessing.get_context("spawn")
    done: list[CampaignResult] = []
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        pending = {pool.submit(_chunk_in_process, blob, runner.n_strata, runner.campaign_seed,
                               runner.compiled, a, b, runner.dof, runner.with_loads)
                   for a, b in ranges}
        while pending:
            finished, pending = wait(pending, timeout=0.5, return_when=FIRST_COMPLETED)
            for f in finished:
                done.append(f.result())
                if progress is not None:
                    n = sum(p.n for p in done)
                    progress(n / total, f"{n} of {total} samples done")
            if should_cancel is not None and should_cancel():
                for f in pending:
                    f.cancel()
                raise InterruptedError("cancelled")
    return done


def rerun_sample(scenario: Scenario, k: int, seed: int | None = None, *,
                 samples: int | None = None, compiled: bool | None = None,
                 dof: int = 3, loads: bool | None = None) -> SimulationResult:
    """Sample k of the campaign of ``scenario`` run alone; its scalars equal the campaign row.

    ``seed``, ``samples`` (the campaign size, which Latin hypercube strata depend on) and
    ``compiled`` must be those of the campaign (campaign.json records them), and so should
    ``loads``. The summary gains ``montecarlo`` (sample, seed, field values), ``requirements``
    (verdicts) and, with loads, ``loads`` (as in the campaign, ``engine.montecarlo.loads``).
    """
    runner = SampleRunner(scenario, samples, seed, compiled, dof, loads)
    values, res, status, message = runner.simulate(int(k))
    if res is None:
        raise ValueError(f"sample {k} did not run ({status}): {message}")
    res.summary["montecarlo"] = {
        "sample": int(k), "seed": runner.campaign_seed, "samples": runner.n_strata,
        "sampling": runner.spec.sampling, "fast_path": runner.fast,
        "values": {t.label: float(v) for t, v in zip(runner.targets, values, strict=True)},
    }
    verdicts = evaluate_all(scenario.requirements, namespace_from_result(res))
    res.summary["requirements"] = [v.as_dict() for v in verdicts]
    return res
