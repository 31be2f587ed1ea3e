"""Droplets against VOF: the SPH droplet size distribution (the ``droplets`` function object)
against OpenFOAM's ``regionSizeDistribution`` on an interFoam run of the same scene
(tutorials/dropletsVOF: a Rayleigh-Plateau column breaking up).

::

    python -m sph4foam.dropletsVOF column VOF_CASE [--field alpha.liquid] [--radius 1]
        [--amplitude 0.05] [--wavelength 9] [--axis-origin 0 0] [--samples 6]
    python -m sph4foam.dropletsVOF compare --sph SPH_CASE --vof VOF_CASE
        [--sph-name drops] [--vof-name drops] [--mirror 8] [--time T]
        [--out-csv F.csv] [--out-png F.png]

column
    writes ``0/<field>``: the volume fraction of r < R (1 + eps cos(2 pi z/lambda)) about
    the z axis through (x0, y0), per cell from samples^3 points on a uniform sub-grid of the
    cell (cubic cells, as blockMesh's uniform blocks give).
compare
    SPH: the tables ``SPH/postProcessing/<sph-name>/<start>/droplets_<index>.h5`` (the
    labelling follows the periodic faces: a drop cut by one is one row).
    VOF: ``VOF/postProcessing/<vof-name>/<time>/`` of regionSizeDistribution (setFormat
    raw): per diameter bin the drop count and the sum of the drop volumes (sum alpha V over
    a region). --mirror M: the VOF case is 1/M of the scene, cut by symmetry planes through
    every drop, so a drop's volume is M times its region's and its diameter M^(1/3) times.
    Both are put in the VOF bins (full diameters), volume-weighted: the fraction of the
    drop volume per bin. Per side: the number of drops, the total drop volume and the
    Sauter mean diameter SMD = sum d^3 / sum d^2 (VOF: per bin its mean drop volume, so
    exact while a bin holds one drop or drops of one size).
    Times: the SPH table nearest to --time (default: the VOF's latest), the VOF time of
    the same value; also the drop count of both at every written time.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from .common import cli
from .common.foamfields import patch_types, write_scalar_field

__all__ = ["column_fraction", "write_column", "read_vof_distribution", "bin_drops",
           "smd", "main"]


def column_fraction(centres, h: float, radius: float, amplitude: float, wavelength: float,
                    axis=(0.0, 0.0), samples: int = 6) -> np.ndarray:
    """Volume fraction of the perturbed column in cubes of side h about the centres."""
    c = np.asarray(centres, dtype=float)
    s = (np.arange(samples) + 0.5) / samples - 0.5
    off = np.stack(np.meshgrid(s, s, s, indexing="ij"), axis=-1).reshape(-1, 3) * h
    frac = np.empty(len(c))
    for i in range(0, len(c), 2048):            # chunks: cells x samples points at a time
        p = c[i:i + 2048, None, :] + off[None]
        r = np.hypot(p[..., 0] - axis[0], p[..., 1] - axis[1])
        surface = radius * (1 + amplitude * np.cos(2 * math.pi * p[..., 2] / wavelength))
        frac[i:i + 2048] = (r < surface).mean(axis=1)
    return frac


def write_column(vof_case, field="alpha.liquid", radius=1.0, amplitude=0.05, wavelength=9.0,
                 axis=(0.0, 0.0), samples=6) -> np.ndarray:
    """0/<field> of the VOF case set to the column (its patches from the file already there)."""
    from .front import cell_geometry

    vof_case = Path(vof_case)
    target = vof_case / "0" / field
    if not target.is_file():
        raise cli.InputError(f"no 0/{field} to take the patches from", vof_case, "copy 0.orig to 0 first")
    centres, volumes = cell_geometry(vof_case)
    h = float(np.cbrt(np.median(volumes)))
    frac = column_fraction(centres, h, radius, amplitude, wavelength, axis, samples)
    write_scalar_field(target, frac, patch_types(target),
                       f"r < {radius:g} (1 + {amplitude:g} cos(2 pi z/{wavelength:g})), {samples}^3 samples per cell")
    return frac


# --------------------------------------------------------------------------- VOF side


def _read_raw(path) -> np.ndarray:
    return np.loadtxt(path, comments="#", ndmin=2)


def read_vof_distribution(time_dir, mirror: float = 1.0) -> dict:
    """regionSizeDistribution's histogram at one time (raw files): bin centres and widths as
    full diameters, drop count and the sum of the drop volumes per bin (times mirror)."""
    time_dir = Path(time_dir)
    count_file, vol_file = time_dir / "diameter_count.xy", time_dir / "diameter_volume_sum.xy"
    for f in (count_file, vol_file):
        if not f.is_file():
            raise cli.InputError("no histogram of regionSizeDistribution", f,
                                 "run interFoam with the regionSizeDistribution function object (setFormat raw)")
    cnt, vol = _read_raw(count_file), _read_raw(vol_file)
    scale = mirror ** (1.0 / 3.0)
    d = cnt[:, 0] * scale
    width = (d[1] - d[0]) if len(d) > 1 else 2 * d[0]
    return {"d": d, "width": width, "count": cnt[:, 1], "volume": vol[:, 1] * mirror,
            "files": (count_file, vol_file)}




# --------------------------------------------------------------------------- statistics


def bin_drops(diameters, volumes, centres, width):
    """Counts and volume sums of drops in the bins of the given centres and width."""
    d = np.asarray(diameters, dtype=float)
    v = np.asarray(volumes, dtype=float)
    edges0 = centres[0] - 0.5 * width
    idx = np.floor((d - edges0) / width).astype(int)
    ok = (idx >= 0) & (idx < len(centres))
    count = np.bincount(idx[ok], minlength=len(centres)).astype(float)
    vol = np.bincount(idx[ok], v[ok], minlength=len(centres))
    return count, vol, int((~ok).sum())


def smd(diameters) -> float:
    """Sauter mean diameter sum d^3 / sum d^2 (NaN without drops)."""
    d = np.asarray(diameters, dtype=float)
    return float(np.sum(d**3) / np.sum(d**2)) if d.size else math.nan


# --------------------------------------------------------------------------- both sides at one time


def sph_drops(sph_case, name: str) -> dict[float, np.ndarray]:
    """``{time: (n, 2) array of (diameter, volume)}`` of the SPH droplets at every labelled time."""
    from .droplets import droplet_tables, read_droplet_table

    root = Path(sph_case) / "postProcessing" / name
    tables = [t for d in sorted(root.glob("*")) if d.is_dir() for t in droplet_tables(d)]
    if not tables:
        raise cli.InputError("no droplet tables (droplets_<index>.h5)", root,
                             "run sphFoam with a 'droplets' function object of that name (or give --sph-name)")
    out = {}
    for path in tables:
        tab = read_droplet_table(path, ids=False)
        vol = tab.volume
        dia = (6 * vol / math.pi) ** (1 / 3) if tab.dimension == 3 else (4 * vol / math.pi) ** 0.5
        out[tab.time] = np.column_stack([dia, vol]) if len(vol) else np.empty((0, 2))
    return dict(sorted(out.items()))


def vof_drops(vof_case, name: str, field: str, mirror: float) -> dict[float, dict | None]:
    """``{time: histogram or None}`` over the VOF case's written times (None: no drop, the
    function object writes nothing then)."""
    from .common.foamfields import time_fields

    root = Path(vof_case) / "postProcessing" / name
    out = {}
    times = time_fields(vof_case, field)
    for tname, t in times.items():
        d = root / tname
        if (d / "diameter_count.xy").is_file():
            out[t] = read_vof_distribution(d, mirror)
        elif t != min(times.values()):      # the start time is not a write of the function object
            out[t] = None
    if not any(v is not None for v in out.values()):
        raise cli.InputError("no regionSizeDistribution histogram at any time", root,
                             "run interFoam with its regionSizeDistribution function object (or give --vof-name)")
    return out


def compare_at(sph: np.ndarray, vof: dict) -> dict:
    """Both sides in the VOF bins: counts, volume fractions, N, total volume, SMD."""
    centres, width = vof["d"], vof["width"]
    c_sph, v_sph, outside = bin_drops(sph[:, 0], sph[:, 1], centres, width)
    n_vof = vof["count"]
    with np.errstate(invalid="ignore", divide="ignore"):
        d_bin = np.where(n_vof > 0, (6 * vof["volume"] / np.maximum(n_vof, 1) / math.pi) ** (1 / 3), 0.0)
    smd_vof = float(np.sum(n_vof * d_bin**3) / np.sum(n_vof * d_bin**2)) if n_vof.sum() else math.nan
    return {"d": centres, "width": width, "count_sph": c_sph, "count_vof": n_vof,
            "vfrac_sph": v_sph / max(v_sph.sum(), 1e-300), "vfrac_vof": vof["volume"] / max(vof["volume"].sum(), 1e-300),
            "N_sph": len(sph), "N_vof": int(n_vof.sum()), "V_sph": float(sph[:, 1].sum()),
            "V_vof": float(vof["volume"].sum()), "SMD_sph": smd(sph[:, 0]), "SMD_vof": smd_vof,
            "outside_sph": outside}


def _compare(a) -> int:
    from .dropletsVOFPlot import plot_comparison, write_comparison

    for what, c in (("--sph", a.sph), ("--vof", a.vof)):
        if not Path(c).is_dir():
            raise cli.InputError("no such case directory", c, f"give the {what} case")
    if not a.mirror > 0:
        raise cli.InputError(f"--mirror {a.mirror:g} is not positive", None, "give the scene's size over the case's")
    vof = vof_drops(a.vof, a.vof_name, a.field, a.mirror)
    sph = sph_drops(a.sph, a.sph_name)
    t_vof = [t for t, h in vof.items()]
    t = a.time if a.time is not None else max(t for t, h in vof.items() if h is not None)
    tv = min(t_vof, key=lambda x: abs(x - t))
    ts = min(sph, key=lambda x: abs(x - t))
    if abs(tv - t) > 1e-6 * max(1, abs(t)) or abs(ts - t) > 1e-6 * max(1, abs(t)):
        raise cli.InputError(f"no SPH table and VOF time at t = {t:g} (nearest: SPH {ts:g}, VOF {tv:g})", a.vof,
                             "give --time of a time both wrote")
    if vof[tv] is None:
        raise cli.InputError(f"no VOF drop at t = {tv:g}", a.vof, "give another --time")
    res = compare_at(sph[ts], vof[tv])
    res["time"] = tv
    series = {"t_sph": np.array(list(sph)), "N_sph": np.array([len(v) for v in sph.values()]),
              "t_vof": np.array(t_vof), "N_vof": np.array([0 if h is None else int(h["count"].sum())
                                                           for h in vof.values()])}
    write_comparison(a.out_csv, res, series)
    plot_comparison(a.out_png, res, series)
    print(f"t = {tv:g}: drops SPH {res['N_sph']} VOF {res['N_vof']}; volume SPH {res['V_sph']:.4g} "
          f"VOF {res['V_vof']:.4g}; SMD SPH {res['SMD_sph']:.4g} VOF {res['SMD_vof']:.4g}")
    for lo, cs, cv, fs, fv in zip(res["d"] - res["width"] / 2, res["count_sph"], res["count_vof"],
                                  res["vfrac_sph"], res["vfrac_vof"]):
        if cs or cv:
            print(f"  d in [{lo:.3g}, {lo + res['width']:.3g}): SPH {int(cs)} ({fs:.3f} of the volume), "
                  f"VOF {int(cv)} ({fv:.3f})")
    print(f"wrote {a.out_csv}, {a.out_png}")
    return 0


# --------------------------------------------------------------------------- CLI


def _parser():
    ap = cli.parser("sph4foam.dropletsVOF", __doc__)
    sub = ap.add_subparsers(dest="mode", required=True)
    c = sub.add_parser("column", help="write the perturbed column into 0/<field> of a VOF case")
    c.add_argument("vof", help="the interFoam case (meshed, 0/ copied from 0.orig)")
    c.add_argument("--field", default="alpha.liquid")
    c.add_argument("--radius", type=float, default=1.0)
    c.add_argument("--amplitude", type=float, default=0.05)
    c.add_argument("--wavelength", type=float, default=9.0)
    c.add_argument("--axis-origin", type=float, nargs=2, default=(0.0, 0.0), metavar=("X0", "Y0"))
    c.add_argument("--samples", type=int, default=6, help="sub-samples per cell edge (default 6)")
    m = sub.add_parser("compare", help="the SPH droplets against regionSizeDistribution")
    m.add_argument("--sph", required=True, help="the SPH case")
    m.add_argument("--vof", required=True, help="the interFoam case")
    m.add_argument("--sph-name", default="drops", help="the droplets function object's name (default drops)")
    m.add_argument("--vof-name", default="drops", help="the regionSizeDistribution's name (default drops)")
    m.add_argument("--field", default="alpha.liquid", help="the VOF field (its times; default alpha.liquid)")
    m.add_argument("--mirror", type=float, default=1.0, help="the scene is M times the VOF case (default 1)")
    m.add_argument("--time", type=float, default=None, help="the time compared (default the VOF's latest with drops)")
    m.add_argument("--out-csv", default="dropletsVOF.csv")
    m.add_argument("--out-png", default="dropletsVOF.png")
    return ap


@cli.guard
def main(argv=None) -> int:
    a = _parser().parse_args(argv)
    if a.mode == "column":
        if a.samples < 1:
            raise cli.InputError(f"--samples {a.samples} is not positive", None, "give 1 or more")
        frac = write_column(a.vof, a.field, a.radius, a.amplitude, a.wavelength, tuple(a.axis_origin), a.samples)
        print(f"wrote {Path(a.vof) / '0' / a.field}: {frac.size} cells, liquid in {int((frac > 0).sum())}")
        return 0
    return _compare(a)


if __name__ == "__main__":
    sys.exit(main())
