"""Outlet reflection of a pressure pulse (docs/design/openBoundaries.md, section 6 item 3).

A right-going Gaussian pulse, A = 1 % rho0 c^2, w = 4 dx, in a 2D duct periodic in y
(10 dx wide, a free-slip wall at x = 0, the outlet 80 dx downstream at p = pBack = 0);
the probe 20 dx upstream of the outlet gives the incident peak A_i and the signed
reflected peak A_r, R = A_r/A_i, and the energy ratio R_E (definitions in
python/sph4foam/outletReflection.py). 800 fluid particles, 320 steps: about a second
per run on one core.

    nonReflecting none             the plain prescribed pressure: a pressure release,
                                   R close to -1 (the measurement is sensitive)
    nonReflecting characteristic   the default: |R| < 0.1
    characteristic, U_ref frozen   relaxTime far beyond the run: the characteristic
                                   condition alone, without the relaxation of the
                                   reference velocity toward the buffer's mean u_n
"""

import math

import pytest

from sph4foam.outletReflection import Params, initial_peak, measure, probe_series, set_pulse, write_case
from sphcase import run


def _reflection(tmp_path_factory, treatment, **kw):
    prm = Params(**kw)
    case = write_case(tmp_path_factory.mktemp(treatment) / "duct", prm, treatment)
    run("sphSetParticles", case)
    set_pulse(case, prm)
    run("sphFoam", case)
    t, p, n = probe_series(case, prm)
    m = measure(t, p, prm)
    m["A_0"] = initial_peak(case, prm)
    m["n_min"] = int(n.min())
    return prm, m


@pytest.fixture(scope="module")
def none(tmp_path_factory):
    return _reflection(tmp_path_factory, "none")


@pytest.fixture(scope="module")
def characteristic(tmp_path_factory):
    return _reflection(tmp_path_factory, "characteristic")


def _describe(m):
    return (f"R = {m['R']:+.3f}, R_E = {m['R_E']:.3f}, A_i = {m['A_i']:.1f} Pa, A_r = {m['A_r']:+.1f} Pa, "
            f"reflected peak at t_r {m['t_peak_r'] - m['t_r']:+.2e} s")


def test_pulse_is_read_back_and_passes_the_probe(none):
    """The edited time-0 file is what sphFoam starts from, and the incident window catches the pulse."""
    prm, m = none
    assert m["A_0"] == pytest.approx(prm.A, rel=0.03)       # summation of the moved particles
    assert m["A_i"] == pytest.approx(prm.A, rel=0.03)
    assert abs(m["t_peak_i"] - m["t_i"]) < prm.dx/prm.c
    assert m["n_min"] == 2*prm.ny                             # two lattice columns in the slab
    assert m["t_end_written"] == pytest.approx(prm.end_time)


def test_none_reflects_a_pressure_release(none):
    prm, m = none
    assert m["R"] < -0.7, _describe(m)
    assert m["R_E"] > 0.7, _describe(m)
    assert abs(m["t_peak_r"] - m["t_r"]) < prm.w*prm.dx/prm.c, _describe(m)


def test_characteristic_default_does_not_reflect(characteristic):
    prm, m = characteristic
    assert math.isfinite(m["R"])
    assert abs(m["R"]) < 0.1, (
        f"nonReflecting characteristic (relaxTime auto): {_describe(m)}. With relaxTime far beyond the "
        f"run (test_characteristic_frozen_reference) the same case gives |R| ~ 0.035: U_ref relaxes "
        f"toward the pulse's own velocity while the pulse is in the buffer")


def test_characteristic_frozen_reference(tmp_path_factory):
    """relaxTime 1e3 s: U_ref keeps its first value (0, the fluid at rest) through the run."""
    prm, m = _reflection(tmp_path_factory, "characteristic", relaxTime="1e3")
    assert abs(m["R"]) < 0.1, _describe(m)
    assert m["R_E"] < 0.1, _describe(m)
