"""The figures of sphCompare: the measures against time, and both fields side by side."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .common.plotting import pyplot

__all__ = ["plot_series", "plot_fields"]


def plot_series(path, rows, title: str) -> Path:
    """compare.png: L1, interface distances, front and column height against time."""
    plt = pyplot()
    t = np.array([r["time"] for r in rows])
    col = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    fig, ax = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    ax[0, 0].plot(t, col["L1"], "o-", label="L1 per mesh volume")
    ax[0, 0].plot(t, col["L1_liquid"], "s--", label="L1 per VOF liquid volume")
    ax[0, 0].set_ylabel("L1 of alpha")
    ax[0, 1].plot(t, col["d_mean"] * 1e3, "o-", label="mean")
    ax[0, 1].plot(t, col["d_max"] * 1e3, "s--", label="max (Hausdorff)")
    ax[0, 1].set_ylabel("interface distance [mm]")
    for a, key, name in ((ax[1, 0], "front", "surge front x"), (ax[1, 1], "height", "column height y")):
        a.plot(t, col[f"{key}_vof"] * 1e3, "k-", label="VOF")
        a.plot(t, col[f"{key}_sph"] * 1e3, "o", color="C3", label="SPH on the VOF mesh")
        a.set_ylabel(f"{name} [mm]")
        a.set_xlabel("t [s]")
    for a in ax.ravel():
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def plot_fields(path, vof_case, fields: dict, field: str, sph_field: str) -> Path | None:
    """fields.png: per time a row of alpha VOF | alpha SPH | difference, drawn on the mesh's
    own cells (2D meshes only; a 3D mesh writes no picture)."""
    from matplotlib.collections import PolyCollection

    from .common.cli import InputError
    from .common.foamfields import plane_cells

    try:
        polys, _ = plane_cells(vof_case)
    except InputError:
        return None
    plt = pyplot()
    lo = np.min([p.min(axis=0) for p in polys], axis=0)
    hi = np.max([p.max(axis=0) for p in polys], axis=0)
    aspect = (hi[1] - lo[1]) / (hi[0] - lo[0])
    fig, axes = plt.subplots(len(fields), 3, figsize=(13, 0.5 + 4.2 * aspect * len(fields) + 0.6), squeeze=False)
    for row, (name, (a_vof, a_sph)) in zip(axes, fields.items()):
        for a, values, label, cmap, lim in ((row[0], a_vof, field, "Blues", (0, 1)),
                                            (row[1], a_sph, sph_field, "Blues", (0, 1)),
                                            (row[2], a_sph - a_vof, "alphaDiff = SPH - VOF", "RdBu_r", (-1, 1))):
            pc = PolyCollection(polys, array=values, cmap=cmap, edgecolors="none")
            pc.set_clim(*lim)
            a.add_collection(pc)
            a.set_xlim(lo[0], hi[0])
            a.set_ylim(lo[1], hi[1])
            a.set_aspect("equal")
            a.set_title(f"{label}, t = {name} s", fontsize=9)
            a.tick_params(labelsize=7)
            fig.colorbar(pc, ax=a, shrink=0.8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)
