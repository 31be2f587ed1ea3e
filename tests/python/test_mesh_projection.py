"""The meshProjection function object (src/sph/functionObjects/meshProjection.H) against known
answers, and its OpenFOAM fields read back by OpenFOAM, foamlib and pyvista.

Known answers, on synthetic time directories (projcase.rewrite_particles: particles placed at will,
run through sphFoam -postProcess), on a blockMesh mesh aligned with the particle lattice (cells of
4 dx by 3 dx, so every particle is inside a cell, never on a face):
  - a uniform block of particles: alpha = 1 where it fills a cell, 0 where it is absent, and the
    exact overlap fraction where it cuts one; U the mean of its particles' velocities; the kernel
    method ~1 inside and equal to an independent kernel sum at every cell centre;
  - a block moving at a different speed at every sample: the running means over a window equal
    the analytical ones (unweighted: the mean of the alphas; Eq. 22: weighted by |U_k| dt_k);
  - an axisymmetric cylinder on a polar lattice (particle volumes r dr dtheta dz): alpha = 1 in
    the crowns it fills, the swirl and axial velocity in (u_r, u_z, u_theta).
On a short dam break run (in-run): -postProcess rewrites the same files byte for byte, and 2 and 3
ranks write the same files as 1. Read back: foamDictionary, postProcess -func 'mag(U...)' (also on
cyclic and symmetry patches), foamlib's FoamFieldFile, pyvista's OpenFOAMReader.
"""

from __future__ import annotations

import filecmp
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from projcase import (DX, GRID, PATCHES, block_mesh, dambreak_with_mesh, foam_tool, lattice, new_case, read_field,
                      rewrite_particles, set_functions)
from sphcase import TUTORIALS, copy_case, run, run_parallel

pytestmark = pytest.mark.skipif(shutil.which("blockMesh") is None, reason="OpenFOAM blockMesh not available")

NX, NY = GRID
CX, CY = 4*DX, 3*DX
RHO = 1000.0


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    return dambreak_with_mesh(tmp_path_factory.mktemp("projection"))


def block(shift=0.0, nx=10, ny=20):
    """The dam break's water column as a lattice block from (shift, 0)."""
    return lattice((shift, 0.0), (nx, ny), DX)


def overlap(lo, hi, edges):
    """Fraction of each interval [edges[i], edges[i+1]) covered by [lo, hi]."""
    a, b = edges[:-1], edges[1:]
    return np.clip(np.minimum(b, hi) - np.maximum(a, lo), 0, None)/(b - a)


def block_alpha(x0, x1, y0, y1):
    """alpha of the block [x0, x1] x [y0, y1] in every cell, x fastest (blockMesh's order)."""
    ox = overlap(x0, x1, np.arange(NX + 1)*CX)
    oy = overlap(y0, y1, np.arange(NY + 1)*CY)
    return np.outer(oy, ox).ravel()


def cell_of(points):
    i = np.floor(points[:, 0]/CX).astype(int)
    j = np.floor(points[:, 1]/CY).astype(int)
    return i + NX*j


def quintic_2d(r, h):
    q = r/h
    w = (np.clip(3 - q, 0, None)**5 - 6*np.clip(2 - q, 0, None)**5 + 15*np.clip(1 - q, 0, None)**5)
    return 7/(478*math.pi*h*h)*w


