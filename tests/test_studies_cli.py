"""The study commands: results and files, and bad input as one line with exit code 2."""

import base64
import csv
import json
from html.parser import HTMLParser

import pytest

from figcheck import assert_png_drawn, capture_figures, has_curve
from railstab.analysis.linear import critical_speed
from railstab.studies.sweep import sweep
from railstab.vehicle.load import load, read_parameters


def _error_line(err):
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("railstab: error: ")
    return lines[0]


@pytest.mark.parametrize("args,match", [
    (["sweep", "bogie6", "--param", "springs.nope.stiffness.x=1:2:3"], "unknown key"),
    (["sweep", "bogie6", "--param", "contact.friction=0.4:0.2:3"], "reversed range"),
    (["sweep", "bogie6", "--param", "contact.friction=0.2:0.4:0"], "empty"),
    (["sweep", "bogie6", "--param", "contact.friction=0.2:0.4:3", "--executor",
      "dask://127.0.0.1:1"], "cannot reach the Dask scheduler"),
    (["sweep", "bogie6", "--param", "contact.friction=0.2:0.4:3", "--executor", "cloud"],
     "--executor"),
    (["sweep", "bogie6", "--param", "contact.friction=0.2:0.4:3", "--resume"], "--resume"),
    (["sweep", "bogie6", "--param", "contact.friction=0.2:0.4:3", "--method", "linear",
      "--amplitude", "3mm"], "--amplitude"),
    (["sensitivity", "bogie6", "--param", "contact.nope"], "unknown key"),
    (["sensitivity", "bogie6", "--step", "80%"], "relative step"),
    (["optimise", "bogie6", "--param", "contact.friction=0.5:0.1"], "reversed"),
    (["optimise", "bogie6", "--param", "contact.friction=0.1:0.5", "--constraint",
      "contact.friction = 1"], "--constraint"),
    (["report", "bogie6", "-o", "report.pdf"], ".html"),
])
def test_bad_input_is_one_line_and_exit_2(cli, args, match, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    trace = tmp_path / "trace.log"
    monkeypatch.setenv("RAILSTAB_STUDY_TRACE", str(trace))
    code, _, err = cli(*args)
    assert code == 2
    assert match in _error_line(err)
    assert not trace.exists()  # nothing was computed


def test_sweep_command_writes_what_the_api_computes(cli, tmp_path, monkeypatch):
    figures = capture_figures(monkeypatch)
    out, fig = tmp_path / "w.csv", tmp_path / "w.png"
    code, stdout, err = cli("sweep", "wickens", "--param", "contact.conicity=0.1:0.3:3",
                            "--method", "linear", "--executor", "serial", "-o", str(out),
                            "--plot", str(fig))
    assert code == 0, err
    assert "3 found" in stdout
    rows = list(csv.DictReader(out.open()))
    api = sweep("wickens", {"contact.conicity": [0.1, 0.2, 0.3]}, "linear", executor="serial")
    assert [float(r["critical_speed_ms"]) for r in rows] == [r["critical_speed_ms"]
                                                            for r in api.rows()]
    # the figure draws the written critical speeds [km/h] over the conicity
    (figure,) = figures
    assert_png_drawn(fig, figure)
    assert has_curve(figure, [0.1, 0.2, 0.3], [3.6 * float(r["critical_speed_ms"])
                                               for r in rows])
    code, stdout, _ = cli("sweep", "wickens", "--param", "contact.conicity=0.1:0.3:3",
                          "--method", "linear", "--executor", "serial", "-o", str(out),
                          "--resume")
    assert code == 0 and "0 computed, 3 from the journal" in stdout


def test_sensitivity_and_optimise_commands(cli, tmp_path, monkeypatch):
    figures = capture_figures(monkeypatch)
    out, fig = tmp_path / "s.csv", tmp_path / "s.png"
    code, stdout, err = cli("sensitivity", "bogie6", "--method", "linear", "--param",
                            "springs.primary_*.stiffness.x", "--param", "contact.conicity",
                            "--executor", "serial", "-o", str(out), "--plot", str(fig))
    assert code == 0, err
    rows = list(csv.DictReader(out.open()))
    assert [r["rank"] for r in rows] == ["1", "2"]
    # the central difference of the default 5 % step about the nominal (linear) critical
    # speed, ranked by its size
    v0 = critical_speed(load("bogie6")).critical_speed_ms
    s = [float(r["sensitivity"]) for r in rows]
    for r, value in zip(rows, s, strict=True):
        vp, vm = float(r["v_plus_ms"]), float(r["v_minus_ms"])
        assert value == pytest.approx((vp - vm) / (2 * 0.05 * v0), rel=1e-9)
    assert abs(s[0]) >= abs(s[1])
    # the bars are those sensitivities, the first ranked on top
    (figure,) = figures
    assert_png_drawn(fig, figure)
    bars = [p.get_width() for p in figure.axes[0].patches]
    assert bars == pytest.approx(s[::-1], rel=1e-12)
    d = tmp_path / "opt"
    code, stdout, err = cli("optimise", "bogie6", "--param",
                            "springs.primary_*.stiffness.x=2e6:3e7", "--objective", "linear",
                            "--maxiter", "2", "--popsize", "4", "--executor", "serial",
                            "-o", str(d))
    assert code == 0, err
    assert {p.name for p in d.iterdir()} >= {"journal.jsonl", "history.csv", "result.json",
                                             "best.yaml", "optimisation.png"}
    assert "best" in stdout
    # the best point is the fastest feasible evaluation of the history, inside the bounds,
    # and best.yaml is a model with that stiffness and that critical speed (computed anew)
    best = json.loads((d / "result.json").read_text())["best"]
    history = list(csv.DictReader((d / "history.csv").open()))
    assert best["critical_speed_ms"] == max(float(r["critical_speed_ms"]) for r in history
                                            if r["feasible"] == "True")
    kx = best["values"]["springs.primary_*.stiffness.x"]
    assert 2e6 <= kx <= 3e7
    model = load(d / "best.yaml")
    assert critical_speed(model).critical_speed_ms == pytest.approx(best["critical_speed_ms"],
                                                                    rel=1e-9)
    springs = {sp["name"]: sp["stiffness"][0] for sp in read_parameters(d / "best.yaml")["springs"]}
    assert springs["primary_ws1"] == springs["primary_ws2"] == kx
    assert_png_drawn(d / "optimisation.png")


class _Tables(HTMLParser):
    """The cells of every <table> of a page, and the PNG images inlined in it."""

    def __init__(self):
        super().__init__()
        self.tables, self.images, self._cell = [], [], None

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self.tables.append([])
        elif tag == "tr":
            self.tables[-1].append([])
        elif tag in ("td", "th"):
            self._cell = ""
        elif tag == "img":
            src = dict(attrs)["src"]
            assert src.startswith("data:image/png;base64,")
            self.images.append(base64.b64decode(src.split(",", 1)[1]))

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data

    def handle_endtag(self, tag):
        if tag in ("td", "th"):
            self.tables[-1][-1].append(self._cell.strip())
            self._cell = None


def test_report_command(cli, tmp_path):
    out = tmp_path / "r.html"
    code, stdout, err = cli("report", "wickens", "-o", str(out), "--no-nonlinear")
    assert code == 0, err
    page = _Tables()
    page.feed(out.read_text(encoding="utf-8"))
    # the critical-speed table holds the numbers of the API, each speed in both units
    header, *rows = page.tables[0]
    assert header[:5] == ["method", "definition", "V [km/h]", "V [m/s]", "f [Hz]"]
    by_method = {r[0]: r for r in rows}
    lin = critical_speed(load("wickens"))
    assert by_method["linear"][2] == f"{lin.critical_speed_kmh:.1f}"
    assert float(by_method["linear"][4]) == pytest.approx(lin.frequency_hz, rel=1e-3)
    assert by_method["nonlinear"][-1] == "left out (--no-nonlinear)"
    for r in rows[:2]:
        assert float(r[2]) == pytest.approx(3.6 * float(r[3]), abs=0.05)
    # the branch table: the quasilinear critical speed is the lowest speed of the branch
    ql = next(r for r in rows if r[0].startswith("quasilinear"))
    branch = next(t for t in page.tables if t[0][:2] == ["A [mm]", "V [km/h]"])
    assert min(float(r[1]) for r in branch[1:]) == pytest.approx(float(ql[2]), abs=0.05)
    # four figures, each a drawn PNG
    assert len(page.images) >= 4
    for k, data in enumerate(page.images):
        path = tmp_path / f"img{k}.png"
        path.write_bytes(data)
        assert_png_drawn(path)
