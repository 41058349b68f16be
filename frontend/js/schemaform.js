// A form generated from the scenario JSON Schema (GET /api/v1/schema). Each field carries
// data-path="vehicle.elements[1].engines[0].isp_vac_s", the path the server's problem+json
// errors use, so an error shows at its field. Untouched fields stay out of the JSON (their
// defaults show as placeholders); units and descriptions come from the schema.
import { h } from "./dom.js";
import { gridField, matrixField } from "./schemagrid.js";

export function pathString(parts) {
  let s = "";
  for (const p of parts) s += typeof p === "number" ? `[${p}]` : (s ? `.${p}` : p);
  return s;
}

export function getAt(obj, parts) {
  let cur = obj;
  for (const p of parts) {
    if (cur === null || typeof cur !== "object") return undefined;
    cur = cur[p];
  }
  return cur;
}

export function setAt(obj, parts, value) {
  let cur = obj;
  parts.slice(0, -1).forEach((p, i) => {
    if (cur[p] === null || typeof cur[p] !== "object") cur[p] = typeof parts[i + 1] === "number" ? [] : {};
    cur = cur[p];
  });
  cur[parts[parts.length - 1]] = value;
}

function deleteAt(obj, parts) {
  const parent = getAt(obj, parts.slice(0, -1));
  if (parent && typeof parent === "object" && !Array.isArray(parent)) {
    delete parent[parts[parts.length - 1]];
  }
}

class SchemaForm {
  constructor(schema, model, { readOnly = false, onChange = () => {} } = {}) {
    this.root = schema;
    this.model = model;
    this.readOnly = readOnly;
    this.onChange = onChange;
    this.open = new Set();
    this.closed = new Set();
    this.element = h("div", { class: "schema-form" });
  }

  resolve(s) {
    let out = s || {};
    for (let i = 0; out.$ref && i < 20; i++) {
      const name = out.$ref.split("/").pop();
      const { $ref, ...rest } = out;
      out = { ...this.root.$defs[name], ...rest };
    }
    return out;
  }

  // {kind, schema, ...}: primitive | object | array | union | nullable | json
  classify(raw) {
    const s = this.resolve(raw);
    const branches = s.anyOf || s.oneOf;
    if (branches) {
      const live = branches.filter((b) => b.type !== "null");
      const meta = { description: s.description, unit: s.unit, default: s.default, title: s.title };
      if (live.length === 1) {
        const inner = { ...this.resolve(live[0]), ...Object.fromEntries(
          Object.entries(meta).filter(([, v]) => v !== undefined)) };
        const kind = this.classify(inner).kind;
        return kind === "object" ? { kind: "nullable", schema: inner } : this.classify(inner);
      }
      return { kind: "union", schema: s, variants: live.map((b) => this.resolve(b)) };
    }
    if (s.type === "object" && s.properties) return { kind: "object", schema: s };
    if (s.type === "array") {
      const item = this.resolve(s.items);
      const itemKind = this.classify(item).kind;
      if (itemKind === "primitive") return { kind: "list", schema: s, item };
      if (itemKind === "object" || itemKind === "union") return { kind: "array", schema: s, item };
      if (itemKind === "list" && ["number", "integer"].includes(this.classify(item).item.type)) {
        return { kind: "matrix", schema: s, item };
      }
      return { kind: "json", schema: s };
    }
    if (s.type === "object") return { kind: "json", schema: s };
    return { kind: "primitive", schema: s };
  }

  changed() { this.onChange(this.model); }

  render(sectionKeys) {
    this.sections = {};
    const props = this.root.properties;
    const required = new Set(this.root.required || []);
    this.element.replaceChildren();
    for (const [section, keys] of Object.entries(sectionKeys)) {
      const body = h("div", { class: "section", dataset: { section } });
      for (const key of keys) {
        if (props[key]) body.append(this.field(props[key], [key], required.has(key), true));
      }
      this.sections[section] = body;
      this.element.append(body);
    }
    return this.element;
  }

  rebuild() {
    const active = this.element.querySelector(".section.active")?.dataset.section;
    const scroll = window.scrollY;
    this.render(this.sectionKeys);
    if (active) this.showSection(active);
    window.scrollTo(0, scroll);
  }

