"""sph4foam.dropletsVOF on known answers: the initial column's volume, the bins of
regionSizeDistribution's histogram with the symmetry factor, SMD. Synthetic inputs only
(no solver runs; the labelling across periodic faces is the droplets function object's:
test_droplets_periodic.py)."""

from __future__ import annotations

import math
import numpy as np
import pytest

from sph4foam.dropletsVOF import bin_drops, column_fraction, compare_at, read_vof_distribution, smd


def test_column_volume():
    """The perturbed column in an eighth of the cell (R/8 cubes): sum alpha V against
    pi R^2 (lambda/2) (1 + eps^2/2) / 4, the volume of r < R (1 + eps cos kz)."""
    h, eps, lam = 0.125, 0.05, 9.0
    g = (np.arange(16) + 0.5) * h
    gz = (np.arange(36) + 0.5) * h
    c = np.stack(np.meshgrid(g, g, gz, indexing="ij"), axis=-1).reshape(-1, 3)
    frac = column_fraction(c, h, 1.0, eps, lam, samples=8)
    exact = math.pi * (lam / 2) * (1 + eps**2 / 2) / 4
    assert frac.sum() * h**3 == pytest.approx(exact, rel=2e-3)
    assert frac.min() == 0.0 and frac.max() == 1.0
    # a cell on the axis at the bulge is liquid, one in the corner gas
    assert frac[0] == 1.0 and frac[-1] == 0.0


def test_bins_and_smd():
    count, vol, out = bin_drops([0.15, 0.18, 0.55, 9.0], [1, 2, 3, 4], np.array([0.05, 0.15, 0.25, 0.35, 0.45, 0.55]),
                                0.1)
    np.testing.assert_array_equal(count, [0, 2, 0, 0, 0, 1])
    np.testing.assert_array_equal(vol, [0, 3, 0, 0, 0, 3])
    assert out == 1
    assert smd([1.0, 2.0]) == pytest.approx(9 / 5)
    assert math.isnan(smd([]))


def test_vof_histogram_mirror(tmp_path):
    """An eighth of the scene: diameters twice, volumes eight times the files'."""
    d = (np.arange(10) + 0.5) * 0.05
    cnt = np.zeros(10)
    vol = np.zeros(10)
    cnt[3], vol[3] = 1, math.pi / 6 * 0.175**3          # one drop of diameter 0.175 in bin 3
    np.savetxt(tmp_path / "diameter_count.xy", np.column_stack([d, cnt]))
    np.savetxt(tmp_path / "diameter_volume_sum.xy", np.column_stack([d, vol]))
    h = read_vof_distribution(tmp_path, mirror=8)
    np.testing.assert_allclose(h["d"], 2 * d)
    assert h["width"] == pytest.approx(0.1)
    assert h["volume"][3] == pytest.approx(8 * vol[3])
    # the same drop on the SPH side (full size: diameter 0.35) lands in the same bin
    res = compare_at(np.array([[0.35, math.pi / 6 * 0.35**3]]), h)
    np.testing.assert_array_equal(res["count_sph"], res["count_vof"])
    np.testing.assert_allclose(res["vfrac_sph"], res["vfrac_vof"])
    assert res["SMD_sph"] == pytest.approx(0.35) and res["SMD_vof"] == pytest.approx(0.35)
    assert res["V_vof"] == pytest.approx(res["V_sph"])
