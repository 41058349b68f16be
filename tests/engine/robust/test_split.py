"""``engine.robust.split.on_two_cores``: the per-point work in order, half of it in a forked
child, the same as in one process; a child's error raised here."""

import os

import pytest

from engine.robust import split


def test_two_cores_give_the_items_in_order_with_half_from_the_child():
    parent = os.getpid()
    ticks = []
    out = split.on_two_cores(lambda i: (i * i, os.getpid() == parent), range(7), ticks.append)
    assert [v for v, _ in out] == [i * i for i in range(7)]
    if split.can_fork():
        assert [here for _, here in out] == [True] * 4 + [False] * 3
    assert ticks[-1] == 7


def test_a_childs_error_is_raised_here_and_one_core_runs_everything_here(monkeypatch):
    def work(i):
        if i == 5:
            raise ValueError("point 5: no loop")
        return i

    with pytest.raises(ValueError, match="point 5"):
        split.on_two_cores(work, range(6))
    monkeypatch.setattr(split, "can_fork", lambda: False)
    parent = os.getpid()
    assert split.on_two_cores(lambda i: os.getpid() == parent, range(4)) == [True] * 4
