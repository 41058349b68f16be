// Monte Carlo result view: campaign facts, output statistics and requirement probabilities
// from the merged summary; the histograms and envelopes are in the campaign's report.html.
import { artifactUrl } from "../api.js";
import { card, clear, fmtNumber, h, table } from "../dom.js";

const VERDICT_CLASS = { met: "state-succeeded", "not met": "state-failed" };
const num = (v, digits = 6) => h("span", { class: "num" }, fmtNumber(v, digits));

function statsTable(outputs) {
  const rows = Object.entries(outputs || {}).map(([name, s]) => [name, s.unit || "",
    num(s.n), num(s.mean), num(s.std, 4), num(s.percentiles?.p1), num(s.percentiles?.p50),
    num(s.percentiles?.p99), num(s.min), num(s.max)]);
  return table(["Output", "Unit", "n", "Mean", "σ", "P1", "P50", "P99", "Min", "Max"], rows,
    { id: "mc-stats" });
}

function requirementsTable(reqs) {
  const rows = (reqs || []).map((r) => [r.name, h("code", {}, r.expression), num(r.required, 4),
    num(r.probability, 4), `${fmtNumber(r.interval_95?.[0], 4)} – ${fmtNumber(r.interval_95?.[1], 4)}`,
    h("span", { class: `badge ${VERDICT_CLASS[r.verdict] || ""}` }, r.verdict ?? "–"),
    r.worst_sample ?? "–"]);
  return table(["Requirement", "Expression", "Required", "P(success)", "95 % interval", "Verdict",
    "Worst sample"], rows, { id: "mc-requirements" });
}

export function isCampaign(summary) {
  return Boolean(summary && summary.status_counts && summary.outputs);
}

export function montecarloView(root, id, result, downloads) {
  const s = result.summary;
  const report = (result.artifacts || []).find((a) => a.name === "report.html");
  const counts = Object.entries(s.status_counts || {}).map(([k, v]) => `${k}: ${v}`).join(", ");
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
    card("Requirement probabilities", requirementsTable(s.requirements)),
    card("Output statistics", statsTable(s.outputs)),
    h("p", { class: "muted small" }, `Scenario hash ${s.scenario_hash || "–"} · engine ${s.engine_version || "–"}`));
}
