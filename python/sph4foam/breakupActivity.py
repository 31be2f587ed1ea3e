"""sphBreakupActivity: N_phi, the breakup events per unit volume and time, on an (r, z) grid.

Reads the events that sphFragmentationTree wrote (postProcessing/fragmentationTree/events.csv:
Eq. 18 positions, times, and in its comments the frames' time span, the axis and the origin).
z = (x - origin).axis, r = |x - origin - z axis|. A cell [r1, r2] x [z1, z2] of the (r, z) map
stands for the crown of volume pi (r2^2 - r1^2) (z2 - z1) (the integral of 2 pi r dr dz; 2D:
the two strips 2 (r2 - r1) (z2 - z1) per unit depth), and

    N_phi(cell) = (events in the cell) / (cell volume x T),  T = the frames' time span.

The axial profile divides by the slab pi rMax^2 dz (2D: 2 rMax dz), the radial one by the
crown pi (r2^2 - r1^2) (zMax - zMin) (2D: 2 dr (zMax - zMin)).

    sphBreakupActivity [-case DIR] [-time RANGES] [-kind breakup|coalescence|all] [-nr 20] [-nz 20]
                       [-rMax R] [-zMin Z] [-zMax Z] [-axis '(0 0 1)'] [-origin '(0 0 0)'] [-out DIR]

Output under postProcessing/breakupActivity/: activity.vtr (the map as a VTK rectilinear grid,
x = r, y = z, cell data N_phi and count), activity_rz.csv, axial.csv, radial.csv, activity.png.
"""

from __future__ import annotations

import argparse
import re
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .common import cli
from .common.cli import InputError
from .common.plotting import pyplot
from .common.tables import read_table, write_table
from .fragmentationLinks import KINDS

__all__ = ["Grid", "activity", "read_events", "main"]

EVENT_COLUMNS = ("kind", "time", "x", "y", "z")


@dataclass
class Grid:
    r_edges: np.ndarray
    z_edges: np.ndarray
    planar: bool = False    # 2D: the cell stands for two strips per unit depth, not a crown

    def crown(self, r1, r2, z1, z2):
        """The volume a cell [r1, r2] x [z1, z2] of the map stands for."""
        return 2 * (r2 - r1) * (z2 - z1) if self.planar else np.pi * (r2**2 - r1**2) * (z2 - z1)


def activity(r: np.ndarray, z: np.ndarray, grid: Grid, span: float) -> dict:
    """N_phi on the map and its profiles: counts per cell over cell volume and time span."""
    re_, ze = grid.r_edges, grid.z_edges
    count, _, _ = np.histogram2d(r, z, bins=[re_, ze])
    vol = grid.crown(re_[:-1, None], re_[1:, None], ze[None, :-1], ze[None, 1:])
    axial_count = count.sum(axis=0)
    radial_count = count.sum(axis=1)
    return {"count": count, "N_phi": count / (vol * span),
            "axial_count": axial_count, "axial": axial_count / (grid.crown(re_[0], re_[-1], ze[:-1], ze[1:]) * span),
            "radial_count": radial_count,
            "radial": radial_count / (grid.crown(re_[:-1], re_[1:], ze[0], ze[-1]) * span),
            "inside": int(count.sum())}


def read_events(path: Path) -> tuple[dict, dict]:
    """events.csv and what its comments say: timeSpan (t0, t1), dimension, axis, origin."""
    if not path.is_file():
        raise InputError("no events table", path, "run sphFragmentationTree on the case first")
    ev = read_table(path, required=EVENT_COLUMNS)
    text = " ".join(ev.pop("comments"))
    meta = {}
    m = re.search(r"timeSpan (\S+) (\S+) dimension (\d)", text)
    a = re.search(r"axis (\S+ \S+ \S+) origin (\S+ \S+ \S+)", text)
    if not m or not a:
        raise InputError("no 'timeSpan ... dimension' and 'axis ... origin' comment lines", path,
                         "give the events.csv that sphFragmentationTree wrote")
    meta["span"] = (float(m.group(1)), float(m.group(2)))
    meta["dimension"] = int(m.group(3))
    try:
        meta["axis"], meta["origin"] = (np.array(cli.vector(g)) for g in a.groups())
    except argparse.ArgumentTypeError as e:
        raise InputError(f"the axis/origin comment is not two vectors ({e})", path,
                         "give the events.csv that sphFragmentationTree wrote") from None
    return ev, meta


def _edges(lo: float, hi: float, n: int, option: str) -> np.ndarray:
    if not hi > lo:
        raise InputError(f"an empty range [{lo:g}, {hi:g}] for {option}", None, f"set {option} (or give events)")
    return np.linspace(lo, hi, n + 1)


