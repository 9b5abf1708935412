"""Issue 23 ("never silently wrong, round three"): one test per class of the probe.

Each test asserts against a source: the number from the un-broken input, a closed form, or the
field and value an error must name.
"""

from __future__ import annotations

import os
import re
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


# ------------------------------------------------------------------ creep overflow

@pytest.mark.parametrize("law", ["linear", "fastsim", "she", "polach"])
@pytest.mark.parametrize("xi", [1e150, 1e155, 1e308, -1e7])
def test_a_creepage_beyond_the_laws_range_is_refused(cli, law, xi):
    code, _, err = cli("creep", "--law", law, "--xi", repr(xi), "--a", "6mm", "--b", "5mm")
    assert code == 2
    assert one_error_line(err).startswith("railstab: error: --xi: must lie within ±1e+06")
    from railstab.contact import creep_forces

    with pytest.raises(ValueError, match=r"xi must lie in \[-1e\+06, 1e\+06\]"):
        creep_forces(law, xi, 0.0, 0.0, 80e3, 0.006, 0.005, 0.3)


@pytest.mark.parametrize("law", ["fastsim", "she", "polach"])
def test_full_sliding_at_the_largest_creepage_is_mu_n(law):
    from railstab.contact import creep_forces

    # far into full sliding the longitudinal force is the friction limit -μN (Coulomb)
    f = creep_forces(law, 1e6, 0.0, 0.0, 80e3, 0.006, 0.005, 0.3)
    assert f.fx == pytest.approx(-0.3 * 80e3, rel=1e-6)


@pytest.mark.parametrize("value", ["0", "-1%"])
def test_a_creep_curve_needs_a_positive_range(cli, tmp_path, value):
    code, _, err = cli("creep-curve", "--max-creepage", value, "-o", str(tmp_path / "c.png"))
    assert code == 2
    assert one_error_line(err).startswith("railstab: error: --max-creepage: must be > 0")
    assert not list(tmp_path.iterdir())


# ------------------------------------------------------------------ meaningless eigen-solutions

@pytest.mark.parametrize(("value", "needle"), [
    ("1e-30", "bodies.frame.mass: 1e-30 is 6.67e-34 times the largest mass"),
    ("1e308", "bodies.frame.mass: 1e+308 is no vehicle mass"),
])
def test_a_mass_out_of_scale_is_refused_not_reported(cli, value, needle):
    code, _, err = cli("critical", "bogie6", "--set", f"bodies.frame.mass={value}")
    assert code == 2
    assert needle in one_error_line(err)


def test_an_unresolved_instability_verdict_is_refused(monkeypatch):
    from railstab.vehicle import model

    monkeypatch.setattr(model, "MASS_RATIO", 1e-40)  # past the model's own check
    bogie = railstab.load("bogie6", ["bodies.frame.mass=1e-30"])
    with pytest.raises(ValueError, match="eigenvalues at 1 m/s are not resolved"):
        critical_speed(bogie)


def test_a_stiffness_out_of_scale_names_its_key(cli):
    code, _, err = cli("critical", "bogie6", "--set", "springs.primary_ws1.stiffness.x=1e308")
    assert code == 2
    assert "springs.primary_ws1.stiffness[0]: 1e+308 is more than 1e+15" in one_error_line(err)


def test_two_wheelsets_at_the_same_x_are_refused(cli):
    code, _, err = cli("critical", "bogie6", "--set", "wheelsets.ws2.x=1.25")
    assert code == 2
    assert "wheelsets.ws2.x: 1.25 m is where wheelset ws1 is" in one_error_line(err)


# ------------------------------------------------------------------ profile files

@pytest.fixture(scope="module")
def mbench() -> Path:
    path = RSGEO.parents[1] / "profiles" / "MBench_S1002_v3.prw"
    if not path.is_file():
        pytest.skip("the Manchester benchmark wheel is absent")
    return path


def _edit(src: Path, dst: Path, old: str, new: str) -> Path:
    text = src.read_text()
    assert old in text
    dst.write_text(text.replace(old, new))
    return dst


@pytest.mark.parametrize(("value", "needle"), [
    ("0,5", "shift.z must be a number, got '0,5' (a decimal comma? write 0.5)"),
])
def test_a_simpack_header_value_is_read_whole(mbench, tmp_path, value, needle):
    from railstab.geometry import load_profile

    path = _edit(mbench, tmp_path / "w.prw", "shift.z        = +0.000000000000000e+00",
                 f"shift.z = {value}")
    with pytest.raises(ValueError, match=re.escape(needle)):
        load_profile(str(path), "wheel")


