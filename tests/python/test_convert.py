"""sphConvert (python/sph4foam/convert.py): each format written, then read back by meshio with the
same points and arrays as the source read by its own reader (read_particles, read_droplet_table,
pyvista for the .vtp surfaces). Synthetic inputs only: no solver runs.
"""

from __future__ import annotations

import meshio
import numpy as np
import pytest

from sph4foam.convert import CLOUD_FORMATS, EXTENSIONS, GEOMETRY_ONLY, SURFACE_FORMATS, main
from sph4foam.droplets import read_droplet_table, write_droplet_table
from sph4foam.particles import read_particles, write_particles
from sph4foam.surface import main as surface_main

DX = 0.01
ASCII = ("avsucd",)     # written as text: the values to 1e-12 relative, not bit for bit


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    """Two times of 3D particles (a ball of water in air, disordered) with droplet tables and surfaces."""
    root = tmp_path_factory.mktemp("convert") / "case"
    rng = np.random.default_rng(5)
    g = (np.arange(10) - 4.5) * DX
    pts = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3) + rng.uniform(-0.2, 0.2, (1000, 3)) * DX
    water = np.linalg.norm(pts, axis=1) < 3.5 * DX
    for k, t in enumerate((0.0, 0.05)):
        write_particles(root / f"{t:g}" / "particles.hdf", pts,
                        {"id": np.arange(1000) + 3_000_000_000, "phase": (~water).astype(int),
                         "rho": rng.uniform(990, 1010, 1000), "mass": np.full(1000, 1e-3), "U": rng.normal(size=(1000, 3)),
                         "p": rng.normal(size=1000)}, time=t, phases=("water", "air"), dimension=3, dx=DX)
        ids = np.flatnonzero(water)
        write_droplet_table(root / "postProcessing" / "droplets" / "0" / f"droplets_{10 * k}.h5", t, 10 * k,
                            [ids[:40], ids[40:]], centre=rng.normal(size=(2, 3)), velocity=rng.normal(size=(2, 3)),
                            sphericity=[0.9, 0.5], touches=[1, 0], dx=DX)
    assert surface_main(["-case", str(root), "-noImage", "-smooth", "taubin"]) == 0
    return root


def _same(read, expected: dict, fmt: str):
    tol = dict(rtol=1e-12, atol=0) if fmt in ASCII else dict(rtol=0, atol=0)
    for name, v in expected.items():
        v = np.asarray(v)
        if fmt == "ply" and v.ndim > 1:            # PLY: one scalar per component
            got = np.column_stack([read.point_data[f"{name}_{i}"] for i in range(v.shape[1])])
        else:
            got = np.asarray(read.point_data[name]).reshape(v.shape)
        np.testing.assert_allclose(got.astype(float), v.astype(float), **tol, err_msg=f"{fmt}: {name}")


@pytest.mark.parametrize("fmt", CLOUD_FORMATS)
def test_particles(case, fmt, tmp_path):
    assert main(["-case", str(case), "-format", fmt, "-out", str(tmp_path)]) == 0
    for t in ("0", "0.05"):
        src = read_particles(case / t / "particles.hdf")
        m = meshio.read(tmp_path / t / f"particles{EXTENSIONS[fmt]}", file_format=fmt)
        np.testing.assert_allclose(m.points, src["points"], rtol=1e-12 if fmt in ASCII else 0, atol=0)
        assert [(c.type, len(c.data)) for c in m.cells] == [("vertex", 1000)] or fmt == "hmf"
        _same(m, src["point_data"], fmt)


@pytest.mark.parametrize("fmt", CLOUD_FORMATS)
def test_droplets(case, fmt, tmp_path):
    assert main(["-case", str(case), "-droplets", "-latestTime", "-format", fmt, "-out", str(tmp_path)]) == 0
    src = read_droplet_table(case / "postProcessing" / "droplets" / "0" / "droplets_10.h5")
    m = meshio.read(tmp_path / "droplets" / "0" / f"droplets_10{EXTENSIONS[fmt]}", file_format=fmt)
    np.testing.assert_allclose(m.points, src.centre, rtol=1e-12 if fmt in ASCII else 0, atol=0)
    _same(m, {"nParticles": src.n_particles, "volume": src.volume, "diameter": src.diameter,
              "velocity": src.velocity, "sphericity": src.sphericity, "touches": src.touches,
              "row": [0, 1]}, fmt)
    assert not (tmp_path / "droplets" / "0" / f"droplets_0{EXTENSIONS[fmt]}").exists()   # -latestTime


@pytest.mark.parametrize("fmt", SURFACE_FORMATS)
def test_surfaces(case, fmt, tmp_path):
    import pyvista as pv

    assert main(["-case", str(case), "-surface", "-time", "0.05", "-format", fmt, "-out", str(tmp_path)]) == 0
    src = pv.read(case / "postProcessing" / "surface" / "0.05" / "water.vtp")
    m = meshio.read(tmp_path / "surface" / "0.05" / f"water{EXTENSIONS[fmt]}", file_format=fmt)
    tri = [c.data for c in m.cells if c.type == "triangle"]
    assert len(tri) == 1 and len(tri[0]) == src.n_faces > 100
    if fmt == "stl":   # STL stores each triangle's corners: compare the corner coordinates
        np.testing.assert_allclose(m.points[tri[0]], src.points[src.regular_faces], rtol=1e-6)  # float32
        return
    np.testing.assert_allclose(m.points, src.points, rtol=1e-12 if fmt in ASCII else 0, atol=0)
    np.testing.assert_array_equal(tri[0], src.regular_faces)
    if fmt not in GEOMETRY_ONLY:
        _same(m, {k: src.point_data[k] for k in ("id", "U", "rho", "p")}, fmt)


def test_format_checks(case, tmp_path, capsys):
    """A surface-only format for particles, an unknown format: the error line, exit 2, nothing written."""
    assert main(["-case", str(case), "-format", "stl", "-out", str(tmp_path / "a")]) == 2
    assert main(["-case", str(case), "-format", "vtu,nosuch", "-out", str(tmp_path / "b")]) == 2
    err = capsys.readouterr().err
    assert "error: -format stl holds surfaces only" in err and "'vtu,nosuch': nosuch" in err
    assert not any(tmp_path.iterdir())
