// Scenario editor: schema form with sections, raw-JSON tab, validation errors at their fields,
// save (a new immutable version), history, diff and the Run menu.
import { api, ApiError } from "../api.js";
import { clear, h, notice } from "../dom.js";
import { buildForm } from "../schemaform.js";
import { flash } from "../members.js";
import { historyPanel, runMenu } from "./editor_extras.js";

const SECTIONS = {
  general: ["schema_version", "name", "description"],
  environment: ["environment"],
  vehicle: ["vehicle"],
  mission: ["mission"],
  simulation: ["simulation"],
  optimization: ["optimization"],
  dispersions: ["dispersions"],
  requirements: ["requirements"],
  loads: ["loads"],
  gnc: ["gnc"],
};

export function loadSchema(ctx) {
  ctx.schemaPromise = ctx.schemaPromise || api("/schema");
  return ctx.schemaPromise;
}

export async function editorPage(root, { params, query, ctx }) {
  const id = Number(params[0]);
  const [scenario, schema] = await Promise.all([
    api(`/scenarios/${id}`, { query: { version: query.v } }), loadSchema(ctx)]);
  return openEditor(root, ctx, { scenario, content: scenario.content, schema, tab: query.tab });
}

function tabBar(names, onSelect) {
  const buttons = names.map(([key, label]) => h("button", { type: "button", role: "tab",
    class: "tab", id: `tab-${key}`, dataset: { tab: key }, onclick: () => onSelect(key) }, label));
  return { el: h("div", { class: "tabs", role: "tablist" }, buttons),
    select: (key) => buttons.forEach((b) => b.classList.toggle("active", b.dataset.tab === key)) };
}

function errorSummary(box, placed, goTo) {
  if (!placed.length) { clear(box); return; }
  clear(box, h("div", { class: "notice notice-error", role: "alert" },
    h("strong", {}, `${placed.length} problem${placed.length > 1 ? "s" : ""}:`),
    h("ul", {}, placed.map((e) => h("li", {}, h("a", { href: "#", onclick: (ev) => {
      ev.preventDefault(); goTo(e);
    } }, h("code", {}, e.path || "(scenario)")), `: ${e.message}`)))));
}

// The raw-JSON tab: a textarea with a live syntax check.
function rawPanel(readOnly) {
  const text = h("textarea", { id: "raw-json", class: "mono raw", spellcheck: "false",
    readonly: readOnly, oninput: () => check() });
  const status = h("div", { class: "status-line", id: "raw-status" });
  const errors = h("div", { id: "raw-errors" });
  const check = () => {
    try {
      JSON.parse(text.value);
      status.textContent = "JSON syntax OK";
      status.className = "status-line ok";
      return true;
    } catch (err) {
      status.textContent = `JSON syntax error: ${err.message}`;
      status.className = "status-line bad";
      return false;
    }
  };
  return { text, errors, check, el: h("div", { class: "panel" }, text, status, errors) };
}

class Editor {
  constructor(ctx, { scenario, content, schema }) {
    this.ctx = ctx;
    this.scenario = scenario;
    this.model = structuredClone(content);
    this.schema = schema;
    this.saved = JSON.stringify(content);
    this.tab = "form";
    this.readOnly = !ctx.canEdit;
    this.dirtyBadge = h("span", { class: "badge warn", hidden: true }, "unsaved changes");
    this.form = buildForm(schema, this.model, { readOnly: this.readOnly,
      onChange: () => this.onChange() }, SECTIONS);
    this.status = h("div", { class: "status-line", id: "save-status" });
    this.summary = h("div", { id: "error-summary" });
    this.sectionTabs = tabBar(Object.keys(SECTIONS).map((k) => [`section-${k}`, k]),
      (key) => this.showSection(key.replace("section-", "")));
    this.raw = rawPanel(this.readOnly);
    this.panels = { form: h("div", { class: "panel" }, this.sectionTabs.el, this.form.element),
      json: this.raw.el, history: h("div", { class: "panel" }) };
    const tabs = [["form", "Form"], ["json", "JSON"], ...(scenario ? [["history", "History"]] : [])];
    this.mainTabs = tabBar(tabs, (key) => this.showTab(key));
  }

  onChange() { this.dirtyBadge.hidden = JSON.stringify(this.model) === this.saved; }

  showSection(name) {
    this.sectionTabs.select(`section-${name}`);
    this.form.showSection(name);
  }

  syncFromRaw() {
    if (this.tab !== "json" || this.readOnly) return true;
    if (!this.raw.check()) return false;
    this.model = JSON.parse(this.raw.text.value);
    this.form.model = this.model;
    this.form.rebuild();
    this.onChange();
    return true;
  }