  showSection(name) {
    for (const [key, el] of Object.entries(this.sections)) el.classList.toggle("active", key === name);
  }

  field(raw, parts, required, top = false) {
    const c = this.classify(raw);
    switch (c.kind) {
      case "object": return this.objectField(c.schema, parts, required, top);
      case "nullable": return this.nullableField(c.schema, parts, top);
      case "array": return this.arrayField(c, parts, required);
      case "union": return this.unionField(c, parts);
      case "list": return this.listField(c, parts, required);
      case "matrix": return matrixField(this, c, parts, required);
      case "json": return this.jsonField(c.schema, parts, required);
      default: return this.primitiveField(c.schema, parts, required);
    }
  }

  label(schema, parts, required) {
    const key = parts[parts.length - 1];
    return h("span", { class: "label" }, h("code", {}, String(key)), required ? h("b", {
      class: "req", title: "required" }, "*") : null);
  }

  row(schema, parts, required, control) {
    const unit = schema.unit && schema.unit !== "1" ? schema.unit : (schema.unit === "1" ? "–" : "");
    return h("div", { class: "field", dataset: { path: pathString(parts) } },
      h("label", { class: "field-line" }, this.label(schema, parts, required), control,
        h("span", { class: "unit", title: "unit" }, unit)),
      h("div", { class: "help" }, schema.description || ""),
      h("div", { class: "field-error", role: "alert" }));
  }

  primitiveField(s, parts, required) {
    const value = getAt(this.model, parts);
    const id = `f-${pathString(parts).replace(/[^\w]/g, "_")}`;
    let control;
    const set = (v) => {
      if (v === undefined) deleteAt(this.model, parts); else setAt(this.model, parts, v);
      this.changed();
    };
    const dflt = s.default === undefined || s.default === null ? "" : String(s.default);
    if (s.const !== undefined) {
      control = h("input", { id, value: String(value ?? s.const), disabled: true });
    } else if (s.enum || s.type === "boolean") {
      const options = s.enum || [true, false];
      control = h("select", { id, disabled: this.readOnly, onchange: (e) => {
        const v = e.target.value;
        set(v === "" ? undefined : (s.type === "boolean" ? v === "true" : v));
      } }, h("option", { value: "" }, dflt ? `(default: ${dflt})` : "—"),
      options.map((o) => h("option", { value: String(o), selected: value !== undefined
        && String(value) === String(o) }, String(o))));
    } else {
      const numeric = s.type === "number" || s.type === "integer";
      const multi = parts[parts.length - 1] === "description";
      control = h(multi ? "textarea" : "input", { id, disabled: this.readOnly,
        rows: multi ? 3 : undefined, inputmode: numeric ? "decimal" : undefined,
        placeholder: dflt, value: value === undefined || value === null ? "" : String(value),
        onchange: (e) => {
          const text = e.target.value.trim();
          if (text === "") set(undefined);
          else if (numeric && Number.isFinite(Number(text))) set(Number(text));
          else set(numeric ? text : e.target.value);
        } });
    }
    return this.row(s, parts, required, control);
  }

  listField(c, parts, required) {
    const value = getAt(this.model, parts);
    const numeric = ["number", "integer"].includes(c.item.type);
    const text = Array.isArray(value) ? value.join(", ") : (value ?? "");
    const dflt = Array.isArray(c.schema.default) ? c.schema.default.join(", ") : "";
    const control = h("input", { class: "wide", disabled: this.readOnly, value: String(text),
      placeholder: dflt || (numeric ? "comma-separated numbers" : "comma-separated names"),
      onchange: (e) => {
        const raw = e.target.value.trim();
        if (raw === "") { deleteAt(this.model, parts); this.changed(); return; }
        const items = raw.split(numeric ? /[\s,;]+/ : /\s*,\s*/).filter((x) => x !== "");
        const nums = items.map(Number);
        setAt(this.model, parts, !numeric ? items : (nums.every(Number.isFinite) ? nums : raw));
        this.changed();
      } });
    return this.row(c.schema, parts, required, control);
  }

