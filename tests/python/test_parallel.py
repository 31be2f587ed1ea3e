"""Parallel runs (mpirun -np 2 and 3) equal the serial run bit for bit.

Why bitwise, not a tolerance: every number the solver computes is a function of
the particle set, not of the arrays' order, the ranks or the boxes. The neighbour
sums run in one canonical order, (cell, id) of the neighbour, over owned and
ghost particles alike; r^2 has one formula (fused multiply-adds) wherever a pair
falls; the density sums use fixed lanes; sums that feed back (outlet reference
velocities, inlet scaling, mass counters) are gathered and added in id order;
new ids are handed out in (patch, id) order of all ranks' crossings. So a
missing or stale halo field shows as a difference, instead of hiding inside a
tolerance that SPH's chaotic growth of round-off would force to be loose.

Each case runs at least 100 steps (asserted from the log). Comparisons sort by id
and check every point array, the points, nextId and boundaryState.
"""

import re
import shutil

import h5py
import numpy as np
import pytest

from sph4foam.particles import time_series
from sph4foam.sameState import differences, state_by_id
from sphcase import TUTORIALS, copy_case, dambreak_case, run, run_parallel, write


def assert_same(a_path, b_path):
    d = differences(a_path, b_path)
    assert not d, f"{a_path} vs {b_path}: " + "; ".join(d)


def steps(log):
    return int(re.findall(r"Run summary: (\d+) steps", log)[-1])


def decompose_dict(case, n, method="simple", coeffs="", balance=""):
    write(case, "system/decomposeParDict",
          "FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }\n"
          f"numberOfSubdomains {n};\nmethod {method};\n{coeffs}\n{balance}\n")


def _dambreak(tmp_path, name, end=0.03):
    case = dambreak_case(tmp_path / name)
    write(case, "system/controlDict.quick", f"endTime {end}; writeInterval 0.01;\n")
    run("sphSetParticles", case)
    return case


def _clone(case, name):
    dst = case.parent.parent / name / case.name
    shutil.copytree(case.parent, dst.parent)
    for t, p in time_series(dst):
        if t > 0:
            shutil.rmtree(p.parent)
    for index in ("particles.hdf.series", "particles.pvd"):
        (dst / index).unlink(missing_ok=True)
    return dst


SLABS = {n: f"simpleCoeffs {{ n ({n} 1 1); delta 0.001; }}" for n in (2, 3)}


def _serial_then_parallel(case, n, method, times):
    """Set up and run the case serially (at least 100 steps), then a copy on n ranks
    (method, and n slabs along x for simple); the written times equal bit for bit.
    Returns the serial and the parallel log."""
    run("sphSetParticles", case)
    log = run("sphFoam", case)
    assert steps(log) >= 100
    par = _clone(case, f"np{n}")
    decompose_dict(par, n, method, SLABS[n] if method == "simple" else "")
    logp = run_parallel("sphFoam", par, n)
    for t in times:
        assert_same(case / t / "particles.hdf", par / t / "particles.hdf")
    return log, logp


def test_dambreak_serial_equals_np2_and_np3_with_load_balancing(tmp_path):
    serial = _dambreak(tmp_path, "serial")
    log = run("sphFoam", serial)
    assert steps(log) >= 100
    p2 = _clone(serial, "np2")
    decompose_dict(p2, 2, "simple", SLABS[2])
    log2 = run_parallel("sphFoam", p2, 2)
    assert "Ranks: 2" in log2 and "halo ghosts" in log2
    p3 = _clone(serial, "np3")
    decompose_dict(p3, 3, "rcb", balance="loadBalancing { enabled yes; maxImbalance 1.01; minInterval 10; }")
    log3 = run_parallel("sphFoam", p3, 3)
    assert len(re.findall(r"Load balancing at step \d+", log3)) >= 2, "the rebalance was not provoked"
    for t in ("0.01", "0.02", "0.03"):
        assert_same(serial / t / "particles.hdf", p2 / t / "particles.hdf")
        assert_same(serial / t / "particles.hdf", p3 / t / "particles.hdf")
    # the collective files open in PyVista; the .vtp (MPI-IO) holds the serial arrays
    import pyvista as pv
    for f in ("particles.hdf", "particles.vtp"):
        a, b = pv.read(serial / "0.03" / f), pv.read(p3 / "0.03" / f)
        oa, ob = np.argsort(a.point_data["id"]), np.argsort(b.point_data["id"])
        assert a.n_points == b.n_points > 0
        assert np.array_equal(np.asarray(a.points)[oa], np.asarray(b.points)[ob])
        for k in a.point_data.keys():
            assert np.array_equal(np.asarray(a.point_data[k])[oa], np.asarray(b.point_data[k])[ob]), (f, k)


