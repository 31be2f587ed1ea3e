"""sphSprayStatistics (sph4foam.sprayStatistics, dropSize).

Known answers: a sampled Rosin-Rammler population (the volume distribution
Q = 1 - exp(-(d/X)^q); the number sizes drawn exactly: u = (d/X)^q is Gamma(1 - 3/q)
distributed) gives back X and q within the sampling error, measured here over 12
populations (mean within 3 standard errors; each fit within 5 standard deviations);
with equal weights the fit is scipy.stats.weibull_min.fit (an independent MLE); SMD,
Q3 and the axis frame on hand-made droplets; the crown volume of the map. An independent
implementation: the per-slice count and SMD of the sliceStatistics function object
(C++) on the same droplets of a real sphFoam -postProcess.
"""

from __future__ import annotations

import math
import shutil

import numpy as np
import pytest
import scipy.stats

from dropletcase import SLICES, circle, droplet_case, drops
from faults import expect_ok, run_python
from sph4foam.common.tables import read_table
from sph4foam.dropSize import rosin_rammler_cdf, rosin_rammler_fit, sauter_mean_diameter, volume_distribution
from sph4foam.sprayStatistics import Droplets, axial_frame, crown_volume, radial_profile, rz_map
from sphcase import run

X_RR, Q_RR = 100e-6, 4.0


def _population(rng, n, X=X_RR, q=Q_RR):
    """Droplet sizes whose volume-weighted distribution is Rosin-Rammler (X, q), q > 3."""
    return X * rng.gamma(1 - 3 / q, 1.0, n) ** (1 / q)


def test_sampled_rosin_rammler_gives_back_its_parameters():
    rng = np.random.default_rng(7)
    fits = []
    for _ in range(12):
        d = _population(rng, 4000)
        f = rosin_rammler_fit(d, math.pi / 6 * d**3)
        fits.append((f.X, f.q))
        assert f.ks < 0.05 and f.r2 > 0.995 and f.n == 4000
    fits = np.array(fits)
    mean, sd = fits.mean(0), fits.std(0, ddof=1)
    assert np.all(sd < 0.05 * np.array([X_RR, Q_RR]))        # the sampling error is a few per cent
    assert np.all(np.abs(mean - (X_RR, Q_RR)) < 3 * sd / math.sqrt(len(fits)))
    assert np.all(np.abs(fits - (X_RR, Q_RR)) < 5 * sd)


def test_equal_weights_is_scipy_weibull_fit():
    d = scipy.stats.weibull_min.rvs(2.5, scale=3e-5, size=500, random_state=2)
    q, _, X = scipy.stats.weibull_min.fit(d, floc=0)
    f = rosin_rammler_fit(d)
    assert f.q == pytest.approx(q, rel=1e-4) and f.X == pytest.approx(X, rel=1e-4)
    assert math.isnan(rosin_rammler_fit([1e-4] * 6).X)                  # one size: no fit
    assert math.isnan(rosin_rammler_fit([1e-4, 2e-4, 3e-4, 4e-4]).X)     # too few droplets


def test_smd_and_volume_distribution():
    d = np.array([1.0, 2.0, 2.0, 3.0])
    assert sauter_mean_diameter(d) == pytest.approx((1 + 16 + 27) / (1 + 8 + 9))
    V = d**3
    edges = np.array([0, 1.5, 2.5, 3.5])
    q3, Q3 = volume_distribution(d, V, edges)
    assert Q3 == pytest.approx([1 / 44, 17 / 44, 1.0]) and np.all(np.diff(Q3) >= 0)
    assert (q3 * np.diff(edges)).sum() == pytest.approx(1.0)
    assert rosin_rammler_cdf(2.0, 2.0, 3.0) == pytest.approx(1 - math.exp(-1))


def test_axis_frame():
    c = np.array([[1.0, 2.0, 5.0], [0.0, 0.0, -1.0], [3.0, 0.0, 2.0]])
    U = np.array([[1.0, 2.0, 7.0], [1.0, 0.0, 2.0], [-1.0, 4.0, 0.0]])
    s, r, ua, ur = axial_frame(c, U, (0, 0, 1), (0, 0, 2))
    assert list(s) == [4, -2, 1] and r == pytest.approx([math.sqrt(5), 0, 3])
    assert list(ua) == [7, 2, 0] and ur == pytest.approx([math.sqrt(5), 0, -1])   # on the axis: 0


def _droplets(s, r, d, dim=3, frames=1):
    n = len(s)
    return Droplets(np.array(s, float), np.array(r, float), np.array(d, float), np.array(d, float)**3,
                    np.full(n, 0.9), np.arange(n, dtype=float), np.ones(n), frames, dim)