@pytest.mark.parametrize(("value", "needle"), [
    ("nan", "units.len.f must be finite, got nan"),
    ("1.0e", "units.len.f must be a number, got '1.0e'"),
])
def test_a_bad_unit_factor_is_refused_at_once(cli, mbench, tmp_path, value, needle):
    path = _edit(mbench, tmp_path / "w.prw", "units.len.f    = +1.000000000000000e+03",
                 f"units.len.f = {value}")
    code, _, err = cli("conicity", str(path), "60E1")
    assert code == 2 and needle in one_error_line(err)


def test_a_profile_in_the_wrong_unit_is_refused_before_the_search(cli, mbench, tmp_path):
    text = mbench.read_text()
    path = tmp_path / "nounits.prw"
    path.write_text("\n".join(ln for ln in text.splitlines() if "units.len.f" not in ln))
    code, _, err = cli("conicity", str(path), "60E1")  # used to hang in the contact search
    assert code == 2
    line = one_error_line(err)
    assert "mm wide, where a wheel profile is about 140 mm" in line
    assert "millimetres read as metres" in line and "units.len.f" in line


@pytest.mark.parametrize(("scale", "needle"), [(1e3, "metres read as millimetres"),
                                                (1e-3, "micrometres read as mm")])
def test_an_ascii_wheel_in_another_unit_names_the_mistake(cli, tmp_path, scale, needle):
    from railstab.geometry.profiles import s1002

    p = s1002(step=1e-3)
    path = tmp_path / "wheel.txt"
    # the reader takes mm: metres are 1000 times too small, micrometres 1000 times too large
    path.write_text("\n".join(f"{float(a) * 1e3 / scale!r} {float(b) * 1e3 / scale!r}"
                              for a, b in zip(p.lateral, p.height, strict=True)))
    code, _, err = cli("conicity", str(path), "60E1")
    assert code == 2
    line = one_error_line(err)
    assert "wheel.txt" in line and needle in line


def test_decimal_commas_and_extra_columns_in_simpack_points_are_refused(mbench, tmp_path):
    from railstab.geometry import load_profile

    lines = mbench.read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.strip().lower() == "point.begin")
    k = next(i for i in range(k + 1, len(lines)) if lines[i].split()
             and not lines[i].strip().startswith("!"))
    y, z = lines[k].split()[:2]
    for new, needle in (((f"{y.replace('.', ',')} {z.replace('.', ',')}"), "a comma in a point"),
                        (f"{y} {z} 1.0 2.0", "expected y z (and an optional weight), got 4")):
        edited = lines.copy()
        edited[k] = new
        path = tmp_path / "w.prw"
        path.write_text("\n".join(edited) + "\n")
        with pytest.raises(ValueError, match=re.escape(f"w.prw: line {k + 1}: {needle}")):
            load_profile(str(path), "wheel")
    # a uniform weight column (SIMPACK's third column) changes nothing: the same profile
    edited = [f"{ln} 1.0" if k <= i and ln.split() and ln.split()[0][0] in "-+0123456789."
              and len(ln.split()) == 2 else ln for i, ln in enumerate(lines)]
    path.write_text("\n".join(edited) + "\n")
    a, b = load_profile(str(mbench), "wheel"), load_profile(str(path), "wheel")
    assert np.array_equal(a.lateral, b.lateral) and np.array_equal(a.height, b.height)


@pytest.mark.parametrize(("width", "needle"), [("1m", "wider than the table's half-width"),
                                               ("0.01mm", "less than the table's step")])
def test_a_smoothing_that_flattens_or_does_nothing_is_refused(cli, tmp_path, width, needle):
    code, _, err = cli("contact-table", "S1002", "60E1", "-o", str(tmp_path / "t.csv"),
                       "--smoothing", width)
    assert code == 2
    line = one_error_line(err)
    assert line.startswith("railstab: error: --smoothing:") and needle in line
    with pytest.raises(ValueError, match=rf"contact.table_smoothing: .* {needle}"):
        railstab.load("coach", ["contact.contact_model=rigid",
                                f"contact.table_smoothing={1.0 if width == '1m' else 1e-5}"])


