"""Particle ids are never reused: the next id is kept in every written file (/sph4foam
attribute nextId) and survives the deletion of the particle that held the largest id."""

import h5py
import numpy as np

from sphcase import CASES, copy_case, run, write
from sph4foam.particles import read_particles, time_series


def test_next_id_survives_deletion_and_restart(tmp_path):
    case = copy_case(CASES / "hydrostatic", tmp_path / "rising")
    # no tank, gravity upwards: the column rises out of the top of the domain, the
    # highest particles (the largest ids of the lattice) first
    text = (case / "system" / "sphSetParticlesDict").read_text()
    start = text.index("walls")
    end = text.index("fluids")
    write(case, "system/sphSetParticlesDict", text[:start] + text[end:])
    g = (case / "constant" / "g").read_text().replace("(0 -9.81 0)", "(0 9.81 0)")
    write(case, "constant/g", g)
    write(case, "system/controlDict.test", "endTime 0.16; writeInterval 0.04;\n")
    # an open scene: particles leaving the domain are removed, not a fault
    write(case, "system/sphSchemes.test", "blowUp { leavingDomain remove; }\n")
    run("sphSetParticles", case)
    p0 = read_particles(case / "0" / "particles.hdf")
    n0 = p0["n_points"]
    assert p0["nextId"] == n0 == int(p0["id"].max()) + 1
    run("sphFoam", case)
    last = read_particles(time_series(case)[-1][1])
    assert last["n_points"] < n0, "no particle left the domain: the test does not test deletion"
    assert int(last["id"].max()) + 1 < n0, "the particle with the largest id should have left"
    assert last["nextId"] == n0          # not max(id) + 1: that would hand out a used id again
    assert len(np.unique(last["id"])) == last["n_points"]
    # a restart from that time carries the counter on
    write(case, "system/controlDict.test", "endTime 0.2; writeInterval 0.04;\n")
    run("sphFoam", case)
    assert read_particles(time_series(case)[-1][1])["nextId"] == n0


def test_files_without_the_counter_fall_back_to_the_largest_id(tmp_path):
    case = copy_case(CASES / "hydrostatic", tmp_path / "old")
    write(case, "system/controlDict.test", "endTime 0.01; writeInterval 0.01;\n")
    run("sphSetParticles", case)
    f = case / "0" / "particles.hdf"
    with h5py.File(f, "r+") as h:
        n = int(h["sph4foam"].attrs["nextId"])
        del h["sph4foam"].attrs["nextId"]
    run("sphFoam", case)
    assert read_particles(case / "0.01" / "particles.hdf")["nextId"] == n
