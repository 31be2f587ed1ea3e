"""The spray-analysis chain end to end (issue 13) on a real tutorial: planarCoflowJet shortened
to a few hundred steps, with its droplets, probes, volumeProbes and sliceStatistics function
objects. Every utility runs through its command line and ends cleanly with its outputs present
and sane (finite numbers, non-empty tables, monotone cumulative distributions, figures that are
not blank), and sphReport lists every figure. The function objects only observe: the same run
without them writes the same particles bit for bit."""

from __future__ import annotations

import csv
import importlib
import re
import shlex
import tomllib

import numpy as np
import pytest

from faults import expect_ok, run_python
from sphcase import ROOT, TUTORIALS, copy_case, run
from sph4foam.report import CHAIN, OWN

END = 3e-4                       # about 470 steps (dt about 6.4e-7 s)
MARK = "// The spray-analysis chain"
MODULES = {name: name[3].lower() + name[4:] for name in (*CHAIN, OWN)}      # sphReport -> report


def _short(case, with_objects: bool):
    """The tutorial's controlDict, shortened; denser labelling and probing (a short run), or
    without the analysis objects (massFlow kept)."""
    cd = case / "system" / "controlDict"
    text = cd.read_text()
    assert MARK in text
    if with_objects:
        text = text.replace("writeInterval   100;", "writeInterval   25;").replace("2e-05;", "5e-06;")
    else:
        text = text[:text.index(MARK)].rstrip() + "\n}\n\n#includeIfPresent \"controlDict.quick\"\n"
    cd.write_text(text)
    (case / "system" / "controlDict.quick").write_text(f"endTime {END:g}; writeInterval 1e-4;\n")
    return case


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The shortened tutorial run with the analysis objects, and without them."""
    root = tmp_path_factory.mktemp("chain")
    out = {}
    for name, with_objects in (("sheet", True), ("bare", False)):
        case = _short(copy_case(TUTORIALS / "planarCoflowJet" / "sheet", root / name), with_objects)
        run("sphSetParticles", case)
        run("sphFoam", case)
        out[name] = case
    return out


def allrun_commands() -> dict[str, list[str]]:
    """The utilities' command lines as the tutorial's Allrun runs them (runAnalysis lines), so
    that this test runs what the tutorial runs."""
    text = (TUTORIALS / "planarCoflowJet" / "Allrun").read_text()
    found = {}
    for line in text.splitlines():
        m = re.match(r"runAnalysis (\w+) -case \. (.*?)\s*\|\| exit 1$", line.strip())
        if m:
            found[m.group(1)] = shlex.split(m.group(2))
    assert list(found) == [*CHAIN, OWN], f"the Allrun runs {list(found)}"
    return found


@pytest.fixture(scope="module")
def chain(runs):
    """Every utility through its command line, in the chain's order, then sphReport."""
    case = runs["sheet"]
    return case, {name: run_python(MODULES[name], "-case", str(case), *args, cwd=case, timeout=300)
                  for name, args in allrun_commands().items()}


def _intact(case) -> bool:
    """One droplet at every labelled step: the sheet never broke (this regime, README.md)."""
    from sph4foam.droplets import read_droplet_series
    return bool((read_droplet_series(case / "postProcessing" / "droplets" / "0" / "droplets.dat")["nDroplets"]
                 == 1).all())


def test_objects_only_observe(runs):
    res = expect_ok(run_python("sameState", str(runs["sheet"]), str(runs["bare"])))
    assert res.out.count("the same bit for bit") >= 4, res.tail()       # times 0, 1e-4, 2e-4, 3e-4
    for f in ("droplets/0/droplets.dat", "sliceStatistics/0/sliceStatistics.dat", "probes/0/p",
              "volumeProbes/0/alpha.liquid"):
        assert (runs["sheet"] / "postProcessing" / f).is_file(), f


def test_sheet_known_answers(runs):
    """The function objects' output against what the sheet is after 0.3 ms: the initial slab,
    0.4 mm of liquid in a 2.4 mm domain, wherever the liquid that entered since (0.5 m/s x 0.3 ms
    = 0.15 mm) has not reached: alpha = 1/6 on a slice across it at mid-length (and within 10 %
    in the slices near the inlet, where it starts to thin in the coflow); it reaches the
    outlet at x = 4 mm (the intact length, from the liquid inlet patch)."""
    from sph4foam.droplets import read_droplet_series
    post = runs["sheet"] / "postProcessing"
    rows = np.loadtxt(post / "volumeProbes" / "0" / "alpha.liquid", comments="#", ndmin=2)
    assert len(rows) > 50 and np.abs(rows[:, 2] - 1 / 6).max() < 1e-3 / 6, "midLength slice: alpha is not 1/6"
    s = np.loadtxt(post / "sliceStatistics" / "0" / "sliceStatistics.dat", comments="#", ndmin=2)
    past_inlet = s[:, 2] >= 0.001                       # sMin: the slices from x = 1 mm on
    assert np.abs(s[past_inlet, 5] - 1 / 6).max() < 1e-2 / 6 and np.abs(s[:, 5] - 1 / 6).max() < 0.1 / 6
    L = read_droplet_series(post / "droplets" / "0" / "droplets.dat")["intactLength"]
    assert ((L > 0.0039) & (L < 0.004)).all(), L


