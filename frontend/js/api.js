// The REST API client: JSON in and out, problem+json errors, team chosen by X-Team.

const BASE = "/api/v1";
const TEAM_KEY = "ascent.team";

export class ApiError extends Error {
  constructor(status, problem) {
    super(problem.detail || problem.title || `HTTP ${status}`);
    this.status = status;
    this.problem = problem;
    this.errors = problem.errors || [];
  }
}

export function currentTeam() {
  return localStorage.getItem(TEAM_KEY) || "";
}

export function setTeam(id) {
  if (id) localStorage.setItem(TEAM_KEY, String(id));
  else localStorage.removeItem(TEAM_KEY);
}

export async function api(path, { method = "GET", body, query, team = true } = {}) {
  const url = new URL(BASE + path, location.origin);
  for (const [k, v] of Object.entries(query || {})) {
    if (v !== undefined && v !== null && v !== "") url.searchParams.set(k, v);
  }
  const headers = { Accept: "application/json" };
  if (team && currentTeam()) headers["X-Team"] = currentTeam();
  if (body !== undefined) headers["Content-Type"] = "application/json";
  const resp = await fetch(url, {
    method, headers, credentials: "same-origin",
    body: body === undefined ? undefined : JSON.stringify(body),
  });
  if (resp.status === 204) return null;
  const text = await resp.text();
  let data = null;
  try { data = text ? JSON.parse(text) : null; } catch { data = { detail: text }; }
  if (!resp.ok) throw new ApiError(resp.status, data || {});
  return data;
}

// EventSource cannot send headers: the team goes in the query.
export function eventsUrl(jobId) {
  const url = new URL(`${BASE}/jobs/${jobId}/events`, location.origin);
  if (currentTeam()) url.searchParams.set("team", currentTeam());
  return url.toString();
}

export function artifactUrl(url) {
  const u = new URL(url, location.origin);
  if (currentTeam()) u.searchParams.set("team", currentTeam());
  return u.toString();
}
