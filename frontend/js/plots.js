// Plotly helpers: draw server-built figures and re-query the series when a time axis is zoomed.
import { api } from "./api.js";
import { loadScript } from "./dom.js";

export const PLOTLY_SRC = "vendor/plotly.min.js"; // served from the installed plotly package
const CONFIG = { responsive: true, displaylogo: false, modeBarButtonsToRemove: ["lasso2d", "select2d"] };
const ZOOM_POINTS = 1000;

export async function plotly() {
  await loadScript(PLOTLY_SRC);
  document.documentElement.dataset.plotly = "ready";
  return window.Plotly;
}

// Once a signed-in page is shown, load plotly.js when the browser is idle: evaluating it takes
// about a second on a slow machine, and a result opened later then draws at once.
export function preloadWhenIdle() {
  const idle = window.requestIdleCallback || ((fn) => setTimeout(fn, 500));
  idle(() => plotly().catch(() => {}), { timeout: 3000 });
}

export async function drawFigure(div, figure) {
  const Plotly = await plotly();
  // Responsive plots fill their box: give the box the figure's height.
  div.style.height = `${figure.layout.height || 430}px`;
  await Plotly.newPlot(div, figure.data, figure.layout, CONFIG);
  return div;
}

// The Server-Timing of the last request to a URL containing ``part`` (read, build, json;
// stored or cache on a hit) and its size on the wire and decoded: the dashboard tests print them.
export function resourceTiming(part) {
  const entries = performance.getEntriesByType("resource").filter((e) => e.name.includes(part));
  const last = entries[entries.length - 1];
  if (!last) return {};
  return { serverTiming: (last.serverTiming || []).map((t) => `${t.name} ${Math.round(t.duration)}`).join(", "),
    wireBytes: String(last.encodedBodySize), jsonBytes: String(last.decodedBodySize) };
}

// Release the plots of a page being left: a responsive plot keeps a window "resize" listener,
// which holds the plot (and its data) in memory until purged.
export function purgeAll(divs) {
  const Plotly = window.Plotly;
  if (!Plotly) return;
  for (const div of divs) Plotly.purge(div);
}

function zoomWindow(ev) {
  if (ev["xaxis.autorange"]) return { t0: null, t1: null };
  const range = ev["xaxis.range"] || (ev["xaxis.range[0]"] !== undefined
    ? [ev["xaxis.range[0]"], ev["xaxis.range[1]"]] : null);
  return range ? { t0: Number(range[0]), t1: Number(range[1]) } : undefined;
}

// The samples of a tagged trace in display units, hidden where its figure hides them
// (meta.mask: aerodynamic angles where q < q_min_Pa, orbital elements before from_s). The
// series holds a break row (values null) in each gap of the data, so no line crosses one.
function masked(series, m) {
  const scale = m.scale ?? 1;
  const q = series.q_Pa;
  const t = series.time_s;
  const qMin = m.mask?.q_min_Pa;
  const from = m.mask?.from_s;
  return series[m.channel].map((v, k) => {
    if (v === null) return null;
    if (qMin !== undefined && q && !(q[k] >= qMin)) return null;
    if (from !== undefined && !(t[k] >= from)) return null;
    return v * scale;
  });
}

// Traces tagged meta.channel (and meta.scale, meta.job) are redrawn from /series on zoom. With
// refine, a plot that opens on a window (the powered ascent) is redrawn at once from the samples
// of that window: the first draw's samples span the whole flight (returns when redrawn).
export function attachZoom(div, defaultJob, { refine = false } = {}) {
  const tagged = div.data.map((tr, i) => [i, tr.meta || {}]).filter(([, m]) => m.channel);
  if (!tagged.length) return Promise.resolve();
  let sequence = 0;
  div.dataset.zoomQueries = "0";
  const load = async (win, counted) => {
    const mine = ++sequence;
    const byJob = new Map();
    for (const [i, m] of tagged) {
      const job = m.job || defaultJob;
      if (!byJob.has(job)) byJob.set(job, []);
      byJob.get(job).push([i, m]);
    }
    const xs = [];
    const ys = [];
    const indices = [];
    for (const [job, traces] of byJob) {
      const wanted = new Set(traces.map(([, m]) => m.channel));
      if (traces.some(([, m]) => m.mask?.q_min_Pa !== undefined)) wanted.add("q_Pa");
      const out = await api(`/results/${job}/series`, { query: { channels: [...wanted].join(","),
        t0: win.t0 ?? undefined, t1: win.t1 ?? undefined, n: ZOOM_POINTS } });
      for (const [i, m] of traces) {
        indices.push(i);
        xs.push(out.series.time_s);
        ys.push(masked(out.series, m));
      }
    }
    if (mine !== sequence) return;
    const Plotly = await plotly();
    await Plotly.restyle(div, { x: xs, y: ys }, indices);
    div.dataset.window = win.t0 === null ? "all" : `${win.t0},${win.t1}`;
    if (counted) div.dataset.zoomQueries = String(Number(div.dataset.zoomQueries) + 1);
  };
  div.on("plotly_relayout", async (ev) => {
    const win = zoomWindow(ev);
    if (win !== undefined) await load(win, true);
  });
  const range = div.layout.xaxis && div.layout.xaxis.autorange === false && div.layout.xaxis.range;
  return refine && range ? load({ t0: Number(range[0]), t1: Number(range[1]) }, false)
    : Promise.resolve();
}
