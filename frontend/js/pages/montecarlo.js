// Monte Carlo result view: campaign facts, output statistics and requirement probabilities
// from the merged summary; histograms, scatter matrix, injection ellipses, envelopes and
// tornado charts from /jobs/{id}/montecarlo/figures; re-run of one sample as a simulate job.
import { api, artifactUrl } from "../api.js";
import { card, clear, fmtNumber, h, notice, table } from "../dom.js";
import { drawInOrder, resourceTiming } from "../plots.js";
import { campaignAuditTable } from "./audit.js";

const VERDICT_CLASS = { met: "state-succeeded", "not met": "state-failed" };
const num = (v, digits = 6) => h("span", { class: "num" }, fmtNumber(v, digits));

function statsTable(outputs) {
  const rows = Object.entries(outputs || {}).map(([name, s]) => [name, s.unit || "",
    num(s.n), num(s.mean), num(s.std, 4), num(s.percentiles?.p1), num(s.percentiles?.p50),
    num(s.percentiles?.p99), num(s.min), num(s.max)]);
  return table(["Output", "Unit", "n", "Mean", "σ", "P1", "P50", "P99", "Min", "Max"], rows,
    { id: "mc-stats" });
}

const pct = (v) => (typeof v === "number" ? `${(100 * v).toFixed(2)} %` : "–");

// The requirements of the campaign in full: the expression as written, the required and the
// estimated probability of success, its 95 % (Wilson) interval, the verdict and the worst sample.
function requirementsTable(reqs) {
  const rows = (reqs || []).map((r) => [r.name, h("code", {}, r.expression),
    h("span", { class: "num" }, pct(r.required)), h("span", { class: "num" }, pct(r.probability)),
    h("span", { class: "num nowrap" }, `${pct(r.interval_95?.[0])} – ${pct(r.interval_95?.[1])}`),
    h("span", { class: `badge ${VERDICT_CLASS[r.verdict] || ""}` }, r.verdict ?? "–"),
    r.worst_sample ?? "–",
    r.worst_margin === null || r.worst_margin === undefined ? "–"
      : `${fmtNumber(r.worst_margin, 4)} ${r.unit || ""}`]);
  return table(["Requirement", "Expression", "Required", "P(success)", "95 % interval", "Verdict",
    "Worst sample", "Worst margin"], rows, { id: "mc-requirements" });
}

// The probability of reaching orbit (a campaign with a target orbit): the samples that reached
// it, the estimate, its 95 % interval and the samples with an engine failure.
function orbitTable(orbit) {
  if (!orbit || typeof orbit.probability !== "number") return null;
  const [low, high] = orbit.interval_95 || [];
  return table(["", ""], [
    ["Samples that reached orbit", h("span", { class: "num" }, `${orbit.reached} of ${orbit.n}`)],
    ["P(orbit)", h("span", { class: "num" }, pct(orbit.probability))],
    [`95 % interval (${orbit.interval || ""})`, h("span", { class: "num nowrap" },
      `${pct(low)} – ${pct(high)}`)],
    ["Samples with an engine failure", num(orbit.failures ?? 0)]], { id: "mc-orbit" });
}

export function isCampaign(summary) {
  return Boolean(summary && summary.status_counts && summary.outputs);
}

async function drawCampaignFigures(box, id) {
  const started = performance.now();
  const figures = await api(`/jobs/${id}/montecarlo/figures`);
  box.dataset.fetchMs = String(Math.round(performance.now() - started));
  clear(box, figures.map(({ title }) => h("div", { class: "plot", "aria-label": title })));
  const drawn = await drawInOrder([...box.children], figures.map((f) => f.figure));
  box.dataset.firstViewMs = String(Math.round(Number(box.dataset.fetchMs) + drawn.firstMs));
  box.dataset.firstScreenMs = String(Math.round(Number(box.dataset.fetchMs) + drawn.screenMs));
  box.dataset.firstScreenFigures = String(drawn.screenCount);
  Object.assign(box.dataset, resourceTiming(`/jobs/${id}/montecarlo/figures`));
  box.dataset.renderMs = String(Math.round(performance.now() - started));
  box.dataset.ready = "1";
}

function rerunForm(ctx, id) {
  const input = h("input", { type: "number", min: 0, step: 1, value: 0, id: "rerun-sample",
    "aria-label": "sample index" });
  const message = h("span", { class: "bad" });
  const submit = async (e) => {
    e.preventDefault();
    message.textContent = "";
    try {
      const job = await api(`/jobs/${id}`);
      const o = job.options;
      const rerun = await api("/jobs", { method: "POST", body: { type: "simulate",
        scenario_version: job.scenario_version_id,
        options: { dof: o.dof || 3, sample: Number(input.value), seed: o.seed, samples: o.samples } } });
      ctx.navigate(`/jobs/${rerun.id}`);
    } catch (err) { message.textContent = err.message || String(err); }
  };
  return h("form", { class: "toolbar", id: "rerun-form", onsubmit: submit },
    h("label", {}, "Sample ", input),
    h("button", { type: "submit", id: "rerun-button" }, "Re-run with time histories"), message);
}

export function montecarloView(root, id, result, downloads, ctx) {
  const s = result.summary;
  const report = (result.artifacts || []).find((a) => a.name === "report.html");
  const counts = Object.entries(s.status_counts || {}).map(([k, v]) => `${k}: ${v}`).join(", ");
  const plots = h("div", { id: "mc-plots" }, h("span", { class: "muted" }, "drawing…"));
  drawCampaignFigures(plots, id).catch((err) => clear(plots, notice(err.message || String(err), "error")));
  clear(root,
    h("div", { class: "editor-head" }, h("h1", {}, `Monte Carlo campaign of job #${id}`),
      h("span", { class: "badge" }, s.scenario || ""),
      h("span", { class: "badge" }, `${s.samples} samples · seed ${s.seed}`),
      report ? h("a", { class: "button", href: artifactUrl(report.url), target: "_blank",
        id: "mc-report" }, "Report with histograms") : null,
      h("a", { class: "button", href: `#/jobs/${id}` }, "Job")),
    h("div", { class: "cards", id: "mc-view" },
      card("Campaign", table(["", ""], [["Samples", num(s.samples)], ["Runs", counts],
        ["Sampling", s.sampling || "–"], ["Stop reason", s.stop_reason || "–"],
        ["Compiled", String(s.compiled)]])),
      card("Downloads", downloads(result.artifacts))),
    s.orbit ? card("Probability of reaching orbit", orbitTable(s.orbit)) : null,
    card("Requirement probabilities", requirementsTable(s.requirements)),
    card("Flight audit of the samples", campaignAuditTable(s.audit)),
    ctx && ctx.canEdit ? card("Re-run one sample", rerunForm(ctx, id)) : null,
    card("Campaign plots", plots),
    card("Output statistics", statsTable(s.outputs)),
    h("p", { class: "muted small" }, `Scenario hash ${s.scenario_hash || "–"} · engine ${s.engine_version || "–"}`));
}
