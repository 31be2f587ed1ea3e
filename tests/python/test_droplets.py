"""The droplets and sliceStatistics function objects on tiny 2D cases of water blobs.

Known answers (two circles: their lattice particle counts, volumes n dx^2, diameters,
centres; a dumbbell joined by a one-particle chain is one droplet, cut it is two),
an independent implementation (SciPy's cKDTree.query_pairs and csgraph's connected
components on the same particle file, hashlib's md5), the same tables bit for bit on
1, 2 and 3 ranks, and sphFoam -postProcess reproducing the in-run tables.
"""

import filecmp
import shutil

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from dropletcase import (BLOB_A, BLOB_B, CHAIN, CUT_CHAIN, DX, FLOOR, PAIR, SETUP_3D, SLICES, assert_same_post_processing,
                         circle, droplet_case, drops, run_on_ranks)
from faults import expect_ok, run_python
from sph4foam.droplets import droplet_key, droplet_tables, read_droplet_series, read_droplet_table
from sph4foam.particles import KIND_FLUID, read_particles
from sphcase import run


def _post(case, name="drops"):
    run("sphFoam", case, "-postProcess")
    return case / "postProcessing" / name / "0"


def _lattice_count(case, x, y, r):
    """The fluid particles of the set-up file inside the circle (the lattice's own count)."""
    d = read_particles(case / "0" / "particles.hdf")
    p = d["points"][d["point_data"]["kind"] == KIND_FLUID]
    return int(np.sum((p[:, 0] - x)**2 + (p[:, 1] - y)**2 < r*r))


def test_two_blobs(tmp_path):
    case = droplet_case(tmp_path / "c", BLOB_A + BLOB_B, drops())
    t = read_droplet_table(_post(case) / "droplets_0.h5")
    assert len(t) == 2 and t.n_dismissed == 0 and t.time == 0
    for k, x in enumerate((0.07, 0.2)):
        n = _lattice_count(case, x, 0.0725, 0.03)
        assert t.n_particles[k] == n and 100 < n < 125
        assert t.volume[k] == pytest.approx(n*DX**2, rel=1e-12)
        assert t.volume[k] == pytest.approx(np.pi*0.03**2, rel=0.05)
        assert t.diameter[k] == pytest.approx(np.sqrt(4*t.volume[k]/np.pi), rel=1e-14)
        assert t.diameter[k] == pytest.approx(0.06, rel=0.03)
        assert np.allclose(t.centre[k], (x, 0.0725, 0), atol=1e-12)   # the lattice is symmetric about it
        assert np.all(t.velocity[k] == 0)
        assert 0.85 < t.sphericity[k] <= 1
        assert t.key[k] == droplet_key(t.droplet_ids(k))
    assert t.phase == "water" and t.dimension == 2 and t.dx == DX and t.intact_length == 0
    res = expect_ok(run_python("droplets", str(case), "--name", "drops"))
    assert "droplets_0.h5: t = 0, 2 droplets, 0 dismissed" in res.out, res.tail()


def test_two_spheres_3d(tmp_path):
    """3D: volumes n dx^3, d = (6V/pi)^(1/3), centres on the lattice's symmetry points."""
    spheres = circle("a", 0.025, 0.05, 0.02, 0.05) + circle("b", 0.075, 0.05, 0.02, 0.05)
    case = droplet_case(tmp_path / "c", spheres, drops().replace("axis (0 1 0)", "axis (0 0 1)"), setup=SETUP_3D)
    t = read_droplet_table(_post(case) / "droplets_0.h5")
    d = read_particles(case / "0" / "particles.hdf")
    p = d["points"][d["point_data"]["kind"] == KIND_FLUID]
    assert len(t) == 2 and t.dimension == 3
    for k, x in enumerate((0.025, 0.075)):
        n = int(np.sum(((p - (x, 0.05, 0.05))**2).sum(1) < 0.02**2))
        assert t.n_particles[k] == n and n > 20
        assert t.volume[k] == pytest.approx(n*0.01**3, rel=1e-12)
        assert t.diameter[k] == pytest.approx(np.cbrt(6*t.volume[k]/np.pi), rel=1e-14)
        assert t.diameter[k] == pytest.approx(0.04, rel=0.1)
        assert np.allclose(t.centre[k], (x, 0.05, 0.05), atol=1e-12)
        assert t.key[k] == droplet_key(t.droplet_ids(k))


