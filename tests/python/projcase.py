"""Helpers for the meshProjection tests: lattice-aligned OpenFOAM meshes made by blockMesh, and
synthetic SPH time directories (particles placed and moved at will, so the projection has known
answers independent of the solver).

    mesh = block_mesh(root / "mesh", lo, hi, (12, 8, 1), patches={"left": "wall", ...})
    rewrite_particles(case / "0" / "particles.hdf", case / "0.1" / "particles.hdf",
                      points, U=U, mass=m, rho=rho, phase=ph, time=0.1)
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np

from sphcase import ROOT, dambreak_case, env, run

SKEWED = ROOT / "tests" / "data" / "meshes" / "skewedBlock" / "system"

# the six faces of a hex block with vertices 0..7 numbered as blockMesh does
FACES = {"xmin": "(0 4 7 3)", "xmax": "(1 2 6 5)", "ymin": "(0 1 5 4)", "ymax": "(3 7 6 2)",
         "zmin": "(0 3 2 1)", "zmax": "(4 5 6 7)"}


def foam_tool(tool: str, case: Path, *args, check: bool = True) -> subprocess.CompletedProcess:
    """An OpenFOAM v1912 utility on a case (WM_PROJECT_DIR set)."""
    proc = subprocess.run([tool, "-case", str(case), *args], capture_output=True, text=True, env=env(),
                          cwd=case, timeout=120)
    if check:
        out = proc.stdout + proc.stderr
        assert proc.returncode == 0 and "FOAM FATAL" not in out, f"{tool} failed on {case}:\n{out[-3000:]}"
    return proc


def block_mesh(case: Path, lo, hi, cells, patches: dict[str, str], types: dict[str, str] | None = None,
               ascii: bool = True) -> Path:
    """One hex block [lo, hi] with `cells` (nx ny nz), meshed by blockMesh. `patches` maps a patch name
    to the faces it takes (space-separated keys of FACES); `types` a patch name to its type (wall when
    not given; more entries may follow, e.g. "cyclic; neighbourPatch right"). A case with controlDict, fvSchemes and fvSolution, so that postProcess runs on it."""
    case.mkdir(parents=True, exist_ok=True)
    shutil.copytree(SKEWED, case / "system", dirs_exist_ok=True)
    cd = case / "system" / "controlDict"
    text = cd.read_text()
    if ascii:
        text = text.replace("writeFormat     binary;", "writeFormat     ascii;")
        text = text.replace("writeCompression on;", "writeCompression off;")
    cd.write_text(text)
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    verts = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
             (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    types = types or {}
    boundary = "\n".join(
        f"    {name}\n    {{\n        type {types.get(name, 'wall')};\n"
        f"        faces ( {' '.join(FACES[f] for f in faces.split())} );\n    }}"
        for name, faces in patches.items())
    (case / "system" / "blockMeshDict").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }\n"
        "scale 1;\nvertices\n(\n" + "\n".join(f"    ({a!r} {b!r} {c!r})" for a, b, c in verts) + "\n);\n"
        f"blocks ( hex (0 1 2 3 4 5 6 7) ({cells[0]} {cells[1]} {cells[2]}) simpleGrading (1 1 1) );\n"
        "boundary\n(\n" + boundary + "\n);\n")
    foam_tool("blockMesh", case)
    (case / "case.foam").touch()
    return case


DX = 0.005715                     # the coarse dam break's spacing (sphcase.dambreak_case)
GRID = (12, 8)                    # dambreak_with_mesh's cells: 4 dx by 3 dx, aligned with the lattice
PATCHES = {"left": "xmin", "walls": "xmax ymin", "top": "ymax", "frontAndBack": "zmin zmax"}
TYPES = {"left": "symmetryPlane", "top": "patch", "frontAndBack": "empty"}


def dambreak_with_mesh(root: Path) -> tuple[Path, Path]:
    """The coarse dam break set up (root/db/freeSurface, its 0/ the template of synthetic particle
    files) and a one-cell-thick mesh over its first 48 x 24 dx (root/mesh, GRID cells aligned with
    the particle lattice, patches PATCHES of types TYPES)."""
    case = dambreak_case(root / "db")
    run("sphSetParticles", case)
    mesh = block_mesh(root / "mesh", (0, 0, -DX/2), (GRID[0]*4*DX, GRID[1]*3*DX, DX/2), (*GRID, 1), PATCHES, TYPES)
    return case, mesh


def set_functions(case: Path, body: str) -> None:
    """The case's controlDict with these function objects (its empty functions block, or appended)."""
    cd = case / "system" / "controlDict"
    text = cd.read_text()
    block = "functions\n{\n" + body + "\n}\n"
    cd.write_text(text.replace("functions\n{\n}", block) if "functions\n{\n}" in text else text + block)


