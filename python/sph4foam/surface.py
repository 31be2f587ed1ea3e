"""sphSurface: the alpha-shape surface of one phase's particles, per written time.

    sphSurface [-case DIR] [-time RANGES | -latestTime] [-phase NAME] [-alpha 1.5]
               [-smooth none|taubin|laplace] [-iterations 20] [-name surface] [-noImage]

The surface is VTK's alpha shape (vtkDelaunay3D with alpha in 3D: the tetrahedra whose
circumsphere radius is at most alpha; vtkDelaunay2D in 2D: the triangles, the region whose
edge is the interface) of the fluid particles of the phase, alpha in units of dx. Optional
smoothing (Taubin's windowed sinc, which keeps the volume, or Laplace's, which shrinks it)
reports the volume before and after. Written under <case>/postProcessing/<name>/:

    <time>/<phase>.vtp    the surface (2D: the region's triangles), the particles' arrays on
                          its vertices, FieldData time, volume, volumeAlphaShape, sumV, alpha
    <time>/<phase>.png    a rendering (off-screen), unless -noImage
    <phase>.pvd           the ParaView index of the .vtp files
    <phase>.dat           Time nParticles sumV volumeAlphaShape area volume volumeLost
                          (2D: areas per unit depth and the perimeter)

The definitions and the sphere test behind the default alpha: docs/analysis.md, sphSurface.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .common import cli
from .common.cli import InputError
from .common.vtkfiles import write_pvd
from .particles import KIND_FLUID, particle_series, read_particles

__all__ = ["PhaseParticles", "phase_particles", "alpha_shape", "enclosed_measure", "boundary_length",
           "smooth", "SurfaceResult", "surface_of", "write_surface", "render", "main"]

DEFAULT_ALPHA = 1.5      # in dx: one region on a lattice disordered by +-0.3 dx (docs/analysis.md)
SMOOTHERS = ("none", "taubin", "laplace")
CARRIED = ("id", "U", "p", "rho")   # particle arrays put on the surface's vertices


@dataclass
class PhaseParticles:
    """The fluid particles of one phase at one time."""
    time: float
    points: np.ndarray         # (n, 3)
    volume: np.ndarray         # (n,) m/rho (docs/formulation.md, section 1)
    arrays: dict               # CARRIED arrays present in the file
    dimension: int
    dx: float


def phase_particles(path, phase: str | None) -> tuple[str, PhaseParticles]:
    """(phase name, its fluid particles) of a particle file; phase None: the file's first phase."""
    d = read_particles(path)
    phases = d["phases"]
    if not phases:
        raise InputError("no phase names (/sph4foam phases)", path, "rerun the time with sphFoam")
    name = phases[0] if phase is None else phase
    if name not in phases:
        raise InputError(f"no phase {name!r}", path, f"the case has phases {phases}: give one with -phase")
    if d["dimension"] not in (2, 3) or not d["dx"]:
        raise InputError(f"dimension {d['dimension']} or dx {d['dx']} unusable", path,
                         "rerun the time with sphFoam (it writes /sph4foam dimension and dx)")
    sel = (np.asarray(d["phase"]) == phases.index(name)) & (np.asarray(d["kind"]) == KIND_FLUID)
    pts = d["points"][sel]
    if d["dimension"] == 2 and len(pts) and np.ptp(pts[:, 2]) > 1e-9 * d["dx"]:
        raise InputError("a 2D file with particles off the plane z = const", path, "is the dimension right?")
    m, rho = np.asarray(d["mass"])[sel], np.asarray(d["rho"])[sel]
    with np.errstate(divide="ignore", invalid="ignore"):
        vol = np.where(rho > 0, m / rho, 0.0)
    arrays = {k: np.asarray(d["point_data"][k])[sel] for k in CARRIED if k in d["point_data"]}
    return name, PhaseParticles(d["time"] if d["time"] is not None else float(Path(path).parent.name),
                                pts, vol, arrays, d["dimension"], d["dx"])


