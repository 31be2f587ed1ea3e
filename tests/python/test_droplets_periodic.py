"""The droplets function object across periodic faces (dropletLabelling.H).

Known answers: in a fully periodic box a droplet cut by the faces (across one face,
and across a corner: 2 faces in 2D, 3 in 3D) is one droplet with the same particle
count, volume, diameter and sphericity as the same droplet (the same lattice pattern)
in the middle of the box, its centre wrapped into the box; a band around the period
is one droplet flagged wrapsPeriod. An independent labelling (SciPy's cKDTree with
boxsize: the minimum image) agrees; the tables are the same bit for bit on 1, 2 and
3 ranks with droplets cut by a processor boundary and by the periodic faces.
"""

import shutil

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from dropletcase import (PDX, PERIODIC_DROPS, PL, assert_same_post_processing, periodic_case, periodic_images,
                         run_on_ranks)
from faults import assert_unchanged, expect_fatal, run_app, snapshot
from sph4foam.droplets import droplet_key, read_droplet_series, read_droplet_table, write_droplet_table
from sph4foam.particles import KIND_FLUID, read_particles
from sphcase import run

L2 = PL[2]
# 2D (L = 0.3, dx = 5 mm): A across the x faces, B the same circle in the middle, a band
# of four rows around the x period, C across the y faces and D across the corner, E the
# same circle as C and D in the middle
FLUIDS_2D = (periodic_images("A", (0, 0.075, 0), 0.03, 2) + periodic_images("B", (0.15, 0.225, 0), 0.03, 2)
             + "    band { phase liquid; geometry { type box; min (-1 0.141 -1); max (2 0.159 1); } }\n"
             + periodic_images("C", (0.225, 0, 0), 0.02, 2) + periodic_images("D", (0.3, 0.3, 0), 0.02, 2)
             + periodic_images("E", (0.075, 0.225, 0), 0.02, 2))
CENTRES_2D = {"A": (0, 0.075), "B": (0.15, 0.225), "C": (0.225, 0), "D": (0, 0), "E": (0.075, 0.225)}
# 3D (L = 0.1, dx = 1 cm): a sphere across the corner (8 pieces) and the same one in the middle
FLUIDS_3D = periodic_images("A", (0, 0, 0), 0.03, 3) + periodic_images("B", (0.05, 0.05, 0.05), 0.03, 3)


def _post(case):
    run("sphFoam", case, "-postProcess")
    return case / "postProcessing" / "drops" / "0"


def _liquid(case):
    d = read_particles(case / "0" / "particles.hdf")
    pd = d["point_data"]
    sel = (pd["kind"] == KIND_FLUID) & (pd["phase"] == 0)
    return d["points"][sel], pd["id"][sel], pd["mass"][sel]/pd["rho"][sel], pd["mass"][sel]


def _image_distance(a, b, L):
    r = np.asarray(a, float) - np.asarray(b, float)
    return np.abs(r - L*np.round(r/L))


def _row_of(t, ids, x, centre, dim):
    """The table row holding the particles around centre (by the minimum image)."""
    near = np.linalg.norm(_image_distance(x[:, :dim], centre[:dim], PL[dim]), axis=1) < 2*PDX[dim]
    rows = {int(np.searchsorted(t.offsets, np.flatnonzero(np.isin(t.ids, i))[0], side="right") - 1)
            for i in ids[near]}
    assert len(rows) == 1
    return rows.pop()


@pytest.fixture(scope="module")
def case2d(tmp_path_factory):
    case = periodic_case(tmp_path_factory.mktemp("p2") / "c", 2, FLUIDS_2D)
    return case, read_droplet_table(_post(case) / "droplets_0.h5")


@pytest.mark.parametrize("dim", [2, 3])
def test_cut_droplet_is_the_droplet_in_the_middle(case2d, tmp_path, dim):
    if dim == 2:
        case, t = case2d
        centres, twins = CENTRES_2D, {"A": "B", "C": "E", "D": "E"}
    else:
        case = periodic_case(tmp_path / "c", 3, FLUIDS_3D)
        t = read_droplet_table(_post(case) / "droplets_0.h5")
        centres, twins = {"A": (0, 0, 0), "B": (0.05, 0.05, 0.05)}, {"A": "B"}
    x, ids, V, _ = _liquid(case)
    L = PL[dim]
    assert len(t) == len(centres) + (dim == 2) and t.n_dismissed == 0   # one droplet each (and the band)
    rows = {k: _row_of(t, ids, x, np.array(c + (0,)*(3 - len(c))), dim) for k, c in centres.items()}
    for k, twin in twins.items():
        r, b = rows[k], rows[twin]
        assert t.wraps_period[b] == 0 and 0.7 < t.sphericity[b] <= 1
        assert np.allclose(t.centre[b][:dim], centres[twin], atol=1e-12)
        assert t.n_particles[r] == t.n_particles[b] and t.n_particles[r] > 20
        assert t.volume[r] == pytest.approx(t.volume[b], rel=1e-12)
        assert t.volume[r] == pytest.approx(t.n_particles[r]*PDX[dim]**dim, rel=1e-12)
        assert t.diameter[r] == pytest.approx(t.diameter[b], rel=1e-12)
        assert t.sphericity[r] == pytest.approx(t.sphericity[b], rel=1e-12)
        assert t.wraps_period[r] == 0
        c = t.centre[r][:dim]
        assert np.all((c >= 0) & (c < L)), c                       # wrapped into the box
        assert np.all(_image_distance(c, centres[k], L) < 1e-12), c