def test_map_per_crown_volume_and_frame():
    dr = _droplets([0.5, 0.5, 0.5, 1.5], [0.2, 0.3, 1.5, 0.1], [1, 2, 3, 1], frames=2)
    z, r = np.array([0.0, 1.0, 2.0]), np.array([0.0, 1.0, 2.0])
    count, conc, smd, sph = rz_map(dr, z, r)
    assert count.tolist() == [[2, 1], [1, 0]]
    assert conc[0, 0] == pytest.approx(2 / (2 * math.pi * 1 * 1))           # 2 droplets, 2 frames, pi r^2 dz
    assert conc[0, 1] == pytest.approx(1 / (2 * math.pi * 3))               # the ring 1 <= r < 2
    assert smd[0, 0] == pytest.approx(9 / 5) and np.isnan(smd[1, 1]) and sph[0, 0] == pytest.approx(0.9)
    assert crown_volume(1.0, 2.0, 0.5, 2) == pytest.approx(1.0)              # 2D: both sides, per unit depth
    count, Ua, _ = radial_profile(dr, dr.s < 1, r)
    assert count.tolist() == [2, 1] and Ua[0] == pytest.approx((0 * 1 + 1 * 8) / 9)   # volume-weighted


def _table(path):
    """A CSV of the utility as an array, its columns in order (read back by read_table)."""
    t = read_table(path)
    return np.column_stack([v for k, v in t.items() if k != "comments"])


# circles of several sizes along x, at two heights (r from the axis line y = 0.075)
BLOBS = (circle("a", 0.03, 0.05, 0.012) + circle("b", 0.08, 0.1, 0.02) + circle("c", 0.13, 0.04, 0.015)
         + circle("d", 0.21, 0.09, 0.025) + circle("e", 0.26, 0.06, 0.01) + circle("f", 0.17, 0.125, 0.008)
         + circle("g", 0.045, 0.12, 0.01))   # slice 0 holds two: a and g


def test_against_slice_statistics(tmp_path):
    case = droplet_case(tmp_path / "c", BLOBS, drops() + SLICES)
    run("sphFoam", case, "-postProcess")
    res = expect_ok(run_python("sprayStatistics", "-case", str(case), "-droplets", "drops", "-axis", "(1 0 0)",
                               "-origin", "(0 0.075 0)", "-nSlices", "6", "-range", "0", "0.3", "-nr", "4",
                               "-latestTime"))
    assert "7 droplets" in res.out, res.tail()
    out = case / "postProcessing" / "sphSprayStatistics"
    assert "slice 0 [0, 0.05): 2 droplets" in res.out, res.tail()
    ours = _table(out / "slices.csv")
    ref = np.loadtxt(case / "postProcessing" / "slices" / "0" / "sliceStatistics.dat", ndmin=2)
    assert ours[:, 1:3] == pytest.approx(ref[:, 2:4], abs=1e-12)
    assert ours[:, 3].tolist() == ref[:, 4].tolist()
    have = ref[:, 4] > 0
    assert ours[have, 4] == pytest.approx(ref[have, 6], rel=1e-9) and np.isnan(ours[~have, 4]).all()
    dsd = _table(out / "dsd.csv")
    for k in range(6):                                                    # monotone, ending at 1
        Q3 = dsd[dsd[:, 0] == k, 4]
        assert np.all(np.diff(Q3) >= 0) and Q3[-1] == pytest.approx(1.0 if ref[k, 4] else 0.0)
    radial = _table(out / "radial.csv")
    filled = radial[:, 3] > 0
    assert radial[:, 3].sum() == 7 and np.all(radial[filled, 4:] == 0)    # at rest
    cells = _table(out / "map.csv")
    assert cells[:, 4].sum() == 7 and np.all((cells[cells[:, 4] > 0, 7] > 0.8) & (cells[cells[:, 4] > 0, 7] <= 1))
    import pyvista as pv
    grid = pv.read(out / "map.vtr")
    assert grid.n_cells == 20 * 4 and grid.cell_data["count"].sum() == 7
    for name in ("dsd.csv", "axial.csv", "dsd.png", "radial.png", "map.png", "axial.png"):
        assert (out / name).stat().st_size > 0
    # a restart at t = 0 after a run from t = -1: its table replaces the earlier run's at t >= 0
    for start in ("-1", "0"):
        shutil.copytree(case / "postProcessing" / "drops" / "0", case / "postProcessing" / "restarted" / start)
    res = expect_ok(run_python("sprayStatistics", "-case", str(case), "-droplets", "restarted", "-axis", "(1 0 0)",
                               "-out", str(tmp_path / "restarted")))
    assert "1 labelled steps t = 0 to 0, 7 droplets" in res.out, res.tail()
