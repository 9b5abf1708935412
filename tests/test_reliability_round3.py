"""Issue 23 ("never silently wrong, round three"): one test per class of the probe.

Each test asserts against a source: the number from the un-broken input, a closed form, or the
field and value an error must name.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import railstab
from railstab.analysis.linear import critical_speed

RSGEO = Path(os.environ.get("RAILSTAB_REFERENCE") or
             Path(__file__).resolve().parents[2] / "shared" / "reference") / "dytsi" / \
    "RSGEO_1o40.dat"
needs_rsgeo = pytest.mark.skipif(not RSGEO.is_file(), reason="DYTSI's RSGEO table is absent")


def one_error_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("railstab: error:"), err
    return lines[0]


# ------------------------------------------------------------------ empty and null values

@pytest.mark.parametrize("assignment", [
    "contact.friction=", "contact.friction=null", "contact.friction=~",
    "springs.primary_*.stiffness=", "contact.flange_clearance=", "contact.friction= ",
])
def test_an_empty_or_null_set_value_is_refused(cli, assignment):
    code, _, err = cli("critical", "bogie6", "--set", assignment)
    assert code == 2
    line = one_error_line(err)
    key = assignment.split("=")[0].replace("*", "ws1")
    assert f"--set {key}" in line and "would put back the default" in line


def test_an_empty_value_in_a_vehicle_file_is_refused(tmp_path):
    from railstab.vehicle.load import read_parameters, to_yaml

    text = to_yaml(read_parameters("bogie6"))
    assert "  friction: 0.2\n" in text  # bogie6's μ (the default is 0.3)
    path = tmp_path / "b.yaml"
    path.write_text(text.replace("  friction: 0.2\n", "  friction:\n"))
    with pytest.raises(ValueError, match=r"contact.friction: empty value .* default 0.3"):
        railstab.load(path)
    # a key whose default is "none" may be written as null: what show --yaml writes reads back
    assert "wheel_worn: null" in text
    path.write_text(text)
    assert read_parameters(path) == read_parameters("bogie6")


# ------------------------------------------------------------------ duplicate keys

def test_a_duplicate_key_in_a_vehicle_file_is_refused_with_file_line_and_key(cli, tmp_path):
    from railstab.vehicle.load import read_parameters, to_yaml

    lines = to_yaml(read_parameters("bogie6")).splitlines()
    at = next(i for i, ln in enumerate(lines) if ln.strip() == "mass: 2500.0")
    lines.insert(at + 1, lines[at].replace("2500.0", "25.0"))
    path = tmp_path / "dup.yaml"
    path.write_text("\n".join(lines) + "\n")
    code, _, err = cli("critical", str(path))
    assert code == 2
    line = one_error_line(err)
    assert f"dup.yaml: line {at + 2}: duplicate key 'mass' (first at line {at + 1})" in line


def test_a_merge_key_may_still_be_overridden():
    from railstab.vehicle.schema import load_yaml

    assert load_yaml("a: &a {x: 1}\nb:\n  <<: *a\n  x: 2\n") == {"a": {"x": 1}, "b": {"x": 2}}


# ------------------------------------------------------------------ external tables

def smooth_table(step: float, lo: float = -0.03, hi: float = 0.03, y_unit: str = "m",
                 gamma_unit: str = "rad") -> str:
    """A generic CSV table of a smooth wheel (r = r0 + λy + κy²), y in ``y_unit``."""
    n = int(round((hi - lo) / step)) + 1
    y = lo + step * np.arange(n)
    r = 0.46 + 0.2 * y + 1.5 * y ** 2
    gamma = 0.2 + 3.0 * y
    sy = {"m": 1.0, "mm": 1e3}[y_unit]
    sg = {"rad": 1.0, "deg": 180.0 / np.pi}[gamma_unit]
    head = f"y [{y_unit}],r [m],gamma [{gamma_unit}],yc [m],A [1/m],B [1/m]"
    rows = [f"{float(a * sy)!r},{float(b)!r},{float(c * sg)!r},{float(0.75 - 0.1 * a)!r},"
            f"1.09,{float(3.0 + 20.0 * a * a)!r}" for a, b, c in zip(y, r, gamma, strict=True)]
    return head + "\n" + "\n".join(rows) + "\n"


def table_speed(path: Path, *extra: str) -> float:
    m = railstab.load("coach", ["contact.profile=table", f"contact.table_file={path}", *extra])
    return critical_speed(m, v_min=10.0, v_max=150.0).critical_speed_ms


@pytest.fixture(scope="module")
def fine_speed(tmp_path_factory):
    path = tmp_path_factory.mktemp("tables") / "fine.csv"
    path.write_text(smooth_table(1e-4))
    return table_speed(path)


@pytest.mark.parametrize(("y_unit", "gamma_unit"), [("mm", "rad"), ("m", "deg"), ("mm", "deg")])
def test_a_declared_unit_of_a_csv_table_is_converted(tmp_path, fine_speed, y_unit, gamma_unit):
    path = tmp_path / "t.csv"
    path.write_text(smooth_table(1e-4, y_unit=y_unit, gamma_unit=gamma_unit))
    assert table_speed(path) == pytest.approx(fine_speed, rel=1e-9)


def test_an_unknown_unit_of_a_csv_table_is_refused(tmp_path):
    from railstab.geometry.external import read_table_csv

    path = tmp_path / "t.csv"
    path.write_text(smooth_table(1e-4).replace("gamma [rad]", "gamma [grad]"))
    with pytest.raises(ValueError, match=r"t.csv: line 1: column 'gamma': unit 'grad' is not "
                                         r"one of rad, deg"):
        read_table_csv(path)


@pytest.mark.parametrize(("step", "lo"), [(2e-3, -0.03), (1e-3, -0.025), (4e-3, -0.03)])
def test_a_coarse_table_is_refused_unless_resampled_and_then_gives_the_fine_speed(
        tmp_path, fine_speed, step, lo):
    path = tmp_path / "coarse.csv"
    path.write_text(smooth_table(step, lo=lo))
    with pytest.raises(ValueError, match=rf"rows are {step * 1e3:g} mm apart, more than the "
                                         r"±0.1 mm of the linearisation \(contact.derivative"):
        table_speed(path)
    # the grid no longer overshoots the file's rows by rounding ("not finite at row 0"), and
    # the spline of a smooth wheel gives the fine table's speed
    assert table_speed(path, "contact.table_resample_step=2.5e-5") == \
        pytest.approx(fine_speed, rel=1e-6)


def test_a_table_railstab_writes_is_read_back(tmp_path):
    from railstab.vehicle.contact_geometry import contact_table_for
    from railstab.vehicle.load import read_parameters

    table = contact_table_for(read_parameters("coach")["contact"])
    path = table.to_csv(tmp_path / "own.csv")  # what railstab contact-table writes
    assert path.read_text().startswith("# railstab contact table, format 1")
    own = critical_speed(railstab.load("coach"), v_min=20.0, v_max=100.0)
    back = critical_speed(railstab.load("coach", ["contact.profile=table",
                                                  f"contact.table_file={path}"]),
                          v_min=20.0, v_max=100.0)
    assert back.critical_speed_ms == pytest.approx(own.critical_speed_ms, rel=1e-12)


def test_the_contact_table_command_output_reads_back(cli, tmp_path):
    path = tmp_path / "t.csv"
    code, _, err = cli("contact-table", "S1002", "60E1", "--y-max", "10mm", "--step", "0.1mm",
                       "-o", str(path))
    assert code == 0, err
    code, _, err = cli("critical", "coach", "--set", "contact.profile=table", "--set",
                       f"contact.table_file={path}", "--json")
    assert code == 0, err


def test_a_table_with_a_header_and_no_rows_is_refused(tmp_path):
    from railstab.geometry.external import read_table_csv

    path = tmp_path / "empty.csv"
    path.write_text(smooth_table(1e-3).splitlines()[0] + "\n")
    with pytest.raises(ValueError, match="empty.csv: a header and no data rows"):
        read_table_csv(path)


def test_a_short_csv_row_is_refused_with_its_line(tmp_path):
    from railstab.geometry.external import read_table_csv

    lines = smooth_table(1e-3).splitlines()
    lines[7] = ",".join(lines[7].split(",")[:4])
    path = tmp_path / "short.csv"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match="short.csv: line 8: expected 6 values .* got 4"):
        read_table_csv(path)


def test_the_resample_step_obeys_the_row_limit(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text(smooth_table(1e-3))
    with pytest.raises(ValueError, match=r"contact.table_resample_step: 600,001 rows .* limit "
                                         r"of 20,001"):
        railstab.load("coach", ["contact.profile=table", f"contact.table_file={path}",
                                "contact.table_resample_step=1e-7"])


@needs_rsgeo
def test_a_malformed_rsgeo_row_is_refused_not_skipped(tmp_path):
    from railstab.geometry.external import read_rsgeo

    lines = RSGEO.read_text().splitlines()
    near = [k for k, line in enumerate(lines) if line.split() and
            line.split()[0][0] in "-0123456789" and abs(float(line.split()[0])) < 6e-4][:100]
    cut = [" ".join(line.split()[:12]) if k in near else line for k, line in enumerate(lines)]
    first = near[0] + 1
    path = tmp_path / "cut.dat"
    path.write_text("\n".join(cut) + "\n")
    with pytest.raises(ValueError, match=rf"cut.dat: line {first}: expected 13 numbers, got 12"):
        read_rsgeo(path)