def alpha_shape(points, alpha: float, dimension: int, point_data: dict | None = None):
    """VTK's alpha shape of the points (alpha a length): a closed triangle surface in 3D, the
    triangles of the region in 2D (points in a plane z = const), with the points' arrays."""
    import pyvista as pv
    import vtk

    cloud = pv.PolyData(np.asarray(points, dtype=np.float64))
    for k, v in (point_data or {}).items():
        cloud.point_data[k] = v
    if dimension == 3:
        f = vtk.vtkDelaunay3D()
        f.SetInputData(cloud)
        f.SetAlpha(alpha)
        # tetrahedra only: lone triangles, edges and points would leave the surface open
        f.AlphaTrisOff()
        f.AlphaLinesOff()
        f.AlphaVertsOff()
        f.SetTolerance(0.0)   # no merging: the surface's vertices are the particles
        f.Update()
        tets = pv.wrap(f.GetOutput())
        if tets.n_cells == 0:
            return pv.PolyData()
        surf = tets.extract_surface(algorithm=None, pass_pointid=False, pass_cellid=False).triangulate()
        return surf.clean(tolerance=0.0, point_merging=False)   # drops the interior particles
    f = vtk.vtkDelaunay2D()
    f.SetInputData(cloud)
    f.SetAlpha(alpha)
    f.SetTolerance(0.0)
    f.Update()
    out = pv.wrap(f.GetOutput())
    if out.n_faces == 0:
        return pv.PolyData()
    # triangles only (vtkDelaunay2D also outputs the lone edges and points within alpha),
    # all counter-clockwise (on a lattice a few come out clockwise), so signed areas add up
    tri = out.regular_faces.copy()
    p = np.asarray(out.points)
    e1, e2 = p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]]
    cw = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] < 0
    tri[cw] = tri[cw][:, [0, 2, 1]]
    region = pv.PolyData.from_regular_faces(p, tri)
    for k in cloud.point_data:
        region.point_data[k] = cloud.point_data[k]
    return region.clean(tolerance=0.0, point_merging=False)


def _triangles(surf) -> np.ndarray:
    return surf.regular_faces if surf.n_faces else np.zeros((0, 3), dtype=np.int64)


def enclosed_measure(surf, dimension: int) -> float:
    """The volume inside the closed surface (3D, VTK's mass properties) or the area of the
    region (2D: the signed sum of its counter-clockwise triangles, so that a fold counts once)."""
    if surf.n_points == 0:
        return 0.0
    if dimension == 3:
        return float(surf.volume)
    p, t = surf.points, _triangles(surf)
    e1, e2 = p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]]
    return float(0.5 * np.sum(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]))


def boundary_length(surf) -> float:
    """The 2D region's perimeter: the length of its boundary edges."""
    if surf.n_points == 0:
        return 0.0
    edges = surf.extract_feature_edges(boundary_edges=True, feature_edges=False, manifold_edges=False,
                                       non_manifold_edges=False)
    return float(edges.compute_cell_sizes(length=True, area=False, volume=False)["Length"].sum()) \
        if edges.n_cells else 0.0


def smooth(surf, method: str, iterations: int):
    """The surface smoothed: 'taubin' (VTK's windowed sinc, Taubin 1995: no shrinkage to first
    order) or 'laplace' (VTK's Laplacian smoothing, which shrinks); 'none' returns it as is.
    Boundary vertices (2D: the interface) move along the boundary."""
    if method == "none" or surf.n_points == 0:
        return surf
    if method == "taubin":
        return surf.smooth_taubin(n_iter=iterations, pass_band=0.1, boundary_smoothing=True,
                                  non_manifold_smoothing=True, edge_angle=180.0)
    # edge_angle 180: a lattice's boundary turns by 45-90 degrees, which would pin every vertex
    return surf.smooth(n_iter=iterations, relaxation_factor=0.1, boundary_smoothing=True, edge_angle=180.0)


@dataclass
class SurfaceResult:
    phase: str
    time: float
    n_particles: int
    sum_v: float               # sum of m/rho
    volume_alpha: float        # of the alpha shape (2D: area)
    area: float                # of the surface (2D: perimeter)
    volume: float              # after smoothing (the alpha shape's without)
    surface: object            # pyvista.PolyData


def surface_of(pp: PhaseParticles, phase: str, alpha_dx: float, method: str = "none",
               iterations: int = 20) -> SurfaceResult:
    """The alpha shape of the particles (alpha in dx), smoothed, with its measures."""
    import pyvista as pv

    enough = len(pp.points) > pp.dimension   # a tetrahedron (triangle) needs dimension + 1
    surf = alpha_shape(pp.points, alpha_dx * pp.dx, pp.dimension, pp.arrays) if enough else pv.PolyData()
    v0 = enclosed_measure(surf, pp.dimension)
    smoothed = smooth(surf, method, iterations)
    v1 = enclosed_measure(smoothed, pp.dimension)
    area = float(smoothed.area) if pp.dimension == 3 and smoothed.n_points else boundary_length(smoothed)
    fd = {"time": pp.time, "volume": v1, "volumeAlphaShape": v0, "sumV": float(pp.volume.sum()),
          "alpha": alpha_dx * pp.dx, "dx": pp.dx}
    for k, v in fd.items():
        smoothed.field_data[k] = np.array([v])
    return SurfaceResult(phase, pp.time, len(pp.points), float(pp.volume.sum()), v0, area, v1, smoothed)


def _save(mesh, path: Path) -> None:
    # a hidden temporary, then renamed: no half-written surface under the final name
    tmp = path.with_name(f".{path.stem}.tmp{path.suffix}")
    mesh.save(tmp, binary=True)
    os.replace(tmp, path)


