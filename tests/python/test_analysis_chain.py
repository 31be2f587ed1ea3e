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


@pytest.fixture(scope="module")
def chain(runs):
    """Every utility through its command line, in the chain's order, then sphReport."""
    case = runs["sheet"]
    return case, {name: run_python(MODULES[name], "-case", str(case), cwd=case, timeout=300)
                  for name in (*CHAIN, OWN)}


def test_objects_only_observe(runs):
    res = expect_ok(run_python("sameState", str(runs["sheet"]), str(runs["bare"])))
    assert res.out.count("the same bit for bit") >= 4, res.tail()       # times 0, 1e-4, 2e-4, 3e-4
    for f in ("droplets/0/droplets.dat", "sliceStatistics/0/sliceStatistics.dat", "probes/0/p",
              "volumeProbes/0/alpha.liquid"):
        assert (runs["sheet"] / "postProcessing" / f).is_file(), f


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


def _check_table(path):
    """Non-empty, finite, cumulative columns monotone."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")))
    assert len(rows) >= 2, f"{path}: no rows"
    header, body = rows[0], rows[1:]
    assert all(len(r) == len(header) for r in body), f"{path}: ragged rows"
    for k, col in enumerate(header):
        v = _numbers(body, k)
        if v is None:
            continue
        assert np.isfinite(v).all(), f"{path}: column {col} is not finite"
        if re.search(r"cumulative|cdf|^F_|_cum", col, re.I):
            assert (np.diff(v) >= -1e-12 * max(1.0, np.abs(v).max())).all(), f"{path}: {col} decreases"
            assert v.min() >= 0 and v.max() <= 1 + 1e-12 or "count" in col.lower(), f"{path}: {col} out of [0, 1]"


@pytest.mark.parametrize("name", list(CHAIN))
def test_utility(chain, name):
    case, results = chain
    expect_ok(results[name])
    out = case / "postProcessing" / CHAIN[name]
    files = [p for p in out.rglob("*") if p.is_file()] if out.is_dir() else []
    assert files, f"{name} wrote nothing in {out}\n{results[name].tail()}"
    from PIL import Image
    for p in files:
        assert p.stat().st_size > 0, p
        if p.suffix == ".csv":
            _check_table(p)
        elif p.suffix == ".png":
            img = np.asarray(Image.open(p).convert("L"), dtype=float)
            assert img.std() > 1, f"{p}: a blank figure"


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