def test_sphericity_of_a_line(tmp_path):
    """A row of 20 particles: d/2 = (20/pi)^(1/2) dx = 2.52 dx about its middle holds 6 of them."""
    row = "    row { phase water; U (0 0 0); geometry { type box; min (0.05 0.071 0); max (0.15 0.074 0); } }\n"
    case = droplet_case(tmp_path / "c", row, drops())
    t = read_droplet_table(_post(case) / "droplets_0.h5")
    assert list(t.n_particles) == [20]
    assert t.sphericity[0] == pytest.approx(6/20, rel=1e-12)
    assert t.diameter[0] == pytest.approx(np.sqrt(4*20/np.pi)*DX, rel=1e-12)


def test_all_dismissed(tmp_path):
    """minParticles above every cluster: an empty table (zero-length datasets), all counted."""
    case = droplet_case(tmp_path / "c", BLOB_A + BLOB_B, drops().replace("minParticles 5", "minParticles 1000"))
    t = read_droplet_table(_post(case) / "droplets_0.h5")
    assert len(t) == 0 and len(t.ids) == 0 and list(t.offsets) == [0]
    assert (t.n_dismissed, t.dismissed_particles) == (2, 2*_lattice_count(case, 0.07, 0.0725, 0.03))


@pytest.mark.parametrize("chain,n", [(CHAIN, 1), (CUT_CHAIN, 2)])
def test_dumbbell(tmp_path, chain, n):
    case = droplet_case(tmp_path / "c", BLOB_A + chain + BLOB_B, drops())
    t = read_droplet_table(_post(case) / "droplets_0.h5")
    assert len(t) == n and t.n_dismissed == 0
    both = _lattice_count(case, 0.07, 0.0725, 0.03) + _lattice_count(case, 0.2, 0.0725, 0.03)
    assert sum(t.n_particles) > both                  # the chain's particles are in the droplets
    if n == 1:
        assert t.sphericity[0] < 0.6                  # a dumbbell is far from round
        assert t.diameter[0] == pytest.approx(np.sqrt(4*t.volume[0]/np.pi), rel=1e-14)


@pytest.mark.parametrize("region,axis,extent", [
    ("region { type box; min (0.05 0.06 0); max (0.06 0.07 0); }", "(1 0 0)", 11*DX),   # blob A, across
    ("region { type box; min (0.19 0.04 0); max (0.21 0.05 0); }", "(0 -2 0)", 10*DX),  # blob B, up (|axis| 2)
    ("region { type box; min (0.5 0.5 0); max (0.6 0.6 0); }", "(1 0 0)", 0),          # nothing inside
])
def test_intact_length_region(tmp_path, region, axis, extent):
    case = droplet_case(tmp_path / "c", BLOB_A + BLOB_B,
                        drops().replace("patch tank;", region).replace("axis (0 1 0)", f"axis {axis}"))
    t = read_droplet_table(_post(case) / "droplets_0.h5")
    assert sum(t.touches) == (extent > 0)
    assert t.intact_length == pytest.approx(extent, rel=1e-12, abs=1e-15)


def _scipy_droplets(particles, cd, min_particles, patch):
    """An independent labelling: SciPy's pairs within cd dx and connected components."""
    pd = particles["point_data"]
    liquid = (pd["kind"] == KIND_FLUID) & (pd["phase"] == 0)
    x, ids = particles["points"][liquid][:, :2], pd["id"][liquid]
    V = pd["mass"][liquid]/pd["rho"][liquid]
    pairs = cKDTree(x).query_pairs(cd*DX, output_type="ndarray")
    g = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(x), len(x)))
    _, comp = connected_components(g, directed=False)
    anchors = particles["points"][pd["patch"] == patch][:, :2]
    near = np.array([len(v) > 0 for v in cKDTree(anchors).query_ball_point(x, cd*DX)])
    out, dismissed = {}, 0
    for c in np.unique(comp):
        sel = np.flatnonzero(comp == c)
        if len(sel) < min_particles:
            dismissed += 1
            continue
        sel = sel[np.argsort(ids[sel])]
        m = pd["mass"][liquid][sel]
        centre = (m[:, None]*x[sel]).sum(0)/m.sum()
        d = np.sqrt(4*V[sel].sum()/np.pi)
        inside = ((x[sel] - centre)**2).sum(1) <= d*d/4
        out[droplet_key(ids[sel])] = dict(n=len(sel), V=V[sel].sum(), centre=centre, d=d,
                                          sph=V[sel][inside].sum()/V[sel].sum(), touches=near[sel].any(),
                                          ext=np.ptp(x[sel][:, 1]))
    return out, dismissed


