"""Function objects probes and volumeProbes, and the sphFoam -postProcess command line.

Known answers: a liquid cylinder on a lattice (3D, set up, not run), whose volume
fraction in a ring around it is the lattice's count of liquid particles in the ring
(computed here from the particle file, independently) and, to the lattice's
discretisation, (R^2 - ri^2)/(ro^2 - ri^2); boxes inside and outside the liquid
read 1 and 0; the hydrostatic pressure rho g depth at points of the water column.
Then: 1 vs 2 ranks byte-identical, -postProcess equal to the in-run rows on the
written times, and what -func/-funcs/-dict/-time/-latestTime select.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from sph4foam.particles import KIND_FLUID, read_particles, time_series
from sphcase import CASES, copy_case, dambreak_case, run, run_parallel, write

HEADER = "FoamFile {{ version 2.0; format ascii; class dictionary; object {}; }}\n"

# the liquid cylinder: axis along z at (C, C), radius R, in a gas; lattice dx
DX, L, LZ, C, R = 0.001, 0.04, 0.006, 0.02, 0.01
RI, RO = 0.006, 0.014


def read_probe_file(path: Path):
    """An OpenFOAM probes file: (times, values [time, column(, component)]); the header
    lines (# ...) skipped, vectors (x y z) split."""
    rows = [ln.replace("(", " ").replace(")", " ").split() for ln in path.read_text().splitlines()
            if ln.strip() and not ln.startswith("#")]
    a = np.array(rows, dtype=float)
    return a[:, 0], a[:, 1:]


def cylinder_case(root: Path) -> Path:
    """A 3D periodic box (L x L x LZ) with a liquid cylinder of radius R along z, in gas."""
    case = root / "cylinder"
    for d in ("system", "constant"):
        (case / d).mkdir(parents=True)
    write(case, "system/controlDict", HEADER.format("controlDict") +
          "application sphFoam; startFrom latestTime; startTime 0; stopAt endTime; endTime 0;\n"
          "deltaT 1e-4; adjustTimeStep yes; writeControl adjustableRunTime; writeInterval 1;\n"
          "particleFormats (vtkhdf);\n#includeIfPresent \"controlDict.test\"\n")
    write(case, "system/sphSchemes", HEADER.format("sphSchemes") +
          "kernel quintic; hByDx 1; timeIntegration predictorCorrector;\n")
    write(case, "constant/g", HEADER.format("g") + "dimensions [0 1 -2 0 0 0 0]; value (0 0 0);\n")
    write(case, "constant/phaseProperties", HEADER.format("phaseProperties") +
          "model multiphase; phases (liquid gas);\n"
          "liquid { rho0 1000; nu 1e-6; c 10; gamma 7; pBack 0; }\n"
          "gas { rho0 1; nu 1e-5; c 10; gamma 1; pBack 0; }\nviscosity cleary;\n")
    # the lattice at (i + 1/2) dx: cell faces on multiples of dx
    write(case, "system/sphSetParticlesDict", HEADER.format("sphSetParticlesDict") +
          f"dimension 3; dx {DX}; origin (0 0 0);\n"
          f"domain {{ min (0 0 0); max ({L} {L} {LZ}); periodic (x y z); }}\n"
          "fluids {\n"
          f"  jet {{ phase liquid; geometry {{ type cylinder; point1 ({C} {C} -1); point2 ({C} {C} 1); "
          f"radius {R}; }} }}\n"
          "  gas { phase gas; geometry { type box; min (-1 -1 -1); max (1 1 1); } }\n}\n")
    return case


def functions_dict(body: str) -> str:
    return "functions\n{\n" + body + "\n}\n"


@pytest.fixture(scope="module")
def cylinder(tmp_path_factory):
    case = cylinder_case(tmp_path_factory.mktemp("probes"))
    # a box in the liquid core and one in the gas corner, faces on the lattice's cell faces
    write(case, "system/controlDict.test", functions_dict(f"""
    rings
    {{
        type volumeProbes;
        fields (alpha.liquid alpha.gas U p.liquid);
        regions
        {{
            ring {{ type annulus; point1 ({C} {C} 0); point2 ({C} {C} {LZ}); innerRadius {RI}; outerRadius {RO}; }}
            core {{ type box; min (0.016 0.016 0); max (0.024 0.024 {LZ}); }}
            corner {{ type box; min (0 0 0); max (0.004 0.004 {LZ}); }}
            cut {{ type slice; point ({C} {C} 0.003); normal (0 0 1); thickness 0.002; }}
        }}
    }}
    points
    {{
        type probes;
        fields (alpha.liquid U.liquid p);
        probeLocations (({C} {C} 0.003) (0.002 0.002 0.003) ({C + R} {C} 0.003));
    }}
    """))
    run("sphSetParticles", case)
    run("sphFoam", case, "-postProcess")
    return case


def test_ring_probe_reads_the_liquid_cylinder(cylinder):
    """The ring's volume fraction is the liquid's particle volume in it over the ring's volume:
    the same as counted here from the file (to the file's 10 digits), and 0.4 to the
    lattice's discretisation. Tolerance 3 %: the liquid particles in the ring are the
    lattice points between the circles ri = 6 dx and R = 10 dx, about 200 per layer; their
    count differs from the area / dx^2 by the points near the two circles (Gauss's circle
    problem: a few points each; measured +2.9 points, +1.5 %)."""
    _, alpha = read_probe_file(cylinder / "postProcessing/rings/0/alpha.liquid")
    d = read_particles(time_series(cylinder)[0][1])
    fl = d["kind"] == KIND_FLUID
    x = d["points"][fl]
    r = np.hypot(x[:, 0] - C, x[:, 1] - C)
    vol = d["mass"][fl]/d["rho"][fl]
    liquid = d["phase"][fl] == 0
    counted = vol[liquid & (r > RI) & (r < RO)].sum()/(math.pi*(RO**2 - RI**2)*LZ)
    assert alpha[0, 0] == pytest.approx(counted, rel=1e-9)
    exact = (R**2 - RI**2)/(RO**2 - RI**2)
    print(f"ring alpha {alpha[0, 0]:.6f}, exact {exact}, error {alpha[0, 0]/exact - 1:+.2%}")
    assert alpha[0, 0] == pytest.approx(exact, rel=0.03)
    # the slice across the column: the liquid's area fraction pi R^2 / L^2, the count of
    # the lattice points in the circle R = 10 dx (about 314)
    slab = (np.abs(x[:, 2] - 0.003) < 0.001) & liquid
    assert alpha[0, 3] == pytest.approx(vol[slab].sum()/(L*L*0.002), rel=1e-9)
    assert alpha[0, 3] == pytest.approx(math.pi*R**2/L**2, rel=0.03)


def test_boxes_in_a_uniform_block_read_one_and_zero(cylinder):
    _, liquid = read_probe_file(cylinder / "postProcessing/rings/0/alpha.liquid")
    _, gas = read_probe_file(cylinder / "postProcessing/rings/0/alpha.gas")
    # whole lattice cells: the particle volume dx^3 times their count is the box's volume
    assert liquid[0, 1] == pytest.approx(1, abs=1e-12) and gas[0, 1] == 0
    assert liquid[0, 2] == 0 and gas[0, 2] == pytest.approx(1, abs=1e-12)
    # the liquid's pressure has no liquid particle in the gas corner: nan
    _, p = read_probe_file(cylinder / "postProcessing/rings/0/p.liquid")
    assert np.isfinite(p[0, 1]) and np.isnan(p[0, 2])
    # point probes: on the axis all liquid, in the corner none, on the surface a mixture
    _, a = read_probe_file(cylinder / "postProcessing/points/0/alpha.liquid")
    assert a[0, 0] == 1 and a[0, 1] == 0 and 0.3 < a[0, 2] < 0.7
    _, u = read_probe_file(cylinder / "postProcessing/points/0/U.liquid")
    assert np.all(u[0, :3] == 0) and np.all(np.isnan(u[0, 3:6]))


def test_probe_files_in_openfoam_layout(cylinder):
    text = (cylinder / "postProcessing/points/0/U.liquid").read_text().splitlines()
    assert text[0] == f"# Probe 0 ({C} {C} 0.003)"
    assert text[3].split() == ["#", "Probe", "0", "1", "2"] and text[4].split() == ["#", "Time"]
    assert text[5].split()[:4] == ["0", "(0", "0", "0)"]
    ring = (cylinder / "postProcessing/rings/0/alpha.liquid").read_text().splitlines()
    assert ring[0].startswith("# Region 0 ring annulus volume ")


def test_hydrostatic_point_probes(tmp_path):
    """Points in the water column of CASES/hydrostatic read rho g (H - y): at the set-up state
    to 1e-9 (the pressure is linear in y and the lattice symmetric around the points: Shepard
    interpolation is exact), after 0.02 s of the run within 2 % of rho g H (the acoustic
    start-up oscillation, as tests/python/test_hydrostatic.py allows)."""
    case = copy_case(CASES / "hydrostatic", tmp_path / "hydrostatic")
    ys = (0.05, 0.1, 0.15)
    write(case, "system/controlDict.test", "endTime 0.02; writeInterval 0.01;\n" + functions_dict(
        "column { type probes; fields (p alpha.water); writeControl writeTime; probeLocations ("
        + " ".join(f"(0.05 {y} 0)" for y in ys) + "); }"))
    run("sphSetParticles", case)
    run("sphFoam", case)
    t, p = read_probe_file(case / "postProcessing/column/0/p")
    assert list(t) == [0, 0.01, 0.02]
    exact = 1000*9.81*(0.2 - np.array(ys))
    assert np.allclose(p[0], exact, rtol=1e-9)
    assert np.abs(p[-1] - exact).max() < 0.02*1000*9.81*0.2
    _, a = read_probe_file(case / "postProcessing/column/0/alpha.water")
    assert np.all(a == 1)


@pytest.fixture(scope="module")
def dambreak(tmp_path_factory):
    """The coarse dam break run to 0.02 s (written every 0.01 s) with probes on the written
    times and volume probes every 5 steps."""
    case = dambreak_case(tmp_path_factory.mktemp("dambreak") / "serial")
    write(case, "system/controlDict.quick", "endTime 0.02; writeInterval 0.01;\n" + functions_dict("""
    pts { type probes; fields (alpha.water U p); writeControl writeTime;
          probeLocations ((0.02 0.02 0) (0.1 0.01 0) (0.2 0.13 0)); }
    vol { type volumeProbes; fields (alpha.water U p); writeControl writeTime;
          regions { col { type box; min (0 0 0); max (0.05715 0.1143 1); }
                    cut { type slice; point (0.03 0 0); normal (1 1 0); thickness 0.01; } } }
    steps { type volumeProbes; fields (U p.water); writeControl timeStep; writeInterval 5;
            regions { floor { type box; min (0 0 0); max (0.3 0.02 0); } } }
    """))
    run("sphSetParticles", case)
    run("sphFoam", case)
    return case


def _files(case: Path) -> dict[str, bytes]:
    return {str(p.relative_to(case)): p.read_bytes() for p in sorted((case / "postProcessing").rglob("*"))
            if p.is_file()}


def test_one_and_two_ranks_write_the_same_bytes(dambreak, tmp_path):
    par = tmp_path / "np2"
    shutil.copytree(dambreak.parent, par)
    par = par / dambreak.name
    for t, p in time_series(par):
        if t > 0:
            shutil.rmtree(p.parent)
    shutil.rmtree(par / "postProcessing")
    write(par, "system/decomposeParDict", "FoamFile { version 2.0; format ascii; class dictionary; "
          "object decomposeParDict; }\nnumberOfSubdomains 2;\nmethod simple;\n"
          "simpleCoeffs { n (2 1 1); delta 0.001; }\n")
    log = run_parallel("sphFoam", par, 2)
    assert "Ranks: 2" in log and "functionObject steps: " in log
    serial, parallel = _files(dambreak), _files(par)
    assert len(serial) == 8 and serial.keys() == parallel.keys()
    for k in serial:
        assert serial[k] == parallel[k], k
    t, _ = read_probe_file(dambreak / "postProcessing/steps/0/U")
    assert len(t) > 10                    # every 5 steps, from the start


def test_postprocess_reproduces_the_in_run_rows(dambreak, tmp_path):
    case = tmp_path / "pp"
    shutil.copytree(dambreak, case)
    inrun = _files(case)
    shutil.rmtree(case / "postProcessing")
    log = run("sphFoam", case, "-postProcess", "-funcs", "(pts vol)")
    assert "functionObject pts: 3 calls, 3 rows" in log
    again = _files(case)
    assert again.keys() == {k for k in inrun if not k.startswith("postProcessing/steps")}
    for k in again:
        assert again[k] == inrun[k], k


def test_func_dict_time_select(dambreak, tmp_path):
    case = tmp_path / "sel"
    shutil.copytree(dambreak, case)
    shutil.rmtree(case / "postProcessing")
    # -func: one object; -time: from 0.01, so its files start there
    run("sphFoam", case, "-postProcess", "-func", "vol", "-time", "0.01:")
    assert sorted(p.name for p in (case / "postProcessing").iterdir()) == ["vol"]
    t, _ = read_probe_file(case / "postProcessing/vol/0.01/p")
    assert list(t) == [0.01, 0.02]
    # -latestTime
    run("sphFoam", case, "-postProcess", "-func", "pts", "-latestTime")
    t, _ = read_probe_file(case / "postProcessing/pts/0.02/U")
    assert list(t) == [0.02]
    # -dict: another file's functions, relative to the case and absolute; a time list
    write(case, "system/probesDict", HEADER.format("probesDict") + functions_dict(
        "other { type probes; fields (p); probeLocations ((0.02 0.02 0)); }"))
    run("sphFoam", case, "-postProcess", "-dict", "system/probesDict", "-time", "0,0.02")
    t, p_rel = read_probe_file(case / "postProcessing/other/0/p")
    assert list(t) == [0, 0.02]
    run("sphFoam", case, "-postProcess", "-dict", str(case / "system/probesDict"), "-func", "other")
    t, p_abs = read_probe_file(case / "postProcessing/other/0/p")
    assert list(t) == [0, 0.01, 0.02] and p_abs[[0, 2]].tolist() == p_rel.tolist()
    # the same point in the controlDict's pts reads the same pressure
    _, p_pts = read_probe_file(dambreak / "postProcessing/pts/0/p")
    assert p_abs[:, 0].tolist() == p_pts[:, 0].tolist()
