// User names of the current team's members (user id -> name), fetched once per page context.
import { api } from "./api.js";

export async function memberNames(ctx) {
  const key = String(ctx.team.id);
  ctx.memberCache = ctx.memberCache || {};
  if (!ctx.memberCache[key]) {
    ctx.memberCache[key] = api(`/teams/${ctx.team.id}/members`)
      .then((rows) => Object.fromEntries(rows.map((m) => [m.user_id, m.username])))
      .catch(() => ({}));
  }
  return ctx.memberCache[key];
}

export function flash(message) {
  if (message === undefined) {
    const text = sessionStorage.getItem("ascent.flash");
    sessionStorage.removeItem("ascent.flash");
    return text;
  }
  sessionStorage.setItem("ascent.flash", message);
  return message;
}
