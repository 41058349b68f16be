// Jobs: the list (pick runs to compare) and one job's live progress over Server-Sent Events.
import { api, eventsUrl } from "../api.js";
import { card, clear, fmtDate, h, notice, table } from "../dom.js";
import { plotly } from "../plots.js";

const ACTIVE = new Set(["queued", "running"]);
// The states of a job whose result is stored: succeeded, or succeeded with an error finding
// of the flight audit (the result exists but is not physical).
export const DONE = new Set(["succeeded", "succeeded_with_findings"]);
const STATE_TEXT = { succeeded_with_findings: "succeeded with findings" };

function pct(progress) { return `${Math.round((progress || 0) * 100)} %`; }

// What the flight audit found, from the message of a job that ended succeeded_with_findings
// ("done; audit errors: impact at 5.1 s, ..."): "impact at 5.1 s, ...".
export function findingsText(job) {
  if (job.state !== "succeeded_with_findings") return "";
  return (job.message || "").replace(/^done; audit errors: /, "");
}

// The state badge; with findings, followed by what the audit found (the outcome in words).
export function stateBadge(state, findings = "") {
  const badge = h("span", { class: `badge state-${state}`, "data-state": state,
    title: state === "succeeded_with_findings"
      ? `The job ended, but the flight audit found an error in its result${findings ? `: ${findings}` : ""}` : null },
  STATE_TEXT[state] || state);
  return findings ? h("span", { class: "state-cell" }, badge, " ", h("span", { class: "findings" }, findings))
    : badge;
}

export function jobRows(items, { pick } = {}) {
  const rows = items.map((j) => [
    pick && DONE.has(j.state) ? h("input", { type: "checkbox", "aria-label": `select job ${j.id}`,
      dataset: { job: j.id }, onchange: (e) => pick(j, e.target.checked) }) : "",
    h("a", { href: `#/jobs/${j.id}` }, `#${j.id}`), j.type, stateBadge(j.state, findingsText(j)), pct(j.progress),
    fmtDate(j.created_at),
    DONE.has(j.state) ? h("a", { href: `#/results/${j.id}` }, "result") : ""]);
  return table(["", "Job", "Type", "State", "Progress", "Submitted", ""], rows, { class: "table jobs" });
}

export async function jobList(root, { query, ctx }) {
  const page = await api("/jobs", { query: { state: query.state, type: query.type, limit: 100 } });
  const selected = new Set();
  const compare = h("button", { type: "button", id: "compare-selected", disabled: true,
    onclick: () => ctx.navigate(`/compare?jobs=${[...selected].join(",")}`) }, "Compare selected");
  const pick = (job, on) => {
    if (on) selected.add(job.id); else selected.delete(job.id);
    compare.disabled = selected.size < 2;
  };
  const filter = h("form", { class: "toolbar", onsubmit: (e) => {
    e.preventDefault();
    const st = e.target.elements.state.value;
    ctx.navigate(st ? `/jobs?state=${st}` : "/jobs");
  } }, h("select", { name: "state", "aria-label": "State", onchange: (e) => e.target.form.requestSubmit() },
    ["", "queued", "running", "succeeded", "succeeded_with_findings", "failed", "cancelled"].map((st) => h("option", { value: st,
      selected: (query.state || "") === st }, STATE_TEXT[st] || st || "any state"))), compare);
  clear(root, h("h1", {}, "Jobs"), filter,
    page.items.length ? jobRows(page.items, { pick }) : notice("No jobs."),
    h("p", { class: "muted" }, `${page.total} job${page.total === 1 ? "" : "s"}`));
}

// The version a job ran, as a link to the scenario editor at that version.
function scenarioLink(place, versionId) {
  if (!place) return `version id ${versionId ?? "?"}`;
  return h("a", { id: "job-scenario", href: `#/scenarios/${place.id}?v=${place.version}` },
    `scenario #${place.id}, version ${place.version}`);
}

// Options in words: {"dof": 6} reads "6-DoF"; the rest as key = value.
export function optionsText(options) {
  const parts = Object.entries(options || {}).map(([k, v]) => (k === "dof" ? `${v}-DoF`
    : `${k} = ${typeof v === "object" ? JSON.stringify(v) : v}`));
  return h("span", { id: "job-options" }, parts.length ? parts.join(", ") : "defaults");
}

function render(view, job, ctx) {
  view.bar.value = job.progress || 0;
  view.pct.textContent = pct(job.progress);
  clear(view.state, stateBadge(job.state, findingsText(job)));
  if (job.message && job.message !== view.lastMessage) {
    view.lastMessage = job.message;
    view.log.append(h("li", {}, h("span", { class: "muted" }, new Date().toLocaleTimeString("en-GB")),
      ` ${job.message}`));
  }
  view.error.textContent = job.error || "";
  view.cancel.hidden = !ctx.canEdit || !ACTIVE.has(job.state) || job.cancel_requested;
  view.cancelNote.hidden = !job.cancel_requested || !ACTIVE.has(job.state);
  if (job.scenario_id) view.place = { id: job.scenario_id, version: job.scenario_version };
  clear(view.details, table(["Submitted", "Started", "Finished", "Attempts", "Scenario version", "Options"],
    [[fmtDate(job.created_at), fmtDate(job.started_at), fmtDate(job.finished_at), job.attempts ?? "–",
      scenarioLink(view.place, job.scenario_version_id), optionsText(job.options)]]));
  // The result is the likely next page: load plotly.js while the user reads this one, or
  // while the job runs (evaluating it takes about a second on a slow machine).
  if (DONE.has(job.state) || ACTIVE.has(job.state)) plotly().catch(() => {});
  clear(view.result, DONE.has(job.state)
    ? h("a", { class: "button primary", id: "open-result", href: `#/results/${job.id}` }, "Open the result")
    : null);
}

export async function jobPage(root, { params, ctx }) {
  const id = Number(params[0]);
  const job = await api(`/jobs/${id}`);
  const view = {
    bar: h("progress", { id: "job-progress", max: 1, value: 0 }),
    pct: h("span", { id: "job-percent", class: "pct" }),
    state: h("span", { id: "job-state" }),
    log: h("ol", { id: "job-messages", class: "log" }),
    error: h("pre", { class: "bad", id: "job-error" }),
    result: h("div", {}),
    cancelNote: h("span", { class: "muted", hidden: true }, "cancel requested…"),
    details: h("div", {}),
  };
  view.cancel = h("button", { type: "button", id: "cancel-job", class: "danger", hidden: true,
    onclick: async () => render(view, await api(`/jobs/${id}/cancel`, { method: "POST" }), ctx) },
  "Cancel");
  clear(root, h("h1", {}, `Job #${id}: ${job.type}`),
    card(null, h("div", { class: "progress-row" }, view.bar, view.pct, view.state, view.cancel,
      view.cancelNote), view.error, view.result),
    card("Messages", view.log),
    card("Details", view.details));
  render(view, job, ctx);
  if (!ACTIVE.has(job.state)) return null;
  const source = new EventSource(eventsUrl(id));
  const onEvent = (e) => render(view, JSON.parse(e.data), ctx);
  source.addEventListener("progress", onEvent);
  source.addEventListener("end", async (e) => {
    source.close();
    try { render(view, await api(`/jobs/${id}`), ctx); } catch { onEvent(e); }
  });
  return () => source.close();
}
