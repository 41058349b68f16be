// Compare runs: the same channels of two or more results overlaid, and their summary differences.
import { api } from "../api.js";
import { card, clear, fmtNumber, h, notice, table } from "../dom.js";
import { attachZoom, drawInOrder, rangeToolbar } from "../plots.js";
import { jobRows } from "./jobs.js";

const CHANNELS = [
  ["alt_m", "Altitude", "km", 1e-3], ["speed_I_m_s", "Inertial speed", "km/s", 1e-3],
  ["q_Pa", "Dynamic pressure", "kPa", 1e-3], ["mass_kg", "Mass", "t", 1e-3],
  ["pitch_deg", "Pitch", "deg", 1], ["n_axial_g", "Axial load factor", "g", 1],
  ["downrange_m", "Downrange", "km", 1e-3], ["flight_path_angle_deg", "Flight-path angle", "deg", 1],
];
// Further channels with a display unit (offered when every run has them, not drawn by default).
const MORE = [
  ["mach", "Mach number", "–", 1], ["qalpha_Pa_deg", "Qα", "kPa·deg", 1e-3],
  ["alpha_deg", "Angle of attack", "deg", 1], ["thrust_N", "Thrust", "kN", 1e-3],
  ["drag_N", "Drag", "kN", 1e-3], ["speed_E_m_s", "Earth-relative speed", "km/s", 1e-3],
];
const METRICS = [
  ["Perigee altitude [km]", (s) => s.injection?.perigee_alt_m, 1e-3],
  ["Apogee altitude [km]", (s) => s.injection?.apogee_alt_m, 1e-3],
  ["Inclination [deg]", (s) => s.injection?.inclination_deg, 1],
  ["Injection time [s]", (s) => s.injection?.time_s, 1],
  ["Mass at injection [kg]", (s) => s.injection?.mass_kg, 1],
  ["Max q [kPa]", (s) => s.max_q?.value_Pa, 1e-3],
  ["Max Qα [kPa·deg]", (s) => s.max_qalpha?.value_Pa_deg, 1e-3],
  ["Max axial load [g]", (s) => s.max_axial_load_g, 1],
];
const COLORS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"];

function differences(jobs, results) {
  const head = ["Quantity", ...jobs.map((j) => `#${j}`), ...jobs.slice(1).map((j) => `Δ #${j} − #${jobs[0]}`)];
  const rows = METRICS.map(([label, get, scale]) => {
    const values = results.map((r) => { const v = get(r.summary); return typeof v === "number" ? v * scale : null; });
    const deltas = values.slice(1).map((v) => (v === null || values[0] === null ? null : v - values[0]));
    return [label, ...values.map((v) => h("span", { class: "num" }, fmtNumber(v, 6))),
      ...deltas.map((d) => h("span", { class: `num ${d ? "changed" : ""}` }, fmtNumber(d, 4)))];
  });
  return table(head, rows, { id: "summary-diff" });
}

// End of the powered ascent of a run (as presentation/figures/phases.py ascent_end): the end of the
// first burn that a coast longer than the flight so far follows, else of the last burn.
function ascentEnd(t, thrust) {
  const arcs = [];
  let start = null;
  let last = null;
  t.forEach((tk, k) => {
    const f = thrust[k];
    if (f === null || tk === null) return; // a break row of a gap: neither burn nor coast
    if (f > 0) { if (start === null) start = tk; last = tk; } else if (start !== null) {
      arcs.push([start, last]); start = null;
    }
  });
  if (start !== null) arcs.push([start, last]);
  if (!arcs.length) return null;
  const tEnd = Math.max(...t.filter((v) => v !== null));
  for (let i = 0; i < arcs.length; i += 1) {
    const next = i + 1 < arcs.length ? arcs[i + 1][0] : tEnd;
    if (next - arcs[i][1] > arcs[i][1] - arcs[0][0]) return arcs[i][1];
  }
  return arcs[arcs.length - 1][1];
}

// The window the overlays open on: lift-off to the latest ascent end of the runs plus 10 %
// (null when that is nearly the whole flight, or a run has no thrust channel).
function ascentWindow(series) {
  let end = -Infinity;
  let tMin = Infinity;
  let tMax = -Infinity;
  for (const s of series) {
    const t = s.series.time_s;
    if (!s.series.thrust_N) return null;
    const e = ascentEnd(t, s.series.thrust_N);
    if (e === null) return null;
    end = Math.max(end, e);
    tMin = Math.min(tMin, t[0]);
    tMax = Math.max(tMax, t[t.length - 1]);
  }
  const stop = end + Math.max(0.1 * (end - tMin), 10);
  return stop - tMin >= 0.85 * (tMax - tMin) ? null : [tMin, stop];
}

