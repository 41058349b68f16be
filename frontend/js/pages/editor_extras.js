// The editor's history tab (versions, diff picker, jobs run from this scenario) and Run menu.
import { api } from "../api.js";
import { card, clear, fmtDate, h, notice, table } from "../dom.js";
import { memberNames } from "../members.js";
import { jobRows } from "./jobs.js";
import { openRunDialog } from "./rundialog.js";

// The Run menu: the entries each job type's row of the job-type table offers (GET /jobs/types:
// simulate has two, 3-DoF and 6-DoF); an entry opens the run dialog generated from the type's
// options schema, starting from the entry's preset options.
export function runMenu(ctx, scenario, isDirty, schema) {
  const list = h("div", { class: "menu-list", role: "menu" }, h("span", { class: "muted" }, "loading…"));
  const menu = h("details", { class: "menu", id: "run-menu" },
    h("summary", { class: "button" }, "Run ▾"), list);
  const message = h("span", { class: "bad" });
  const item = (type, info, { key, title, description, preset }) => h("button", {
    type: "button", role: "menuitem", class: "menu-item", dataset: { type: key },
    onclick: () => {
      menu.open = false;
      if (isDirty()) { message.textContent = "Save first: runs use a saved version."; return; }
      message.textContent = "";
      openRunDialog({ ctx, scenario, schema, type, info, preset, title });
    } }, h("strong", {}, title), h("span", { class: "muted small" }, description));
  api("/jobs/types").then((types) => {
    clear(list, Object.entries(types).flatMap(([type, info]) => info.menu.map((m) => item(type, info, m))));
  });
  return h("span", { class: "run" }, menu, message);
}

function versionsTable(scenario, versions, names) {
  const last = versions.length;
  const radio = (name, n, checked) => h("input", { type: "radio", name, value: n, checked,
    "aria-label": `${name === "a" ? "from" : "to"} version ${n}` });
  const rows = versions.slice().reverse().map((v) => [
    h("a", { href: `#/scenarios/${scenario.id}?v=${v.number}` }, `v${v.number}`),
    fmtDate(v.created_at), names[v.created_by] || "–", h("code", {}, v.content_hash.slice(0, 12)),
    radio("a", v.number, v.number === Math.max(1, last - 1)), radio("b", v.number, v.number === last)]);
  return table(["Version", "Saved", "By", "Content hash", "Diff from", "to"], rows, { id: "versions" });
}

export async function historyPanel(panel, ctx, scenario) {
  const [versions, names, jobs] = await Promise.all([
    api(`/scenarios/${scenario.id}/versions`), memberNames(ctx),
    api("/jobs", { query: { scenario: scenario.id, limit: 50 } })]);
  const form = h("form", { class: "toolbar", onsubmit: (e) => {
    e.preventDefault();
    const a = e.target.elements.a.value;
    const b = e.target.elements.b.value;
    ctx.navigate(`/scenarios/${scenario.id}/diff?a=${a}&b=${b}`);
  } }, versionsTable(scenario, versions, names),
  h("button", { type: "submit", id: "diff-versions", disabled: versions.length < 2 }, "Show differences"));
  const selected = new Set();
  const compare = h("button", { type: "button", id: "compare-jobs", disabled: true, onclick: () =>
    ctx.navigate(`/compare?jobs=${[...selected].join(",")}`) }, "Compare selected runs");
  const pick = (job, on) => {
    if (on) selected.add(job.id); else selected.delete(job.id);
    compare.disabled = selected.size < 2;
  };
  clear(panel, card("Versions", form),
    card("Runs of this scenario", jobs.items.length
      ? [jobRows(jobs.items, { pick }), compare] : notice("No runs yet.")));
}