# ------------------------------------------------------------------ worker processes

def test_the_worker_count_is_capped(cli, tmp_path, monkeypatch):
    from railstab import limits
    from railstab.numerics.executors import check_workers

    cores = os.cpu_count() or 1
    cap = limits.MAX_WORKERS_PER_CORE * cores
    assert check_workers(None) == cores
    assert check_workers(cap) == cap
    assert check_workers(8, points=2) == 2  # never more workers than points
    with pytest.raises(ValueError, match=rf"--workers: {cap + 1:,} is more than"):
        check_workers(cap + 1)
    monkeypatch.chdir(tmp_path)
    code, _, err = cli("sweep", "bogie6", "--param", "contact.friction=0.2:0.3:2",
                       "--workers", "10000")
    assert code == 2
    assert one_error_line(err).startswith("railstab: error: --workers: 10,000 is more than")


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return False


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")
def test_workers_die_with_a_killed_parent(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    script = ("from railstab.numerics.executors import process_pool\n"
              "pool = process_pool(2)\n"
              "print(' '.join(str(p) for p in pool._processes), flush=True)\n"
              "import time; time.sleep(60)\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = str(Path(__file__).resolve().parents[1] / "src")
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True,
                            env=env)
    pids = [int(p) for p in proc.stdout.readline().split()]
    assert len(pids) == 2 and all(_alive(p) for p in pids)
    proc.send_signal(signal.SIGKILL)  # no handler runs: only the kernel can stop the workers
    proc.wait()
    end = time.monotonic() + 10.0
    while time.monotonic() < end and any(_alive(p) for p in pids):
        time.sleep(0.1)
    assert not any(_alive(p) for p in pids)


def test_an_interrupt_during_the_spawn_stops_every_worker(monkeypatch):
    import signal
    from concurrent.futures import ProcessPoolExecutor

    from railstab.numerics import executors

    started: list[ProcessPoolExecutor] = []
    submit = ProcessPoolExecutor.submit

    def interrupted_submit(self, *args, **kwargs):
        if not started:
            started.append(self)
            signal.raise_signal(signal.SIGINT)  # a Ctrl-C half-way through the spawn
        return submit(self, *args, **kwargs)

    monkeypatch.setattr(ProcessPoolExecutor, "submit", interrupted_submit)
    with pytest.raises(KeyboardInterrupt):
        executors.process_pool(2)
    procs = list((started[0]._processes or {}).values())
    assert all(not p.is_alive() for p in procs)


# ------------------------------------------------------------------ options accepted and ignored

def test_a_rail_cant_on_a_built_in_rail_is_refused(cli):
    code, _, err = cli("conicity", "S1002", "60E1", "--rail-cant", "1:20")
    assert code == 2
    line = one_error_line(err)
    assert line.startswith("railstab: error: --rail-cant:") and "'60E1'" in line
    from railstab.geometry import load_profile

    with pytest.raises(ValueError, match="rail_cant: .* would do nothing"):
        load_profile("60E1", "rail", rail_cant=0.05)
    assert load_profile("60E1", "rail", rail_cant=0.0).name  # no cant: fine


@pytest.mark.parametrize(("args", "option"), [
    (["eigen", "bogie6", "--speeds", "100,200", "-o", "a.csv", "-o", "b.csv"], "-o/--output"),
    (["eigen", "bogie6", "--speeds", "100,200", "--output=a.csv", "-o", "b.csv"],
     "-o/--output"),
    (["critical", "bogie6", "--method", "linear", "--method", "quasilinear"], "--method"),
])
def test_an_option_given_twice_is_refused(cli, tmp_path, monkeypatch, args, option):
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(*args)
    assert code == 2
    assert one_error_line(err).startswith(f"railstab: error: {option}: given 2 times")
    assert not list(tmp_path.iterdir())


def test_options_meant_to_repeat_still_repeat(cli):
    code, out, err = cli("critical", "bogie6", "--set", "contact.friction=0.3", "--set",
                         "contact.friction=0.2", "--json")
    assert code == 0, err
    code2, out2, _ = cli("critical", "bogie6", "--json")  # bogie6's own μ is 0.2
    assert out == out2


def test_an_irregularity_too_short_to_be_seen_is_refused(cli):
    # 1e-6 m at 50 m/s passes in 2e-8 s: the integrator steps over it
    code, _, err = cli("simulate", "bogie6", "--speed", "180", "--irregularity", "5mm",
                       "--wavelength", "1e-6m")
    assert code == 2
    line = one_error_line(err)
    assert line.startswith("railstab: error: --wavelength: 1e-06 m passes under a wheelset in "
                           "2e-08 s at 50 m/s")


# ------------------------------------------------------------------ unclear messages

@pytest.fixture(params=[b"\xff" * 64, b"\x01\x00\x00\x00\x00\x00\x00\x00\x05", b"HTTP/1.0 400"])
def garbage_server(request):
    """A TCP server that answers every connection with these bytes, then closes it."""
    import socket
    import threading

    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    sock.listen(8)
    stop = threading.Event()

    def serve():
        sock.settimeout(0.2)
        while not stop.is_set():
            try:
                conn, _ = sock.accept()
            except OSError:
                continue
            try:
                conn.sendall(request.param)
            finally:
                conn.close()

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    yield sock.getsockname()[1]
    stop.set()
    thread.join(2.0)
    sock.close()


def test_a_dask_address_that_answers_garbage_says_so(garbage_server):
    pytest.importorskip("distributed")
    from railstab.numerics.executors import dask_client

    with pytest.raises(ValueError, match=rf"--executor: tcp://127.0.0.1:{garbage_server} "
                                         r"(answered, but not in the Dask protocol|answered, but "
                                         r"not as a Dask scheduler)"):
        dask_client(f"tcp://127.0.0.1:{garbage_server}", timeout=2.0)


@pytest.mark.parametrize(("args", "needles"), [
    (["critical", "bogie6", "--set", "contact.rolling_radius=1e-9"],
     ["contact.conicity", "contact.rolling_radius 1e-09 m"]),
    (["critical", "bogie6", "--set", "contact.conicity=1e6"],
     ["contact.conicity: 1e+06", "contact.table_half_width"]),
    (["critical", "bogie6", "--v-max", "1e308"],
     ["--v-max: 1e+308 km/h is more than the limit of 3,600 km/h"]),
    (["element-loop", "coach_yd", "--element", "yaw_damper_frame1", "--amplitude", "2mm",
      "--frequency", "1e308Hz"], ["--frequency: 1e+308 Hz is more than the limit"]),
    (["hertz", "--wheel-radius", "-460mm", "--rail-radius", "300mm"],
     ["--wheel-radius: must be > 0", "-460mm"]),
    (["hertz", "--wheel-radius", "460mm", "--rail-radius", "300mm",
      "--wheel-profile-radius", "-200mm"], ["--wheel-profile-radius: -200mm"]),
])
def test_messages_name_the_key_or_option_and_the_value(cli, args, needles):
    code, _, err = cli(*args)
    assert code == 2
    line = one_error_line(err)
    for needle in needles:
        assert needle in line, line


def test_a_huge_integer_in_a_vehicle_file_names_file_and_line(cli, tmp_path):
    from railstab.vehicle.load import read_parameters, to_yaml

    lines = to_yaml(read_parameters("bogie6")).splitlines()
    at = next(i for i, ln in enumerate(lines) if ln.strip() == "mass: 2500.0")
    lines[at] = lines[at].replace("2500.0", "1" * 5000)
    path = tmp_path / "big.yaml"
    path.write_text("\n".join(lines) + "\n")
    code, _, err = cli("critical", str(path))
    assert code == 2
    line = one_error_line(err)
    assert f"big.yaml: line {at + 1}: an integer of 5,000 digits" in line and len(line) < 300


def test_the_linear_search_sizes_its_scan():
    with pytest.raises(ValueError, match=r"v_max: .* speeds \(a scan of 1 to 1e\+308 m/s"):
        critical_speed(railstab.load("bogie6"), v_max=1e308)


# ------------------------------------------------------------------ the Python API

def test_the_methods_take_a_model_name_as_the_studies_do():
    from railstab.analysis.linear import eigen_sweep
    from railstab.analysis.linear.modes import eigen

    model = railstab.load("wickens")
    assert critical_speed("wickens").critical_speed_ms == \
        critical_speed(model).critical_speed_ms
    speeds = np.array([10.0, 20.0])
    assert np.array_equal(eigen_sweep("wickens", speeds).eigenvalues,
                          eigen_sweep(model, speeds).eigenvalues)
    assert eigen("wickens", 20.0).least_damped().eigenvalue == \
        eigen(model, 20.0).least_damped().eigenvalue
    with pytest.raises(TypeError, match=r"model: must be a VehicleModel .* got int 3"):
        critical_speed(3)


def test_a_positional_dt_out_is_refused_by_simulate():
    from railstab.analysis.nonlinear import simulate

    with pytest.raises(TypeError, match=r"perturbation: must be a Perturbation .* got float "
                                        r"0.005; the output step is the keyword dt_out="):
        simulate(railstab.load("bogie6"), 50.0, 1.0, 0.005)


def test_a_range_text_for_eigen_sweep_names_the_argument():
    from railstab.analysis.linear import eigen_sweep

    with pytest.raises(ValueError, match=r"speeds: must be an array of speeds \[m/s\], got the "
                                         r"text '10:20:1'"):
        eigen_sweep(railstab.load("bogie6"), "10:20:1")


# ------------------------------------------------------------------ more external tables

def test_a_spline_that_rings_below_zero_names_the_column():
    from railstab.geometry.external import build_external_table

    y = np.arange(-0.01, 0.01 + 1e-12, 1e-3)
    b = np.where(np.abs(y) < 0.0035, 3.0, 0.02)  # a jump of the curvature sum B
    with pytest.raises(ValueError, match=r"t.csv: column 'B' \(left wheel\) is -[0-9.e-]+ at "
                                         r"y = .* mm; it must be > 0; the cubic spline"):
        build_external_table(y, {"r": 0.46 + 0.1 * y, "gamma": 0.1 + 0 * y,
                                 "yc": 0.75 + 0 * y, "A": 1 + 0 * y, "B": b}, {}, dy=2.5e-5,
                             where="t.csv")


@needs_rsgeo
def test_every_40th_row_of_rsgeo_resampled_is_read(tmp_path):
    lines = RSGEO.read_text().splitlines()
    rows = [ln for ln in lines if ln.split() and ln.split()[0][0] in "-0123456789"]
    path = tmp_path / "r40.dat"
    path.write_text("\n".join(rows[::40]) + "\n")

    def speed(table, *extra):
        m = railstab.load("dtu_cooperrider", [f"contact.table_file={table}", *extra])
        return critical_speed(m, v_min=50.0, v_max=200.0).critical_speed_ms

    # no longer "not finite at row 0": the spline of the 0.4 mm rows is within 2 % of the
    # full table (0.01 mm rows)
    assert speed(path, "contact.table_resample_step=2.5e-5") == \
        pytest.approx(speed(RSGEO), rel=0.02)


def test_the_api_refuses_an_irregularity_too_short_to_be_seen():
    from railstab.analysis.nonlinear import Perturbation, simulate

    pert = Perturbation(amplitude=0.001, irregularity_amplitude=0.005,
                        irregularity_wavelength=1e-6)
    with pytest.raises(ValueError, match=r"perturbation: an irregularity of wavelength 1e-06 m "
                                         r"passes under a wheelset in 2e-08 s"):
        simulate(railstab.load("bogie6"), 50.0, 1.0, pert)


def test_a_railstab_table_with_no_rows_is_refused_without_a_warning(tmp_path):
    import warnings

    from railstab.geometry.external import read_table_csv
    from railstab.geometry.tables import ContactTable

    full = ContactTable.conical(0.15, 0.46).to_csv(tmp_path / "full.csv").read_text()
    path = tmp_path / "empty.csv"
    path.write_text("\n".join(full.splitlines()[:3]) + "\n")  # format, meta, header
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match="empty.csv: a header and no data rows"):
            read_table_csv(path)


def test_simpack_weights_that_would_matter_are_refused(mbench, tmp_path):
    from railstab.geometry import load_profile

    lines = mbench.read_text().replace("approx.smooth  = +0.000000000000000e+00",
                                       "approx.smooth = 0.5").splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.strip().lower() == "point.begin")
    n = 0
    for i in range(k + 1, len(lines)):
        parts = lines[i].split()
        if len(parts) == 2 and parts[0][0] in "-+0123456789.":
            lines[i] = f"{lines[i]} {1.0 + (n % 2)}"  # weights 1, 2, 1, 2, ...
            n += 1
    path = tmp_path / "w.prw"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match=r"w.prw: point weights .* approx.smooth = 0.5"):
        load_profile(str(path), "wheel")
