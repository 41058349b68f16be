// The optimization part of an optimize job's result: how the solve went, its notes, the free
// parameters it chose and the constraint table (summary.json of engine.optimization).
import { fmtNumber, h, table } from "../dom.js";

export function isOptimization(summary) {
  return summary && summary.objective !== undefined && Array.isArray(summary.constraints);
}

export function succeeded(summary) {
  return summary.status === "completed" || summary.converged === true;
}

function objectiveText(s) {
  const o = s.objective;
  if (o === null || typeof o !== "object") return fmtNumber(o, 8);
  return `${o.quantity} ${fmtNumber(o.value, 8)} ${o.unit} (${o.name})`;
}

function solveTable(s) {
  const t = (v) => `${fmtNumber(v, 3)} s`;
  return table(["Item", "Value"], [
    ["Status", h("span", { class: `badge ${s.converged ? "state-succeeded" : "state-failed"}` },
      `${s.status} (${s.ipopt_status})`)],
    ["Objective", h("span", { class: "num" }, objectiveText(s))],
    ["Transcription", s.transcription || "–"],
    ["IPOPT iterations", String(s.iterations)],
    ["Set-up / IPOPT / function evaluations", `${t(s.setup_time_s)} / ${t(s.solve_time_s)} / ${t(s.function_eval_time_s)}`],
    ["Largest constraint violation", `${fmtNumber(s.max_constraint_violation_scaled, 3)} scaled (${s.worst_constraint || "–"}: ${fmtNumber(s.max_constraint_violation, 3)} in its units)`],
  ], { id: "optimization-solve" });
}

function parameterTable(parameters) {
  const rows = Object.entries(parameters || {}).map(([name, v]) => [name,
    h("span", { class: "num" }, fmtNumber(v, 7))]);
  return table(["Free parameter", "Optimal value"], rows, { id: "optimization-parameters" });
}

function constraintState(c) {
  if (!c.satisfied) return h("span", { class: "badge state-failed" }, "violated");
  if (c.active) return h("span", { class: "badge" }, "active");
  return c.screened ? "screened" : "";
}

function constraintTable(constraints) {
  const bound = (v) => (v === null || v === undefined ? "–" : fmtNumber(v, 6));
  const rows = (constraints || []).map((c) => [c.name, h("span", { class: "num" }, fmtNumber(c.value, 6)),
    bound(c.lower), bound(c.upper), constraintState(c)]);
  return table(["Constraint", "Value", "Lower", "Upper", ""], rows, { id: "optimization-constraints" });
}

export function optimizationView(s) {
  const notes = (s.notes || []).map((n) => h("li", {}, n));
  return h("div", { id: "optimization" },
    solveTable(s),
    notes.length ? h("ul", { class: "small", id: "optimization-notes" }, notes) : "",
    parameterTable(s.parameters),
    constraintTable(s.constraints));
}