def test_uniform_block(tmp_path, base):
    case, mesh = new_case(tmp_path, base, """
    deposit { type meshProjection; meshCase "../mesh"; }
    kernel  { type meshProjection; meshCase "../mesh"; method kernel; fields (alpha); fieldSuffix K; }""")
    fluid = block()
    walls = fluid[:5] + [0, 0, 0]                      # wall particles on top of the block: left out
    outside = np.array([[60.5*DX, 2.5*DX, 0.0]])       # beyond the mesh: counted, not projected
    pts = np.vstack([fluid, walls, outside])
    n = len(pts)
    kind = np.zeros(n)
    kind[len(fluid):len(fluid) + 5] = 1
    U = np.column_stack([pts[:, 0]*3, 1 + pts[:, 1], 0*pts[:, 0]])
    rewrite_particles(case / "0" / "particles.hdf", case / "0" / "particles.hdf", pts, U=U,
                      mass=np.full(n, RHO*DX*DX), rho=np.full(n, RHO), kind=kind)
    out = run("sphFoam", case, "-postProcess")
    assert f"{len(fluid) + 1} particles (1 outside the mesh, not projected)" in out

    alpha = read_field(mesh / "0" / "alpha.water")
    expected = block_alpha(0, 10*DX, 0, 20*DX)
    assert set(np.round(expected, 9)) == set(np.round([0, 1/3, 0.5, 2/3, 1], 9))   # full, empty and cut
    np.testing.assert_allclose(alpha, expected, rtol=0, atol=1e-12)

    # U: the mean velocity of each cell's particles (equal masses), 0 where none
    Ucells = read_field(mesh / "0" / "U.water")
    c = cell_of(fluid)
    for cell in range(NX*NY):
        sel = c == cell
        want = U[:len(fluid)][sel].mean(axis=0) if sel.any() else np.zeros(3)
        np.testing.assert_allclose(Ucells[cell], want, rtol=1e-13, atol=1e-15)

    # kernel: an independent sum of the quintic (h = dx) at the cell centres; ~1 inside
    ak = read_field(mesh / "0" / "alpha.waterK")
    xc = (np.arange(NX) + 0.5)*CX
    yc = (np.arange(NY) + 0.5)*CY
    centres = np.array([(x, y) for y in yc for x in xc])
    r = np.linalg.norm(centres[:, None, :] - fluid[None, :, :2], axis=2)
    want = (quintic_2d(r, DX)*DX*DX).sum(axis=1)
    np.testing.assert_allclose(ak, want, rtol=1e-12, atol=1e-15)
    inside = (centres[:, 0] >= 3*DX) & (centres[:, 0] <= 7*DX) & (centres[:, 1] >= 3*DX) & (centres[:, 1] <= 17*DX)
    assert inside.sum() >= 4
    np.testing.assert_allclose(ak[inside], 1, atol=3e-3)
    assert not (mesh / "0" / "U.waterK").exists()


def test_moving_blob_means(tmp_path, base):
    """A block moving with speed s_k at sample t_k; the window 0.1..0.4 holds three samples with
    dt 0.1 (the first takes the second's), 0.1 and 0.2."""
    case, mesh = new_case(tmp_path, base, """
    blob { type meshProjection; meshCase "../mesh"; mean { timeStart 0.1; timeEnd 0.4; } }""")
    times = ["0", "0.1", "0.2", "0.4", "0.5"]
    shift = np.array([0, 4, 6, 14, 16])*DX
    speed = np.array([1, 3, 0.5, 2, 4])
    template = case / "0" / "particles.hdf"
    staged = tmp_path / "template.hdf"
    shutil.copy(template, staged)
    for t, x, s in zip(times, shift, speed):
        pts = block(x)
        n = len(pts)
        rewrite_particles(staged, case / t / "particles.hdf", pts, U=np.tile([s, 0, 0], (n, 1)),
                          mass=np.full(n, RHO*DX*DX), rho=np.full(n, RHO), time=float(t))
    run("sphFoam", case, "-postProcess")

    assert not (mesh / "0" / "alpha.waterMean").exists()            # before the window
    alphas = [block_alpha(x, x + 10*DX, 0, 20*DX) for x in shift]
    w = np.array([1, 2, 3])                                           # the window: 0.1, 0.2, 0.4
    dt = np.array([0.1, 0.1, 0.2])
    a = np.array([alphas[k] for k in w])
    s = speed[w]
    mean = a.mean(axis=0)
    meanW = (dt[:, None]*s[:, None]*a).sum(axis=0)/(dt*s).sum()
    n = a                                                             # particles per cell, in units of a full cell
    Umean = np.where(n.sum(axis=0) > 0, (n*s[:, None]).sum(axis=0)/np.maximum(n.sum(axis=0), 1e-300), 0)
    wn = dt[:, None]*s[:, None]*n
    UmeanW = np.where(wn.sum(axis=0) > 0, (wn*s[:, None]).sum(axis=0)/np.maximum(wn.sum(axis=0), 1e-300), 0)
    assert np.abs(meanW - mean).max() > 0.1                          # the weight matters here
    for t in ("0.4", "0.5"):                                          # after timeEnd: the final means
        np.testing.assert_allclose(read_field(mesh / t / "alpha.waterMean"), mean, atol=1e-12)
        np.testing.assert_allclose(read_field(mesh / t / "alpha.waterMeanW"), meanW, atol=1e-12)
        np.testing.assert_allclose(read_field(mesh / t / "U.waterMean")[:, 0], Umean, atol=1e-12)
        np.testing.assert_allclose(read_field(mesh / t / "U.waterMeanW")[:, 0], UmeanW, atol=1e-12)
    # the running mean after the window's first sample: that sample alone
    np.testing.assert_allclose(read_field(mesh / "0.1" / "alpha.waterMeanW"), alphas[1], atol=1e-12)
    np.testing.assert_allclose(read_field(mesh / "0.5" / "alpha.water"), alphas[4], atol=1e-12)


