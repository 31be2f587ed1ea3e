"""Bad entries of the droplets and sliceStatistics function objects: a FOAM FATAL error
naming system/controlDict and the entry (and the valid choices where there are some),
in-run, with -postProcess and on 2 ranks; nothing written under postProcessing and the
case's files as they were."""

from __future__ import annotations

import pytest

from dropletcase import BLOB_A, SLICES, decompose_dict, droplet_case, drops
from faults import (assert_unchanged, expect_fatal, expect_ok, fill_disk, run_app, run_parallel_app, snapshot, tmpfs,
                    umount)
from sphcase import write

GOOD = drops()

# (the functions entry, words the message must hold)
FAULTS = {
    "phase that does not exist": (GOOD.replace("phase water", "phase oil"),
                                  ["controlDict", "functions.drops.phase", "oil", "water"]),
    "connectionDistance 0": (GOOD.replace("connectionDistance 1.5", "connectionDistance 0"),
                             ["controlDict", "connectionDistance", "in units of dx"]),
    "connectionDistance negative": (GOOD.replace("connectionDistance 1.5", "connectionDistance -2"),
                                    ["controlDict", "connectionDistance"]),
    "connectionDistance a word": (GOOD.replace("connectionDistance 1.5", "connectionDistance far"),
                                  ["controlDict", "connectionDistance"]),
    "minParticles 0": (GOOD.replace("minParticles 5", "minParticles 0"), ["controlDict", "minParticles"]),
    "unknown intactLength patch": (GOOD.replace("patch tank", "patch nozzle"),
                                   ["controlDict", "intactLength.patch", "nozzle", "tank"]),
    "intactLength patch and region": (GOOD.replace("patch tank;", "patch tank; region { type box; min (0 0 0); "
                                                   "max (1 1 0); }"), ["controlDict", "intactLength", "not both"]),
    "intactLength without axis": (GOOD.replace("axis (0 1 0);", ""), ["controlDict", "axis"]),
    "intactLength axis zero": (GOOD.replace("axis (0 1 0)", "axis (0 0 0)"), ["controlDict", "axis"]),
    "intactLength bad region": (GOOD.replace("patch tank;", "region { type cube; }"),
                                ["controlDict", "type", "cube", "box"]),
    "unknown keyword": (GOOD.replace("minParticles 5;", "minParticles 5; minParticle 3;"),
                        ["controlDict", "minParticle"]),
    "slices: phase": (SLICES.replace("phase water", "phase oil"), ["controlDict", "functions.slices.phase", "oil"]),
    "slices: axis zero": (SLICES.replace("axis (1 0 0)", "axis (0 0 0)"), ["controlDict", "axis"]),
    "slices: oblique axis without area": (SLICES.replace("axis (1 0 0)", "axis (1 1 0)"),
                                          ["controlDict", "axis", "area"]),
    "slices: edges and nSlices": (SLICES.replace("nSlices 6;", "nSlices 6; edges (0 1);"),
                                  ["controlDict", "edges", "nSlices"]),
    "slices: edges decreasing": (SLICES.replace("nSlices 6; range (0 0.3);", "edges (0 0.2 0.1);"),
                                 ["controlDict", "edges", "increasing"]),
    "slices: range reversed": (SLICES.replace("range (0 0.3)", "range (0.3 0)"), ["controlDict", "range"]),
    "slices: area negative": (SLICES.replace("nSlices 6;", "nSlices 6; area -1;"), ["controlDict", "area"]),
}


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    return droplet_case(tmp_path_factory.mktemp("faults") / "c", BLOB_A, GOOD, end_time=0.0005)


def _with(base, tmp_path, functions):
    import shutil
    case = shutil.copytree(base, tmp_path / "c")
    cd = (case / "system" / "controlDict").read_text().replace(GOOD, functions)
    write(case, "system/controlDict", cd)
    return case


def test_good_case_runs(base, tmp_path):
    case = _with(base, tmp_path, GOOD)
    expect_ok(run_app("sphFoam", case))
    assert (case / "postProcessing" / "drops" / "0" / "droplets_0.h5").is_file()


@pytest.mark.parametrize("name", list(FAULTS))
@pytest.mark.parametrize("mode", ["inRun", "postProcess"])
def test_fault(base, tmp_path, name, mode):
    functions, needles = FAULTS[name]
    case = _with(base, tmp_path, functions)
    before = snapshot(case)
    res = run_app("sphFoam", case, *(["-postProcess"] if mode == "postProcess" else []))
    expect_fatal(res, *needles)
    assert_unchanged(case, before)
    assert not (case / "postProcessing").exists(), "something was written"


@pytest.mark.parametrize("name", ["phase that does not exist", "unknown intactLength patch", "slices: phase",
                                  "connectionDistance 0", "slices: oblique axis without area"])
def test_fault_parallel(base, tmp_path, name):
    functions, needles = FAULTS[name]
    case = _with(base, tmp_path, functions)
    decompose_dict(case, 2)
    before = snapshot(case)
    res = expect_fatal(run_parallel_app("sphFoam", case, 2), *needles)
    assert res.out.count("FOAM FATAL") == 1, res.tail()
    assert_unchanged(case, before)
    assert not (case / "postProcessing").exists()


def test_full_disk_writes_no_half_table(base, tmp_path):
    """postProcessing on a full file system: a FOAM FATAL naming the table, and neither a
    half table nor its hidden temporary left behind."""
    case = _with(base, tmp_path, GOOD)
    out = tmpfs(case / "postProcessing", "1m")
    if out is None:
        pytest.skip("mounting a tmpfs needs root")
    try:
        fill_disk(out, leave=4096)               # room for droplets.dat's header, not for the table
        res = expect_fatal(run_app("sphFoam", case, "-postProcess"), "droplets_0.h5")
        assert "cannot write" in res.out, res.tail()
        left = sorted(p.name for p in (out / "drops" / "0").iterdir())
        assert left == ["droplets.dat"], left
    finally:
        umount(out)
