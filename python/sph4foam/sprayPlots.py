"""Figures and the VTK grid of sphSprayStatistics (matplotlib Agg; pyvista for map.vtr)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .common.plotting import pyplot
from .dropSize import rosin_rammler_cdf

__all__ = ["plot_dsd", "plot_radial", "plot_map", "plot_axial", "write_map_vtr"]

MAP_NAMES = ("count", "concentration", "SMD", "sphericity")


def _slice_label(edges, k) -> str:
    return f"[{edges[k]:.3g}, {edges[k + 1]:.3g})"


def plot_dsd(path: Path, edges, d_edges, dsd, fits) -> None:
    """Volume cumulative Q3 per slice (steps) and the fitted Rosin-Rammler law (lines)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4))
    rows = np.array(dsd).reshape(-1, 5)
    dd = np.linspace(0, d_edges[-1], 200)
    for k, fit in enumerate(fits):
        Q3 = rows[rows[:, 0] == k, 4]
        if not Q3.any():
            continue
        line = ax.step(d_edges[1:] * 1e6, Q3, where="post", lw=1, label=f"slice {_slice_label(edges, k)}")
        if np.isfinite(fit.X):
            ax.plot(dd * 1e6, rosin_rammler_cdf(dd, fit.X, fit.q), "--", lw=0.8, color=line[0].get_color())
    ax.set(xlabel="d [um]", ylabel="Q3 (volume cumulative)", title="drop sizes; dashed: Rosin-Rammler fits")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_radial(path: Path, edges, r_edges, radial) -> None:
    """Volume-weighted mean axial and radial droplet velocity against r, per slice."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    rows = np.array(radial).reshape(-1, 6)
    rc = 0.5 * (r_edges[:-1] + r_edges[1:]) * 1e3
    for k in range(len(edges) - 1):
        sel = rows[:, 0] == k
        for ax, col in zip(axes, (4, 5)):
            ax.plot(rc, rows[sel, col], "o-", ms=3, label=f"slice {_slice_label(edges, k)}")
    axes[0].set(xlabel="r [mm]", ylabel="U.axis [m/s]", title="axial velocity")
    axes[1].set(xlabel="r [mm]", ylabel="U.r [m/s]", title="radial velocity")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_map(path: Path, z_edges, r_edges, maps, dimension: int) -> None:
    """(r, z) maps of number concentration, SMD and mean sphericity."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(12, 4.5), sharey=True)
    unit = "1/m3" if dimension == 3 else "1/m2"
    for ax, m, title in zip(axes, maps[1:], (f"concentration [{unit}]", "SMD [m]", "sphericity")):
        im = ax.pcolormesh(r_edges * 1e3, z_edges * 1e3, np.ma.masked_invalid(m), shading="flat")
        fig.colorbar(im, ax=ax, shrink=0.8)
        ax.set(xlabel="r [mm]", title=title)
    axes[0].set_ylabel("s along the axis [mm]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_axial(path: Path, z_edges, axial) -> None:
    """Axial profiles of concentration, SMD and sphericity."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.5))
    zc = 0.5 * (z_edges[:-1] + z_edges[1:]) * 1e3
    for ax, m, title in zip(axes, axial[1:], ("concentration", "SMD [m]", "sphericity")):
        ax.plot(zc, m, "o-", ms=3)
        ax.set(xlabel="s [mm]", title=title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_map_vtr(path: Path, z_edges, r_edges, maps) -> None:
    """The (r, z) maps as a VTK rectilinear grid (x = r, y = s; cell data) for ParaView."""
    import pyvista as pv

    grid = pv.RectilinearGrid(np.asarray(r_edges, float), np.asarray(z_edges, float), np.zeros(1))
    for name, m in zip(MAP_NAMES, maps):
        grid.cell_data[name] = np.asarray(m, float).ravel()   # x (r) varies fastest, as m[z, r] ravels
    grid.save(str(path))