def test_axisymmetric_cylinder(tmp_path):
    """A cylinder r < 0.3, 0.2 < z < 0.8 about the axis through (0.5 0.5 0) along z, on a polar
    lattice (2 rings per cell, rings of 8 + 16 i particles), volumes r dr dtheta dz: the crowns it
    fills have alpha = 1 exactly; u = (0, 0, 1) + omega e_z x (x - o)."""
    src = copy_case(TUTORIALS / "squareDroplet" / "3D", tmp_path / "case")
    (src / "system" / "resolution").write_text("spacing 0.1;\n")
    run("sphSetParticles", src)
    dr, dz, omega = 0.025, 0.05, 2.0
    pts, vol, vel = [], [], []
    for i in range(12):
        r = (i + 0.5)*dr
        nth = 8 + 16*i
        th = (np.arange(nth) + 0.5)*2*math.pi/nth
        for k in range(12):
            z = 0.2 + (k + 0.5)*dz
            pts += [(0.5 + r*np.cos(t), 0.5 + r*np.sin(t), z) for t in th]
            vol += [r*dr*(2*math.pi/nth)*dz]*nth
            vel += [(-omega*r*np.sin(t), omega*r*np.cos(t), 1.0) for t in th]
    pts, vol, vel = np.array(pts), np.array(vol), np.array(vel)
    n = len(pts)
    rewrite_particles(src / "0" / "particles.hdf", src / "0" / "particles.hdf", pts, U=vel, mass=vol,
                      rho=np.ones(n), phase=np.zeros(n))
    mesh = block_mesh(tmp_path / "mesh", (0, 0, -0.05), (0.4, 1.0, 0.05), (8, 10, 1),
                      {"axis": "xmin", "outer": "xmax", "bottom": "ymin", "top": "ymax", "frontAndBack": "zmin zmax"},
                      {"axis": "patch", "outer": "patch", "bottom": "patch", "top": "patch", "frontAndBack": "empty"})
    set_functions(src, """
    crowns { type meshProjection; meshCase "../mesh"; phases (liquid); axisymmetric { origin (0.5 0.5 0); axis (0 0 2); } }""")
    out = run("sphFoam", src, "-postProcess")
    assert f"time 0, {n} particles ->" in out
    alpha = read_field(mesh / "0" / "alpha.liquid").reshape(10, 8)
    expected = np.zeros((10, 8))
    expected[2:8, :6] = 1
    np.testing.assert_allclose(alpha, expected, atol=1e-12)
    U = read_field(mesh / "0" / "U.liquid").reshape(10, 8, 3)
    rings = (np.arange(12) + 0.5)*dr
    for ci in range(6):
        ri = rings[2*ci:2*ci + 2]
        utheta = omega*(ri**2).sum()/ri.sum()          # mass-weighted: a ring's mass is proportional to r
        np.testing.assert_allclose(U[2:8, ci], np.tile([0, 1, utheta], (6, 1)), atol=1e-12)
    assert not (mesh / "0" / "alpha.gas").exists()


# --- a short dam break run: in-run, -postProcess, 1, 2 and 3 ranks ------------------------------

RUN_FUNCTIONS = """
    project { type meshProjection; meshCase "../mesh"; fieldSuffix SPH; mean { timeStart 0.0025; timeEnd 1; } }
    smooth  { type meshProjection; meshCase "../mesh"; method kernel; fieldSuffix K; }"""