  jsonField(s, parts, required) {
    const value = getAt(this.model, parts);
    const control = h("textarea", { class: "wide mono", rows: 3, disabled: this.readOnly,
      placeholder: "JSON", value: value === undefined ? "" : JSON.stringify(value),
      onchange: (e) => {
        const raw = e.target.value.trim();
        if (raw === "") deleteAt(this.model, parts);
        else {
          try { setAt(this.model, parts, JSON.parse(raw)); } catch { setAt(this.model, parts, raw); }
        }
        this.changed();
      } });
    return this.row(s, parts, required, control);
  }

  group(parts, summary, body, { top = false, tools = [], defaultOpen = parts.length <= 2 } = {}) {
    const path = pathString(parts);
    if (top) {
      return h("div", { class: "group top", dataset: { path } },
        h("div", { class: "field-error", role: "alert" }), body);
    }
    const open = this.open.has(path) || (defaultOpen && !this.closed.has(path));
    const details = h("details", { class: "group", dataset: { path }, open,
      ontoggle: (e) => {
        if (e.target !== details) return;
        if (details.open) { this.open.add(path); this.closed.delete(path); }
        else { this.open.delete(path); this.closed.add(path); }
      } },
    h("summary", {}, summary, ...tools), h("div", { class: "field-error", role: "alert" }), body);
    return details;
  }

  objectBody(s, parts) {
    return h("div", { class: "group-body" }, this.fields(s.properties, parts, s.required));
  }

  // The fields of an object's properties; sibling tables (numeric lists of one length) as one
  // grid, placed where the first of them is.
  fields(properties, parts, required = [], skip = null) {
    const req = new Set(required);
    const entries = Object.entries(properties).filter(([k]) => k !== skip);
    const grids = new Map();
    for (const group of this.tableGroups(entries, parts)) group.forEach((k) => grids.set(k, group));
    return entries.flatMap(([k, sub]) => {
      const group = grids.get(k);
      if (!group) return [this.field(sub, [...parts, k], req.has(k))];
      return group[0] === k ? [gridField(this, group.map((key) => [key, properties[key]]), parts)] : [];
    });
  }

  // Keys of the numeric-list properties whose values have one length (at least 2 rows), by
  // length; a group of two or more is a table.
  tableGroups(entries, parts) {
    const byLength = new Map();
    for (const [k, sub] of entries) {
      const c = this.classify(sub);
      if (c.kind !== "list" || !["number", "integer"].includes(c.item.type)) continue;
      const v = getAt(this.model, [...parts, k]);
      if (!Array.isArray(v) || v.length < 2 || !v.every((x) => typeof x === "number")) continue;
      if (!byLength.has(v.length)) byLength.set(v.length, []);
      byLength.get(v.length).push(k);
    }
    return [...byLength.values()].filter((g) => g.length >= 2);
  }

  objectField(s, parts, required, top) {
    const body = this.objectBody(s, parts);
    const key = parts[parts.length - 1];
    const summary = h("span", {}, h("code", {}, String(key)), " ",
      h("span", { class: "muted" }, s.description || s.title || ""));
    return this.group(parts, summary, body, { top, defaultOpen: true });
  }

  nullableField(s, parts, top) {
    const present = getAt(this.model, parts) !== undefined && getAt(this.model, parts) !== null;
    const toggle = h("label", { class: "toggle" }, h("input", { type: "checkbox", checked: present,
      disabled: this.readOnly, onchange: (e) => {
        if (e.target.checked) { setAt(this.model, parts, {}); this.open.add(pathString(parts)); }
        else deleteAt(this.model, parts);
        this.changed();
        this.rebuild();
      } }), ` define ${parts[parts.length - 1]}`);
    const header = h("div", { class: "field", dataset: { path: pathString(parts) } },
      toggle, h("div", { class: "help" }, s.description || ""),
      h("div", { class: "field-error", role: "alert" }));
    if (!present) return header;
    const inner = this.objectField(s, parts, false, top);
    return h("div", { class: "nullable" }, header, inner);
  }

