"""sphSprayStatistics: spray statistics of the droplets function object's tables on axial
slices (paper section 2.4; FORMULATION.md section 5).

::

    sphSprayStatistics [-case DIR] [-time RANGES | -latestTime] [-droplets droplets]
                       [-origin '(x y z)'] [-axis '(x y z)'] [-edges s0,s1,... | -nSlices 4 [-range S0 S1]]
                       [-bins 20] [-nr 10] [-rMax R] [-nz 20] [-out DIR]

Droplets by their centre c, over the selected labelled steps (frames) pooled: the axial
coordinate s = (c - origin).a and the distance from the axis r = |(c - origin) - s a|,
a = axis/|axis| (in a 2D planar case, the distance from the axis line in the plane: both
sides of it fold onto r >= 0). Slices [edges[k], edges[k+1]) as sliceStatistics takes them.
Per slice:
- the volume-weighted drop-size distribution on -bins equal bins of d in [0, d_max]:
  q3 = V in the bin / (sum V x bin width) and its cumulative Q3 (monotone, ending at 1);
- SMD = sum d^3 / sum d^2;
- a Rosin-Rammler distribution Q(d) = 1 - exp(-(d/X)^q) fitted to the volume-weighted
  sizes by weighted maximum likelihood (each droplet weighted by its volume; dropSize.py),
  with the Kolmogorov-Smirnov distance and R^2 of the cumulative;
- radial profiles on -nr bins of r in [0, rMax]: droplet count and volume-weighted mean
  axial velocity U.a and radial velocity U.(c - origin - s a)/r.
(r, z) maps on -nz bins of s over the slices' range times the radial bins, and axial
profiles over r < rMax: number concentration = droplets / (frames x crown volume), the
crown volume pi (r1^2 - r0^2) dz (2D: 2 (r1 - r0) dz per unit depth, both sides of the
axis line), SMD, and the mean sphericity (by number).

Outputs in -out (default <case>/postProcessing/sphSprayStatistics): slices.csv, dsd.csv,
radial.csv, map.csv, axial.csv, map.vtr (pyvista RectilinearGrid: x = r, y = s), and
dsd.png, radial.png, map.png, axial.png. Exit 0; 2 on a bad input.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .common import cli
from .common.cli import InputError
from .common.tables import columns, write_table
from .droplets import DropletTable, droplet_tables, read_droplet_table
from .probes import start_directories
from .dropSize import rosin_rammler_fit, sauter_mean_diameter, volume_distribution
from .sprayPlots import plot_axial, plot_dsd, plot_map, plot_radial, write_map_vtr

__all__ = ["Droplets", "read_frames", "pool", "axial_frame", "radial_profile", "rz_map", "main"]


@dataclass
class Droplets:
    """The selected frames' droplets, pooled: per droplet s, r, d, V, sphericity, U.a, U.r."""
    s: np.ndarray
    r: np.ndarray
    d: np.ndarray
    V: np.ndarray
    sphericity: np.ndarray
    ua: np.ndarray
    ur: np.ndarray
    frames: int
    dimension: int


def read_frames(case: Path, name: str) -> list[tuple[float, DropletTable]]:
    """The droplet tables of every <startTime>, as (time, table) in time order; a restart's
    tables replace the earlier run's from its start time on."""
    dirs = start_directories(case, name)
    tables = [(d, droplet_tables(d)) for d in dirs]
    if not any(files for _, files in tables):
        raise InputError("no droplet tables (droplets_<timeIndex>.h5)", case / "postProcessing" / name,
                         "run sphFoam with a droplets function object of that name (or give -droplets)")
    frames: list[tuple[float, DropletTable]] = []
    for d, files in tables:
        start = float(d.name)
        frames = [f for f in frames if f[0] < start - 1e-12 * max(1.0, abs(start))]
        for p in cli.progress(files, f"reading {d.relative_to(case)}", len(files)):
            t = read_droplet_table(p, ids=False)   # the rows only: many frames stay in memory
            frames.append((t.time, t))
    return frames


