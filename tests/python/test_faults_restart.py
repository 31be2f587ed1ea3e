"""Fault injection: the start state a run reads, and the size of the fill (issue 11, classes 8 and 6).

Class 8, inconsistent restart state: a copy of a written start file (or of the case) is
corrupted one way per case, with h5py, and sphFoam must stop before the first step with a
FOAM FATAL error naming the file, the array or attribute, what differs and the fix, in a
serial run and (a few) with mpirun -np 2, where every rank checks its slice.

Class 6, unbounded sizes: sphSetParticles refuses a lattice it cannot fill (too many points,
more memory than is available: SPH4FOAM_MEMORY_LIMIT stands in for a small machine, `ulimit
-v` for a real limit) and a fluid region that gets no particle, before writing anything.
"""

from __future__ import annotations

import shutil

import h5py
import numpy as np
import pytest

from faults import assert_unchanged, expect_fatal, expect_ok, run_app, run_cmd, run_parallel_app, snapshot
from sphcase import app, dambreak_case, run, write

START = "0.002"                 # the base run's last time: the restart's start file


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    """A coarse dam break (516 particles) run to 0.002: times 0, 0.001, 0.002."""
    root = tmp_path_factory.mktemp("base") / "damBreak"
    case = dambreak_case(root)
    write(case, "system/controlDict.quick", "endTime 0.002; writeInterval 0.001;\n")
    run("sphSetParticles", case)
    run("sphFoam", case)
    return case


def clone(base, tmp_path):
    """A copy of the base case that would run on to 0.003."""
    shutil.copytree(base.parent, tmp_path / "damBreak")
    case = tmp_path / "damBreak" / base.name
    write(case, "system/controlDict.quick", "endTime 0.003; writeInterval 0.001;\n")
    for log in case.glob("log.*"):
        log.unlink()
    return case


