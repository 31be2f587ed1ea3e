"""sphSurface (python/sph4foam/surface.py): the alpha shape of a phase's particles.

Known answers: a block of lattice particles gives the box through its outer centres exactly;
a sphere (circle) of lattice particles of radius R = 10 dx gives a volume (area) within the
bound stated in docs/analysis.md of 4/3 pi R^3 (pi R^2) and of sum V; an independent
implementation (SciPy's Delaunay, the tetrahedra of circumradius <= alpha) gives the same
volume on disordered particles; Taubin smoothing loses less volume than Laplace's and the
table reports the loss; the .pvd lists the .vtp files; the PNG is written. Synthetic particle
files only (sph4foam.particles.write_particles): no solver runs.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import Delaunay

from sph4foam.common.vtkfiles import read_pvd
from sph4foam.particles import write_particles
from sph4foam.surface import alpha_shape, enclosed_measure, main

DX = 1e-3
R = 10          # in dx


def _lattice(dim: int, radius: float | None = None, n: int = 2 * R + 2) -> np.ndarray:
    """Lattice points (cell centres, spacing 1) of an n^dim block centred at 0, or those within radius."""
    g = np.arange(n) - n / 2 + 0.5
    pts = np.stack(np.meshgrid(*[g] * dim, indexing="ij"), -1).reshape(-1, dim)
    if radius is not None:
        pts = pts[np.linalg.norm(pts, axis=1) <= radius]
    return np.column_stack([pts, np.zeros((len(pts), 3 - dim))])


def _case(root, pts_dx, dim, times=(0.0, 0.1)):
    """A case whose water particles are pts_dx * DX (air particles: none), rho 1000, m = rho dx^dim."""
    pts = pts_dx * DX
    n = len(pts)
    for t in times:
        write_particles(root / f"{t:g}" / "particles.hdf", pts,
                        {"rho": np.full(n, 1000.0), "mass": np.full(n, 1000.0 * DX**dim),
                         "U": np.tile([1.0 + t, 0, 0], (n, 1))},
                        time=t, phases=("water", "air"), dimension=dim, dx=DX)
    return root


def _table(path) -> dict:
    lines = path.read_text().splitlines()
    head = next(ln for ln in lines if ln.startswith("# Time"))[1:].split()
    rows = np.array([[float(v) for v in ln.split()] for ln in lines if not ln.startswith("#")], ndmin=2)
    return {k: rows[:, i] for i, k in enumerate(head)}


@pytest.mark.parametrize("dim", [2, 3])
def test_block_is_the_box_through_its_outer_centres(dim):
    """Any alpha above the lattice cell's circumradius: the convex hull, (n - 1)^dim exactly."""
    pts = _lattice(dim, n=6)
    s = alpha_shape(pts, 1.5, dim)
    assert enclosed_measure(s, dim) == pytest.approx(5.0**dim, rel=1e-12)


@pytest.mark.parametrize("dim", [2, 3])
def test_sphere_within_the_stated_bound(dim):
    """R = 10 dx: the surface through the outer centres lies inside the ball (a hard bound) and
    holds 0.85-0.95 of it and of sum V (docs/analysis.md: measured 0.889 in 3D, 0.914 in 2D)."""
    pts = _lattice(dim, R)
    v = enclosed_measure(alpha_shape(pts, 1.5, dim), dim)
    ball = 4 / 3 * np.pi * R**3 if dim == 3 else np.pi * R**2
    assert 0.85 * ball < v <= ball
    assert 0.85 * len(pts) < v < 0.95 * len(pts)     # sum V: one dx^dim per particle