def test_multiphase_periodic_np2_along_the_period(tmp_path):
    case = copy_case(TUTORIALS / "poiseuille" / "channel", tmp_path / "serial" / "channel")
    write(case, "system/resolution", "spacing 1e-4;\n")
    write(case, "system/controlDict.quick", "endTime 0.08; writeInterval 0.04;\n")
    _, log = _serial_then_parallel(case, 2, "simple", ("0.08",))
    assert "halo ghosts" in log


def test_surface_tension_np3(tmp_path):
    """CSF: colour gradient, two smoothing passes, normals and curvature across ranks."""
    case = copy_case(TUTORIALS / "squareDroplet" / "2D", tmp_path / "serial" / "N25")
    write(case, "system/resolution", "spacing 0.04;\n")
    write(case, "system/controlDict.quick", "endTime 0.06; writeInterval 0.03;\n")
    _serial_then_parallel(case, 3, "simple", ("0.03", "0.06"))


def _channel(root):
    case = copy_case(TUTORIALS / "channelInletOutlet" / "channel", root / "channel")
    write(case, "system/parameters", "spacing 1e-4;\nUbar 0.01;\ninletProfile uniform;\n")
    # 10 dx long (outlet marker at 1 mm), so that with 3 slabs the buffers' mirror
    # points, up to two buffer depths from a buffer particle, lie on the next rank
    d = (case / "system/sphSetParticlesDict").read_text()
    d = d.replace("max         (0.0055 0.0015 0);", "max         (0.0015 0.0015 0);")
    d = d.replace("centre (0.005 0.0005 0)", "centre (0.001 0.0005 0)")
    assert "(0.0015 0.0015 0)" in d and "centre (0.001 " in d
    (case / "system/sphSetParticlesDict").write_text(d)
    c = (case / "system/controlDict").read_text()
    c = re.sub(r"writeControl    runTime;\n\s*writeInterval   0.01;", "writeControl    timeStep;\n        writeInterval   5;", c)
    (case / "system/controlDict").write_text(c)
    write(case, "system/controlDict.quick", "endTime 0.06;\nwriteInterval 0.02;\n")
    return case


def test_inlet_outlet_np3_mirror_points_across_ranks(tmp_path):
    """Buffers whose mirror point lies on another rank, new ids, outlet tiles, mass counters."""
    case = _channel(tmp_path / "serial")
    run("sphSetParticles", case)
    log = run("sphFoam", case)
    assert steps(log) >= 100
    par = _clone(case, "np3")
    decompose_dict(par, 3, "simple", SLABS[3])
    logp = run_parallel("sphFoam", par, 3)
    requests = [int(m) for m in re.findall(r"mirror requests (\d+) \(total\)", logp)]
    assert requests and requests[-1] > 0, "no mirror point was evaluated on another rank"
    for t in ("0.02", "0.04", "0.06"):
        assert_same(case / t / "particles.hdf", par / t / "particles.hdf")
    a, _ = state_by_id(case / "0.06" / "particles.hdf")
    assert a["nextId"] > a["id"].max() and len(np.unique(a["id"])) == len(a["id"])
    flux = lambda c: next((c / "postProcessing").rglob("massFlow.dat")).read_text()
    assert flux(case).splitlines()[:6] == flux(par).splitlines()[:6]
    rows = lambda c: np.loadtxt(next((c / "postProcessing").rglob("massFlow.dat")))
    fs, fp = rows(case), rows(par)
    assert fs.shape == fp.shape
    # in/out/lost rates come from bitwise-equal counters; M (a monitor summed in
    # MPI's order) agrees to round-off
    np.testing.assert_allclose(fp, fs, rtol=1e-12, atol=1e-18)


