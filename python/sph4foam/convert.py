"""sphConvert: particle files, droplet tables and surfaces to the formats other tools read (meshio).

    sphConvert [-case DIR] [-time RANGES | -latestTime] [-format vtu[,xdmf,...]]
               [-particles] [-droplets [NAME]] [-surface [NAME]] [-out DIR]

meshio reads neither the particle files (VTKHDF) nor the surfaces (.vtp); this writes them,
and the droplet tables, in meshio's formats (each tested by reading it back with meshio):

    point clouds (particles, droplets): vtu, xdmf (+ .h5), vtk, gmsh, med, avsucd, hmf, ply
    surfaces (sphSurface's .vtp):       the same, and stl, obj, off (geometry only)

Particles keep every array of the file; droplets become points at their centres with
nParticles, volume, diameter, velocity, sphericity, touches and row (their row in the
table); surfaces keep the arrays on their vertices. PLY stores scalars only: a vector U is
written as U_0, U_1, U_2. Nothing selected: -particles. Written under -out (default
<case>/postProcessing/sphConvert):

    <time>/particles.<ext>
    <NAME>/<startTime>/droplets_<timeIndex>.<ext>
    <NAME>/<time>/<phase>.<ext>          (surfaces: NAME the sphSurface -name, default surface)
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from .common import cli
from .common.cli import InputError
from .common.vtkfiles import read_pvd
from .droplets import droplet_tables, read_droplet_table
from .particles import particle_series, read_particles

__all__ = ["EXTENSIONS", "CLOUD_FORMATS", "SURFACE_FORMATS", "particle_mesh", "droplet_mesh", "surface_mesh",
           "write_mesh", "main"]

# meshio format name -> file extension; the ones whose read back by meshio test_convert.py checks
EXTENSIONS = {"vtu": ".vtu", "xdmf": ".xdmf", "vtk": ".vtk", "gmsh": ".msh", "med": ".med", "avsucd": ".avs",
              "hmf": ".hmf", "ply": ".ply", "stl": ".stl", "obj": ".obj", "off": ".off"}
CLOUD_FORMATS = ("vtu", "xdmf", "vtk", "gmsh", "med", "avsucd", "hmf", "ply")
SURFACE_FORMATS = CLOUD_FORMATS + ("stl", "obj", "off")
GEOMETRY_ONLY = ("stl", "obj", "off")      # no point arrays in these formats
SCALARS_ONLY = ("ply",)                    # PLY properties are scalars


def _array(a) -> np.ndarray:
    a = np.asarray(a)
    return a.astype(np.int32) if a.dtype == bool or a.dtype == np.uint8 else a   # not every format has bytes


def _cloud(points, arrays: dict):
    import meshio

    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    return meshio.Mesh(points, [("vertex", np.arange(len(points), dtype=np.int64).reshape(-1, 1))],
                       point_data={k: _array(v) for k, v in arrays.items()})


def particle_mesh(path):
    """A particle file as a meshio point cloud ('vertex' cells) with all its point arrays."""
    d = read_particles(path)
    return _cloud(d["points"], d["point_data"])


def droplet_mesh(path):
    """A droplet table as a meshio point cloud: one point per droplet at its centre."""
    t = read_droplet_table(path, ids=False)
    return _cloud(t.centre, {"row": np.arange(len(t), dtype=np.int64), "nParticles": t.n_particles,
                             "volume": t.volume, "diameter": t.diameter, "velocity": t.velocity,
                             "sphericity": t.sphericity, "touches": t.touches})


def surface_mesh(path):
    """A .vtp surface (sphSurface) as a meshio triangle mesh with its point arrays."""
    import meshio
    import pyvista as pv

    path = Path(path)
    if not path.is_file():
        raise InputError("no surface file", path, "run sphSurface on the case (or rerun it: the index lists it)")
    try:
        s = pv.read(path)
    except Exception as e:   # VTK's reader says little: name the file
        raise InputError(f"not a readable .vtp surface ({type(e).__name__})", path, "rerun sphSurface") from None
    if not isinstance(s, pv.PolyData) or (s.n_points and not s.is_all_triangles):
        raise InputError("not a triangle surface", path, "give a .vtp written by sphSurface")
    cells = [("triangle", np.asarray(s.regular_faces, dtype=np.int64))] if s.n_faces else []
    return meshio.Mesh(np.asarray(s.points, dtype=np.float64), cells,
                       point_data={k: _array(s.point_data[k]) for k in s.point_data})


def _ply_int(v: np.ndarray) -> np.ndarray:
    """PLY has no 64-bit integers: int32 when the values fit, else float64 (exact below 2^53)."""
    if v.dtype != np.int64:
        return v
    fits = v.size == 0 or (v.min() >= np.iinfo(np.int32).min and v.max() <= np.iinfo(np.int32).max)
    return v.astype(np.int32) if fits else v.astype(np.float64)


def write_mesh(mesh, path: Path, fmt: str) -> Path:
    """Write the mesh in meshio's format fmt, fitting the arrays to what the format holds."""
    import meshio

    data = {} if fmt in GEOMETRY_ONLY else dict(mesh.point_data)
    if fmt in SCALARS_ONLY:
        data = {(f"{k}_{i}" if v.ndim > 1 else k): _ply_int(v[:, i] if v.ndim > 1 else v)
                for k, v in data.items() for i in range(v.shape[1] if v.ndim > 1 else 1)}
    cells = [(c.type, _ply_int(c.data) if fmt in SCALARS_ONLY else c.data) for c in mesh.cells]
    path.parent.mkdir(parents=True, exist_ok=True)
    extra = {"binary": True} if fmt == "stl" else {}   # binary STL: what CAD tools expect, a fifth the size
    meshio.write(path, meshio.Mesh(mesh.points, cells, point_data=data), file_format=fmt, **extra)
    return path