@pytest.mark.parametrize("dim", [2, 3])
def test_disordered_sphere_equals_scipy_delaunay(dim):
    """Particles moved +-0.3 dx: VTK's alpha shape holds the SciPy Delaunay simplices whose
    circumradius is at most alpha (an independent implementation), to round-off."""
    rng = np.random.default_rng(7)
    pts = _lattice(dim, 6)
    pts[:, :dim] += rng.uniform(-0.3, 0.3, (len(pts), dim))
    simplices = pts[Delaunay(pts[:, :dim]).simplices][:, :, :dim]
    edges = simplices[:, 1:] - simplices[:, :1]
    size = np.abs(np.linalg.det(edges)) / (6 if dim == 3 else 2)
    # circumcentre c (relative to the first vertex) solves 2 e_k . c = |e_k|^2
    centre = np.linalg.solve(2 * edges, np.sum(edges**2, axis=2)[..., None])[..., 0]
    keep = np.linalg.norm(centre, axis=1) <= 1.5
    s = alpha_shape(pts, 1.5, dim, {"id": np.arange(len(pts))})
    assert enclosed_measure(s, dim) == pytest.approx(size[keep].sum(), rel=1e-12)
    assert np.array_equal(s.points, pts[s.point_data["id"]])        # the vertices carry their particle's arrays
    assert s.connectivity().point_data["RegionId"].max() == 0      # one piece, no holes torn


def test_cli_3d_smoothing_pvd_png(tmp_path, capsys):
    case = _case(tmp_path / "c", _lattice(3, 6), 3)
    assert main(["-case", str(case), "-smooth", "taubin"]) == 0
    out = capsys.readouterr().out
    assert out.count("taubin-smoothed") == 2 and "% lost" in out
    post = case / "postProcessing" / "surface"
    tab = _table(post / "water.dat")
    assert np.all(tab["nParticles"] == len(_lattice(3, 6)))
    assert tab["sumV"] == pytest.approx(len(_lattice(3, 6)) * DX**3, rel=1e-12)
    assert tab["volumeLost"] == pytest.approx(tab["volumeAlphaShape"] - tab["volume"], rel=1e-9)
    taubin_loss = tab["volumeLost"][0] / tab["volumeAlphaShape"][0]
    assert abs(taubin_loss) < 0.005
    # the .pvd lists one .vtp per time, each the surface of the table's row
    import pyvista as pv
    entries = read_pvd(post / "water.pvd")
    assert [t for t, _ in entries] == [0.0, 0.1]
    for (t, vtp), v in zip(entries, tab["volume"]):
        assert vtp == post / f"{t:g}" / "water.vtp"
        s = pv.read(vtp)
        assert s.volume == pytest.approx(v, rel=1e-9) and s.field_data["time"][0] == t
        assert np.allclose(s.point_data["U"][:, 0], 1 + t)      # the particles' arrays carried over
        png = vtp.with_suffix(".png")
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 5000
    # Laplace's smoothing shrinks: it loses more than Taubin's
    assert main(["-case", str(case), "-smooth", "laplace", "-latestTime", "-noImage", "-name", "lap"]) == 0
    lap = _table(case / "postProcessing" / "lap" / "water.dat")
    assert lap["volumeLost"][0] / lap["volumeAlphaShape"][0] > max(taubin_loss, 0.01)
    assert not (case / "postProcessing" / "lap" / "0.1" / "water.png").exists()


def test_cli_2d_circle_area(tmp_path, capsys):
    pts = _lattice(2, R)
    case = _case(tmp_path / "c", pts, 2, times=(0.0,))
    assert main(["-case", str(case), "-noImage"]) == 0
    assert "alpha-shape area" in capsys.readouterr().out
    tab = _table(case / "postProcessing" / "surface" / "water.dat")
    area = tab["volumeAlphaShape"][0] / DX**2
    assert 0.85 * np.pi * R**2 < area <= np.pi * R**2
    assert tab["area"][0] / DX == pytest.approx(2 * np.pi * R, rel=0.1)   # the perimeter


def test_cli_phase_without_particles(tmp_path, capsys):
    """A phase present in the file but with no particles: an empty surface, volume 0."""
    case = _case(tmp_path / "c", _lattice(3, 3), 3, times=(0.0,))
    assert main(["-case", str(case), "-phase", "air", "-noImage"]) == 0
    tab = _table(case / "postProcessing" / "surface" / "air.dat")
    assert tab["nParticles"][0] == 0 and tab["volume"][0] == 0
