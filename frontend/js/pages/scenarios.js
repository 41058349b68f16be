// Scenario list (search, owner, last modified) and the new-scenario page (from a template).
import { api } from "../api.js";
import { card, clear, fmtDate, h, notice, table } from "../dom.js";
import { memberNames } from "../members.js";
import { openEditor, loadSchema } from "./editor.js";

const PAGE = 50;

export async function scenarioList(root, { query, ctx }) {
  const q = query.q || "";
  const offset = Number(query.offset || 0);
  const [page, names] = await Promise.all([
    api("/scenarios", { query: { q, limit: PAGE, offset } }), memberNames(ctx)]);
  const search = h("form", { class: "toolbar", role: "search", onsubmit: (e) => {
    e.preventDefault();
    const value = e.target.elements.q.value.trim();
    ctx.navigate(value ? `/scenarios?q=${encodeURIComponent(value)}` : "/scenarios");
  } }, h("input", { name: "q", type: "search", placeholder: "Search by name", value: q,
    "aria-label": "Search scenarios" }), h("button", { type: "submit" }, "Search"),
  ctx.canEdit ? h("a", { class: "button primary", href: "#/scenarios/new", id: "new-scenario" },
    "New scenario") : null);
  const rows = page.items.map((s) => [
    h("a", { href: `#/scenarios/${s.id}` }, s.name), `v${s.latest_version}`,
    names[s.created_by] || (s.created_by ? `user ${s.created_by}` : "–"), fmtDate(s.updated_at)]);
  const more = h("div", { class: "pager" },
    offset > 0 ? h("a", { href: `#/scenarios?q=${encodeURIComponent(q)}&offset=${Math.max(0, offset - PAGE)}` }, "← previous") : null,
    h("span", { class: "muted" }, `${page.total} scenario${page.total === 1 ? "" : "s"}`),
    offset + PAGE < page.total ? h("a", { href: `#/scenarios?q=${encodeURIComponent(q)}&offset=${offset + PAGE}` }, "next →") : null);
  clear(root, h("h1", {}, "Scenarios"), search,
    page.items.length ? table(["Name", "Version", "Owner", "Last modified"], rows,
      { id: "scenario-table" }) : notice(q ? `No scenario matches “${q}”.` : "No scenarios yet."),
    more);
}

function templateCard(examples, onPick) {
  const file = h("input", { type: "file", accept: ".json,application/json", id: "import-file",
    onchange: async (e) => {
      const f = e.target.files[0];
      if (!f) return;
      try { onPick(JSON.parse(await f.text())); } catch (err) { alert(`Not JSON: ${err.message}`); }
    } });
  const blank = { schema_version: 1, name: "new scenario", vehicle: { elements: [], configurations: [] },
    mission: { launch_site: {}, phases: [] } };
  return card("Start from",
    h("ul", { class: "templates" },
      examples.map((ex) => h("li", {}, h("button", { class: "template", dataset: { file: ex.file },
        onclick: () => onPick(structuredClone(ex.content)) }, h("strong", {}, ex.name),
      h("span", { class: "muted small" }, `${ex.file} — ${ex.description.slice(0, 160)}…`)))),
      h("li", {}, h("button", { class: "template", onclick: () => onPick(blank) },
        h("strong", {}, "Blank scenario"), h("span", { class: "muted small" }, "an empty vehicle and mission")))),
    h("label", { class: "import" }, "…or import a scenario JSON file ", file));
}

// A name no live scenario of the team has: ``base``, else "base (2)", "base (3)", ...
// (names are unique per team: a template started twice gets the next free one).
export async function freeName(base) {
  const page = await api("/scenarios", { query: { q: base, limit: 200 } });
  const taken = new Set(page.items.map((s) => s.name));
  let name = base;
  for (let n = 2; taken.has(name); n++) name = `${base} (${n})`;
  return name;
}

export async function newScenario(root, { ctx }) {
  if (!ctx.canEdit) { clear(root, notice("Viewers cannot create scenarios.", "error")); return; }
  const [examples, schema] = await Promise.all([api("/examples"), loadSchema(ctx)]);
  clear(root, h("h1", {}, "New scenario"), templateCard(examples, async (content) => {
    const name = await freeName(String(content.name || "new scenario").slice(0, 190));
    openEditor(root, ctx, { scenario: null, content, schema, name });
  }));
}
