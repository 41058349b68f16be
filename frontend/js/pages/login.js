// Password sign-in.
import { api } from "../api.js";
import { clear, h } from "../dom.js";

export function loginPage(root, ctx, onSignedIn) {
  const error = h("p", { class: "field-error", role: "alert" });
  const form = h("form", { class: "card login", id: "login-form", onsubmit: async (e) => {
    e.preventDefault();
    error.textContent = "";
    const data = new FormData(form);
    try {
      await api("/auth/login", { method: "POST", team: false,
        body: { username: data.get("username"), password: data.get("password") } });
      onSignedIn();
    } catch (err) {
      error.textContent = err.message;
    }
  } },
  h("h1", {}, "Sign in to Ascent"),
  h("label", {}, "User name", h("input", { name: "username", autocomplete: "username",
    required: true, autofocus: true })),
  h("label", {}, "Password", h("input", { name: "password", type: "password",
    autocomplete: "current-password", required: true })),
  error,
  h("button", { type: "submit", class: "primary" }, "Sign in"),
  h("p", { class: "muted small" },
    "Embedded mode prints a one-time sign-in link on first start."));
  clear(root, h("div", { class: "center" }, form));
}
