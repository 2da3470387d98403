"""Memos on an argument's identity: one answer per object, equal objects apart."""

from __future__ import annotations

from smtplan_amao.identity import by_identity


def _counting(size: int = 1 << 16):
    calls: list[object] = []

    @by_identity(size)
    def names(cond: tuple[str, ...]) -> frozenset[str]:
        calls.append(cond)
        return frozenset(cond)

    return names, calls


def test_an_object_is_asked_once() -> None:
    names, calls = _counting()
    cond = ("a", "b")
    assert names(cond) == {"a", "b"}
    assert names(cond) is names(cond)
    assert len(calls) == 1


def test_equal_objects_are_asked_apart() -> None:
    names, calls = _counting()
    first, second = ["a"], ["a"]  # equal, not the same object
    names(tuple(first))
    names(tuple(second))
    assert len(calls) == 2


def test_the_object_is_kept_so_its_id_is_not_reused() -> None:
    names, calls = _counting()
    for n in range(50):  # each tuple dropped by the caller at once: without the keep,
        names((f"x{n}",))  # a new one could take its id and get its answer
    assert [names((f"x{n}",)) for n in range(50)] == [frozenset({f"x{n}"}) for n in range(50)]


def test_a_full_table_starts_again() -> None:
    names, calls = _counting(size=2)
    kept = [("a",), ("b",), ("c",)]
    for cond in kept:
        names(cond)
    names(kept[0])  # cleared when the third came: asked again
    assert len(calls) == 4
