"""Members carry the date they joined the team (``since``); a role change keeps it."""

from __future__ import annotations

from datetime import UTC, datetime, timedelta


def _parse(value: str) -> datetime:
    d = datetime.fromisoformat(value.replace("Z", "+00:00"))
    return d if d.tzinfo else d.replace(tzinfo=UTC)


def test_member_since(client, member):
    adm = member("admin")
    other = member("viewer")
    url = f"/api/v1/teams/{adm.team_id}/members"
    added = client.post(url, json={"username": other.username, "role": "viewer"},
                        headers=adm.headers)
    assert added.status_code == 201, added.text
    since = _parse(added.json()["since"])
    assert abs(datetime.now(UTC) - since) < timedelta(minutes=5)
    changed = client.patch(f"{url}/{other.user_id}", json={"role": "editor"}, headers=adm.headers)
    assert changed.json()["role"] == "editor"
    assert _parse(changed.json()["since"]) == since
    rows = {m["username"]: m for m in client.get(url, headers=adm.headers).json()}
    assert _parse(rows[other.username]["since"]) == since
    assert rows[adm.username]["since"] is not None