def axial_frame(centre, velocity, origin, axis):
    """(s, r, ua, ur): axial coordinate and distance from the axis of the centres, axial and
    radial velocity (ur = 0 on the axis)."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    rel = np.asarray(centre, float) - np.asarray(origin, float)
    s = rel @ a
    radial = rel - np.outer(s, a)
    r = np.linalg.norm(radial, axis=1)
    ua = np.asarray(velocity, float) @ a
    with np.errstate(invalid="ignore", divide="ignore"):
        ur = np.where(r > 0, np.einsum("ij,ij->i", velocity, radial) / np.where(r > 0, r, 1), 0.0)
    return s, r, ua, ur


def pool(frames, origin, axis) -> Droplets:
    """The droplets of the frames, in the axis' frame."""
    tables = [t for _, t in frames]
    dims = {t.dimension for t in tables}
    if len(dims) != 1:
        raise InputError(f"the tables mix dimensions {sorted(dims)}", None, "select one case's run with -time")
    dim = dims.pop()
    if dim == 2 and abs(np.asarray(axis, float)[2]) > 0:
        raise InputError(f"-axis {' '.join(map(str, axis))}: a 2D case's axis lies in the xy-plane", None,
                         "give e.g. -axis 0 1 0")
    cat = lambda get: np.concatenate([get(t) for t in tables]) if tables else np.zeros(0)   # noqa: E731
    s, r, ua, ur = axial_frame(cat(lambda t: t.centre).reshape(-1, 3), cat(lambda t: t.velocity).reshape(-1, 3),
                               origin, axis)
    return Droplets(s, r, cat(lambda t: t.diameter), cat(lambda t: t.volume), cat(lambda t: t.sphericity),
                    ua, ur, len(tables), dim)


def crown_volume(r0, r1, dz, dimension: int):
    """The volume of a ring r0 <= r < r1 over dz: pi (r1^2 - r0^2) dz; 2D planar: both sides
    of the axis line, 2 (r1 - r0) dz per unit depth."""
    r0, r1 = np.asarray(r0, float), np.asarray(r1, float)
    return (math.pi * (r1**2 - r0**2) if dimension == 3 else 2 * (r1 - r0)) * dz


def _binned_mean(values, weights, index, n):
    """sum w v / sum w per bin (nan in an empty bin)."""
    num = np.bincount(index, weights * values, minlength=n)[:n]
    den = np.bincount(index, weights, minlength=n)[:n]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0, num / np.where(den > 0, den, 1), np.nan)


def _bin(x, edges):
    """Bin index of x in [edges[0], edges[-1]) (len(edges) - 1 outside)."""
    k = np.searchsorted(edges, x, side="right") - 1
    return np.where((k >= 0) & (k < len(edges) - 1), k, len(edges) - 1)


def radial_profile(dr: Droplets, sel, r_edges):
    """(count, Ua, Ur) per radial bin of the selected droplets: volume-weighted means."""
    n = len(r_edges) - 1
    k = _bin(dr.r[sel], r_edges)
    count = np.bincount(k, minlength=n + 1)[:n]
    return count, _binned_mean(dr.ua[sel], dr.V[sel], k, n), _binned_mean(dr.ur[sel], dr.V[sel], k, n)


def _smd_binned(d, index, n):
    d3 = np.bincount(index, d**3, minlength=n + 1)[:n]
    d2 = np.bincount(index, d**2, minlength=n + 1)[:n]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(d2 > 0, d3 / np.where(d2 > 0, d2, 1), np.nan)


def rz_map(dr: Droplets, z_edges, r_edges):
    """(count, concentration, SMD, sphericity), each (nz, nr): droplets per frame and crown
    volume, Sauter mean diameter and mean sphericity per cell."""
    nz, nr = len(z_edges) - 1, len(r_edges) - 1
    kz, kr = _bin(dr.s, z_edges), _bin(dr.r, r_edges)
    inside = (kz < nz) & (kr < nr)
    cell = kz[inside] * nr + kr[inside]
    n = nz * nr
    count = np.bincount(cell, minlength=n)[:n].reshape(nz, nr)
    vol = crown_volume(r_edges[None, :-1], r_edges[None, 1:], np.diff(z_edges)[:, None], dr.dimension)
    conc = count / (max(dr.frames, 1) * vol)
    smd = _smd_binned(dr.d[inside], cell, n).reshape(nz, nr)
    sph = _binned_mean(dr.sphericity[inside], np.ones(inside.sum()), cell, n).reshape(nz, nr)
    return count, conc, smd, sph