def test_entry_points():
    """pyproject.toml names each command, and each resolves to its module's guarded main."""
    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    for name, module in MODULES.items():
        assert scripts[name] == f"sph4foam.{module}:main", name
        main = importlib.import_module(f"sph4foam.{module}").main
        assert callable(main) and hasattr(main, "__wrapped__"), f"{name}: main is not wrapped by cli.guard"


@pytest.mark.parametrize("name", [*CHAIN, OWN])
def test_help_openfoam_style(name):
    res = expect_ok(run_python(MODULES[name], "-help"))
    for option in ("-case", "-time", "-latestTime"):
        assert option in res.out, f"{name} -help does not offer {option}\n{res.tail()}"


def _numbers(rows, k):
    out = []
    for r in rows:
        try:
            out.append(float(r[k]))
        except ValueError:
            return None                  # a text column (keys, names)
    return np.array(out)


def _check_table(path, may_be_empty=False):
    """A header and rows (may_be_empty: a header at least); numbers finite, except nan where a row
    counts nothing (count 0: no droplet, the mean is undefined); cumulative columns (Q3, ...cdf,
    ...cumulative) monotone from 0 to 1 within each group of the first column (slice, probe)."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")))
    assert len(rows) >= (1 if may_be_empty else 2), f"{path}: no rows"
    header, body = [h.strip() for h in rows[0]], rows[1:]
    assert all(len(r) == len(header) for r in body), f"{path}: ragged rows"
    empty = np.zeros(len(body), bool)
    if "count" in header:
        empty = _numbers(body, header.index("count")) == 0
    groups = _numbers(body, 0) if header[0] in ("slice", "probe") else np.zeros(len(body))
    for k, col in enumerate(header):
        v = _numbers(body, k)
        if v is None:
            continue
        bad = ~np.isfinite(v) & ~(empty & np.isnan(v))
        assert not bad.any(), f"{path}: column {col} is not finite in rows {np.flatnonzero(bad)[:5] + 2}"
        if re.fullmatch(r"Q\d", col) or re.search(r"cumulative|cdf", col, re.I):   # q3 is a density
            for g in np.unique(groups):
                c = v[groups == g]
                assert (np.diff(c) >= -1e-12).all() and c.min() >= 0 and c.max() <= 1 + 1e-9, \
                    f"{path}: {col} is not a cumulative distribution (group {g:g})"


@pytest.mark.parametrize("name", list(CHAIN))
def test_utility(chain, name):
    case, results = chain
    expect_ok(results[name])
    out = case / "postProcessing" / CHAIN[name]
    files = [p for p in out.rglob("*") if p.is_file()] if out.is_dir() else []
    assert files, f"{name} wrote nothing in {out}\n{results[name].tail()}"
    # the sheet stays whole: the tree's event tables are empty, and that is the known answer
    no_events = name in ("sphFragmentationTree", "sphBreakupActivity") and _intact(case)
    from PIL import Image
    for p in files:
        assert p.stat().st_size > 0, p
        if p.suffix == ".csv":
            _check_table(p, may_be_empty=no_events)
        elif p.suffix == ".png":
            img = np.asarray(Image.open(p).convert("L"), dtype=float)
            assert img.std() > 1, f"{p}: a blank figure"


def test_intact_sheet_has_no_breakup(chain):
    """Known answer: one droplet at every labelled step, so the tree finds no breakup event
    and the activity map is zero everywhere."""
    case, results = chain
    assert _intact(case)
    events = (case / "postProcessing" / "fragmentationTree" / "events.csv").read_text()
    rows = [ln for ln in events.splitlines() if ln.strip() and not ln.startswith("#")]
    assert rows[0].startswith("event,") and len(rows) == 1, rows[:3]
    assert "0 breakup events" in results["sphBreakupActivity"].out, results["sphBreakupActivity"].tail()


def test_report_lists_every_figure(chain):
    case, results = chain
    res = expect_ok(results[OWN])
    page = (case / "postProcessing" / OWN / "report.html").read_text()
    md = (case / "postProcessing" / OWN / "report.md").read_text()
    figures = sorted(p.relative_to(case).as_posix() for d in CHAIN.values()
                     for p in (case / "postProcessing" / d).rglob("*.png"))
    assert figures, "the chain drew no figure"
    missing = [f for f in figures if f not in page or f not in md]
    assert not missing, f"the report does not list {missing}"
    assert page.count("<figure") == len(figures)
    assert f"{len(figures)} figure" in res.out
    steps = re.search(r"<tr><td>steps</td><td>(\d+)</td>", page)
    assert steps and 300 < int(steps.group(1)) < 1000, "the run's steps are not in the report"