def test_restart_on_another_rank_count(tmp_path):
    """np 2 to t1, np 3 to t2, serial to t3: equal to the uninterrupted serial run."""
    serial = _dambreak(tmp_path, "serial")
    run("sphFoam", serial)
    case = _clone(serial, "chain")
    write(case, "system/controlDict.quick", "endTime 0.01; writeInterval 0.01;\n")
    decompose_dict(case, 2, "simple", SLABS[2])
    run_parallel("sphFoam", case, 2)
    write(case, "system/controlDict.quick", "endTime 0.02; writeInterval 0.01;\n")
    decompose_dict(case, 3, "rcb")
    log = run_parallel("sphFoam", case, 3)
    assert "Starting from time 0.01 " in log
    write(case, "system/controlDict.quick", "endTime 0.03; writeInterval 0.01;\n")
    log = run("sphFoam", case)
    assert "Starting from time 0.02 " in log
    for t in ("0.01", "0.02", "0.03"):
        assert_same(serial / t / "particles.hdf", case / t / "particles.hdf")


def test_start_from_sphDecomposePar(tmp_path):
    serial = _dambreak(tmp_path, "serial", end=0.02)
    run("sphFoam", serial)
    case = _clone(serial, "decomposed")
    decompose_dict(case, 3, "rcb")
    run("sphDecomposePar", case)
    shutil.rmtree(case / "0")                      # only the processor directories hold time 0
    log = run_parallel("sphFoam", case, 3)
    assert "processor directories" in log
    assert_same(serial / "0.02" / "particles.hdf", case / "0.02" / "particles.hdf")
    with h5py.File(case / "0.02" / "particles.hdf", "r") as f:     # a whole file, not a processor file
        assert "processor" not in f["sph4foam"].attrs and "subdomain" not in f["sph4foam"].attrs


def test_particle_order_is_not_state(tmp_path):
    """Shuffling the start file's particles changes no bit of the result (serial)."""
    serial = _dambreak(tmp_path, "serial", end=0.02)
    run("sphFoam", serial)
    case = _clone(serial, "shuffled")
    f = case / "0" / "particles.hdf"
    with h5py.File(f, "r+") as h:
        pd = h["VTKHDF/PointData"]
        perm = np.random.default_rng(1).permutation(pd["id"].shape[0])
        for k in pd.keys():
            pd[k][...] = pd[k][()][perm]
        h["VTKHDF/Points"][...] = h["VTKHDF/Points"][()][perm]
    run("sphFoam", case)
    assert_same(serial / "0.02" / "particles.hdf", case / "0.02" / "particles.hdf")


def test_parallel_errors(tmp_path):
    case = _dambreak(tmp_path, "errors", end=0.01)
    decompose_dict(case, 3, "rcb")
    out = run_parallel("sphFoam", case, 2, check=False)
    assert "FOAM FATAL" in out and "numberOfSubdomains 3 differs from the 2 MPI ranks" in out
    assert "mpirun -np 3" in out and "decomposeParDict" in out
    run("sphDecomposePar", case)
    decompose_dict(case, 2, "rcb")
    shutil.rmtree(case / "0")
    out = run_parallel("sphFoam", case, 2, check=False)
    assert "FOAM FATAL" in out and "decomposition into 3 processors" in out and "sphReconstructPar" in out


