"""Restart from a written time equals the uninterrupted run, bit for bit (serial).

Why bitwise: the written state holds every quantity the next step depends on
(positions, velocities, density, the accelerations of the last evaluation, ids), the
time is stored as a double, and every sum runs in a canonical order over each
particle's neighbour list, (cell, id) of the neighbour, so the arrays' order is not
state (test_parallel.py shuffles a start file). So a restarted run repeats exactly
the operations of the uninterrupted one.

Also: a run killed mid-way leaves only complete times, and restarts from the last.
"""

import shutil
import signal
import subprocess
import time

import numpy as np
import pytest

from sph4foam.particles import read_particles, time_series
from sphcase import CASES, TUTORIALS, app, copy_case, dambreak_case, env, run, write


def _arrays(path):
    p = read_particles(path)
    out = {"points": p["points"]}
    out.update(p["point_data"])
    return out, p["time"]


def _assert_bitwise(a_path, b_path):
    a, ta = _arrays(a_path)
    b, tb = _arrays(b_path)
    assert ta == tb
    assert a.keys() == b.keys()
    for k in a:
        assert a[k].shape == b[k].shape, k
        assert np.array_equal(a[k], b[k]), f"{k} differs: max |diff| {np.max(np.abs(a[k] - b[k]))}"


def _dambreak(tmp_path, mode_dir):
    case = dambreak_case(tmp_path / "damBreak", mode_dir)
    write(case, "system/controlDict.quick", "endTime 0.03; writeInterval 0.01;\n")
    return case


def _restart_equals_uninterrupted(case, tmp_path, threads=1):
    run("sphSetParticles", case)
    run("sphFoam", case, threads=threads)
    times = [t for t, _ in time_series(case)]
    assert times[-1] == pytest.approx(0.03)
    restarted = case.parent / (case.name + "Restarted")   # beside it: relative #includes hold
    shutil.copytree(case, restarted)
    for t, p in time_series(restarted):
        if t > 0.015:
            shutil.rmtree(p.parent)
    run("sphFoam", restarted, threads=threads)
    log = (restarted / "log.sphFoam").read_text()
    assert "Starting from time 0.01 " in log
    _assert_bitwise(case / "0.03" / "particles.hdf", restarted / "0.03" / "particles.hdf")


def test_restart_freeSurface(tmp_path):
    _restart_equals_uninterrupted(_dambreak(tmp_path, "freeSurface"), tmp_path)


def test_restart_multiphase_periodic(tmp_path):
    case = copy_case(TUTORIALS / "poiseuille" / "channel", tmp_path / "channel")
    write(case, "system/resolution", "spacing 1e-4;\n")
    write(case, "system/controlDict.quick", "endTime 0.03; writeInterval 0.01;\n")
    _restart_equals_uninterrupted(case, tmp_path)


def test_threads_do_not_change_results(tmp_path):
    """Every sum runs over one particle's list in list order: 1 and 2 threads agree bitwise."""
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    case1 = _dambreak(tmp_path / "a", "freeSurface")
    case2 = _dambreak(tmp_path / "b", "freeSurface")
    for c, n in ((case1, 1), (case2, 2)):
        run("sphSetParticles", c)
        run("sphFoam", c, threads=n)
    _assert_bitwise(case1 / "0.03" / "particles.hdf", case2 / "0.03" / "particles.hdf")


def test_killed_run_restarts_from_last_complete_time(tmp_path):
    case = _dambreak(tmp_path, "freeSurface")
    write(case, "system/controlDict.quick", "endTime 0.2; writeInterval 0.005;\n")
    run("sphSetParticles", case)
    proc = subprocess.Popen([str(app("sphFoam")), "-case", str(case)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, env=env(1))
    deadline = time.time() + 120
    while time.time() < deadline and len(time_series(case)) < 4:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    times = time_series(case)
    assert len(times) >= 4
    for t, p in times:   # every listed time is complete and readable
        d = read_particles(p)
        assert d["time"] == pytest.approx(t)
    # leftovers of an interrupted write: a partial new time and a half-replaced old one
    last_t, last_p = times[-1]
    partial = case / ".9.tmp12345"
    partial.mkdir()
    (partial / "particles.hdf").write_bytes(b"\x89HDF garbage")
    half = case / f".{last_p.parent.name}.old12345"
    shutil.move(str(last_p.parent), str(half))     # replaced copy never arrived
    write(case, "system/controlDict.quick", f"endTime {last_t + 0.01}; writeInterval 0.005;\n")
    out = run("sphFoam", case)
    assert "interrupted write" in out
    assert not partial.exists() and not half.exists()
    assert f"Starting from time {last_p.parent.name} " in out