  arrayField(c, parts, required) {
    const items = getAt(this.model, parts);
    const list = Array.isArray(items) ? items : [];
    const key = parts[parts.length - 1];
    const rows = list.map((item, i) => {
      const itemParts = [...parts, i];
      const remove = this.readOnly ? null : h("button", { type: "button", class: "icon",
        title: "remove", "aria-label": `remove ${key}[${i}]`, onclick: (e) => {
          e.preventDefault();
          list.splice(i, 1);
          this.changed();
          this.rebuild();
        } }, "✕");
      const kind = this.classify(c.item);
      const inner = kind.kind === "object" ? this.objectBody(kind.schema, itemParts)
        : this.field(c.item, itemParts, true);
      const name = item && typeof item === "object" ? (item.name || item.phase || item.kind || "") : "";
      const summary = h("span", {}, h("code", {}, `${key}[${i}]`), " ", String(name));
      return this.group(itemParts, summary, inner, { tools: [remove], defaultOpen: false });
    });
    const add = this.readOnly ? null : h("button", { type: "button", class: "small",
      onclick: () => {
        setAt(this.model, parts, [...list, {}]);
        this.open.add(pathString([...parts, list.length]));
        this.changed();
        this.rebuild();
      } }, `+ add to ${key}`);
    const summary = h("span", {}, h("code", {}, String(key)), required ? h("b", { class: "req" },
      "*") : null, " ", h("span", { class: "muted" }, `${c.schema.description || ""} (${list.length})`));
    const body = h("div", { class: "group-body" }, rows, add);
    return this.group(parts, summary, body);
  }

  variantIndex(c, value) {
    const disc = c.schema.discriminator;
    if (disc && value && typeof value === "object") {
      const i = c.variants.findIndex((v) => v.properties?.[disc.propertyName]?.const
        === value[disc.propertyName]);
      return i;
    }
    if (!value || typeof value !== "object") return 0;
    const keys = Object.keys(value);
    const fits = c.variants.findIndex((v) => (v.required || []).every((k) => k in value)
      && keys.every((k) => k in (v.properties || {})));
    return fits >= 0 ? fits : 0;
  }

  variantName(c, v) {
    const disc = c.schema.discriminator;
    if (disc) return v.properties[disc.propertyName].const;
    return (v.title || "variant").replace(/([a-z])([A-Z])/g, "$1 $2").toLowerCase();
  }

  unionField(c, parts) {
    const value = getAt(this.model, parts);
    const index = this.variantIndex(c, value);
    const disc = c.schema.discriminator;
    const select = h("select", { disabled: this.readOnly, onchange: (e) => {
      const v = c.variants[Number(e.target.value)];
      setAt(this.model, parts, disc ? { [disc.propertyName]: this.variantName(c, v) } : {});
      this.changed();
      this.rebuild();
    } }, index < 0 ? h("option", { value: "", selected: true }, `(unknown: ${value?.[disc?.propertyName]})`) : null,
    c.variants.map((v, i) => h("option", { value: i, selected: i === index },
      this.variantName(c, v))));
    const head = this.row({ description: c.schema.description }, parts, true, select);
    const variant = c.variants[Math.max(index, 0)];
    const body = this.fields(variant.properties || {}, parts, variant.required,
      disc ? disc.propertyName : null);
    return h("div", { class: "union" }, head, h("div", { class: "group-body" }, body));
  }

  // Show server errors at their fields (or the closest enclosing one); returns the placements.
  showErrors(errors) {
    for (const el of this.element.querySelectorAll(".has-error")) el.classList.remove("has-error");
    for (const el of this.element.querySelectorAll(".field-error")) el.textContent = "";
    return errors.map((err) => {
      let path = err.path || "";
      let el = null;
      while (true) {
        el = this.element.querySelector(`[data-path="${CSS.escape(path)}"]`);
        if (el || !path) break;
        path = path.replace(/(\[\d+\]|\.?[^.[\]]+)$/, "");
      }
      if (!el) return { ...err, placed: null };
      el.classList.add("has-error");
      const slot = el.querySelector(":scope > .field-error");
      if (slot) slot.textContent = slot.textContent ? `${slot.textContent}; ${err.message}` : err.message;
      for (let p = el; p; p = p.parentElement) if (p.tagName === "DETAILS") p.open = true;
      return { ...err, placed: el, section: el.closest(".section")?.dataset.section };
    });
  }
}

export function buildForm(schema, model, options, sectionKeys) {
  const form = new SchemaForm(schema, model, options);
  form.sectionKeys = sectionKeys;
  form.render(sectionKeys);
  return form;
}