def test_killed_parallel_run_restarts_from_last_complete_time(tmp_path):
    """SIGKILL to every rank while the master writes: only complete times remain, and a
    parallel restart continues from the last of them, equal to the serial run."""
    import os
    import signal
    import subprocess
    import time

    from sphcase import MPIRUN_FLAGS, app, env

    serial = _dambreak(tmp_path, "serial", end=0.05)
    write(serial, "system/controlDict.quick", "endTime 0.05; writeInterval 0.0025;\n")
    run("sphFoam", serial)
    case = _clone(serial, "killed")
    decompose_dict(case, 2, "simple", SLABS[2])
    e = env(1, OMPI_MCA_btl_vader_single_copy_mechanism="none")
    proc = subprocess.Popen([shutil.which("mpirun"), *MPIRUN_FLAGS, "-x", "OMP_NUM_THREADS=1", "-np", "2",
                             str(app("sphFoam")), "-parallel", "-case", str(case)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=e)
    deadline = time.time() + 120
    while time.time() < deadline and len(time_series(case)) < 5:
        time.sleep(0.01)
    # this run's ranks only: the sphFoam processes below mpirun
    def descendants(pid):
        kids = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout.split()
        return [int(k) for k in kids] + [d for k in kids for d in descendants(int(k))]
    ranks = [p for p in descendants(proc.pid)
             if open(f"/proc/{p}/comm").read().strip() == "sphFoam"]
    assert ranks, "no rank found below mpirun"
    for pid in ranks:
        os.kill(pid, signal.SIGKILL)
    proc.wait(timeout=60)
    times = time_series(case)
    assert 5 <= len(times) < len(time_series(serial)), "the run was not interrupted"
    for t, p in times:                      # every listed time is complete and the serial run's
        assert_same(serial / p.parent.name / "particles.hdf", p)
    last = times[-1][1].parent.name
    log = run_parallel("sphFoam", case, 2)
    assert f"Starting from time {last} " in log
    assert_same(serial / "0.05" / "particles.hdf", case / "0.05" / "particles.hdf")


def test_3d_periodic_in_every_direction_np3_rcb(tmp_path):
    """3D, periodic along x, y and z (images across faces, edges and corners), surface
    tension, rcb into 3 boxes: the halo's (rank, shift) targets in full."""
    case = copy_case(TUTORIALS / "squareDroplet" / "3D", tmp_path / "serial" / "cube")
    write(case, "system/resolution", "spacing 0.0833333333333333;\n")     # 12 per side
    write(case, "system/controlDict.quick", "endTime 0.24; writeInterval 0.12;\n")
    _, log = _serial_then_parallel(case, 3, "rcb", ("0.12", "0.24"))
    assert "halo ghosts" in log


def test_two_phase_dambreak_air_np2(tmp_path):
    """Water and air at density ratio 1000 (continuity density, delta-SPH), walls across the cut."""
    case = dambreak_case(tmp_path / "serial", "twoPhase")
    write(case, "system/controlDict.quick", "endTime 0.004; writeInterval 0.002;\n")
    _serial_then_parallel(case, 2, "simple", ("0.002", "0.004"))


def test_model_options_across_ranks(tmp_path):
    """The opt-in terms: HuAdams pressure with the blended interface pressure (the
    distance to the interface across ranks), and Skillen particle shifting (the
    concentration gradient) in a channel with an inlet and an outlet."""
    drop = copy_case(TUTORIALS / "squareDroplet" / "2D", tmp_path / "serial" / "drop")
    write(drop, "system/resolution", "spacing 0.04;\n")
    write(drop, "system/controlDict.quick", "endTime 0.06; writeInterval 0.03;\n")
    pp = (drop / "constant/phaseProperties").read_text()
    (drop / "constant/phaseProperties").write_text(pp + "\npressureForce HuAdams;\ninterfacePressure blended;\n")
    chan = _channel(tmp_path / "serial")
    sch = (chan / "system/sphSchemes").read_text()
    (chan / "system/sphSchemes").write_text(sch + "\nparticleShifting { type Skillen; coefficient 2; maxShift 0.1; }\n")
    log, _ = _serial_then_parallel(drop, 2, "rcb", ("0.06",))
    assert "Hu and Adams" in log and "blended" in log
    log, _ = _serial_then_parallel(chan, 3, "simple", ("0.06",))
    assert "shifting" in log.lower()
