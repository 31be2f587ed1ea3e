"""Faults at run time (issue 11, classes 1 and 9): a run that blows up, loses fluid or would
write every step stops with a FOAM FATAL error naming the cause and the fix; fluid never
disappears with exit 0, and the times written before stay as they were."""

from __future__ import annotations

from pathlib import Path

import pytest

from faults import assert_unchanged, expect_fatal, expect_ok, run_app, snapshot
from sphcase import CASES, copy_case, run, write


def _replace(case: Path, rel: str, old: str, new: str) -> None:
    text = (case / rel).read_text()
    assert old in text, f"{old!r} not in {rel}"
    write(case, rel, text.replace(old, new))


def _no_walls(case: Path) -> None:
    """The hydrostatic column without its tank: it falls out through the floor."""
    text = (case / "system/sphSetParticlesDict").read_text()
    write(case, "system/sphSetParticlesDict", text[:text.index("walls")] + text[text.index("fluids"):])


@pytest.fixture()
def case(tmp_path):
    c = copy_case(CASES / "hydrostatic", tmp_path / "hydrostatic")
    write(c, "system/controlDict.test", "endTime 0.1; writeInterval 0.02;\n")
    return c


def _set_and_run(case: Path, *args):
    run("sphSetParticles", case)
    before = snapshot(case)
    res = run_app("sphFoam", case, *args)
    return res, before


# (edit of the case, words the message must hold)
BLOW_UPS = {
    "gravity 1e12": (lambda c: _replace(c, "constant/g", "(0 -9.81 0)", "(0 -1e12 0)"),
                     ["blown up", "sphSchemes", "id "]),
    "gravity 1e8 sideways": (lambda c: _replace(c, "constant/g", "(0 -9.81 0)", "(1e8 -9.81 0)"),
                             ["sphSchemes"]),
    "no walls: fluid falls out": (_no_walls, ["left the domain", "y min", "leavingDomain remove", "walls",
                                              "last complete time"]),
    "no walls, gravity up": (lambda c: (_no_walls(c), _replace(c, "constant/g", "(0 -9.81 0)", "(0 9.81 0)"),
                                        write(c, "system/controlDict.test", "endTime 0.3; writeInterval 0.02;\n")),
                             ["left the domain", "y max", "leavingDomain"]),
    "no walls, leavingDomain stop": (lambda c: (_no_walls(c), write(c, "system/sphSchemes.test",
                                                                   "blowUp { leavingDomain stop; }\n")),
                                     ["left the domain"]),
    "writeInterval 1e-12": (lambda c: write(c, "system/controlDict.test", "endTime 0.1; writeInterval 1e-12;\n"),
                            ["writeInterval", "controlDict", "every step would write", "writeControl timeStep"]),
    "writeInterval 1e-9 runTime": (lambda c: write(c, "system/controlDict.test",
                                                   "endTime 0.1; writeInterval 1e-9; writeControl runTime;\n"),
                                   ["writeInterval", "every step would write"]),
    "leavingDomain keyword": (lambda c: write(c, "system/sphSchemes.test", "blowUp { leavingDomain delete; }\n"),
                              ["leavingDomain", "delete", "stop", "remove", "sphSchemes"]),
    "speed of sound 1e300": (lambda c: _replace(c, "constant/phaseProperties", "c           20;", "c           1e300;"),
                             ["'c' of phase water", "phaseProperties", "stiffness"]),
    "speed of sound 1e-300": (lambda c: _replace(c, "constant/phaseProperties", "c           20;",
                                                 "c           1e-300;"),
                              ["'c' of phase water", "phaseProperties", "stiffness"]),
    "speed of sound 1e-110": (lambda c: _replace(c, "constant/phaseProperties", "c           20;",
                                                 "c           1e-110;"),
                              ["'c' of phase water", "stiffness"]),
    # set-up entries that would do nothing
    "surfaceLevel with uniform pressure": (lambda c: _replace(c, "system/sphSetParticlesDict", "pressure        hydrostatic;",
                                                              "pressure        uniform;"),
                                           ["surfaceLevel", "sphSetParticlesDict", "pressure hydrostatic"]),
    "hydrostatic without gravity": (lambda c: _replace(c, "constant/g", "(0 -9.81 0)", "(0 0 0)"),
                                    ["pressure hydrostatic needs gravity", "constant/g", "sphSetParticlesDict"]),
    "wall outside the domain": (lambda c: _replace(c, "system/sphSetParticlesDict",
                                                   "side        outside;\n        geometry    { type box; min (0 0 0); max (0.1 0.25 0); }",
                                                   "side        inside;\n        geometry    { type box; min (10 10 0); max (11 11 0); }"),
                                ["wall tank received no particles", "walls.tank"]),
    "kernel support overflows": (lambda c: write(c, "system/sphSchemes.test", "hByDx 1e307;\n"),
                                 ["kernel support", "hByDx", "dx"]),
}

