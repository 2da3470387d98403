"""Encoding presets and switches: every one documented in encodings/README.md."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from smtplan_amao.encoding_config import EncodingConfig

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
