// Tables of the schema form as grids: sibling numeric lists of one length (a Mach table's
// mach and cd, an attitude table's time_s and pitch_deg) edit as the columns of one grid, with
// add and remove row, and paste from a spreadsheet (tab-separated text pasted into a cell
// fills the grid from that cell, adding rows as needed). Each column keeps its data-path, so a
// server error on "….pitch_deg" or "….pitch_deg[3]" shows under the grid.
import { h } from "./dom.js";
import { getAt, pathString, setAt } from "./schemaform.js";

function unitText(schema) {
  if (!schema.unit) return "";
  return schema.unit === "1" ? " [–]" : ` [${schema.unit}]`;
}

// "1.5" -> 1.5; text that is not a number stays text (the server names it at its path).
function parseCell(text) {
  const t = text.trim().replace(/\u2212/g, "-");
  return t !== "" && Number.isFinite(Number(t)) ? Number(t) : t;
}

// Rows of a spreadsheet paste: tab-separated cells, one row a line (CRLF too).
export function parseSheet(text) {
  const lines = text.replace(/\r\n?/g, "\n").split("\n");
  while (lines.length && lines[lines.length - 1].trim() === "") lines.pop();
  return lines.map((line) => line.split("\t"));
}

export function gridField(form, cols, parts) {
  const keys = cols.map(([k]) => k);
  const columns = () => keys.map((k) => getAt(form.model, [...parts, k]));
  const rows = columns()[0].length;
  const commit = () => { form.changed(); form.rebuild(); };
  const setCell = (r, c, value) => { columns()[c][r] = value; };
  const addRow = (at) => {  // a copy of row ``at`` after it
    keys.forEach((k) => { const col = getAt(form.model, [...parts, k]); col.splice(at + 1, 0, col[at]); });
  };
  const removeRow = (at) => { keys.forEach((k) => getAt(form.model, [...parts, k]).splice(at, 1)); };
  const paste = (e, r0, c0) => {
    const text = e.clipboardData?.getData("text/plain") || "";
    if (!/[\t\n]/.test(text.trim())) return;  // one value: an ordinary paste
    e.preventDefault();
    const sheet = parseSheet(text);
    const need = r0 + sheet.length;
    while (columns()[0].length < need) addRow(columns()[0].length - 1);
    sheet.forEach((cells, i) => cells.forEach((cell, j) => {
      if (c0 + j < keys.length) setCell(r0 + i, c0 + j, parseCell(cell));
    }));
    commit();
  };
  const ro = form.readOnly;
  const head = h("tr", {}, h("th", {}, "#"), cols.map(([k, sub]) => {
    const s = form.classify(sub).schema;
    return h("th", { title: s.description || "" }, h("code", {}, k), unitText(s));
  }), ro ? null : h("th", {}, ""));
  const body = [];
  for (let r = 0; r < rows; r++) {
    body.push(h("tr", {}, h("td", { class: "grid-index" }, String(r)),
      keys.map((k, c) => h("td", {}, h("input", { class: "grid-cell", disabled: ro,
        inputmode: "decimal", "aria-label": `${k}[${r}]`,
        dataset: { cell: pathString([...parts, k, r]), row: r, col: c },
        value: String(columns()[c][r] ?? ""),
        onchange: (e) => { setCell(r, c, parseCell(e.target.value)); form.changed(); },
        onpaste: (e) => paste(e, r, c) }))),
      ro ? null : h("td", { class: "grid-tools" },
        h("button", { type: "button", class: "icon", title: "add a row below (a copy)",
          "aria-label": `add row after ${r}`, onclick: () => { addRow(r); commit(); } }, "+"),
        rows > 1 ? h("button", { type: "button", class: "icon", title: "remove this row",
          "aria-label": `remove row ${r}`, onclick: () => { removeRow(r); commit(); } }, "✕") : null)));
  }
  const errors = keys.map((k) => h("div", { class: "field", dataset: { path: pathString([...parts, k]) } },
    h("div", { class: "field-error", role: "alert" })));
  const help = cols.map(([k, sub]) => form.classify(sub).schema.description).filter(Boolean);
  return h("div", { class: "grid-field", dataset: { grid: pathString(parts), columns: keys.join(",") } },
    h("table", { class: "grid-table" }, h("thead", {}, head), h("tbody", {}, body)),
    h("div", { class: "help" }, `${rows} rows. ${help.join(" · ")}`,
      ro ? "" : " Paste cells from a spreadsheet into a cell to fill the grid from there."),
    errors);
}