def short_run(tmp: Path, base, np_: int = 1, threads: int = 1) -> tuple[Path, Path]:
    case, mesh = new_case(tmp, base, RUN_FUNCTIONS)
    cd = case / "system" / "controlDict"
    cd.write_text(cd.read_text().replace("endTime         0.1727;", "endTime         0.0075;"))
    dp = case / "system" / "decomposeParDict"
    dp.write_text(dp.read_text().replace("numberOfSubdomains 2;", f"numberOfSubdomains {np_};")
                  .replace("n           (2 1 1);", f"n           ({np_} 1 1);"))
    if np_ == 1:
        run("sphFoam", case, threads=threads)
    else:
        run_parallel("sphFoam", case, np_, threads=threads)
    return case, mesh


def field_files(mesh: Path) -> dict[str, Path]:
    files = {str(p.relative_to(mesh)): p for p in mesh.glob("[0-9]*/*") if p.is_file()}
    assert files
    return files


@pytest.fixture(scope="module")
def serial_run(tmp_path_factory, base):
    return short_run(tmp_path_factory.mktemp("serial"), base)


def test_run_writes_every_time(serial_run):
    case, mesh = serial_run
    names = sorted(field_files(mesh))
    times = sorted({n.split("/")[0] for n in names}, key=float)
    assert times == ["0", "0.0025", "0.005", "0.0075"]
    assert "0/alpha.waterSPHMean" not in names and "0.0025/U.waterSPHMeanW" in names
    assert "0.0075/alpha.waterK" in names and "0.0075/alpha.waterKMean" not in names


def test_postprocess_reproduces_the_run(tmp_path, serial_run):
    case, mesh = serial_run
    ref = field_files(mesh)
    c2, m2 = tmp_path / "case", tmp_path / "mesh"
    shutil.copytree(case, c2)
    shutil.copytree(mesh, m2, ignore=shutil.ignore_patterns("[0-9]*"))
    run("sphFoam", c2, "-postProcess")
    got = field_files(m2)
    assert sorted(got) == sorted(ref)
    bad = [k for k in ref if not filecmp.cmp(ref[k], got[k], shallow=False)]
    assert not bad, f"-postProcess differs from the run in {bad}"


@pytest.mark.parametrize("nprocs,threads", [(2, 1), (3, 1), (1, 2)], ids=["2ranks", "3ranks", "2threads"])
def test_ranks_write_the_same_files(tmp_path, base, serial_run, nprocs, threads):
    ref = field_files(serial_run[1])
    _, mesh = short_run(tmp_path, base, nprocs, threads)
    got = field_files(mesh)
    assert sorted(got) == sorted(ref)
    bad = [k for k in ref if not filecmp.cmp(ref[k], got[k], shallow=False)]
    assert not bad, f"{nprocs} ranks x {threads} threads differ from 1 x 1 in {bad}"