def fluid_row(f):
    """The row of a fluid particle in the middle of the file, and its id."""
    kind = f["VTKHDF/PointData/kind"][()]
    row = int(np.flatnonzero(kind == 0)[len(np.flatnonzero(kind == 0))//2])
    return row, int(f["VTKHDF/PointData/id"][row])


def set_value(name, value, comp=None):
    def corrupt(f, row):
        ds = f["VTKHDF/" + name]
        a = ds[()]
        if comp is None:
            a[row] = value
        else:
            a[row, comp] = value
        ds[...] = a
    return corrupt


def replace(name, fn):
    """Replace a dataset by fn(its data)."""
    def corrupt(f, row):
        data = f["VTKHDF/" + name][()]
        del f["VTKHDF/" + name]
        f["VTKHDF/" + name] = fn(data)
    return corrupt


def delete(name):
    def corrupt(f, row):
        del f["VTKHDF/" + name]
    return corrupt


def attr(name, value):
    def corrupt(f, row):
        f["sph4foam"].attrs[name] = value
    return corrupt


def del_attr(name):
    def corrupt(f, row):
        del f["sph4foam"].attrs[name]
    return corrupt


def duplicate_id(f, row):
    ids = f["VTKHDF/PointData/id"][()]
    ids[row + 1] = ids[row]
    f["VTKHDF/PointData/id"][...] = ids


def no_fluid(f, row):
    kind = f["VTKHDF/PointData/kind"][()]
    patch = f["VTKHDF/PointData/patch"][()]
    patch[kind == 0] = 0
    kind[kind == 0] = 1
    f["VTKHDF/PointData/kind"][...] = kind
    f["VTKHDF/PointData/patch"][...] = patch


nan, inf = float("nan"), float("inf")
FIX = "sphSetParticles"
# name: (corruption, words the message must hold; "{id}" is the corrupted particle's id)
FILE_FAULTS = {
    "rho-nan": (set_value("PointData/rho", nan), ["'rho'", "density", "id {id}", FIX]),
    "rho-zero": (set_value("PointData/rho", 0.0), ["'rho'", "non-positive", "id {id}", FIX]),
    "rho-negative": (set_value("PointData/rho", -1000.0), ["'rho'", "non-positive", "id {id}", "-1000"]),
    "rho-inf": (set_value("PointData/rho", inf), ["'rho'", "non-finite", "id {id}", "inf"]),
    "mass-nan": (set_value("PointData/mass", nan), ["'mass'", "mass", "id {id}", FIX]),
    "mass-zero": (set_value("PointData/mass", 0.0), ["'mass'", "non-positive", "id {id}"]),
    "mass-negative": (set_value("PointData/mass", -0.03), ["'mass'", "non-positive", "id {id}"]),
    "x-nan": (set_value("Points", nan, 0), ["'Points'", "position", "id {id}", FIX]),
    "y-inf": (set_value("Points", -inf, 1), ["'Points'", "position", "id {id}"]),
    "U-nan": (set_value("PointData/U", nan, 1), ["'U'", "velocity", "id {id}"]),
    "acceleration-inf": (set_value("PointData/acceleration", inf, 0), ["'acceleration'", "id {id}"]),
    "drho-nan": (set_value("PointData/drho", nan), ["'drho'", "density rate", "id {id}"]),
    "phase-out-of-range": (set_value("PointData/phase", 3), ["'phase'", "outside", "(water)", "id {id}"]),
    "phase-negative": (set_value("PointData/phase", -1), ["'phase'", "outside", "id {id}"]),
    "kind-unknown": (set_value("PointData/kind", 7), ["'kind'", "outletBuffer 3", "id {id}", "kind 7"]),
    "kind-negative": (set_value("PointData/kind", -2), ["'kind'", "id {id}"]),
    "patch-out-of-range": (set_value("PointData/patch", 5), ["'patch'", "(tank)", "id {id}"]),
    "id-negative": (set_value("PointData/id", -5), ["'id'", "negative", "id -5"]),
    "id-duplicate": (duplicate_id, ["'id'", "1 id(s) held by more than one", "id {id}", FIX]),
    "nextId-low": (attr("nextId", np.int64(10)), ["nextId 10", "largest particle id 515", "516"]),
    "no-fluid": (no_fluid, ["no fluid", "nothing to simulate", FIX]),
    "missing-rho": (delete("PointData/rho"), ["no dataset 'rho'", FIX]),
    "missing-points": (delete("Points"), ["no dataset 'Points'", FIX]),
    "missing-attribute-dx": (del_attr("dx"), ["no attribute /sph4foam/dx", FIX]),
    "short-rho": (replace("PointData/rho", lambda a: a[:-1]), ["'rho'", "515 values, expected 516", FIX]),
    "short-U": (replace("PointData/U", lambda a: a[:-2]), ["'U'", "1542 values, expected 1548", "3 components"]),
    "id-as-float": (replace("PointData/id", lambda a: a.astype(np.float64)), ["'id'", "not of type integer", FIX]),
    "rho-as-float32": (replace("PointData/rho", lambda a: a.astype(np.float32)),
                       ["'rho'", "not of type float64", "4 bytes"]),
    "time-attribute": (attr("time", 0.0), ["holds time 0 ", "directory is time 0.002", "rename the directory"]),
    "dimension-attribute": (attr("dimension", np.int32(3)), ["is 3D", "dimension 2", "sphSetParticlesDict"]),
    "dx-attribute": (attr("dx", 0.005), ["dx 0.005 ", "dx 0.005715", "restore dx 0.005 in"]),
    "phase-added": (attr("phases", np.array(["water", "air"], dtype=h5py.string_dtype())),
                    ["(water air)", "lists (water)", "phaseProperties"]),
}


def restart_with(base, tmp_path, corrupt, start=START):
    """A clone whose start file is corrupted; the run's result and the files before it."""
    case = clone(base, tmp_path)
    with h5py.File(case / start / "particles.hdf", "r+") as f:
        row, pid = fluid_row(f)
        corrupt(f, row)
    return case, pid


@pytest.mark.parametrize("fault", FILE_FAULTS)
def test_corrupted_start_file(base, tmp_path, fault):
    corrupt, words = FILE_FAULTS[fault]
    case, pid = restart_with(base, tmp_path, corrupt)
    before = snapshot(case.parent)
    res = run_app("sphFoam", case)
    expect_fatal(res, f"{START}/particles.hdf", *[w.format(id=pid) for w in words])
    assert "Starting time loop" not in res.out
    assert_unchanged(case.parent, before)


@pytest.mark.parametrize("fault", ["rho-nan", "mass-zero", "kind-unknown"])
def test_corrupted_set_up_file(base, tmp_path, fault):
    """The issue's case: sphSetParticles' 0/particles.hdf damaged, the run starts from 0."""
    corrupt, words = FILE_FAULTS[fault]
    case = clone(base, tmp_path)
    for t in ("0.001", START):
        shutil.rmtree(case / t)
    with h5py.File(case / "0" / "particles.hdf", "r+") as f:
        row, pid = fluid_row(f)
        corrupt(f, row)
    before = snapshot(case.parent)
    expect_fatal(run_app("sphFoam", case), "0/particles.hdf", *[w.format(id=pid) for w in words])
    assert_unchanged(case.parent, before)


def test_time_directory_renamed(base, tmp_path):
    """A time copied under another name: it would restart at 0.002 and overwrite 0.003."""
    case = clone(base, tmp_path)
    shutil.copytree(case / START, case / "0.07")
    before = snapshot(case.parent)
    expect_fatal(run_app("sphFoam", case), "0.07/particles.hdf", "holds time 0.002", "directory is time 0.07",
                 "rename the directory to 0.002")
    assert_unchanged(case.parent, before)


def edit(case, rel, old, new):
    text = (case / rel).read_text()
    assert old in text, (rel, old)
    (case / rel).write_text(text.replace(old, new))


CASE_FAULTS = {
    # dx of the case changed after the set-up
    "dx-changed": (("system/damBreakGeometry", "spacing         0.005715;", "spacing         0.005;"),
                   ["sphSetParticlesDict", "dx 0.005715", "dx 0.005 ", "restore dx 0.005715"]),
    # a phase renamed in constant/phaseProperties (and where the set-up names it)
    "phase-renamed": (("constant/phaseProperties", "phases          (water);\n\nwater",
                       "phases          (liquid);\n\nliquid"),
                      ["phaseProperties", "phases (water)", "lists (liquid)", "restore phases (water)"]),
}


@pytest.mark.parametrize("fault", CASE_FAULTS)
def test_case_changed_since_set_up(base, tmp_path, fault):
    (rel, old, new), words = CASE_FAULTS[fault]
    case = clone(base, tmp_path)
    edit(case, rel, old, new)
    if fault == "phase-renamed":
        edit(case, "system/sphSetParticlesDict", "phase           water;", "phase           liquid;")
    before = snapshot(case.parent)
    expect_fatal(run_app("sphFoam", case), f"{START}/particles.hdf", *words)
    assert_unchanged(case.parent, before)


def test_intact_restart_still_runs(base, tmp_path):
    """The checks pass a correct start file (serial and parallel)."""
    case = clone(base, tmp_path)
    out = expect_ok(run_app("sphFoam", case)).out
    assert f"Starting from time {START} " in out and (case / "0.003" / "particles.hdf").is_file()


def test_restart_after_raising_time_precision(base, tmp_path):
    """A time written at 6 digits ("0.002" for 0.0020000347) still matches its directory once
    timePrecision is raised: the check accepts the name at any number of digits."""
    case = clone(base, tmp_path)
    with h5py.File(case / START / "particles.hdf", "r+") as f:
        f["sph4foam"].attrs["time"] = 0.0020000347
    write(case, "system/controlDict.quick", "endTime 0.003; writeInterval 0.001; timePrecision 8;\n")
    out = expect_ok(run_app("sphFoam", case)).out
    assert f"Starting from time {START} " in out


def decompose(case):
    write(case, "system/decomposeParDict", "FoamFile { version 2.0; format ascii; class dictionary; "
          "object decomposeParDict; }\nnumberOfSubdomains 2;\nmethod rcb;\n")


def last_row_duplicates_first(f, row):
    """Ids equal in the first and the last row: read by different ranks."""
    ids = f["VTKHDF/PointData/id"][()]
    ids[-1] = ids[0]
    f["VTKHDF/PointData/id"][...] = ids


PARALLEL_FAULTS = {
    "rho-nan": (FILE_FAULTS["rho-nan"][0], ["'rho'", "1 particle(s)", "id {id}"]),
    "phase-out-of-range": FILE_FAULTS["phase-out-of-range"],
    "id-duplicate-across-ranks": (last_row_duplicates_first, ["'id'", "1 id(s) held by more than one"]),
    "nextId-low": FILE_FAULTS["nextId-low"],
    "time-attribute": FILE_FAULTS["time-attribute"],
}


@pytest.mark.parametrize("fault", PARALLEL_FAULTS)
def test_corrupted_start_file_parallel(base, tmp_path, fault):
    """Each rank checks its slice; every rank stops, with the master's one message."""
    corrupt, words = PARALLEL_FAULTS[fault]
    case, pid = restart_with(base, tmp_path, corrupt)
    decompose(case)
    before = snapshot(case.parent)
    res = run_parallel_app("sphFoam", case, 2)
    expect_fatal(res, f"{START}/particles.hdf", *[w.format(id=pid) for w in words])
    assert res.out.count("FOAM FATAL") == 1, res.tail()
    assert "[processor 1]" not in res.out
    assert_unchanged(case.parent, before)


def test_intact_restart_still_runs_parallel(base, tmp_path):
    case = clone(base, tmp_path)
    decompose(case)
    out = expect_ok(run_parallel_app("sphFoam", case, 2)).out
    assert f"Starting from time {START} " in out and (case / "0.003" / "particles.hdf").is_file()


# ---------------------------------------------------------------- class 6: the fill's size


def fill_case(base, tmp_path, dx):
    case = clone(base, tmp_path)
    for t in ("0", "0.001", START):
        shutil.rmtree(case / t)
    edit(case, "system/sphSetParticlesDict", "dx              $spacing;", f"dx              {dx};")
    return case


SIZE_FAULTS = {
    # dx: (environment, words)
    "dx-tiny": ("1e-9", {}, ["sphSetParticlesDict.dx", "lattice points", "larger dx"]),
    "dx-huge": ("1e300", {}, ["fluids.column", "no particles", "larger than the domain", "smaller than the region"]),
    "dx-above-region": ("0.2", {}, ["fluids.column", "no particles", "smaller than the region"]),
    "memory-limit": ("0.0002", {"SPH4FOAM_MEMORY_LIMIT": "20M"},
                     ["sphSetParticlesDict.dx", "SPH4FOAM_MEMORY_LIMIT=20M", "GB are available", "larger dx",
                      "more ranks"]),
}


@pytest.mark.parametrize("fault", SIZE_FAULTS)
def test_fill_refused(base, tmp_path, fault):
    dx, extra_env, words = SIZE_FAULTS[fault]
    case = fill_case(base, tmp_path, dx)
    before = snapshot(case.parent)
    res = run_app("sphSetParticles", case, timeout=60, **extra_env)
    expect_fatal(res, *words)
    assert not (case / "0").exists()
    assert_unchanged(case.parent, before)


@pytest.mark.parametrize("override", [None, "1T"])
def test_fill_under_address_space_limit(base, tmp_path, override):
    """ulimit -v: refused by the estimate; with the estimate told of more memory than there
    is (SPH4FOAM_MEMORY_LIMIT=1T) the failed allocation is still a FOAM FATAL, not an abort."""
    case = fill_case(base, tmp_path, "0.0001")
    before = snapshot(case.parent)
    extra = {"SPH4FOAM_MEMORY_LIMIT": override} if override else {}
    res = run_cmd(["bash", "-c", f"ulimit -v 250000; exec {app('sphSetParticles')} -case {case}"], timeout=60,
                  **extra)
    expect_fatal(res, "sphSetParticlesDict.dx", "larger dx", *(["out of memory"] if override else ["ulimit -v"]))
    assert not (case / "0").exists()
    assert_unchanged(case.parent, before)


def test_fill_progress_and_few_particles(base, tmp_path):
    """A fill reports its progress; a region of a few particles is a warning, not an error."""
    case = fill_case(base, tmp_path, "0.002")
    res = expect_ok(run_app("sphSetParticles", case, SPH4FOAM_PROGRESS_SECONDS="0.000001"))
    assert "filling: " in res.out and "% of the lattice" in res.out
    case = fill_case(base, tmp_path / "few", "0.03")
    res = run_app("sphSetParticles", case)
    assert "fluids.column has only 8 particles" in res.out
    # at that dx the tank's shell holds no lattice point: a leaking tank is refused
    expect_fatal(res, "wall tank received no particles", "walls.tank")


# "dx-attribute" and "time-attribute": a header check on one rank's own file (each rank
# reads its processor file), which every rank must still stop on (a hang before)
@pytest.mark.parametrize("fault", ["rho-nan", "kind-unknown", "dx-attribute", "time-attribute"])
def test_corrupted_processor_file(base, tmp_path, fault):
    """A decomposed case (sphDecomposePar): the message names the processor file that is bad."""
    corrupt, words = FILE_FAULTS[fault]
    case = clone(base, tmp_path)
    decompose(case)
    run("sphDecomposePar", case, "-latestTime")
    with h5py.File(case / "processor1" / START / "particles.hdf", "r+") as f:
        row, pid = fluid_row(f)
        corrupt(f, row)
    before = snapshot(case.parent)
    res = run_parallel_app("sphFoam", case, 2, timeout=120)
    expect_fatal(res, f"processor1/{START}/particles.hdf", *[w.format(id=pid) for w in words])
    assert res.out.count("FOAM FATAL") == 1, res.tail()
    assert_unchanged(case.parent, before)