def axial_profile(dr: Droplets, z_edges, r_max: float):
    """(count, concentration, SMD, sphericity) per axial bin over r < r_max."""
    nz = len(z_edges) - 1
    sel = dr.r < r_max
    kz = _bin(dr.s[sel], z_edges)
    count = np.bincount(kz, minlength=nz + 1)[:nz]
    conc = count / (max(dr.frames, 1) * crown_volume(0.0, r_max, np.diff(z_edges), dr.dimension))
    sph = _binned_mean(dr.sphericity[sel], np.ones(sel.sum()), kz, nz)
    return count, conc, _smd_binned(dr.d[sel], kz, nz), sph


# --- the command line ---------------------------------------------------------------------

def _edges(a, s) -> np.ndarray:
    if a.edges:
        try:
            e = np.array([float(x) for x in a.edges.split(",") if x.strip()])
        except ValueError:
            raise InputError(f"-edges {a.edges!r} is not a list of numbers", None, "give e.g. -edges 0,0.01,0.02") \
                from None
    else:
        lo, hi = a.range if a.range else (float(s.min()), float(np.nextafter(s.max(), np.inf))) if len(s) else (0, 1)
        e = np.linspace(lo, hi, a.nSlices + 1)
    if len(e) < 2 or np.any(np.diff(e) <= 0):
        raise InputError(f"slice edges {list(e)} are not increasing", None, "check -edges, -nSlices and -range")
    return e


def statistics(a, dr: Droplets, out: Path, info: list[str]) -> list[str]:
    """Every table and figure; the summary lines."""
    edges = _edges(a, dr.s)
    d_edges = np.linspace(0.0, float(dr.d.max()) if len(dr.d) else 1.0, a.bins + 1)
    r_max = a.rMax or float((dr.r + dr.d / 2).max())   # the spray's extent: a droplet on the axis still has one
    r_edges = np.linspace(0.0, r_max, a.nr + 1)
    ks = _bin(dr.s, edges)
    slices, dsd, radial, fits, lines = [], [], [], [], []
    for k in range(len(edges) - 1):
        sel = ks == k
        d, V = dr.d[sel], dr.V[sel]
        smd = sauter_mean_diameter(d)
        fit = rosin_rammler_fit(d, V)
        fits.append(fit)
        slices.append((k, edges[k], edges[k + 1], sel.sum(), smd, fit.X, fit.q, fit.ks, fit.r2))
        q3, Q3 = volume_distribution(d, V, d_edges)
        dsd += [(k, d_edges[j], d_edges[j + 1], q3[j], Q3[j]) for j in range(a.bins)]
        count, Ua, Ur = radial_profile(dr, sel, r_edges)
        radial += [(k, r_edges[j], r_edges[j + 1], count[j], Ua[j], Ur[j]) for j in range(a.nr)]
        lines.append(f"slice {k} [{edges[k]:.4g}, {edges[k + 1]:.4g}): {sel.sum()} droplets, SMD {smd:.4g} m, "
                     f"Rosin-Rammler X {fit.X:.4g} m q {fit.q:.3g} (KS {fit.ks:.3g}, R2 {fit.r2:.4f})")
    write_table(out / "slices.csv", columns(["slice", "sMin", "sMax", "count", "SMD", "X", "q", "KS", "R2"], slices), info)
    write_table(out / "dsd.csv", columns(["slice", "dLo", "dHi", "q3", "Q3"], dsd), info)
    write_table(out / "radial.csv", columns(["slice", "rLo", "rHi", "count", "Ua", "Ur"], radial), info)
    z_edges = np.linspace(edges[0], edges[-1], a.nz + 1)
    maps = rz_map(dr, z_edges, r_edges)
    write_table(out / "map.csv", columns(["zLo", "zHi", "rLo", "rHi", "count", "concentration", "SMD", "sphericity"],
         [(z_edges[i], z_edges[i + 1], r_edges[j], r_edges[j + 1], *(m[i, j] for m in maps))
          for i in range(a.nz) for j in range(a.nr)]), info)
    axial = axial_profile(dr, z_edges, r_max)
    write_table(out / "axial.csv", columns(["zLo", "zHi", "count", "concentration", "SMD", "sphericity"],
         [(z_edges[i], z_edges[i + 1], *(m[i] for m in axial)) for i in range(a.nz)]), info)
    plot_dsd(out / "dsd.png", edges, d_edges, dsd, fits)
    plot_radial(out / "radial.png", edges, r_edges, radial)
    plot_map(out / "map.png", z_edges, r_edges, maps, dr.dimension)
    plot_axial(out / "axial.png", z_edges, axial)
    write_map_vtr(out / "map.vtr", z_edges, r_edges, maps)
    return lines


