"""The element table of docs/vehicle.md is the one generated from the vehicle-file schema, and
it lists every key of every element type built from a section."""

from pathlib import Path

import pytest

from railstab.vehicle.element_table import (
    BEGIN,
    END,
    documented_table,
    element_table,
    replace_table,
)
from railstab.vehicle.elements import element_types, entry_spec

DOC = Path(__file__).resolve().parents[1] / "docs" / "vehicle.md"


def test_the_documented_table_is_the_generated_one():
    documented = documented_table(DOC.read_text(encoding="utf-8"))
    assert documented == element_table(), (
        "docs/vehicle.md: the element table is stale; run "
        "`python -m railstab.vehicle.element_table docs/vehicle.md`")


def test_the_table_has_a_row_per_key_with_its_unit():
    rows = [[c.strip().strip("`") for c in line.strip("|").split(" | ")]
            for line in element_table().splitlines()[2:]]
    listed = {(r[0], r[1], r[2]): r[4] for r in rows}
    expected = {(c.section, c.kind, k): (f.unit or "-") for c in element_types()
                if c.section is not None for k, f in entry_spec(c).items()}
    assert listed == expected
    assert listed[("dampers", "maxwell", "series_stiffness")] == "N/m"
    assert listed[("stops", "table_stop", "force")] == "N"


def test_replace_needs_the_markers():
    assert documented_table(replace_table(f"a\n{BEGIN}\nold\n{END}\nb")) == element_table()
    with pytest.raises(ValueError, match="markers"):
        replace_table("no markers here")