def test_openfoam_reads_the_fields(serial_run):
    """foamDictionary, postProcess -func 'mag(U.waterSPH)', foamlib and pyvista read the fields."""
    _, mesh = serial_run
    t = "0.0075"
    ours = read_field(mesh / t / "U.waterSPH")
    assert np.abs(ours).max() > 0
    proc = foam_tool("foamDictionary", mesh, "-entry", "boundaryField.left.type", "-value", f"{t}/U.waterSPH")
    assert proc.stdout.strip().splitlines()[-1] == "symmetryPlane"     # (after any PWD warning)
    foam_tool("postProcess", mesh, "-func", "mag(U.waterSPH)", "-time", t)
    mag = read_openfoam_scalar(mesh / t / "mag(U.waterSPH)")
    np.testing.assert_allclose(mag, np.linalg.norm(ours, axis=1), rtol=1e-5, atol=1e-12)

    foamlib = pytest.importorskip("foamlib")
    f = foamlib.FoamFieldFile(mesh / t / "alpha.waterSPH")
    np.testing.assert_array_equal(np.asarray(f.internal_field), read_field(mesh / t / "alpha.waterSPH"))
    assert set(f.boundary_field.keys()) == set(PATCHES)

    pv = pytest.importorskip("pyvista")
    reader = pv.OpenFOAMReader(str(mesh / "case.foam"))
    reader.set_active_time_value(float(t))
    internal = reader.read()["internalMesh"]
    # VTK's reader keeps float32
    np.testing.assert_allclose(internal.cell_data["U.waterSPH"], ours, rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(internal.cell_data["alpha.waterSPHMeanW"],
                               read_field(mesh / t / "alpha.waterSPHMeanW"), rtol=1e-6, atol=1e-12)


def read_openfoam_scalar(path: Path) -> np.ndarray:
    """internalField of a volScalarField as OpenFOAM writes it (ascii, uniform or nonuniform)."""
    text = path.read_text()
    body = text.split("internalField", 1)[1].split(";", 1)[0].strip()
    if body.startswith("uniform"):
        return np.full(NX*NY, float(body.split()[1]))
    values = body.split("(", 1)[1].rsplit(")", 1)[0].split()
    return np.array([float(v) for v in values])


@pytest.mark.parametrize("sides", ["cyclic", "symmetry"])
def test_constraint_patches_read_back(tmp_path, base, sides):
    """Fields on a mesh whose left and right patches are a cyclic pair or symmetry: their entries
    take the patch's type, and OpenFOAM's postProcess evaluates mag(U.water) on them."""
    case, _ = base
    c = tmp_path / "case"
    shutil.copytree(case, c)
    types = ({"left": "cyclic; neighbourPatch right", "right": "cyclic; neighbourPatch left"} if sides == "cyclic"
             else {"left": "symmetry", "right": "symmetry"})
    mesh = block_mesh(tmp_path / "mesh", (0, 0, -DX/2), (NX*CX, NY*CY, DX/2), (NX, NY, 1),
                      {"left": "xmin", "right": "xmax", "walls": "ymin ymax", "frontAndBack": "zmin zmax"},
                      {**types, "frontAndBack": "empty"})
    pts = block()
    n = len(pts)
    rewrite_particles(c / "0" / "particles.hdf", c / "0" / "particles.hdf", pts, U=np.tile([0.3, -0.4, 0], (n, 1)),
                      mass=np.full(n, RHO*DX*DX), rho=np.full(n, RHO))
    set_functions(c, '    project { type meshProjection; meshCase "../mesh"; }')
    run("sphFoam", c, "-postProcess")
    for side in ("left", "right"):
        proc = foam_tool("foamDictionary", mesh, "-entry", f"boundaryField.{side}.type", "-value", "0/U.water")
        assert proc.stdout.strip().splitlines()[-1] == sides
    foam_tool("postProcess", mesh, "-func", "mag(U.water)", "-time", "0")
    mag = read_openfoam_scalar(mesh / "0" / "mag(U.water)")
    np.testing.assert_allclose(mag, np.linalg.norm(read_field(mesh / "0" / "U.water"), axis=1), rtol=1e-5, atol=1e-12)
    assert set(np.round(mag, 6)) == {0, 0.5}


def test_restart_starts_the_means_again(tmp_path, serial_run):
    """A run restarted at 0.0075 (its latest time) to 0.01: its means cover its own samples only,
    0.0075 and 0.01 (documented in meshProjection.H); the instantaneous fields of 0.0075 are the
    same as the first run's."""
    case, mesh = serial_run
    c, m = tmp_path / "case", tmp_path / "mesh"
    shutil.copytree(case, c)
    shutil.copytree(mesh, m)
    before = (m / "0.0075" / "alpha.waterSPH").read_bytes()
    cd = c / "system" / "controlDict"
    cd.write_text(cd.read_text().replace("endTime         0.0075;", "endTime         0.01;"))
    out = run("sphFoam", c)
    assert "from this run's samples on (time 0.0075)" in out
    assert (m / "0.0075" / "alpha.waterSPH").read_bytes() == before
    a0, a1 = read_field(m / "0.0075" / "alpha.waterSPH"), read_field(m / "0.01" / "alpha.waterSPH")
    np.testing.assert_array_equal(read_field(m / "0.0075" / "alpha.waterSPHMean"), a0)
    np.testing.assert_allclose(read_field(m / "0.01" / "alpha.waterSPHMean"), (a0 + a1)/2, rtol=1e-14, atol=1e-15)