# faults that sphSetParticles (which reads the same model) already stops on
SET_UP_FAULTS = ("speed of sound", "leavingDomain", "surfaceLevel", "hydrostatic without", "wall outside",
                 "kernel support")


@pytest.mark.parametrize("name", sorted(BLOW_UPS))
def test_fault_stops_and_keeps_written_times(name, case):
    edit, needles = BLOW_UPS[name]
    edit(case)
    if name.startswith(SET_UP_FAULTS):
        # an input error: sphSetParticles reads the same model and stops first
        res = run_app("sphSetParticles", case)
        expect_fatal(res, *needles)
        return
    res, before = _set_and_run(case)
    expect_fatal(res, *needles)
    assert_unchanged(case, before)


def test_open_scene_removes_leaving_particles_when_asked(case):
    """The opt-in: leavingDomain remove counts the lost fluid and runs to the end."""
    _no_walls(case)
    write(case, "system/sphSchemes.test", "blowUp { leavingDomain remove; }\n")
    res, _ = _set_and_run(case)
    expect_ok(res)
    assert "particles leaving the domain removed" in res.out
    left = [l for l in res.out.splitlines() if l.startswith("Wall check:")][-1]
    assert int(left.split(";")[-1].split()[0]) > 0, left


def test_nan_in_start_state_stops_at_the_first_step(case):
    """A NaN velocity in one particle (a start file the checks let through: velocity is free)
    is a blow-up at once, named by particle id, not fluid removed."""
    import h5py
    import numpy as np
    run("sphSetParticles", case)
    with h5py.File(case / "0/particles.hdf", "r+") as f:
        grp = f["VTKHDF/PointData"]
        u = grp["U"][...]
        i = int(np.flatnonzero(grp["kind"][...] == 0)[0])
        u[i] = np.nan
        grp["U"][...] = u
    before = snapshot(case)
    res = run_app("sphFoam", case)
    expect_fatal(res, "NaN")
    assert "End" not in res.out.split("FOAM FATAL")[-1]
    assert_unchanged(case, before)


def test_per_phase_speeds_are_logged(tmp_path):
    """Two phases: the log reports each phase's largest speed and Mach number (the gas's
    spurious velocities), bounded by blowUp.maxMach."""
    from sphcase import dambreak_case
    c = dambreak_case(tmp_path / "db", "twoPhase")
    write(c, "system/controlDict.quick", "endTime 0.001; writeInterval 0.001; logInterval 10;\n")
    run("sphSetParticles", c)
    out = run("sphFoam", c)
    lines = [l for l in out.splitlines() if l.startswith("max|U| per phase:")]
    assert lines, out[-2000:]
    words = lines[-1].split()
    for phase in ("water", "air"):
        k = words.index(phase)
        speed, mach = float(words[k + 1]), float(words[k + 3].rstrip(")"))
        assert 0 <= speed < 20 and 0 <= mach < 1, lines[-1]


def test_users_hidden_files_survive_the_clean_up(case):
    """The start removes interrupted writes (.<time>.tmp<pid>) and restores replaced times
    (.<time>.old<pid>), and touches nothing else: a user's .tmpdata/ or .results.old/ stays."""
    run("sphSetParticles", case)
    mine = [case / ".tmpdata", case / ".results.old", case / ".0.05.tmpfiles"]
    for d in mine:
        d.mkdir()
        (d / "notes.txt").write_text("mine\n")
    interrupted = case / ".0.02.tmp4242"
    interrupted.mkdir()
    (interrupted / "particles.hdf").write_bytes(b"half")
    before = {str(d): (d / "notes.txt").read_text() for d in mine}
    expect_ok(run_app("sphFoam", case))
    assert not interrupted.exists()
    assert {str(d): (d / "notes.txt").read_text() for d in mine} == before
