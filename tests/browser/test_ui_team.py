"""The team page in headless Chromium: members (an admin adds, changes, removes; a viewer only
reads) and the caller's API keys (created in the UI, used from Python, revoked in the UI)."""

from __future__ import annotations

import secrets

from support.accounts import make_member
from support.browser import playwright_api

expect = playwright_api().expect

from support.ui_steps import login  # noqa: E402


def _open_team(page, server, member):
    login(page, server, member)
    page.click("#nav a:text-is('Team')")
    page.wait_for_url("**/#/team*")
    expect(page.locator("#nav a.active")).to_have_text("Team")
    expect(page.locator("#members")).to_contain_text(member.username)


def _roles(http, admin) -> dict[str, str]:
    r = http.get(f"/api/v1/teams/{admin.team_id}/members", headers=admin.headers)
    assert r.status_code == 200, r.text
    return {m["username"]: m["role"] for m in r.json()}


def _submit_member(page, username, role="viewer", password=""):
    form = page.locator("#add-member")
    form.locator("input[name=username]").fill(username)
    form.locator("select[name=role]").select_option(role)
    form.locator("input[name=password]").fill(password)
    form.locator("button[type=submit]").click()
    return form


def _add_errors_in_place(page, shots):
    newcomer = f"newcomer-{secrets.token_hex(3)}"
    form = _submit_member(page, newcomer)
    expect(form.locator(".form-error")).to_contain_text("give a password to create them")
    form = _submit_member(page, newcomer, password="short")
    expect(form.locator('[data-error-for="password"]')).to_contain_text("at least 8")
    expect(form.locator(".form-field.has-error")).to_have_count(1)
    shots(page, "21-team-add-member-errors")


def test_admin_manages_members(page, server, http, db_engine_ui, admin, shots):
    outsider = make_member(db_engine_ui, "viewer")  # a user of another team
    _open_team(page, server, admin)
    expect(page.locator("#my-role")).to_have_text("your role: admin")
    shots(page, "20-team-admin")
    _add_errors_in_place(page, shots)

    status = page.locator("#members-status")
    form = _submit_member(page, outsider.username, "viewer")
    expect(status).to_contain_text(f"{outsider.username} was added as viewer")
    expect(form.locator(".form-error")).to_be_empty()
    expect(form.locator("input[name=username]")).to_have_value("")
    row = page.locator("#members tbody tr", has_text=outsider.username)
    expect(row.locator("td").nth(2)).not_to_have_text("–")  # member since
    assert _roles(http, admin)[outsider.username] == "viewer"

    row.locator("select").select_option("editor")
    expect(status).to_contain_text(f"{outsider.username} is now editor")
    assert _roles(http, admin)[outsider.username] == "editor"

    own = page.locator(f'#members select[data-user="{admin.user_id}"]')
    own.select_option("viewer")
    expect(status).to_contain_text("a team keeps at least one admin")
    expect(own).to_have_value("admin")
    assert _roles(http, admin)[admin.username] == "admin"

    row.locator("button[data-action=remove]").click()
    expect(row.locator(".confirm-question")).to_contain_text(f"Remove {outsider.username} from")
    shots(page, "22-team-remove-confirm")
    row.locator("button[data-confirm=no]").click()
    expect(row.locator("button[data-action=remove]")).to_be_visible()
    assert outsider.username in _roles(http, admin)
    row.locator("button[data-action=remove]").click()
    row.locator("button[data-confirm=yes]").click()
    expect(status).to_contain_text(f"{outsider.username} was removed from the team")
    expect(page.locator("#members tbody tr", has_text=outsider.username)).to_have_count(0)
    assert outsider.username not in _roles(http, admin)


def test_admin_steps_down(page, server, db_engine_ui, shots):
    """Changing one's own role reloads the session: the page turns read-only at once."""
    boss = make_member(db_engine_ui, "admin")
    deputy = make_member(db_engine_ui, "admin", boss.team_id)
    _open_team(page, server, boss)
    expect(page.locator("#members")).to_contain_text(deputy.username)
    page.locator(f'#members select[data-user="{boss.user_id}"]').select_option("editor")
    expect(page.locator("#my-role")).to_have_text("your role: editor")
    expect(page.locator("#add-member")).to_have_count(0)
    expect(page.locator("#members select")).to_have_count(0)
    expect(page.locator("#team-switcher option:checked")).to_contain_text("(editor)")


def test_api_key_lifecycle(page, server, http, admin, shots):
    page.context.grant_permissions(["clipboard-read", "clipboard-write"], origin=server)
    _open_team(page, server, admin)
    name = f"ci-{secrets.token_hex(3)}"
    page.fill("#new-key input[name=name]", name)
    page.click("#new-key button[type=submit]")
    box = page.locator("#new-key-box")
    expect(box).to_contain_text("it is not shown again")
    key = page.locator("#new-key-value").input_value()
    assert len(key) > 20
    page.click("#copy-key")
    expect(page.locator("#copy-status")).to_have_text("Copied.")
    assert page.evaluate("navigator.clipboard.readText()") == key
    row = page.locator("#api-keys tbody tr", has_text=name)
    expect(row).to_contain_text(key[:12])
    expect(row).to_contain_text("active")
    assert key not in page.locator("#api-keys").inner_text()
    shots(page, "23-team-new-key")

    bearer = {"Authorization": f"Bearer {key}"}
    me = http.get("/api/v1/auth/me", headers=bearer)
    assert me.status_code == 200, me.text
    assert me.json()["username"] == admin.username

    row.locator("button[data-action=revoke]").click()
    expect(row.locator(".confirm-question")).to_contain_text("stop working")
    row.locator("button[data-confirm=yes]").click()
    expect(page.locator("#api-keys-status")).to_contain_text(f"“{name}” was revoked")
    expect(row).to_contain_text("revoked")
    expect(row.locator("button[data-action=revoke]")).to_have_count(0)
    shots(page, "24-team-key-revoked")
    assert http.get("/api/v1/auth/me", headers=bearer).status_code == 401
    assert http.get("/api/v1/auth/me", headers=admin.headers).status_code == 200

    page.reload()
    expect(page.locator("#api-keys")).to_contain_text(name)
    expect(page.locator("#new-key-value")).to_have_count(0)  # shown once only


def test_viewer_sees_team_read_only(page, server, editor, viewer, shots):
    _open_team(page, server, viewer)
    members = page.locator("#members")
    expect(members).to_contain_text(editor.username)
    expect(page.locator("#my-role")).to_have_text("your role: viewer")
    expect(page.locator("#add-member")).to_have_count(0)
    expect(members.locator("select, button, input")).to_have_count(0)
    expect(page.locator("#new-key")).to_be_visible()  # one's own keys stay one's own
    shots(page, "25-team-viewer")
