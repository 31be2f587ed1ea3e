"""The CSV and the figure of sph4foam.dropletsVOF compare."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .common.foamfields import write_atomic
from .common.plotting import pyplot

__all__ = ["write_comparison", "plot_comparison"]


def write_comparison(path, res: dict, series: dict) -> Path:
    """Per bin (the VOF's, full diameters): counts and volume fractions of both; the
    summary (N, volume, SMD) and the drop counts per time as '#' lines."""
    out = [f"# droplets against VOF at t = {res['time']:.10g}: SPH droplets in the bins of "
           "regionSizeDistribution (full diameters), volume-weighted"]
    for side in ("sph", "vof"):
        out.append(f"# {side}: N {res['N_' + side]}, volume {res['V_' + side]:.6g}, SMD {res['SMD_' + side]:.6g}")
    if res["outside_sph"]:
        out.append(f"# sph: {res['outside_sph']} drops outside the bins (counted in N, not in the bins)")
    for side in ("sph", "vof"):
        out.append(f"# drops per time, {side}: " + " ".join(
            f"{t:g}:{n}" for t, n in zip(series["t_" + side], series["N_" + side])))
    out.append("d_lo,d_hi,count_sph,count_vof,volume_fraction_sph,volume_fraction_vof")
    for d, cs, cv, fs, fv in zip(res["d"], res["count_sph"], res["count_vof"], res["vfrac_sph"], res["vfrac_vof"]):
        out.append(f"{d - res['width'] / 2:.6g},{d + res['width'] / 2:.6g},{int(cs)},{int(cv)},{fs:.6g},{fv:.6g}")
    return write_atomic(path, "\n".join(out) + "\n")


def plot_comparison(path, res: dict, series: dict) -> Path:
    """Left: the volume-weighted distributions (same bins); right: drops against time."""
    plt = pyplot()
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    used = np.nonzero((res["count_sph"] + res["count_vof"]) > 0)[0]
    lo, hi = (used.min() - 2, used.max() + 3) if used.size else (0, len(res["d"]))
    sel = slice(max(lo, 0), min(hi, len(res["d"])))
    w = res["width"]
    a.bar(res["d"][sel] - w / 4, res["vfrac_sph"][sel], width=w / 2, color="C3",
          label=f"SPH droplets: N {res['N_sph']}, SMD {res['SMD_sph']:.3g}")
    a.bar(res["d"][sel] + w / 4, res["vfrac_vof"][sel], width=w / 2, color="C0",
          label=f"interFoam regionSizeDistribution: N {res['N_vof']}, SMD {res['SMD_vof']:.3g}")
    a.set_xlabel("drop diameter d / R")
    a.set_ylabel("fraction of the drop volume per bin")
    a.set_title(f"t = {res['time']:g}", fontsize=10)
    a.legend(fontsize=8)
    b.step(series["t_sph"], series["N_sph"], where="post", color="C3", label="SPH")
    b.step(series["t_vof"], series["N_vof"], where="post", color="C0", ls="--", label="interFoam")
    b.set_xlabel("t sqrt(sigma / (rho R^3))")
    b.set_ylabel("number of drops")
    b.legend(fontsize=8)
    for ax in (a, b):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)