def test_band_wraps_the_period(case2d):
    case, t = case2d
    band = [k for k in range(len(t)) if t.wraps_period[k]]
    assert len(band) == 1
    k = band[0]
    assert t.wraps_period[k] == 1                                 # x only
    assert t.n_particles[k] == 4*round(L2/PDX[2])                 # four rows around the period
    assert t.centre[k][1] == pytest.approx(0.15, abs=1e-12) and 0 <= t.centre[k][0] < L2
    # the circle of the band's area, radius (240/pi)^(1/2) dx = 8.7 dx, holds about 17 of its 60 columns
    assert 0.25 < t.sphericity[k] < 0.35
    # the intact length (the region holds everything: the largest droplet, the band) is its
    # extent through the faces along x, under a period
    assert L2 - 2*PDX[2] < t.intact_length < L2


def _scipy_droplets(x, ids, V, m, cd, dx, L, min_particles):
    """An independent labelling: cKDTree's periodic pairs, csgraph's components; centres of
    droplets under half a period by the minimum image from the smallest-id particle."""
    pairs = cKDTree(np.mod(x, L), boxsize=L).query_pairs(cd*dx, output_type="ndarray")
    g = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(x), len(x)))
    _, comp = connected_components(g, directed=False)
    out = {}
    for c in np.unique(comp):
        sel = np.flatnonzero(comp == c)
        if len(sel) < min_particles:
            continue
        sel = sel[np.argsort(ids[sel])]
        rel = x[sel] - x[sel[0]]
        rel -= L*np.round(rel/L)
        centre = np.mod(x[sel[0]] + (m[sel, None]*rel).sum(0)/m[sel].sum(), L)
        out[droplet_key(ids[sel])] = dict(n=len(sel), V=V[sel].sum(), centre=centre, half=np.ptp(rel, 0).max() < L/2)
    return out


def test_matches_scipy(case2d):
    case, t = case2d
    x, ids, V, m = _liquid(case)
    ref = _scipy_droplets(x[:, :2], ids, V, m, t.connection_distance, t.dx, L2, t.min_particles)
    assert sorted(ref) == sorted(t.key)
    for k, key in enumerate(t.key):
        r = ref[key]
        assert t.n_particles[k] == r["n"] and t.volume[k] == pytest.approx(r["V"], rel=1e-12)
        if r["half"]:
            assert np.all(_image_distance(t.centre[k][:2], r["centre"], L2) < 1e-10)


@pytest.mark.parametrize("mode", [[], ["-postProcess"]])
def test_connection_distance_over_half_the_period(tmp_path, mode):
    """5.5 dx > L/2 = 5 dx: one image per pair no longer holds."""
    case = periodic_case(tmp_path / "c", 3, FLUIDS_3D, PERIODIC_DROPS.replace("connectionDistance 1.5",
                                                                              "connectionDistance 5.5"))
    before = snapshot(case)
    expect_fatal(run_app("sphFoam", case, *mode), "controlDict", "functions.drops.connectionDistance",
                 "half the periodic length")
    assert_unchanged(case, before)
    assert not (case / "postProcessing").exists(), "something was written"


@pytest.fixture(scope="module")
def ranks(tmp_path_factory):
    """The 2D case run a few steps on 1, 2 and 3 ranks, split along x (simple): A across the
    x faces is on the first and the last rank, B, the band and C cross processor boundaries."""
    root = tmp_path_factory.mktemp("pranks")
    base = periodic_case(root / "base", 2, FLUIDS_2D, end_time=0.001)
    return run_on_ranks(base, root)


def test_same_on_1_2_3_ranks(ranks):
    files = assert_same_post_processing(ranks)
    assert len([f for f in files if f.suffix == ".h5"]) >= 3
    series = read_droplet_series(ranks[1] / "postProcessing" / "drops" / "0" / "droplets.dat")
    assert np.all(series["nDroplets"] == 6) and np.all(series["nDismissed"] == 0)


def test_a_is_cut_by_the_periodic_face_and_a_rank_boundary(ranks, tmp_path):
    """The 3-rank tables are worth comparing: A's particles lie on the first and the last rank."""
    case = shutil.copytree(ranks[3], tmp_path / "c")
    run("sphDecomposePar", case, "-time", "0")
    t = read_droplet_table(case / "postProcessing" / "drops" / "0" / "droplets_0.h5")
    x, ids, _, _ = _liquid(case)
    a = set(t.droplet_ids(_row_of(t, ids, x, np.array([0, 0.075, 0]), 2)))
    holding = [p for p in range(3)
               if a & set(read_particles(case / f"processor{p}" / "0" / "particles.hdf")["point_data"]["id"])]
    assert holding == [0, 2]


def test_table_without_wraps_period_reads(tmp_path):
    """Tables written before wrapsPeriod read as no droplet wrapping."""
    import h5py
    path = write_droplet_table(tmp_path / "droplets_0.h5", 0.0, 0, [[1, 2, 3, 4, 5], [7, 8, 9, 10, 11]])
    assert list(read_droplet_table(path).wraps_period) == [0, 0]
    with h5py.File(path, "a") as f:
        del f["wrapsPeriod"]
    t = read_droplet_table(path)
    assert len(t) == 2 and list(t.wraps_period) == [0, 0] and t.wraps_period.dtype == np.uint8
