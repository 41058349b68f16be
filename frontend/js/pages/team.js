// Team page: the current team's members (an admin adds, changes roles and removes them) and
// the caller's own API keys (a new key is shown once; revoke). Server errors show in place.
import { api, ApiError } from "../api.js";
import { card, clear, fmtDate, h, notice, table } from "../dom.js";

const ROLES = ["viewer", "editor", "admin"];

// --- errors and confirmations ------------------------------------------------------------

function clearErrors(box, form) {
  clear(box);
  for (const slot of form ? form.querySelectorAll(".field-error") : []) slot.textContent = "";
  for (const el of form ? form.querySelectorAll(".has-error") : []) el.classList.remove("has-error");
}

// The problem+json detail goes in ``box``; each field error at its field of ``form``.
function showError(box, err, form = null) {
  clearErrors(box, form);
  const errors = err instanceof ApiError ? err.errors : [];
  const unplaced = errors.filter((e) => {
    const slot = form && form.querySelector(`[data-error-for="${CSS.escape(e.path || "")}"]`);
    if (!slot) return true;
    slot.textContent = slot.textContent ? `${slot.textContent}; ${e.message}` : e.message;
    slot.parentElement.classList.add("has-error");
    return false;
  });
  clear(box, h("div", { class: "notice notice-error", role: "alert" }, err.message || String(err),
    unplaced.length ? h("ul", {}, unplaced.map((e) => h("li", {},
      e.path ? h("code", {}, e.path) : null, e.path ? ": " : "", e.message))) : null));
}

function showOk(box, text) {
  clear(box, notice(text, "ok"));
}

// A button that asks before it acts: "Remove" becomes "Remove alice? [Yes, remove] [Cancel]".
function confirmButton(label, question, onYes, attrs = {}) {
  const wrap = h("span", { class: "confirm" });
  const idle = () => clear(wrap, h("button", { type: "button", class: "small", ...attrs,
    onclick: ask }, label));
  function ask() {
    const yes = h("button", { type: "button", class: "small danger", "data-confirm": "yes",
      onclick: async () => {
        yes.disabled = true;
        try { await onYes(); } finally { if (wrap.isConnected) idle(); }
      } }, `Yes, ${label.toLowerCase()}`);
    clear(wrap, h("span", { class: "confirm-question" }, question), yes,
      h("button", { type: "button", class: "small", "data-confirm": "no", onclick: idle }, "Cancel"));
    yes.focus();
  }
  idle();
  return wrap;
}

// A labelled input with its own error slot (``data-error-for`` is the field path).
function labelled(text, control) {
  return h("label", { class: "form-field" }, h("span", { class: "label" }, text), control,
    h("span", { class: "field-error", "data-error-for": control.name, role: "alert" }));
}

// --- members -------------------------------------------------------------------------------

function forgetNames(ctx) {
  if (ctx.memberCache) delete ctx.memberCache[String(ctx.team.id)];
}

function roleSelect(m, onChange) {
  return h("select", { name: "role", "aria-label": `Role of ${m.username}`,
    dataset: { user: m.user_id }, onchange: (e) => onChange(m, e.target) },
  ROLES.map((r) => h("option", { value: r, selected: r === m.role }, r)));
}

function memberRows(ctx, members, admin) {
  return members.map((m) => {
    const me = m.user_id === ctx.me.id;
    const name = [m.username, me ? h("span", { class: "muted" }, " (you)") : null];
    const when = fmtDate(m.since);
    if (!admin) return [name, h("span", { class: "badge" }, m.role), when];
    return [name, roleSelect(m, admin.changeRole), when,
      confirmButton("Remove", `Remove ${m.username} from ${ctx.team.name}?`,
        () => admin.remove(m), { dataset: { action: "remove", user: m.user_id } })];
  });
}

function addMemberForm(onSubmit) {
  const form = h("form", { id: "add-member", class: "inline-form", novalidate: true,
    onsubmit: (e) => { e.preventDefault(); onSubmit(form); } },
  labelled("User name", h("input", { name: "username", required: true, autocomplete: "off" })),
  labelled("Role", h("select", { name: "role" }, ROLES.map((r) => h("option", { value: r }, r)))),
  labelled("Password (only to create a new user)", h("input", { name: "password",
    type: "password", autocomplete: "new-password" })),
  h("button", { type: "submit", class: "primary" }, "Add member"),
  h("div", { class: "form-error" }));
  return form;
}