function overlay(channel, label, unit, scale, jobs, series, ascent) {
  const data = jobs.map((job, i) => ({
    type: "scatter", mode: "lines", name: `#${job}`, x: series[i].series.time_s,
    y: series[i].series[channel].map((v) => (v === null ? null : v * scale)),
    line: { color: COLORS[i % COLORS.length], width: 2 },
    meta: { channel, scale, job },
  }));
  const axis = (text) => ({ title: { text }, showline: true, zeroline: false, gridcolor: "#eceff3" });
  const layout = { height: 410, title: { text: label, x: 0 }, paper_bgcolor: "#fff", plot_bgcolor: "#fff",
    font: { family: "Inter, 'Segoe UI', Helvetica, Arial, sans-serif", size: 12 },
    margin: { l: 70, r: 30, t: 60, b: 90 }, hovermode: "x unified",
    xaxis: axis("Time [s]"), yaxis: axis(`${label} [${unit}]`),
    // below the plot: over it, the legend met the title
    legend: { orientation: "h", x: 0, xanchor: "left", y: 0, yref: "container", yanchor: "bottom" } };
  if (ascent) {
    Object.assign(layout, { meta: { window: ascent },
      xaxis: { ...layout.xaxis, range: [...ascent], autorange: false } });
  }
  return { data, layout };
}

async function picker(root, ctx) {
  // runs with a stored result: succeeded, or succeeded with audit findings
  const pages = await Promise.all(["succeeded", "succeeded_with_findings"].map((state) =>
    api("/jobs", { query: { state, limit: 100 } })));
  const page = { items: pages.flatMap((p) => p.items).sort((a, b) => b.id - a.id).slice(0, 100) };
  const selected = new Set();
  const go = h("button", { type: "button", class: "primary", id: "compare-go", disabled: true,
    onclick: () => ctx.navigate(`/compare?jobs=${[...selected].join(",")}`) }, "Compare");
  const pick = (job, on) => { if (on) selected.add(job.id); else selected.delete(job.id); go.disabled = selected.size < 2; };
  clear(root, h("h1", {}, "Compare runs"), card("Pick two or more succeeded runs",
    page.items.length ? [jobRows(page.items, { pick }), go] : notice("No succeeded runs yet.")));
}

// Stored units in words ("1" is a ratio).
const UNIT_TEXT = { 1: "–", "Pa*deg": "Pa·deg", "m/s^2": "m/s²", "m^2": "m²", "W/m^2": "W/m²", "kg/m^3": "kg/m³" };

// Label, unit and scale of a channel: the known ones in display units, the others by their
// stored description and unit.
function describe(channel, units, descriptions = {}) {
  const known = [...CHANNELS, ...MORE].find((c) => c[0] === channel);
  if (known) return known.slice(1);
  const unit = units[channel] || "1";
  return [descriptions[channel] || channel, UNIT_TEXT[unit] || unit, 1];
}

// Checkboxes of the channels every result has, by description and unit (the stored name on
// hover); a change goes in the URL (&channels=a,b).
function chooser(common, chosen, units, descriptions, onChange) {
  const boxes = common.map((ch) => {
    const [label, unit] = describe(ch, units, descriptions);
    return h("label", { class: "channel-choice", title: `${descriptions[ch] || label} (${ch})`,
      dataset: { channel: ch } },
    h("input", { type: "checkbox", name: "channel", value: ch, checked: chosen.includes(ch),
      onchange: () => onChange(boxes.filter((b) => b.querySelector("input").checked)
        .map((b) => b.querySelector("input").value)) }),
    ` ${label} `, h("span", { class: "muted small unit" }, `[${unit}]`));
  });
  return h("div", { id: "compare-channels", class: "channel-chooser" }, boxes);
}

// The DoF of a run: its options', else the type's (linearization runs 6-DoF, the others 3).
function dofOf(job, summary) {
  return job.options?.dof ?? summary?.dof ?? 3;
}

