"""I/O faults (issue 11, classes 2, 3, 7, 13, 14): a write either commits a complete time
or stops with a FOAM FATAL error naming the file, the cause and the fix, on every rank,
leaving the case as it was; the decomposition tools check what they are given; the .vtp
and the .hdf carry the same arrays; no rank outlives its mpirun.

Every fault case goes through faults.py: exit code, no signal or crash marker, the message
naming the cause, and the files written before byte-identical (snapshot/assert_unchanged).
The cases are the coarse dam break (516 particles), set up once per module and copied.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from faults import (assert_unchanged, expect_fatal, expect_ok, fill_disk, run_app, run_cmd,
                    run_parallel_app, snapshot, tmpfs, umount)
from sph4foam.particles import read_particles
from sphcase import MPIRUN_FLAGS, app, dambreak_case, env, run, write

DECOMPOSE = ("FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }\n"
             "numberOfSubdomains %d;\nmethod %s;\n%s\n")
FULL = ("No space left on device", "cannot write", "df ")
READ_ONLY = ("Read-only file system", "cannot write", "remount")


# ------------------------------------------------------------------ cases

@pytest.fixture(scope="module")
def base(tmp_path_factory):
    """The dam break with its time 0 (sphSetParticles), 2 ranks by rcb, 0.005 s in 0.0025 s writes."""
    case = dambreak_case(tmp_path_factory.mktemp("io") / "damBreak")
    write(case, "system/controlDict.quick", "endTime 0.005; writeInterval 0.0025;\n")
    write(case, "system/decomposeParDict", DECOMPOSE % (2, "rcb", ""))
    run("sphSetParticles", case)
    return case


@pytest.fixture(scope="module")
def decomposed(tmp_path_factory, base):
    """The base case run to 0.005 and decomposed into 3 processors at its three times."""
    case = _copy(base, tmp_path_factory.mktemp("dec"))
    run("sphFoam", case)
    write(case, "system/decomposeParDict", DECOMPOSE % (3, "rcb", ""))
    run("sphDecomposePar", case, "-time", "0:0.005")
    return case


@pytest.fixture
def disk(tmp_path):
    """A 3 MB tmpfs (root only), unmounted afterwards."""
    fs = tmpfs(tmp_path / "fs", "3m")
    if fs is None:
        pytest.skip("mounting a tmpfs needs root")
    yield fs
    umount(fs)


def _copy(case: Path, where: Path, times: bool = True) -> Path:
    """A copy of the case (with its shared geometry beside it); without times: no time
    directories, indices or processor directories."""
    dst = where / case.parent.name
    ignore = None if times else shutil.ignore_patterns("[0-9]*", "particles.*", "processor*", "log.*")
    shutil.copytree(case.parent, dst, ignore=ignore)
    return dst / case.name


def _read_only(fs: Path) -> None:
    proc = subprocess.run(["mount", "-o", "remount,ro", str(fs)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


def _times(case: Path) -> list[str]:
    return sorted((p.name for p in case.iterdir() if p.is_dir() and re.fullmatch(r"[0-9.e+-]+", p.name)),
                  key=float)


def _remove_times(case: Path) -> None:
    """A decomposed case as after the decomposition, its whole times removed."""
    for t in _times(case):
        shutil.rmtree(case / t)
    for index in ("particles.hdf.series", "particles.pvd"):
        (case / index).unlink()


def assert_consistent(case: Path) -> None:
    """No hidden leftover; the indices list exactly the complete times, each readable."""
    hidden = [p.name for p in case.iterdir() if p.name.startswith(".") and p.name != ".filler"]
    assert not hidden, f"leftovers of a failed write: {hidden}"
    times = [t for t in _times(case) if (case / t / "particles.hdf").exists()]
    series = case / "particles.hdf.series"
    if series.exists():
        listed = [f["name"].split("/")[0] for f in json.loads(series.read_text())["files"]]
        assert listed == times, f"particles.hdf.series lists {listed}, the case holds {times}"
        pvd = re.findall(r'file="([^/"]+)/particles.vtp"', (case / "particles.pvd").read_text())
        assert pvd == [t for t in times if (case / t / "particles.vtp").exists()]
    for t in times:
        d = read_particles(case / t / "particles.hdf")
        assert d["n_points"] > 0


# ------------------------------------------------------------------ class 2 and 7: a full disk

FULL_DISK = [
    # (application, ranks, bytes left free): every write needs ~170 kB, so each fails in
    # another file or step (the .hdf's creation, its datasets, its flush, the .vtp)
    ("sphSetParticles", 1, 0), ("sphSetParticles", 1, 40_000), ("sphSetParticles", 1, 100_000),
    ("sphSetParticles", 1, 150_000),
    ("sphFoam", 1, 0), ("sphFoam", 1, 60_000), ("sphFoam", 1, 150_000),
    ("sphFoam", 2, 0), ("sphFoam", 2, 60_000), ("sphFoam", 2, 150_000),
    ("sphDecomposePar", 1, 0), ("sphDecomposePar", 1, 50_000),
    ("sphReconstructPar", 1, 0), ("sphReconstructPar", 1, 100_000),
]


@pytest.mark.parametrize("name,np_,leave", FULL_DISK)
def test_full_disk(base, decomposed, disk, name, np_, leave):
    if name == "sphSetParticles":
        case = _copy(base, disk, times=False)
    elif name == "sphReconstructPar":
        case = _copy(decomposed, disk)
        _remove_times(case)
    else:
        case = _copy(base, disk)
    before = snapshot(case)
    fill_disk(disk, leave=leave)
    res = run_parallel_app(name, case, np_) if np_ > 1 else run_app(name, case)
    expect_fatal(res, *FULL, str(case))
    assert res.out.count("FOAM FATAL") == 1, res.tail()     # once, not per rank
    assert_unchanged(case, before)
    assert_consistent(case)
    if name == "sphDecomposePar":
        assert not list(case.glob("processor*")), "a half decomposition was left"
    if name == "sphFoam" and leave == 60_000:
        # with space again the run restarts from its last complete time and finishes
        (disk / ".filler").unlink()
        expect_ok(run_parallel_app(name, case, np_) if np_ > 1 else run_app(name, case))
        assert_consistent(case)
        assert _times(case) == ["0", "0.0025", "0.005"]


def test_full_disk_keeps_the_old_decomposition(base, disk):
    """sphDecomposePar -force on a full disk: the processor directories it would replace
    stay as they were."""
    case = _copy(base, disk)
    expect_ok(run_app("sphDecomposePar", case))
    before = snapshot(case)
    fill_disk(disk)
    expect_fatal(run_app("sphDecomposePar", case, "-force"), *FULL)
    assert_unchanged(case, before)
    assert sorted(p.name for p in case.glob("processor*")) == ["processor0", "processor1"]
    assert_consistent(case)


# ------------------------------------------------------------------ class 7: a read-only case

@pytest.mark.parametrize("name,np_", [("sphSetParticles", 1), ("sphFoam", 1), ("sphFoam", 2),
                                      ("sphDecomposePar", 1), ("sphReconstructPar", 1)])
def test_read_only_case(base, decomposed, disk, name, np_):
    if name == "sphSetParticles":
        case = _copy(base, disk, times=False)
    elif name == "sphReconstructPar":
        case = _copy(decomposed, disk)
        shutil.rmtree(case / "0.005")
    else:
        case = _copy(base, disk)
    before = snapshot(case)
    _read_only(disk)
    res = run_parallel_app(name, case, np_) if np_ > 1 else run_app(name, case)
    expect_fatal(res, *READ_ONLY, str(case))
    assert_unchanged(case, before)


# ------------------------------------------------------------------ class 3: reconstruction

def _set_attr(path: Path, **attrs) -> None:
    with h5py.File(path, "r+") as f:
        for k, v in attrs.items():
            f["sph4foam"].attrs[k] = v


def _total(path: Path) -> int:
    with h5py.File(path, "r") as f:
        return int(f["sph4foam"].attrs["nTotal"])


def _break_missing(c):
    shutil.rmtree(c / "processor1")


def _break_missing_first(c):
    shutil.rmtree(c / "processor0")


def _break_extra(c):
    shutil.copytree(c / "processor2", c / "processor3")


def _break_missing_time(c):
    shutil.rmtree(c / "processor2" / "0.005")


def _break_other_time(c):
    shutil.copy(c / "processor1" / "0.0025" / "particles.hdf", c / "processor1" / "0.005" / "particles.hdf")


def _break_swapped(c):
    (c / "processor0").rename(c / "swap")
    (c / "processor1").rename(c / "processor0")
    (c / "swap").rename(c / "processor1")


def _break_one_total(c):
    f = c / "processor2" / "0" / "particles.hdf"
    _set_attr(f, nTotal=np.int64(_total(f) + 1))


def _break_all_totals(c):
    for p in range(3):
        f = c / f"processor{p}" / "0" / "particles.hdf"
        _set_attr(f, nTotal=np.int64(_total(f) + 1))


def _break_duplicate_ids(c):
    # processor2's file replaced by processor1's, relabelled, with totals to match
    f1, f2 = (c / f"processor{p}" / "0" / "particles.hdf" for p in (1, 2))
    shutil.copy(f1, f2)
    _set_attr(f2, processor=np.int32(2))
    n = sum(read_particles(c / f"processor{p}" / "0" / "particles.hdf")["n_points"] for p in range(3))
    for p in range(3):
        _set_attr(c / f"processor{p}" / "0" / "particles.hdf", nTotal=np.int64(n))


RECONSTRUCT = [
    (_break_missing, ("processor1", "is missing", "3 processors", "sphDecomposePar -force")),
    (_break_missing_first, ("processor0", "is missing")),
    (_break_extra, ("processor3", "does not belong", "3 processors")),
    (_break_missing_time, ("0.005", "missing on processor2")),
    (_break_other_time, ("processor1/0.005/particles.hdf", "holds time 0.0025")),
    (_break_swapped, ("is processor 1 of 3, not 0",)),
    (_break_one_total, ("processor2/0/particles.hdf", "disagrees", "total particle count")),
    (_break_all_totals, ("hold 516 particles", "the decomposition wrote 517")),
    (_break_duplicate_ids, ("held by two processors",)),
]


@pytest.mark.parametrize("damage,needles", RECONSTRUCT, ids=[d.__name__[7:] for d, _ in RECONSTRUCT])
def test_reconstruct_checks_the_decomposition(decomposed, tmp_path, damage, needles):
    case = _copy(decomposed, tmp_path)
    _remove_times(case)
    damage(case)
    before = snapshot(case)
    expect_fatal(run_app("sphReconstructPar", case), *needles)
    assert_unchanged(case, before)
    # a time before the damaged one may be reconstructed (complete, and listed)
    assert_consistent(case)
    assert "0.005" not in _times(case), "a time was reconstructed from an inconsistent decomposition"


# ------------------------------------------------------------------ class 3: decomposition

DECOMPOSE_FAULTS = [
    (DECOMPOSE % (1000, "rcb", ""), ("numberOfSubdomains 1000 exceeds the 516 particles", "decomposeParDict")),
    (DECOMPOSE % (2, "metis", ""), ("metis", "rcb", "decomposeParDict")),
    (DECOMPOSE % (2, "foo", ""), ("foo", "hierarchical", "method")),
    (DECOMPOSE % (400, "simple", "simpleCoeffs { n (400 1 1); delta 0.001; }"), ("holds no particle", "rcb")),
    (DECOMPOSE % (0, "rcb", ""), ("numberOfSubdomains must be at least 1",)),
]


@pytest.mark.parametrize("text,needles", DECOMPOSE_FAULTS, ids=["too-many", "metis", "unknown", "empty", "zero"])
def test_decompose_refuses(base, tmp_path, text, needles):
    case = _copy(base, tmp_path)
    write(case, "system/decomposeParDict", text)
    before = snapshot(case)
    expect_fatal(run_app("sphDecomposePar", case), *needles)
    assert_unchanged(case, before)
    assert not [p for p in case.iterdir() if "processor" in p.name], "processor directories were left"


def test_decompose_records_the_total(decomposed):
    for t in ("0", "0.0025", "0.005"):
        n = [read_particles(decomposed / f"processor{p}" / t / "particles.hdf")["n_points"] for p in range(3)]
        assert [_total(decomposed / f"processor{p}" / t / "particles.hdf") for p in range(3)] == [sum(n)] * 3


# ------------------------------------------------------------------ class 13: the two formats agree

@pytest.mark.parametrize("np_", [1, 2])
def test_vtp_and_hdf_carry_the_same_arrays(base, tmp_path, np_):
    import pyvista as pv

    case = _copy(base, tmp_path)
    res = expect_ok(run_parallel_app("sphFoam", case, np_) if np_ > 1 else run_app("sphFoam", case))
    series = {f["name"].split("/")[0]: f["time"]
              for f in json.loads((case / "particles.hdf.series").read_text())["files"]}
    pvd = dict(re.findall(r'timestep="([^"]+)" part="0" file="([^/]+)/', (case / "particles.pvd").read_text()))
    assert sorted(series) == sorted(pvd.values()) == ["0", "0.0025", "0.005"]
    for t, time_value in series.items():
        h, v = pv.read(case / t / "particles.hdf"), pv.read(case / t / "particles.vtp")
        assert sorted(h.point_data.keys()) == sorted(v.point_data.keys()), t
        assert "drho" in v.point_data
        for k in h.point_data.keys():
            assert np.array_equal(np.asarray(h.point_data[k]), np.asarray(v.point_data[k])), (t, k)
        # the .vtp: the .hdf's field data, VTK's TimeValue and the phase names
        assert set(v.field_data.keys()) == set(h.field_data.keys()) | {"TimeValue", "phases"}, t
        assert float(v.field_data["TimeValue"][0]) == float(h.field_data["time"][0]) == pytest.approx(time_value)
        assert list(v.field_data["phases"]) == read_particles(case / t / "particles.hdf")["phases"] == ["water"]
    if np_ == 1:
        # the log names the physical limiter, the shortening onto the write time apart
        limited = re.findall(r"deltaT = \S+\s+limited by (.*)", res.out)
        assert limited and not any("alignment" in x for x in limited), limited
        assert all(re.match(r"(acoustic|viscous|capillary|acceleration|maxDeltaT)", x) for x in limited), limited
        assert any(re.search(r"shortened from \S+ to hit the (write|end) time", x) for x in limited), limited


# ------------------------------------------------------------------ class 14: ranks and their launcher

@pytest.mark.parametrize("name", ["sphFoam", "sphSetParticles", "sphDecomposePar"])
def test_mpirun_without_parallel(base, tmp_path, name):
    """Two serial copies would each write the whole case: refused, printed once."""
    case = _copy(base, tmp_path, times=(name != "sphSetParticles"))
    before, entries = snapshot(case), sorted(p.name for p in case.iterdir())
    mpirun = shutil.which("mpirun")
    res = run_cmd([mpirun, *MPIRUN_FLAGS, "-np", "2", app(name), "-case", case],
                  OMPI_MCA_btl_vader_single_copy_mechanism="none")
    expect_fatal(res, f"{name} started by mpirun on 2 ranks without -parallel", "add -parallel")
    assert res.out.count("FOAM FATAL") == 1, res.tail()
    assert_unchanged(case, before)
    assert sorted(p.name for p in case.iterdir()) == entries, "files were written"


def _descendants(pid: int) -> list[int]:
    kids = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout.split()
    return [int(k) for k in kids] + [d for k in kids for d in _descendants(int(k))]


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0] != "Z"
    except OSError:
        return False


def test_killed_mpirun_leaves_no_rank(base, tmp_path):
    """SIGKILL to mpirun: its ranks stop at once (they used to run on, writing times, until
    their next log line met the dead launcher's pipe); what was written is complete."""
    case = _copy(base, tmp_path)
    # a write every ~1 s and nothing logged between writes
    write(case, "system/controlDict.quick", "endTime 1; writeInterval 0.1; logInterval 1000000;\n")
    write(case, "system/decomposeParDict", DECOMPOSE % (2, "rcb", "loadBalancing { enabled no; }"))
    e = env(1, OMPI_MCA_btl_vader_single_copy_mechanism="none")
    proc = subprocess.Popen([shutil.which("mpirun"), *MPIRUN_FLAGS, "-x", "OMP_NUM_THREADS=1", "-np", "2",
                             str(app("sphFoam")), "-parallel", "-case", str(case)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=e)
    left = []
    try:
        deadline = time.time() + 120
        while time.time() < deadline and not (case / "0.1").exists():
            time.sleep(0.02)
        ranks = [p for p in _descendants(proc.pid) if Path(f"/proc/{p}/comm").read_text().strip() == "sphFoam"]
        assert len(ranks) == 2, ranks
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
        deadline = time.time() + 0.8
        while time.time() < deadline and any(_alive(p) for p in ranks):
            time.sleep(0.02)
        left = [p for p in ranks if _alive(p)]
    finally:
        for p in left:                      # this test's ranks only, by pid
            os.kill(p, signal.SIGKILL)
    assert not left, f"ranks {left} outlived mpirun"
    # what was written is complete; the restart continues from its last time
    last = _times(case)[-1]
    write(case, "system/controlDict.quick", f"endTime {float(last) + 0.0025:g}; writeInterval 0.0025;\n")
    res = expect_ok(run_parallel_app("sphFoam", case, 2))
    assert f"Starting from time {last} " in res.out
    assert_consistent(case)


def test_sigterm_stops_a_serial_run_cleanly(base, tmp_path):
    case = _copy(base, tmp_path)
    write(case, "system/controlDict.quick", "endTime 1; writeInterval 0.0025; logInterval 1000000;\n")
    proc = subprocess.Popen([str(app("sphFoam")), "-case", str(case)], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, env=env(1), text=True)
    deadline = time.time() + 60
    while time.time() < deadline and not (case / "0.005").exists():
        time.sleep(0.02)
    proc.send_signal(signal.SIGTERM)
    out = proc.communicate(timeout=30)[0]
    assert proc.returncode == 128 + signal.SIGTERM, out[-2000:]
    assert "Stopped by SIGTERM" in out and "written times are complete" in out
    assert "terminate called" not in out and "Segmentation" not in out
    # the times written are complete: the restart continues from the last one
    last = _times(case)[-1]
    write(case, "system/controlDict.quick", f"endTime {float(last) + 0.0025:g}; writeInterval 0.0025;\n")
    res = expect_ok(run_app("sphFoam", case))
    assert f"Starting from time {last} " in res.out
    assert_consistent(case)


def test_leftovers_of_a_kill_are_removed_and_the_indices_rebuilt(base, tmp_path):
    """A kill between the commit and the indices' renames: the next run removes the
    temporaries and lists exactly the complete times."""
    case = _copy(base, tmp_path)
    (case / ".0.0025.tmp4242").mkdir()
    (case / ".0.0025.tmp4242" / "particles.hdf").write_bytes(b"half")
    (case / ".particles.pvd.tmp4242").write_text("<half")
    # the indices as they were before the last commit: without time 0
    (case / "particles.hdf.series").write_text('{ "file-series-version" : "1.0", "files" : [] }\n')
    res = expect_ok(run_app("sphFoam", case))
    assert "removed or restored 2 leftover(s)" in res.out
    assert_consistent(case)
