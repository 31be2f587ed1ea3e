"""Bad input to the meshProjection function object (issue 12): a missing or broken polyMesh, a
meshCase that is not there, a phase that does not exist, a field name that exists with another
type, and the entries' own errors. Each: a FOAM FATAL naming the file and the entry, exit non-zero,
and nothing written: every file of the SPH case and of the mesh case byte-identical, no field of
the first time written (the checks come before the first file).

Each fault runs sphFoam -postProcess on the coarse dam break; a few also in-run and on 2 ranks."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from faults import assert_unchanged, expect_fatal, run_app, run_parallel_app, snapshot
from projcase import DX, GRID, PATCHES, TYPES, block_mesh, dambreak_with_mesh, new_case

pytestmark = pytest.mark.skipif(shutil.which("blockMesh") is None, reason="OpenFOAM blockMesh not available")

GOOD = 'type meshProjection; meshCase "../mesh";'


def broken_owner(case: Path, mesh: Path) -> None:
    (mesh / "constant" / "polyMesh" / "owner").write_text("FoamFile { class labelList; }\n3 ( 0 1")


def no_polymesh(case: Path, mesh: Path) -> None:
    shutil.rmtree(mesh / "constant" / "polyMesh")


def vector_named_alpha(case: Path, mesh: Path) -> None:
    (mesh / "0").mkdir()
    (mesh / "0" / "alpha.water").write_text(
        "FoamFile { version 2.0; format ascii; class volVectorField; object alpha.water; }\n"
        "dimensions [0 0 0 0 0 0 0];\ninternalField uniform (0 0 0);\nboundaryField { \".*\" { type zeroGradient; } }\n")


def unknown_patch_type(case: Path, mesh: Path) -> None:
    b = mesh / "constant" / "polyMesh" / "boundary"
    b.write_text(b.read_text().replace("symmetryPlane", "fancyCoupled"))


def two_cells_thick(case: Path, mesh: Path) -> None:
    block_mesh(mesh, (0, 0, -DX/2), (GRID[0]*4*DX, GRID[1]*3*DX, DX/2), (*GRID, 2), PATCHES, TYPES)


# (id, entries of the function object, change to the cases, what the message names)
FAULTS = [
    ("meshCase-missing", 'type meshProjection; meshCase "../nowhere";', None, ("meshCase", "nowhere", "controlDict")),
    ("meshCase-without-polyMesh", GOOD, no_polymesh, ("meshCase", "mesh has no constant/polyMesh")),
    ("polyMesh-broken-owner", GOOD, broken_owner, ("mesh/constant/polyMesh/owner",)),
    ("phase-unknown", GOOD + " phases (water oil);", None, ("oil", "phases", "water", "controlDict")),
    ("field-exists-as-vector", GOOD, vector_named_alpha, ("mesh/0/alpha.water", "volVectorField", "fieldSuffix",
                                                           "controlDict.functions.project")),
    ("fields-unknown", GOOD + " fields (alpha p);", None, ("fields", "p", "controlDict")),
    ("method-unknown", GOOD + " method nearest;", None, ("method", "nearest", "deposit", "kernel")),
    ("kernel-axisymmetric", GOOD + " method kernel; axisymmetric { axis (0 0 1); }", None, ("method", "axisymmetric")),
    ("axisymmetric-2D-case", GOOD + " axisymmetric { axis (0 1 0); }", None, ("axisymmetric", "2D")),
    ("axis-zero", GOOD + " axisymmetric { axis (0 0 0); }", None, ("axis",)),
    ("mean-reversed", GOOD + " mean { timeStart 1; timeEnd 0.5; }", None, ("timeEnd", "timeStart")),
    ("entry-unknown", GOOD + " fieldSufix SPH;", None, ("fieldSufix", "fieldSuffix")),
    ("2D-case-on-thick-mesh", GOOD, two_cells_thick, ("one cell thick", "meshCase")),
    ("patch-type-unknown", GOOD, unknown_patch_type, ("fancyCoupled", "mesh/constant/polyMesh/boundary")),
]


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    return dambreak_with_mesh(tmp_path_factory.mktemp("projectionFaults"))


def faulty(tmp_path: Path, base, entries: str, change) -> tuple[Path, Path, dict]:
    case, mesh = new_case(tmp_path, base, f"    project {{ {entries} }}")
    if change:
        change(case, mesh)
    return case, mesh, snapshot(tmp_path)


def assert_nothing_written(tmp_path: Path, mesh: Path, before: dict) -> None:
    assert_unchanged(tmp_path, before)
    written = [p for p in mesh.glob("[0-9]*/*") if p.is_file() and str(p.relative_to(tmp_path)) not in before]
    assert not written, f"fields written before the error: {written}"


@pytest.mark.parametrize("entries,change,needles", [f[1:] for f in FAULTS], ids=[f[0] for f in FAULTS])
def test_postprocess_fault(tmp_path, base, entries, change, needles):
    case, mesh, before = faulty(tmp_path, base, entries, change)
    expect_fatal(run_app("sphFoam", case, "-postProcess"), *needles)
    assert_nothing_written(tmp_path, mesh, before)


@pytest.mark.parametrize("fault", ["phase-unknown", "field-exists-as-vector", "meshCase-missing"])
def test_in_run_fault_stops_before_the_first_step(tmp_path, base, fault):
    _, entries, change, needles = next(f for f in FAULTS if f[0] == fault)
    case, mesh, before = faulty(tmp_path, base, entries, change)
    res = expect_fatal(run_app("sphFoam", case), *needles)
    assert "Starting time loop" not in res.out
    assert_nothing_written(tmp_path, mesh, before)


@pytest.mark.parametrize("fault", ["phase-unknown", "field-exists-as-vector"])
def test_parallel_fault_every_rank_stops(tmp_path, base, fault):
    _, entries, change, needles = next(f for f in FAULTS if f[0] == fault)
    case, mesh, before = faulty(tmp_path, base, entries, change)
    res = expect_fatal(run_parallel_app("sphFoam", case, 2), *needles)
    assert res.out.count("FOAM FATAL") == 1, res.tail()
    assert_nothing_written(tmp_path, mesh, before)
