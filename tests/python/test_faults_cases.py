"""A tutorial case works wherever it is copied (issue 11, class 11): OpenFOAM users copy a
tutorial to their run folder first, so no case may #include a file outside itself."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from faults import expect_ok, run_cmd
from sphcase import TUTORIALS, app, copy_case

CASE_DIRS = sorted(p.parent.parent.relative_to(TUTORIALS) for p in TUTORIALS.glob("*/*/system/controlDict"))


def _dictionaries(case: Path) -> list[Path]:
    return sorted(p for d in ("system", "constant") for p in (case / d).glob("*")
                  if p.is_file() and "FoamFile" in p.read_text(errors="replace")[:2000])


def test_every_tutorial_case_is_listed():
    assert len(CASE_DIRS) >= 10, CASE_DIRS


@pytest.mark.parametrize("rel", CASE_DIRS, ids=str)
def test_case_copied_alone_reads_every_dictionary(rel, tmp_path):
    """The case alone, two levels deeper than in the repository: every dictionary expands."""
    case = copy_case(TUTORIALS / rel, tmp_path / "run" / "deeper" / rel.name)
    dicts = _dictionaries(case)
    assert dicts, f"no dictionaries in {rel}"
    for d in dicts:
        expect_ok(run_cmd([app("sphFoamDictionary"), "-expand", d], cwd=case))


def test_dambreak_geometry_is_one_file_in_two_cases():
    """The self-contained damBreak cases carry the same geometry: it must not drift apart."""
    a = (TUTORIALS / "damBreak/freeSurface/system/damBreakGeometry").read_text()
    b = (TUTORIALS / "damBreak/twoPhase/system/damBreakGeometry").read_text()
    assert a == b


def test_copied_dambreak_sets_particles(tmp_path):
    """The first thing a user does: copy the tutorial and run it (at a/10, a few hundred particles)."""
    case = copy_case(TUTORIALS / "damBreak/freeSurface", tmp_path / "myRun")
    geo = case / "system/damBreakGeometry"
    geo.write_text(geo.read_text().replace("spacing         0.00142875;", "spacing         0.005715;"))
    shutil.rmtree(case / "0", ignore_errors=True)
    expect_ok(run_cmd([app("sphSetParticles"), "-case", case]))
    assert (case / "0/particles.hdf").is_file()
