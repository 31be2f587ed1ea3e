"""Bad input to probes, volumeProbes and sphFoam -postProcess: a FOAM FATAL error naming
the file and the entry, and nothing written before changed (and no function object's
file started: every object is checked before any starts).

The case: CASES/hydrostatic (2D, 800 particles) set up once; each test a copy.
"""

from __future__ import annotations

import shutil

import pytest

from faults import assert_unchanged, expect_fatal, run_app, snapshot
from sphcase import CASES, copy_case, run, write

GOOD = "good { type probes; fields (p); probeLocations ((0.05 0.1 0)); }\n"


@pytest.fixture(scope="module")
def setup(tmp_path_factory):
    case = copy_case(CASES / "hydrostatic", tmp_path_factory.mktemp("faults") / "hydrostatic")
    run("sphSetParticles", case)
    return case


@pytest.fixture
def case(setup, tmp_path):
    dst = tmp_path / "case"
    shutil.copytree(setup, dst)
    return dst


def _functions(case, body):
    write(case, "system/controlDict.test", "endTime 0.002;\nfunctions\n{\n" + GOOD + body + "\n}\n")


def _fatal_before_anything(case, *needles, args=()):
    before = snapshot(case)
    res = run_app("sphFoam", case, *args)
    expect_fatal(res, *needles)
    assert_unchanged(case, before)
    assert not (case / "postProcessing").exists(), "a function object started before the error"
    return res


BAD_OBJECTS = {
    "probe outside the domain": ("bad { type probes; fields (p); probeLocations ((0.05 0.1 0) (0.2 0.1 0)); }",
                                 ("controlDict", "functions.bad.probeLocations", "Probe 1", "outside the domain")),
    "probe list empty": ("bad { type probes; fields (p); probeLocations (); }",
                         ("controlDict", "functions.bad.probeLocations")),
    "unknown field": ("bad { type probes; fields (p T); probeLocations ((0.05 0.1 0)); }",
                      ("controlDict", "functions.bad.fields", "'T'", "alpha.water")),
    "phase that does not exist": ("bad { type volumeProbes; fields (alpha.oil); "
                                  "regions { a { type box; min (0 0 0); max (0.1 0.1 0); } } }",
                                  ("controlDict", "functions.bad.fields", "oil", "alpha.water")),
    "alpha without a phase": ("bad { type probes; fields (alpha); probeLocations ((0.05 0.1 0)); }",
                              ("controlDict", "functions.bad.fields", "alpha.<phase>")),
    "box of zero size": ("bad { type volumeProbes; fields (p); "
                         "regions { a { type box; min (0 0 0); max (0 0.1 0); } } }",
                         ("controlDict", "functions.bad.regions.a.max")),
    "box outside the domain": ("bad { type volumeProbes; fields (p); "
                               "regions { a { type box; min (1 1 0); max (2 2 0); } } }",
                               ("controlDict", "functions.bad.regions.a.min", "outside")),
    "slice of zero thickness": ("bad { type volumeProbes; fields (p); "
                                "regions { a { type slice; point (0 0.1 0); normal (0 1 0); thickness 0; } } }",
                                ("controlDict", "functions.bad.regions.a.thickness")),
    "slice without a normal": ("bad { type volumeProbes; fields (p); "
                               "regions { a { type slice; point (0 0.1 0); normal (0 0 1); thickness 0.01; } } }",
                               ("controlDict", "functions.bad.regions.a.normal")),
    "cylinder in 2D": ("bad { type volumeProbes; fields (p); regions { a { type cylinder; point1 (0 0 0); "
                       "point2 (0 0.1 0); radius 0.01; } } }",
                       ("controlDict", "functions.bad.regions.a.type", "3D")),
    "unknown region type": ("bad { type volumeProbes; fields (p); regions { a { type sphere; centre (0 0 0); "
                            "radius 0.01; } } }",
                            ("controlDict", "functions.bad.regions.a.type", "annulus", "slice")),
    "no regions": ("bad { type volumeProbes; fields (p); regions { } }",
                   ("controlDict", "functions.bad.regions")),
}


@pytest.mark.parametrize("name", list(BAD_OBJECTS), ids=str)
def test_bad_object_in_run_and_in_postprocess(case, name):
    body, needles = BAD_OBJECTS[name]
    _functions(case, body)
    _fatal_before_anything(case, *needles)
    _fatal_before_anything(case, *needles, args=("-postProcess",))


def test_cylinder_reaching_out_of_the_domain(tmp_path):
    """3D: a ring that reaches out of the domain box would count space without particles."""
    from test_probes import cylinder_case
    c = cylinder_case(tmp_path)
    run("sphSetParticles", c)
    write(c, "system/controlDict.test", "functions { ring { type volumeProbes; fields (alpha.liquid); "
          "regions { r { type annulus; point1 (0.02 0.02 0); point2 (0.02 0.02 0.006); innerRadius 0.01; "
          "outerRadius 0.03; } } } }\n")
    _fatal_before_anything(c, "controlDict", "functions.ring.regions.r.point1", "reaches out of")
    write(c, "system/controlDict.test", "functions { ring { type volumeProbes; fields (alpha.liquid); "
          "regions { r { type cylinder; point1 (0.02 0.02 0); point2 (0.02 0.02 0.006); radius -1; } } } }\n")
    _fatal_before_anything(c, "controlDict", "functions.ring.regions.r", "radius", args=("-postProcess",))


def test_unknown_func_lists_the_valid_names(case):
    _functions(case, "")
    _fatal_before_anything(case, "controlDict", "functions.nope", "good", args=("-postProcess", "-func", "nope"))
    _fatal_before_anything(case, "functions.other", "good", args=("-postProcess", "-funcs", "(good other)"))
    _fatal_before_anything(case, "-funcs", args=("-postProcess", "-funcs", "()"))


def test_func_without_functions(case):
    _fatal_before_anything(case, "controlDict", "functions", args=("-postProcess", "-func", "good"))


def test_missing_or_empty_dict_file(case):
    _fatal_before_anything(case, "-dict", "system/missingDict", args=("-postProcess", "-dict", "system/missingDict"))
    write(case, "system/emptyDict", "FoamFile { version 2.0; format ascii; class dictionary; object x; }\n")
    _fatal_before_anything(case, "emptyDict", "functions", args=("-postProcess", "-dict", "system/emptyDict"))


def test_postprocess_options_without_postprocess(case):
    for opt in (("-func", "good"), ("-dict", "system/controlDict"), ("-latestTime",), ("-time", "0")):
        _fatal_before_anything(case, opt[0], "-postProcess", args=opt)


def test_time_that_is_not_written(case):
    _functions(case, "")
    _fatal_before_anything(case, "-time", "0.7", args=("-postProcess", "-time", "0.7"))