// One run in words: "#12 simulate, 6-DoF — small-launcher-2stage, version 3".
export function runLabel(job, summary) {
  const scenario = summary?.scenario || (job.scenario_id ? `scenario #${job.scenario_id}` : "scenario");
  const version = job.scenario_version ? `, version ${job.scenario_version}` : "";
  return `#${job.id} ${job.type}, ${dofOf(job, summary)}-DoF — ${scenario}${version}`;
}

export async function comparePage(root, { query, ctx, isCurrent, show }) {
  const jobs = (query.jobs || "").split(",").map(Number).filter((n) => n > 0);
  if (jobs.length < 2) return picker(root, ctx);
  // Three samples of every channel: their names and units, to offer the ones all runs have.
  const [results, probes, runs] = await Promise.all([
    Promise.all(jobs.map((j) => api(`/results/${j}`))),
    Promise.all(jobs.map((j) => api(`/results/${j}/series`, { query: { n: 3 } }))),
    Promise.all(jobs.map((j) => api(`/jobs/${j}`)))]);
  const units = Object.assign({}, ...probes.map((p) => p.units || {}));
  const descriptions = Object.assign({}, ...probes.map((p) => p.descriptions || {}));
  const common = Object.keys(probes[0].series).filter((ch) => ch !== "time_s"
    && probes.every((p) => ch in p.series)).sort((a, b) => {
    const ia = [...CHANNELS, ...MORE].findIndex((c) => c[0] === a);
    const ib = [...CHANNELS, ...MORE].findIndex((c) => c[0] === b);
    return (ia < 0 ? 1e9 : ia) - (ib < 0 ? 1e9 : ib) || a.localeCompare(b);
  });
  const asked = (query.channels || "").split(",").filter((ch) => common.includes(ch));
  const chosen = query.channels !== undefined ? asked
    : CHANNELS.map((c) => c[0]).filter((ch) => common.includes(ch));
  // with the thrust when every run has it: the overlays open on the powered ascent
  const asked2 = common.includes("thrust_N") && !chosen.includes("thrust_N")
    ? [...chosen, "thrust_N"] : chosen;
  const series = chosen.length ? await Promise.all(jobs.map((j) => api(`/results/${j}/series`,
    { query: { channels: asked2.join(","), n: 1500 } }))) : [];
  const ascent = series.length ? ascentWindow(series) : null;
  // the overlays open on the ascent: drawn from one query of that window per run (a zoom
  // re-queries per figure; the first draw refined each figure alone: 2 x 8 queries, 8 redraws)
  const shown = ascent ? await Promise.all(jobs.map((j) => api(`/results/${j}/series`,
    { query: { channels: chosen.join(","), t0: ascent[0], t1: ascent[1], n: 1000 } }))) : series;
  const relink = (picked) => ctx.navigate(`/compare?jobs=${jobs.join(",")}`
    + `&channels=${picked.join(",")}`
    + (query.team ? `&team=${query.team}` : ""));
  const grid = h("div", { class: "plots", id: "plots" });
  const toolbar = h("div", { class: "plots-head" });
  const names = h("ul", { id: "compare-runs" }, jobs.map((j, i) => h("li", {}, h("a", {
    href: `#/results/${j}`, style: `color:${COLORS[i % COLORS.length]}` }, runLabel(runs[i], results[i].summary)))));
  clear(root, h("h1", {}, `Compare ${jobs.map((j) => `#${j}`).join(", ")}`),
    h("div", { class: "cards" }, card("Runs", names), card("Summary differences", differences(jobs, results))),
    card(`Channels (${chosen.length} of the ${common.length} all runs have)`,
      chooser(common, chosen, units, descriptions, relink)),
    toolbar, grid);
  const divs = chosen.map((ch) => h("div", { class: "plot", "aria-label": ch }));
  clear(grid, divs.length ? divs : notice("Pick at least one channel."));
  show(); // plotly measures its box: draw into the page
  const figures = chosen.map((ch) => overlay(ch, ...describe(ch, units, descriptions), jobs,
    shown, ascent));
  clear(toolbar, rangeToolbar(divs, figures));
  // the overlays hold the ascent's samples only: "Whole flight" re-queries the run
  const held = (div) => { if (ascent) div.dataset.window = `${ascent[0]},${ascent[1]}`; };
  await drawInOrder(divs, figures, (div) => { held(div); attachZoom(div, jobs[0]); });
  if (isCurrent()) grid.dataset.ready = "1";
}
