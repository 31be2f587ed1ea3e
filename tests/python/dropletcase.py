"""Tiny 2D cases of water blobs for the droplets and sliceStatistics tests.

The damBreak tutorial's dictionaries (freeSurface mode, water, the closed tank wall
'tank') with a set-up dictionary of our own: dx = 5 mm, a tank 0.3 x 0.15 m, and
the fluid regions given (uniform pressure: every particle has V = m/rho = dx^2).
"""

from __future__ import annotations

import filecmp
import itertools
import shutil
from pathlib import Path

from sphcase import dambreak_case, run, run_parallel, write

DX = 0.005

HEADER = "FoamFile { version 2.0; format ascii; class dictionary; object %s; }\n"

SETUP = HEADER % "sphSetParticlesDict" + """
dimension 2;
dx        %(dx)g;
origin    (0 0 0);
domain    { min (-0.02 -0.02 0); max (0.32 0.17 0); periodic (); }
walls
{
    tank { boundary noSlip; side outside; geometry { type box; min (0 0 0); max (0.3 0.15 0); } }
}
fluids
{
%(fluids)s
}
"""


# a 3D box 0.1 m wide at dx = 1 cm
SETUP_3D = HEADER % "sphSetParticlesDict" + """
dimension 3;
dx        0.01;
origin    (0 0 0);
domain    { min (-0.04 -0.04 -0.04); max (0.14 0.14 0.14); periodic (); }
walls
{
    tank { boundary noSlip; side outside; geometry { type box; min (0 0 0); max (0.1 0.1 0.1); } }
}
fluids
{
%(fluids)s
}
"""


def circle(name: str, x: float, y: float, r: float, z: float = 0) -> str:
    """A circle (2D) or sphere (3D) of water."""
    return f"    {name} {{ phase water; U (0 0 0); geometry {{ type sphere; centre ({x} {y} {z}); radius {r}; }} }}\n"


def box(name: str, lo, hi) -> str:
    return (f"    {name} {{ phase water; U (0 0 0); geometry {{ type box; min ({lo[0]} {lo[1]} 0); "
            f"max ({hi[0]} {hi[1]} 0); }} }}\n")


# two circles of radius 6 dx, 26 dx apart (centre to centre); the chain: one lattice row
# (y = 0.0725) from the left circle's edge to the right one's
BLOB_A = circle("blobA", 0.07, 0.0725, 0.03)
BLOB_B = circle("blobB", 0.2, 0.0725, 0.03)
CHAIN = box("chain", (0.099, 0.071), (0.171, 0.074))
# the chain with two particles (x = 0.1325, 0.1375) missing: a gap of 3 dx
CUT_CHAIN = box("chainL", (0.099, 0.071), (0.13, 0.074)) + box("chainR", (0.14, 0.071), (0.171, 0.074))
# 4 rows on the tank floor (touches the wall 'tank'), and a pair of particles (dismissed)
FLOOR = box("floor", (0.24, 0.0), (0.28, 0.02))
PAIR = box("pair", (0.14, 0.12), (0.15, 0.124))

DROPLETS = """
    drops {{ type droplets; phase water; connectionDistance {cd}; minParticles 5; writeControl {wc};
             writeInterval {wi}; intactLength {{ patch tank; axis (0 1 0); }} }}
"""
SLICES = """
    slices { type sliceStatistics; phase water; axis (1 0 0); nSlices 6; range (0 0.3);
             writeControl timeStep; writeInterval 4; }
"""


def droplet_case(root: Path, fluids: str, functions: str = "", end_time: float = 0.0,
                 write_interval: float = 0.001, setup: str = SETUP) -> Path:
    """A case of `fluids` (set up by sphSetParticles from `setup`) with `functions` in its controlDict."""
    case = dambreak_case(root)
    write(case, "system/sphSetParticlesDict", setup % {"dx": DX, "fluids": fluids})
    cd = (case / "system" / "controlDict").read_text().replace("functions\n{\n}", "functions\n{\n%s}" % functions)
    write(case, "system/controlDict", cd)
    write(case, "system/controlDict.quick", f"endTime {end_time:g}; writeInterval {write_interval:g}; "
                                            "particleFormats (vtkhdf);\n")
    run("sphSetParticles", case)
    return case


def drops(cd: float = 1.5, wc: str = "writeTime", wi: float = 1) -> str:
    return DROPLETS.format(cd=cd, wc=wc, wi=wi)