function membersCard(ctx) {
  const teamId = ctx.team.id;
  const status = h("div", { id: "members-status" });
  const list = h("div", {});
  const path = `/teams/${teamId}/members`;

  // Changing one's own role or membership changes what this page may show: reload the session.
  async function after(m, message) {
    forgetNames(ctx);
    if (m.user_id === ctx.me.id) { ctx.reload(); return; }
    showOk(status, message);
    await load();
  }

  const admin = ctx.team.role !== "admin" ? null : {
    async changeRole(m, select) {
      try {
        const out = await api(`${path}/${m.user_id}`, { method: "PATCH", body: { role: select.value } });
        await after(m, `${out.username} is now ${out.role}.`);
      } catch (err) {
        select.value = m.role;
        showError(status, err);
      }
    },
    async remove(m) {
      try {
        await api(`${path}/${m.user_id}`, { method: "DELETE" });
        await after(m, `${m.username} was removed from the team.`);
      } catch (err) {
        showError(status, err);
      }
    },
  };

  async function load() {
    const members = await api(path);
    clear(list, table(admin ? ["User", "Role", "Member since", ""] : ["User", "Role", "Member since"],
      memberRows(ctx, members, admin), { id: "members" }));
  }

  async function add(f) {
    const data = new FormData(f);
    const body = { username: data.get("username").trim(), role: data.get("role") };
    if (data.get("password")) body.password = data.get("password");
    const box = f.querySelector(".form-error");
    clearErrors(box, f);
    clear(status);
    try {
      const out = await api(path, { method: "POST", body });
      f.reset();
      forgetNames(ctx);
      showOk(status, `${out.username} was added as ${out.role}.`);
      await load();
    } catch (err) {
      showError(box, err, f);
    }
  }

  const form = admin ? addMemberForm(add) : null;
  const el = card("Members", status, list, form ? h("h3", {}, "Add a member") : null, form,
    admin ? null : h("p", { class: "muted small" },
      "Only an admin of the team adds, changes or removes members."));
  return { el, load };
}

// --- API keys ------------------------------------------------------------------------------

async function copyText(input, note) {
  try {
    await navigator.clipboard.writeText(input.value);
    note.textContent = "Copied.";
  } catch {
    input.select();
    note.textContent = document.execCommand("copy") ? "Copied." : "Select the key and copy it.";
  }
}

function newKeyBox(created, onDone) {
  const input = h("input", { id: "new-key-value", class: "mono key-value", readonly: true,
    value: created.key, "aria-label": "The new API key", onfocus: (e) => e.target.select() });
  const note = h("span", { class: "muted small", id: "copy-status", role: "status" });
  return h("div", { class: "notice notice-warn key-box", id: "new-key-box" },
    h("p", {}, h("strong", {}, `New key “${created.name || created.prefix}”. `),
      "Copy it now: it is not shown again, only its prefix is kept."),
    h("div", { class: "toolbar" }, input,
      h("button", { type: "button", id: "copy-key", onclick: () => copyText(input, note) }, "Copy"),
      note, h("button", { type: "button", class: "link", onclick: onDone }, "Done")),
    h("p", { class: "muted small" }, "Use it as ", h("code", {}, "Authorization: Bearer <key>"),
      " (add ", h("code", {}, "X-Team: <team id>"), " if you are in several teams)."));
}

function keyRows(keys, revoke) {
  return keys.map((k) => [k.name || h("span", { class: "muted" }, "(no name)"),
    h("code", {}, `${k.prefix}…`), fmtDate(k.created_at),
    k.revoked_at ? h("span", { class: "badge state-cancelled" }, `revoked ${fmtDate(k.revoked_at)}`)
      : h("span", { class: "badge state-succeeded" }, "active"),
    k.revoked_at ? "" : confirmButton("Revoke", `Revoke “${k.name || k.prefix}”? Programs using it stop working.`,
      () => revoke(k), { dataset: { action: "revoke", key: k.id } })]);
}

function newKeyForm(onSubmit) {
  const form = h("form", { id: "new-key", class: "inline-form", novalidate: true,
    onsubmit: (e) => { e.preventDefault(); onSubmit(form); } },
  labelled("Name", h("input", { name: "name", maxlength: 100, autocomplete: "off",
    placeholder: "e.g. laptop scripts" })),
  h("button", { type: "submit", class: "primary" }, "Create key"),
  h("div", { class: "form-error" }));
  return form;
}

function keysCard() {
  const status = h("div", { id: "api-keys-status" });
  const fresh = h("div", {});
  const list = h("div", {});

  async function load() {
    const keys = await api("/auth/api-keys", { team: false });
    clear(list, keys.length ? table(["Name", "Prefix", "Created", "State", ""], keyRows(keys, revoke),
      { id: "api-keys" }) : Object.assign(notice("You have no API keys."), { id: "api-keys" }));
  }

  async function revoke(k) {
    try {
      await api(`/auth/api-keys/${k.id}`, { method: "DELETE", team: false });
      showOk(status, `Key “${k.name || k.prefix}” was revoked.`);
      await load();
    } catch (err) {
      showError(status, err);
    }
  }

  async function create(f) {
    const box = f.querySelector(".form-error");
    clearErrors(box, f);
    clear(status);
    try {
      const created = await api("/auth/api-keys", { method: "POST", team: false,
        body: { name: new FormData(f).get("name").trim() } });
      f.reset();
      clear(fresh, newKeyBox(created, () => clear(fresh)));
      await load();
    } catch (err) {
      showError(box, err, f);
    }
  }

  const el = card("My API keys",
    h("p", { class: "muted small" }, "Keys let programs call the REST API as you; they are yours, not the team's."),
    status, fresh, list, h("h3", {}, "Create a key"), newKeyForm(create));
  return { el, load };
}

export async function teamPage(root, { ctx }) {
  const members = membersCard(ctx);
  const keys = keysCard();
  await Promise.all([members.load(), keys.load()]);
  clear(root, h("div", { class: "editor-head" }, h("h1", {}, `Team ${ctx.team.name}`),
    h("span", { class: "badge", id: "my-role" }, `your role: ${ctx.team.role}`)),
  members.el, keys.el);
}
