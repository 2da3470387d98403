"""Encoding presets and switches: every one documented in encodings/README.md."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from smtplan_amao.encoding_config import (
    EncodingConfig,
    load_preset,
    member_names,
    portfolios,
    presets,
)
from smtplan_amao.errors import InputError

ENCODINGS = Path(__file__).parent.parent / "encodings"


def _table_names() -> set[str]:
    """The backquoted names in the first column of the README's tables."""
    names: set[str] = set()
    for line in (ENCODINGS / "README.md").read_text().splitlines():
        if line.startswith("| `"):
            first = line.split("|")[1]
            names.update(part for k, part in enumerate(first.split("`")) if k % 2)
    return names


def test_every_switch_has_a_row() -> None:
    fields = {f.name for f in dataclasses.fields(EncodingConfig)} - {"name", "description"}
    assert fields - _table_names() == set()


def test_every_preset_file_has_a_row() -> None:
    files = {p.name for p in ENCODINGS.glob("*.toml")}
    assert files - _table_names() == set()


def test_a_nonlinear_table_is_read_and_checked(tmp_path: Path) -> None:
    path = tmp_path / "mixed.toml"
    path.write_text(
        'random_seed = 7\n[nonlinear]\nbackend = "yices"\nrandom_seed = 0\n'
        "[nonlinear.z3_options]\nrandom_seed = 3\n"
    )
    config = load_preset(path)
    assert config.random_seed == 7 and config.backend == ""
    assert dict(config.nonlinear) == {
        "backend": "yices",
        "random_seed": 0,
        "z3_options": (("random_seed", 3),),
    }
    for text, word in [
        ('[nonlinear]\nbakend = "yices"\n', "bakend"),
        ('[nonlinear]\nname = "other"\n', "name"),
        ("[nonlinear]\ncascade_depth = 0\n", "cascade_depth"),
        ('backend = "cvc9"\n', "cvc9"),
    ]:
        path.write_text(text)
        with pytest.raises(InputError, match=word):
            load_preset(path)


def test_a_portfolio_file_names_its_members(tmp_path: Path) -> None:
    (tmp_path / "fast.toml").write_text('goal_agenda = true\ndescription = "one"\n')
    (tmp_path / "pair.toml").write_text('description = "two"\nportfolio = ["default", "fast"]\n')
    assert sorted(presets(tmp_path)) == ["default", "fast"]  # a portfolio is no preset
    assert portfolios(tmp_path)["pair"].members == ("default", "fast")
    assert member_names("pair", tmp_path) == ["default", "fast"]
    assert member_names("fast, pair", tmp_path) == ["fast", "default", "fast"]
    with pytest.raises(InputError, match="unknown encoding preset"):
        member_names("pair,nope", tmp_path)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('portfolio = ["default", "nope"]\n', "bad portfolio"),
        ("portfolio = []\n", "bad portfolio"),
        ('portfolio = "default"\n', "bad portfolio"),
        ('portfolio = ["default"]\ngoal_agenda = true\n', "unknown keys in portfolio"),
    ],
)
def test_a_bad_portfolio_file_is_an_input_error(tmp_path: Path, text: str, message: str) -> None:
    (tmp_path / "pair.toml").write_text(text)
    with pytest.raises(InputError, match=message):
        portfolios(tmp_path)


def test_the_shipped_race_runs_two_shipped_presets() -> None:
    assert member_names("race") == ["agenda-widen-hold", "agenda-seed-yices"]


def test_a_preset_file_changed_on_disk_is_read_again(tmp_path: Path) -> None:
    # the registries are read once per state of the directory's files, not once per run
    path = tmp_path / "fast.toml"
    path.write_text("random_seed = 1\n")
    assert presets(tmp_path)["fast"].random_seed == 1
    path.write_text("random_seed = 22\n")
    assert presets(tmp_path)["fast"].random_seed == 22
    (tmp_path / "pair.toml").write_text('portfolio = ["fast"]\n')
    assert member_names("pair", tmp_path) == ["fast"]