def _formats(text: str) -> list[str]:
    fmts = [f.strip() for f in text.split(",") if f.strip()]
    bad = [f for f in fmts if f not in EXTENSIONS]
    if bad or not fmts:
        raise InputError(f"-format {text!r}: {', '.join(bad) or 'none'} not a format of sphConvert", None,
                         f"give one or more of {', '.join(EXTENSIONS)}")
    return fmts


def _droplet_jobs(case: Path, name: str, args) -> list:
    root = case / "postProcessing" / name
    files = [f for start in sorted(p for p in root.glob("*") if p.is_dir()) for f in droplet_tables(start)] \
        if root.is_dir() else []
    if not files:
        raise InputError("no droplet tables (<startTime>/droplets_<timeIndex>.h5)", root,
                         f"run sphFoam with a droplets function object named {name}")
    tables = sorted(((read_droplet_table(f, ids=False).time, f) for f in files), key=lambda e: e[0])
    chosen = cli.select_times(tables, args, "droplet tables", root)
    return [(t, f, Path(name) / f.parent.name / f.stem, droplet_mesh) for t, f in chosen]


def _surface_jobs(case: Path, name: str, args) -> list:
    root = case / "postProcessing" / name
    indexes = sorted(root.glob("*.pvd")) if root.is_dir() else []
    if not indexes:
        raise InputError("no surfaces (<phase>.pvd)", root, f"run sphSurface -name {name} on the case first")
    jobs = []
    for pvd in indexes:
        chosen = cli.select_times(read_pvd(pvd), args, f"surfaces of {pvd.stem}", pvd)
        jobs += [(t, f, Path(name) / f.parent.name / f.stem, surface_mesh) for t, f in chosen]
    return jobs


@cli.guard
def main(argv=None) -> int:
    ap = cli.parser("sph4foam.convert", __doc__)
    cli.add_case_options(ap)
    cli.add_time_options(ap)
    ap.add_argument("-format", "--format", default="vtu", help=f"formats, comma-separated: {', '.join(EXTENSIONS)}")
    ap.add_argument("-particles", "--particles", action="store_true", help="the particle files (the default)")
    ap.add_argument("-droplets", "--droplets", nargs="?", const="droplets", default=None, metavar="NAME",
                    help="the tables of the droplets function object NAME (default droplets)")
    ap.add_argument("-surface", "--surface", nargs="?", const="surface", default=None, metavar="NAME",
                    help="the surfaces of sphSurface -name NAME (default surface)")
    ap.add_argument("-out", "--out", type=Path, default=None,
                    help="output directory (default <case>/postProcessing/sphConvert)")
    a = ap.parse_args(argv)
    fmts = _formats(a.format)
    if not a.case.is_dir():
        raise InputError("no such case directory" if not a.case.exists() else "not a directory", a.case,
                         "give the case directory with -case")
    jobs = []
    if a.particles or (a.droplets is None and a.surface is None):
        cloud_only = [f for f in fmts if f not in CLOUD_FORMATS]
        if cloud_only:
            raise InputError(f"-format {','.join(cloud_only)} holds surfaces only, not point clouds", None,
                             f"for particles and droplets give {', '.join(CLOUD_FORMATS)}")
        chosen = cli.select_times(particle_series(a.case), a, "particle files", a.case)
        jobs += [(t, p, Path(p.parent.name) / "particles", particle_mesh) for t, p in chosen]
    if a.droplets is not None:
        if any(f not in CLOUD_FORMATS for f in fmts):
            raise InputError(f"-format {a.format}: droplets are a point cloud", None,
                             f"give {', '.join(CLOUD_FORMATS)}")
        jobs += _droplet_jobs(a.case, a.droplets, a)
    if a.surface is not None:
        jobs += _surface_jobs(a.case, a.surface, a)
    out = a.out if a.out is not None else a.case / "postProcessing" / "sphConvert"
    n = 0
    for t, src, stem, reader in cli.progress(jobs, "sphConvert", total=len(jobs)):
        mesh = reader(src)
        for fmt in fmts:
            if fmt in GEOMETRY_ONLY and not len(mesh.cells):
                print(f"t = {t:g}: {src} is empty; no {fmt} written")
                continue
            dst = write_mesh(mesh, out / stem.with_suffix(EXTENSIONS[fmt]), fmt)
            n += 1
            print(f"t = {t:g}: {src} -> {dst} ({len(mesh.points)} points)")
    print(f"wrote {n} files under {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