@cli.guard
def main(argv=None) -> int:
    ap = cli.parser("sph4foam.breakupActivity", __doc__)
    cli.add_case_options(ap)
    cli.add_time_options(ap)
    ap.add_argument("-events", "--events", type=Path, default=None,
                    help="the events table (default CASE/postProcessing/fragmentationTree/events.csv)")
    ap.add_argument("-kind", "--kind", choices=[*KINDS, "all"], default="breakup", help="the events counted")
    ap.add_argument("-nr", "--nr", type=int, default=20, help="radial cells (default 20)")
    ap.add_argument("-nz", "--nz", type=int, default=20, help="axial cells (default 20)")
    ap.add_argument("-rMax", "--rMax", type=float, default=None, help="outer radius (default: the farthest event)")
    ap.add_argument("-zMin", "--zMin", type=float, default=None, help="default: the lowest event")
    ap.add_argument("-zMax", "--zMax", type=float, default=None, help="default: the highest event")
    ap.add_argument("-axis", "--axis", type=cli.vector, default=None, help="the spray axis (default: the tree's)")
    ap.add_argument("-origin", "--origin", type=cli.vector, default=None, help="a point of the axis (default: the tree's)")
    ap.add_argument("-out", "--out", type=Path, default=None,
                    help="default CASE/postProcessing/breakupActivity")
    a = ap.parse_args(argv)
    if a.nr < 1 or a.nz < 1:
        raise InputError(f"-nr {a.nr} -nz {a.nz}: cells must be at least 1", None, "give e.g. -nr 20 -nz 20")
    path = a.events or a.case / "postProcessing" / "fragmentationTree" / "events.csv"
    ev, meta = read_events(path)
    axis = np.asarray(a.axis, dtype=float) if a.axis else meta["axis"]
    origin = np.asarray(a.origin, dtype=float) if a.origin else meta["origin"]
    if not np.linalg.norm(axis):
        raise InputError("-axis is the zero vector", None, "give the spray axis, e.g. -axis '(0 0 1)'")
    axis = axis / np.linalg.norm(axis)
    t0, t1 = meta["span"]
    if a.time or a.latestTime:
        ranges = cli.parse_time_ranges(a.time) if a.time else [(t1, t1)]
        t0, t1 = max(t0, min(r[0] for r in ranges)), min(t1, max(r[1] for r in ranges))
        keep = np.array([cli.time_selected(t, ranges) for t in ev["time"]], dtype=bool)
    else:
        keep = np.ones(len(ev["time"]), bool)
    if not t1 > t0:
        raise InputError(f"the frames span no time ({t0:g} to {t1:g})", path, "link at least two frames, check -time")
    if a.kind != "all":
        keep &= ev["kind"] == KINDS.index(a.kind)
    d = np.column_stack([ev["x"], ev["y"], ev["z"]])[keep] - origin
    z = d @ axis
    r = np.linalg.norm(d - z[:, None] * axis, axis=1)
    grid = Grid(_edges(0.0, a.rMax if a.rMax is not None else (r.max() if len(r) else 0.0), a.nr, "-rMax"),
                _edges(a.zMin if a.zMin is not None else (z.min() if len(z) else 0.0),
                       a.zMax if a.zMax is not None else (z.max() if len(z) else 0.0), a.nz, "-zMin/-zMax"),
                planar=meta["dimension"] == 2)
    act = activity(r, z, grid, t1 - t0)
    out = a.out or a.case / "postProcessing" / "breakupActivity"
    volume = "2 dr dz per unit depth" if grid.planar else "crown pi (r2^2 - r1^2) dz"
    _write(out, grid, act, [f"sphBreakupActivity of {path.resolve()}: {a.kind} events per volume and time",
                            f"timeSpan {t0!r} {t1!r}; volume: {volume}"])
    peak = np.unravel_index(np.argmax(act["N_phi"]), act["N_phi"].shape)
    rc, zc = 0.5 * (grid.r_edges[:-1] + grid.r_edges[1:]), 0.5 * (grid.z_edges[:-1] + grid.z_edges[1:])
    print(f"wrote {out}: activity.vtr, activity_rz.csv, axial.csv, radial.csv, activity.png")
    print(f"breakupActivity: {act['inside']} {a.kind} events in the grid ({len(r) - act['inside']} outside), "
          f"T = {t1 - t0:g} s, max N_phi = {act['N_phi'].max():.4g} at r = {rc[peak[0]]:.4g}, z = {zc[peak[1]]:.4g}")
    return 0


def _write(out: Path, grid: Grid, act: dict, comments) -> None:
    import pyvista as pv

    out.mkdir(parents=True, exist_ok=True)
    re_, ze = grid.r_edges, grid.z_edges
    R1, Z1 = np.meshgrid(re_[:-1], ze[:-1], indexing="ij")
    R2, Z2 = np.meshgrid(re_[1:], ze[1:], indexing="ij")
    write_table(out / "activity_rz.csv", {"rLo": R1.ravel(), "rHi": R2.ravel(), "zLo": Z1.ravel(), "zHi": Z2.ravel(),
                                          "count": act["count"].ravel(), "N_phi": act["N_phi"].ravel()}, comments)
    write_table(out / "axial.csv", {"zLo": ze[:-1], "zHi": ze[1:], "count": act["axial_count"],
                                    "N_phi": act["axial"]}, comments)
    write_table(out / "radial.csv", {"rLo": re_[:-1], "rHi": re_[1:], "count": act["radial_count"],
                                     "N_phi": act["radial"]}, comments)
    g = pv.RectilinearGrid(re_, ze, np.zeros(1))
    # VTK orders cells x fastest: (r, z) arrays go out transposed
    g.cell_data["N_phi"] = act["N_phi"].T.ravel()
    g.cell_data["count"] = act["count"].T.ravel()
    g.save(out / "activity.vtr")
    plt = pyplot()
    fig, ax = plt.subplots(1, 3, figsize=(12, 3.8))
    m = ax[0].pcolormesh(re_, ze, act["N_phi"].T, shading="flat")
    fig.colorbar(m, ax=ax[0], label=r"$N_\phi$ [1/(m$^2$ s) per m depth]" if grid.planar else r"$N_\phi$ [1/(m$^3$ s)]")
    ax[0].set(xlabel="r [m]", ylabel="z [m]", title="breakup activity")
    ax[1].step(ze, np.r_[act["axial"], act["axial"][-1:]], where="post")
    ax[1].set(xlabel="z [m]", ylabel=r"$N_\phi$", title="axial profile")
    ax[2].step(re_, np.r_[act["radial"], act["radial"][-1:]], where="post")
    ax[2].set(xlabel="r [m]", ylabel=r"$N_\phi$", title="radial profile")
    fig.tight_layout()
    fig.savefig(out / "activity.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