// A matrix (a list of numeric lists, such as C_A[mach][alpha] or a correlation matrix) as a
// grid: one row per outer entry; add and remove row, and paste from a spreadsheet (which may
// widen the rows too).
export function matrixField(form, c, parts, required) {
  const get = () => getAt(form.model, parts);
  const value = get();
  const rows = Array.isArray(value) ? value : [];
  const width = Math.max(0, ...rows.map((r) => (Array.isArray(r) ? r.length : 0)));
  const commit = () => { form.changed(); form.rebuild(); };
  const ensure = (nRows, nCols) => {
    if (!Array.isArray(get())) setAt(form.model, parts, []);
    const m = get();
    while (m.length < nRows) m.push(m.length ? [...m[m.length - 1]] : []);
    m.forEach((r, i) => { if (!Array.isArray(r)) m[i] = []; while (m[i].length < nCols) m[i].push(0); });
    return m;
  };
  const paste = (e, r0, c0) => {
    const text = e.clipboardData?.getData("text/plain") || "";
    if (!/[\t\n]/.test(text.trim())) return;
    e.preventDefault();
    const sheet = parseSheet(text);
    const cols = Math.max(...sheet.map((r) => r.length));
    const m = ensure(r0 + sheet.length, Math.max(width, c0 + cols));
    sheet.forEach((cells, i) => cells.forEach((cell, j) => { m[r0 + i][c0 + j] = parseCell(cell); }));
    commit();
  };
  const ro = form.readOnly;
  const head = h("tr", {}, h("th", {}, "#"), Array.from({ length: width }, (_, j) => h("th", {}, String(j))),
    ro ? null : h("th", {}, ""));
  const body = rows.map((row, r) => h("tr", {}, h("td", { class: "grid-index" }, String(r)),
    Array.from({ length: width }, (_, j) => h("td", {}, h("input", { class: "grid-cell", disabled: ro,
      inputmode: "decimal", "aria-label": `${parts[parts.length - 1]}[${r}][${j}]`,
      dataset: { cell: pathString([...parts, r, j]) }, value: String(row?.[j] ?? ""),
      onchange: (e) => { ensure(r + 1, j + 1)[r][j] = parseCell(e.target.value); form.changed(); },
      onpaste: (e) => paste(e, r, j) }))),
    ro ? null : h("td", { class: "grid-tools" },
      h("button", { type: "button", class: "icon", title: "add a row below (a copy)",
        "aria-label": `add row after ${r}`, onclick: () => { get().splice(r + 1, 0, [...get()[r]]); commit(); } }, "+"),
      h("button", { type: "button", class: "icon", title: "remove this row",
        "aria-label": `remove row ${r}`, onclick: () => { get().splice(r, 1); commit(); } }, "✕"))));
  const start = rows.length || ro ? null : h("button", { type: "button", class: "small",
    onclick: () => { ensure(1, 1); commit(); } }, "+ add a row");
  const grid = h("div", { class: "grid-field", dataset: { matrix: pathString(parts) } },
    rows.length ? h("table", { class: "grid-table" }, h("thead", {}, head), h("tbody", {}, body)) : null, start,
    ro ? null : h("div", { class: "help" }, `${rows.length} × ${width}. Paste cells from a spreadsheet into a cell to fill the grid from there.`));
  const field = form.row(c.schema, parts, required, h("span", { class: "muted small" }, "a table, below"));
  field.querySelector(":scope > .help").after(grid);  // the whole width, not the input column
  return field;
}