@cli.guard
def main(argv=None) -> int:
    ap = cli.parser("sph4foam.sprayStatistics", __doc__)
    cli.add_case_options(ap)
    cli.add_time_options(ap)
    ap.add_argument("-droplets", default="droplets", help="name of the droplets function object (default droplets)")
    ap.add_argument("-origin", type=cli.vector, default=(0.0, 0.0, 0.0), metavar="'(X Y Z)'",
                    help="a point of the axis (default 0 0 0)")
    ap.add_argument("-axis", type=cli.vector, default=(0.0, 0.0, 1.0), metavar="'(X Y Z)'",
                    help="the spray axis (default 0 0 1; a 2D case: in the xy-plane)")
    ap.add_argument("-edges", default=None, help="slice edges along the axis, e.g. 0,0.01,0.025")
    ap.add_argument("-nSlices", type=int, default=4, help="equal slices over -range (default 4)")
    ap.add_argument("-range", nargs=2, type=float, default=None, metavar=("S0", "S1"),
                    help="the slices' range along the axis (default that of the droplets)")
    ap.add_argument("-bins", type=int, default=20, help="drop-size bins (default 20)")
    ap.add_argument("-nr", type=int, default=10, help="radial bins (default 10)")
    ap.add_argument("-rMax", type=float, default=None,
                    help="outer radius of the profiles (default the largest r + d/2 of the droplets)")
    ap.add_argument("-nz", type=int, default=20, help="axial bins of the maps (default 20)")
    ap.add_argument("-out", type=Path, default=None,
                    help="output directory (default <case>/postProcessing/sphSprayStatistics)")
    a = ap.parse_args(argv)
    for opt in ("nSlices", "bins", "nr", "nz"):
        if getattr(a, opt) < 1:
            raise InputError(f"-{opt} {getattr(a, opt)} must be at least 1", None, "see -h")
    if np.linalg.norm(a.axis) == 0:
        raise InputError("-axis 0 0 0 has no direction", None, "give e.g. -axis '(0 0 1)'")
    if a.rMax is not None and a.rMax <= 0:
        raise InputError(f"-rMax {a.rMax} must be positive", None, "see -h")
    if not a.case.is_dir():
        raise InputError("no such case", a.case, "give -case DIR")
    frames = cli.select_times(read_frames(a.case, a.droplets), a, "labelled steps", a.case / "postProcessing" / a.droplets)
    dr = pool(frames, a.origin, a.axis)
    if len(dr.d) == 0:
        raise InputError(f"no droplet in the {len(frames)} selected labelled steps", a.case / "postProcessing" / a.droplets,
                         "select later times (-time) or check the droplets function object's phase")
    out = a.out or a.case / "postProcessing" / "sphSprayStatistics"
    out.mkdir(parents=True, exist_ok=True)
    info = [f"{a.case}: {len(frames)} labelled steps t = {frames[0][0]:g} to {frames[-1][0]:g}, {len(dr.d)} droplets",
            f"origin {' '.join(map(str, a.origin))}, axis {' '.join(map(str, a.axis))}, dimension {dr.dimension}"]
    print(info[0])
    for line in statistics(a, dr, out, info):
        print(line)
    print(f"written: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
