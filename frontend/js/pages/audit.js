// The flight audit (engine/audit): findings of a result with severity badges, errors first,
// and a campaign's counts of samples per finding code.
import { fmtNumber, h, notice, table } from "../dom.js";

const ORDER = { error: 0, warning: 1, info: 2 };

export function auditErrors(findings) {
  return (findings || []).filter((f) => f.severity === "error").length;
}

export function auditTable(findings) {
  if (!Array.isArray(findings)) return notice("This result carries no flight audit.");
  if (!findings.length) return h("p", { id: "audit-clean", class: "ok" }, "Clean: no findings.");
  const rows = [...findings].sort((a, b) => (ORDER[a.severity] ?? 3) - (ORDER[b.severity] ?? 3))
    .map((f) => [h("span", { class: `badge sev-${f.severity}`, "data-severity": f.severity }, f.severity),
      h("code", {}, f.code), f.message,
      h("span", { class: "num" }, f.time_s === null || f.time_s === undefined ? "–" : `${fmtNumber(f.time_s)} s`),
      f.channel || "–"]);
  return table(["Severity", "Code", "Finding", "At", "Channel"], rows, { id: "audit" });
}

export function campaignAuditTable(audit) {
  if (!audit) return notice("This campaign carries no flight audit.");
  const rows = Object.entries(audit.samples_by_code || {}).filter(([, n]) => n > 0)
    .map(([code, n]) => [h("code", {}, code), h("span", { class: "num" }, String(n)),
      h("span", { class: "num" }, String(audit.findings_by_code?.[code] ?? "–"))]);
  const head = h("p", { id: "audit-campaign", class: audit.samples_with_errors ? "bad" : "ok" },
    `${audit.samples_with_errors} of ${audit.samples} samples with an error finding` +
    (audit.error_samples?.length ? ` (samples ${audit.error_samples.slice(0, 20).join(", ")}${audit.error_samples.length > 20 ? ", …" : ""})` : ""));
  return [head, rows.length ? table(["Code", "Samples", "Findings"], rows, { id: "audit-codes" }) : null];
}