def new_case(tmp: Path, base: tuple[Path, Path], functions: str) -> tuple[Path, Path]:
    """Copies of dambreak_with_mesh's case (tmp/case) and mesh (tmp/mesh: meshCase "../mesh"), the
    case's controlDict with these function objects."""
    case, mesh = base
    c, m = tmp / "case", tmp / "mesh"
    shutil.copytree(case, c)
    shutil.copytree(mesh, m)
    set_functions(c, functions)
    return c, m


def rewrite_particles(src: Path, dst: Path, points, *, U=None, mass=None, rho=None, phase=None, kind=None,
                      time: float | None = None, time_index: int | None = None) -> Path:
    """A copy of the solver's particle file `src` (its layout and attributes; src may be dst) holding other particles:
    every per-particle array is replaced (those not given: zeros, ids 0..N-1, patch -1, kind fluid, phase 0)."""
    import h5py

    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    n = len(points)
    dst.parent.mkdir(parents=True, exist_ok=True)
    if Path(src).resolve() != Path(dst).resolve():
        shutil.copy(src, dst)
    given = {"U": U, "mass": mass, "rho": rho, "phase": phase, "kind": kind, "id": np.arange(n), "patch": -1}
    with h5py.File(dst, "r+") as f:
        g = f["VTKHDF"]
        n_old = int(g["NumberOfPoints"][0])
        for name, value in (("NumberOfPoints", [n]), ("NumberOfCells", [n]), ("NumberOfConnectivityIds", [n])):
            g[name][...] = np.asarray(value, dtype=np.int64)

        def replace(group, name, data):
            dtype = group[name].dtype
            del group[name]
            group.create_dataset(name, data=np.asarray(data, dtype=dtype))

        replace(g, "Points", points)
        replace(g, "Connectivity", np.arange(n))
        replace(g, "Offsets", np.arange(n + 1))
        replace(g, "Types", np.ones(n))
        pd = g["PointData"]
        for name in list(pd.keys()):
            shape = pd[name].shape
            assert shape[0] == n_old, f"{name} of {src} is not per particle"
            value = given.get(name)
            if value is None:
                value = np.zeros((n,) + shape[1:])
            replace(pd, name, np.broadcast_to(np.asarray(value), (n,) + shape[1:]))
        s = f["sph4foam"]
        if time is not None:
            s.attrs["time"] = np.float64(time)
            if "FieldData" in g and "time" in g["FieldData"]:
                g["FieldData"]["time"][...] = time
        if time_index is not None:
            s.attrs["timeIndex"] = np.int64(time_index)
        if "nTotal" in s.attrs:
            s.attrs["nTotal"] = np.int64(n)
        if "nextId" in s.attrs:
            s.attrs["nextId"] = np.int64(n)
    return dst


def lattice(lo, n, dx: float) -> np.ndarray:
    """The points (i + 1/2) dx from lo, n = (nx, ny[, nz]) per direction; z = 0 in 2D."""
    axes = [lo[d] + (np.arange(n[d]) + 0.5)*dx for d in range(len(n))]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(n))
    return np.column_stack([grid, np.zeros(len(grid))]) if len(n) == 2 else grid


def read_field(path: Path) -> np.ndarray:
    """The internalField of a field file this project wrote (nonuniform ASCII List)."""
    text = path.read_text()
    body = text.split("internalField", 1)[1].split("boundaryField", 1)[0]
    head, rest = body.split("(", 1)
    n = int(head.split(">")[1].strip())
    rows = rest.rsplit(")", 1)[0].strip().splitlines()
    assert len(rows) == n, f"{path}: {len(rows)} values for {n}"
    if rows and rows[0].startswith("("):
        return np.array([[float(v) for v in r.strip("()").split()] for r in rows])
    return np.array([float(r) for r in rows])