@pytest.fixture(scope="module")
def ranks(tmp_path_factory):
    """The blob case run for 24 steps on 1, 2 and 3 ranks (droplets every 5 steps and at
    every write, slices every 4 steps)."""
    root = tmp_path_factory.mktemp("ranks")
    functions = drops(wc="timeStep", wi=5) + drops(wc="writeTime").replace("drops", "dropsW") + SLICES
    base = droplet_case(root / "base", BLOB_A + CHAIN + BLOB_B + FLOOR + PAIR, functions, end_time=0.003)
    return run_on_ranks(base, root)


def test_same_on_1_2_3_ranks(ranks):
    files = assert_same_post_processing(ranks)
    assert len([f for f in files if f.suffix == ".h5"]) >= 8
    ref = ranks[1] / "postProcessing"
    series = read_droplet_series(ref / "drops" / "0" / "droplets.dat")
    assert np.all(series["nDroplets"] == 2) and np.all(series["nDismissed"] == 1)
    # at the start: the pair dismissed, the 4 x 8 block on the floor touches the tank,
    # its 4 rows 3 dx high
    t = read_droplet_table(ref / "drops" / "0" / "droplets_0.h5")
    assert (t.n_dismissed, t.dismissed_particles) == (1, 2) and series["dismissedParticles"][0] == 2
    assert sum(t.touches) == 1 and t.n_particles[t.touches] == [32]
    assert t.intact_length == pytest.approx(3*DX, rel=1e-12) and series["intactLength"][0] == pytest.approx(3*DX)


@pytest.mark.parametrize("n", [2, 3])
def test_dumbbell_spans_every_rank(ranks, tmp_path, n):
    """The tables above are worth comparing: the dumbbell is cut by every processor
    boundary (sphDecomposePar cuts as the parallel run does), so its label is merged."""
    case = shutil.copytree(ranks[n], tmp_path / "c")
    run("sphDecomposePar", case, "-time", "0")
    t = read_droplet_table(case / "postProcessing" / "drops" / "0" / "droplets_0.h5")
    dumbbell = set(t.droplet_ids(int(np.argmax(t.n_particles))))
    holding = [p for p in range(n)
               if dumbbell & set(read_particles(case / f"processor{p}" / "0" / "particles.hdf")["point_data"]["id"])]
    assert holding == list(range(n))


def test_matches_scipy(ranks):
    case = ranks[1]
    tables = droplet_tables(case / "postProcessing" / "dropsW" / "0")
    last = read_droplet_table(tables[-1])
    assert last.time == pytest.approx(0.003)
    particles = read_particles(case / "0.003" / "particles.hdf")
    patch = 0                                           # 'tank', the only wall
    ref, dismissed = _scipy_droplets(particles, 1.5, 5, patch)
    assert sorted(ref) == sorted(last.key) and last.n_dismissed == dismissed
    for k, key in enumerate(last.key):
        r = ref[key]
        assert last.n_particles[k] == r["n"]
        assert last.volume[k] == pytest.approx(r["V"], rel=1e-12)
        assert last.diameter[k] == pytest.approx(r["d"], rel=1e-12)
        assert np.allclose(last.centre[k][:2], r["centre"], rtol=0, atol=1e-12)
        assert last.sphericity[k] == pytest.approx(r["sph"], rel=1e-12)
        assert bool(last.touches[k]) == r["touches"]
    touching = [ref[k] for k in last.key if ref[k]["touches"]]
    assert touching and last.intact_length == pytest.approx(max(touching, key=lambda r: r["n"])["ext"], rel=1e-12)


