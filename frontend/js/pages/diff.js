// Differences between two versions of a scenario, by field path.
import { api } from "../api.js";
import { card, clear, h, notice, table } from "../dom.js";

function show(value) {
  if (value === undefined) return "";
  const text = JSON.stringify(value);
  return h("code", { title: text }, text.length > 120 ? `${text.slice(0, 117)}…` : text);
}

export async function diffPage(root, { params, query }) {
  const id = Number(params[0]);
  const a = Number(query.a || 1);
  const b = Number(query.b || 2);
  const [scenario, diff] = await Promise.all([api(`/scenarios/${id}`),
    api(`/scenarios/${id}/diff`, { query: { a, b } })]);
  const rows = diff.changes.map((c) => [h("code", {}, c.path), h("span", { class: `op op-${c.op}` }, c.op),
    show(c.a), show(c.b)]);
  clear(root,
    h("p", {}, h("a", { href: `#/scenarios/${id}?tab=history` }, `← ${scenario.name}`)),
    h("h1", {}, `${scenario.name}: version ${a} → ${b}`),
    card(`${diff.changes.length} change${diff.changes.length === 1 ? "" : "s"}`,
      diff.changes.length ? table(["Field", "Change", `v${a}`, `v${b}`], rows, { id: "diff-table" })
        : notice("The two versions have the same content.")));
}