  showTab(key) {
    if (key !== "json" && !this.syncFromRaw()) return;
    if (key === "json") { this.raw.text.value = JSON.stringify(this.model, null, 2); this.raw.check(); }
    if (key === "history" && !this.panels.history.dataset.loaded) {
      this.panels.history.dataset.loaded = "1";
      historyPanel(this.panels.history, this.ctx, this.scenario);
    }
    this.tab = key;
    this.mainTabs.select(key);
    Object.entries(this.panels).forEach(([k, p]) => { p.hidden = k !== key; });
  }

  goTo(err) {
    if (!err.placed) return;
    this.showTab("form");
    this.showSection(err.section);
    err.placed.scrollIntoView({ block: "center" });
    err.placed.querySelector("input, select, textarea")?.focus();
  }

  showErrors(errors) {
    const placed = this.form.showErrors(errors);
    const counts = {};
    placed.forEach((e) => { if (e.section) counts[e.section] = (counts[e.section] || 0) + 1; });
    for (const b of this.sectionTabs.el.querySelectorAll(".tab")) {
      b.dataset.errors = counts[b.dataset.tab.replace("section-", "")] || "";
    }
    errorSummary(this.summary, placed, (e) => this.goTo(e));
    clear(this.raw.errors, errors.length ? h("ul", { class: "errors" }, errors.map((e) =>
      h("li", {}, h("code", {}, e.path || "(scenario)"), `: ${e.message}`))) : null);
    if (placed.length && this.tab === "form" && placed[0].section) this.showSection(placed[0].section);
  }

  async validate() {
    if (!this.syncFromRaw()) return;
    const res = await api("/scenarios/validate", { method: "POST", body: this.model });
    this.showErrors(res.errors || []);
    clear(this.status, res.valid
      ? h("span", { class: "ok" }, `Valid (content hash ${res.content_hash.slice(0, 12)}…)`)
      : h("span", { class: "bad" }, "Not valid"));
  }

  async save() {
    this.flashed?.remove();  // the last save's "Saved version n." no longer describes the page
    this.flashed = null;
    clear(this.status);
    this.nameError("");
    if (!this.syncFromRaw()) return;
    const body = { name: this.nameInput.value.trim() || undefined, content: this.model };
    try {
      const out = this.scenario
        ? await api(`/scenarios/${this.scenario.id}`, { method: "PUT", body })
        : await api("/scenarios", { method: "POST", body });
      flash(`Saved version ${out.version.number}.`);
      this.ctx.navigate(`/scenarios/${out.id}`);
    } catch (err) {
      if (!(err instanceof ApiError)) throw err;
      if (err.status === 409) this.nameError(err.message);  // the name is taken: at the name
      else this.showErrors(err.errors);
      clear(this.status, h("span", { class: "bad" }, `Not saved: ${err.message}`));
    }
  }

  nameError(message) {
    this.nameBox.classList.toggle("has-error", Boolean(message));
    this.nameBox.querySelector(".field-error").textContent = message || "";
    if (message) this.nameInput.focus();
  }

  header(content, name) {
    const { scenario, readOnly } = this;
    this.nameInput = h("input", { id: "scenario-name", class: "title-input", disabled: readOnly,
      value: scenario ? scenario.name : (name || content.name || ""), "aria-label": "Scenario name",
      oninput: () => this.nameError("") });
    this.nameBox = h("span", { class: "name-field", dataset: { path: "scenario-name" } }, this.nameInput,
      h("div", { class: "field-error", role: "alert", id: "name-error" }));
    const head = h("div", { class: "editor-head" }, this.nameBox,
      h("span", { class: "badge", id: scenario ? "version-badge" : null },
        scenario ? `version ${scenario.version.number}` : "new"),
      readOnly ? h("span", { class: "badge" }, "read only") : null);
    const tools = h("div", { class: "toolbar" },
      h("button", { type: "button", id: "validate", onclick: () => this.validate() }, "Validate"),
      readOnly ? null : h("button", { type: "button", class: "primary", id: "save",
        onclick: () => this.save() }, scenario ? "Save version" : "Create scenario"),
      scenario && !readOnly ? runMenu(this.ctx, scenario, () => !this.dirtyBadge.hidden, this.schema) : null,
      this.dirtyBadge);
    return [head, tools];
  }
}

// ``name``: a new scenario's name (default: the content's own).
export function openEditor(root, ctx, { scenario, content, schema, tab, name }) {
  const editor = new Editor(ctx, { scenario, content, schema });
  const flashed = flash();
  editor.flashed = flashed ? notice(flashed, "ok") : null;
  clear(root, ...editor.header(content, name), editor.flashed, editor.status,
    editor.summary, editor.mainTabs.el, ...Object.values(editor.panels));
  editor.showSection("vehicle");
  editor.showTab(tab && editor.panels[tab] ? tab : "form");
}