def test_post_process_reproduces_in_run(ranks, tmp_path):
    case = shutil.copytree(ranks[1], tmp_path / "c")
    in_run = shutil.copytree(case / "postProcessing", tmp_path / "inRun")
    shutil.rmtree(case / "postProcessing")
    run("sphFoam", case, "-postProcess")
    post = case / "postProcessing"
    # labelled at every write in both: the same files, byte for byte
    names = sorted(p.name for p in (in_run / "dropsW" / "0").iterdir())
    assert names == sorted(p.name for p in (post / "dropsW" / "0").iterdir()) and len(names) == 5
    for name in names:
        assert filecmp.cmp(in_run / "dropsW" / "0" / name, post / "dropsW" / "0" / name, shallow=False), name
    # every 5 steps in-run: the written times that are labelled steps are equal
    common = {p.name for p in (post / "drops" / "0").glob("*.h5")} & {p.name for p in (in_run / "drops" / "0").glob("*.h5")}
    assert "droplets_0.h5" in common
    for name in common:
        assert filecmp.cmp(in_run / "drops" / "0" / name, post / "drops" / "0" / name, shallow=False), name
    # the slices of the start (the one labelled step every 4 that is also written)
    rows = [(d / "slices" / "0" / "sliceStatistics.dat").read_text().splitlines() for d in (in_run, post)]
    assert [r for r in rows[0] if r.startswith("0\t")] == [r for r in rows[1] if r.startswith("0\t")] != []


def test_post_process_latest_time_only(ranks, tmp_path):
    """-func dropsW -latestTime: one table, in postProcessing/dropsW/<latest>/, the in-run one's bytes."""
    case = shutil.copytree(ranks[1], tmp_path / "c")
    in_run = droplet_tables(case / "postProcessing" / "dropsW" / "0")[-1]
    run("sphFoam", case, "-postProcess", "-func", "dropsW", "-latestTime")
    post = case / "postProcessing" / "dropsW" / "0.003"
    assert [p.name for p in droplet_tables(post)] == [in_run.name]
    assert filecmp.cmp(in_run, post / in_run.name, shallow=False)
    assert not (case / "postProcessing" / "drops" / "0.003").exists()


def test_slice_statistics(ranks):
    case = ranks[1]
    rows = np.loadtxt(case / "postProcessing" / "slices" / "0" / "sliceStatistics.dat", ndmin=2)
    t0 = rows[rows[:, 0] == 0]
    assert len(t0) == 6
    table = read_droplet_table(case / "postProcessing" / "drops" / "0" / "droplets_0.h5")
    particles = read_particles(case / "0" / "particles.hdf")
    pd = particles["point_data"]
    liquid = pd["kind"] == KIND_FLUID
    x, V = particles["points"][liquid][:, 0], (pd["mass"]/pd["rho"])[liquid]
    for k, (_, _, s0, s1, count, alpha, smd, ux, uy, uz) in enumerate(t0):
        inside = (table.centre[:, 0] >= s0) & (table.centre[:, 0] < s1)
        assert count == inside.sum()
        # the domain's cross-section normal to x: its height, 0.19 m (per unit depth)
        sel = (x >= s0) & (x < s1)
        assert alpha == pytest.approx(V[sel].sum()/((s1 - s0)*0.19), rel=1e-9)
        d = table.diameter[inside]
        assert smd == pytest.approx((d**3).sum()/(d**2).sum() if len(d) else 0, rel=1e-9)
        assert ux == uy == uz == 0


def test_table_without_ids(tmp_path):
    """read_droplet_table(ids=False): the same rows, the particle ids left on disk."""
    from sph4foam.droplets import write_droplet_table
    path = write_droplet_table(tmp_path / "droplets_3.h5", 0.5, 3, [[4, 2, 9], [1, 7]], dimension=2)
    full, rows = read_droplet_table(path), read_droplet_table(path, ids=False)
    assert len(full.ids) == 5 and len(rows.ids) == 0
    assert list(rows.key) == list(full.key) and list(rows.offsets) == list(full.offsets)
    assert np.array_equal(rows.volume, full.volume) and rows.time == full.time == 0.5