def decompose_dict(case: Path, n: int) -> None:
    write(case, "system/decomposeParDict", HEADER % "decomposeParDict"
          + f"numberOfSubdomains {n};\nmethod simple;\nsimpleCoeffs {{ n ({n} 1 1); delta 0.001; }}\n")


# A fully periodic box of side PL (2D: x y; 3D: x y z) of gas, at zero gravity, with droplets of
# 'liquid' (multiphase): droplets cut by the periodic faces, given as their images' pieces
PL = {2: 0.3, 3: 0.1}
PDX = {2: DX, 3: 0.01}
PERIODIC_DROPS = """
    drops { type droplets; phase liquid; connectionDistance 1.5; minParticles 5; writeControl timeStep;
            writeInterval 2; intactLength { region { type box; min (-1 -1 -1); max (2 2 2); } axis (1 0 0); } }
"""


def periodic_images(name: str, centre, r: float, dim: int) -> str:
    """A circle (sphere) of liquid and its images across the periodic faces it crosses."""
    L, out = PL[dim], []
    axes = [[0.0] + ([L] if c - r < 0 else []) + ([-L] if c + r > L else []) for c in centre[:dim]]
    for k, s in enumerate(itertools.product(*axes)):
        c = [centre[a] + (s[a] if a < dim else 0) for a in range(3)]
        out.append(f"    {name}{k} {{ phase liquid; geometry {{ type sphere; centre ({c[0]} {c[1]} {c[2]}); "
                   f"radius {r}; }} }}\n")
    return "".join(out)


def periodic_case(root: Path, dim: int, fluids: str, functions: str = PERIODIC_DROPS, end_time: float = 0.0) -> Path:
    """The periodic box of `fluids` (liquid; gas fills the rest), set up by sphSetParticles."""
    L, dx, z = PL[dim], PDX[dim], "z" if dim == 3 else ""
    case = Path(root)
    for d in ("system", "constant"):
        (case / d).mkdir(parents=True)
    write(case, "system/controlDict", HEADER % "controlDict" +
          f"application sphFoam; startFrom latestTime; startTime 0; stopAt endTime; endTime {end_time:g};\n"
          f"deltaT 1e-4; adjustTimeStep yes; writeControl adjustableRunTime; writeInterval {max(end_time, 1):g};\n"
          "particleFormats (vtkhdf);\nfunctions\n{\n" + functions + "}\n")
    write(case, "system/sphSchemes", HEADER % "sphSchemes" + "kernel quintic; hByDx 1; timeIntegration predictorCorrector;\n")
    write(case, "constant/g", HEADER % "g" + "dimensions [0 1 -2 0 0 0 0]; value (0 0 0);\n")
    write(case, "constant/phaseProperties", HEADER % "phaseProperties" +
          "model multiphase; phases (liquid gas);\n"
          "liquid { rho0 1; nu 1e-4; c 10; gamma 7; pBack 1; }\n"       # ratio 0.1 and a background
          "gas { rho0 0.1; nu 1e-3; c 10; gamma 1; pBack 1; }\nviscosity cleary;\n")  # pressure: a quiet start
    write(case, "system/sphSetParticlesDict", HEADER % "sphSetParticlesDict" +
          f"dimension {dim}; dx {dx}; origin (0 0 0);\n"
          f"domain {{ min (0 0 0); max ({L} {L} {L if dim == 3 else 0}); periodic (x y {z}); }}\n"
          "fluids {\n" + fluids +
          "  gas { phase gas; geometry { type box; min (-1 -1 -1); max (2 2 2); } }\n}\n")
    run("sphSetParticles", case)
    return case


def run_on_ranks(base: Path, root: Path, ranks=(1, 2, 3)) -> dict[int, Path]:
    """Copies of base run by sphFoam on each rank count (simple decomposition along x)."""
    cases = {}
    for n in ranks:
        case = shutil.copytree(base, root / f"np{n}")
        if n == 1:
            run("sphFoam", case)
        else:
            decompose_dict(case, n)
            run_parallel("sphFoam", case, n)
        cases[n] = case
    return cases


def assert_same_post_processing(cases: dict[int, Path]) -> list[Path]:
    """Every rank count wrote the same files under postProcessing, byte for byte; the files."""
    ref = cases[1] / "postProcessing"
    files = sorted(p.relative_to(ref) for p in ref.rglob("*") if p.is_file())
    for n, case in cases.items():
        other = case / "postProcessing"
        assert sorted(p.relative_to(other) for p in other.rglob("*") if p.is_file()) == files
        for f in files:
            assert filecmp.cmp(ref / f, other / f, shallow=False), f"{f} differs on {n} ranks"
    return files