def write_surface(res: SurfaceResult, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    _save(res.surface, path)
    return path


def render(res: SurfaceResult, path: Path, dimension: int) -> Path:
    """An off-screen PNG of the surface, coloured by |U| when the particles carry U."""
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")   # no X server here
    import pyvista as pv

    pv.OFF_SCREEN = True
    pl = pv.Plotter(off_screen=True, window_size=(800, 600))
    surf = res.surface
    if surf.n_points:
        if "U" in surf.point_data:
            surf.point_data["|U|"] = np.linalg.norm(surf.point_data["U"], axis=1)
            pl.add_mesh(surf, scalars="|U|", cmap="viridis", smooth_shading=dimension == 3,
                        scalar_bar_args={"title": "|U| [m/s]"})
        else:
            pl.add_mesh(surf, color="steelblue", smooth_shading=dimension == 3)
    pl.add_text(f"{res.phase}, t = {res.time:g}, V = {res.volume:.4g}", font_size=10)
    if dimension == 2:
        pl.view_xy()
    else:
        pl.view_isometric()
    tmp = path.with_name(f".{path.stem}.tmp.png")
    pl.screenshot(str(tmp))
    pl.close()
    os.replace(tmp, path)
    return path


def _table_line(r: SurfaceResult) -> str:
    lost = r.volume_alpha - r.volume
    return "\t".join(f"{v:.10g}" for v in (r.time, r.n_particles, r.sum_v, r.volume_alpha, r.area, r.volume, lost))


@cli.guard
def main(argv=None) -> int:
    ap = cli.parser("sph4foam.surface", __doc__)
    cli.add_case_options(ap)
    cli.add_time_options(ap)
    ap.add_argument("-phase", "--phase", default=None, help="the phase (default the case's first)")
    ap.add_argument("-alpha", "--alpha", type=float, default=DEFAULT_ALPHA,
                    help=f"alpha radius in dx (default {DEFAULT_ALPHA})")
    ap.add_argument("-smooth", "--smooth", choices=SMOOTHERS, default="none", help="smoothing (default none)")
    ap.add_argument("-iterations", "--iterations", type=int, default=20, help="smoothing iterations (default 20)")
    ap.add_argument("-name", "--name", default="surface", help="output directory under postProcessing/")
    ap.add_argument("-noImage", "--noImage", action="store_true", help="no PNG")
    a = ap.parse_args(argv)
    if not a.alpha > 0:
        raise InputError(f"-alpha {a.alpha} is not positive", None, "give the alpha radius in dx, e.g. 1.5")
    if a.iterations < 1:
        raise InputError(f"-iterations {a.iterations} is not positive", None, "give e.g. 20")
    times = cli.select_times(particle_series(a.case), a, "particle files", a.case)
    out = a.case / "postProcessing" / a.name
    rows, entries, phase = [], [], a.phase
    for t, path in cli.progress(times, "sphSurface", total=len(times)):
        phase, pp = phase_particles(path, phase)
        res = surface_of(pp, phase, a.alpha, a.smooth, a.iterations)
        vtp = write_surface(res, out / path.parent.name / f"{phase}.vtp")
        entries.append((res.time, vtp.relative_to(out)))
        if not a.noImage:
            render(res, vtp.with_suffix(".png"), pp.dimension)
        rows.append(_table_line(res))
        what = "area" if pp.dimension == 2 else "volume"
        ratio = f" ({res.volume_alpha / res.sum_v:.4f} of sum V)" if res.sum_v > 0 else ""
        line = (f"t = {res.time:g}: {res.n_particles} particles of {phase}, sum V {res.sum_v:.6g}, "
                f"alpha-shape {what} {res.volume_alpha:.6g}{ratio}")
        if a.smooth != "none":
            lost = (res.volume_alpha - res.volume) / res.volume_alpha if res.volume_alpha else 0.0
            line += f", {a.smooth}-smoothed {res.volume:.6g} ({100 * lost:+.3f} % lost)"
        print(line)
    write_pvd(out / f"{phase}.pvd", entries)
    two = pp.dimension == 2
    header = (f"# sphSurface: phase {phase}, alpha {a.alpha:g} dx, smoothing {a.smooth}"
              + (f" ({a.iterations} iterations)" if a.smooth != "none" else "")
              + ("; 2D: areas per unit depth, area = perimeter" if two else "") + "\n"
              "# Time\tnParticles\tsumV\tvolumeAlphaShape\tarea\tvolume\tvolumeLost\n")
    tmp = out / f".{phase}.dat.tmp"
    tmp.write_text(header + "\n".join(rows) + "\n")
    os.replace(tmp, out / f"{phase}.dat")
    print(f"wrote {out / (phase + '.pvd')} ({len(entries)} times) and {out / (phase + '.dat')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
