"""Static drop: Laplace pressure and spurious currents of a relaxed square droplet.

For each case (one resolution), at the last written time: the drop radius from its
area (2D) or volume (3D), R = sqrt(A/pi) or (3V/(4 pi))^(1/3); the mean pressure of
the drop's core (r < R/2) minus that of the far gas (r > 1.5 R, in the periodic box);
the Young-Laplace jump sigma/R (2D) or 2 sigma/R (3D) from the validation CSV's
formula; the largest speed as a capillary number |u|max mu/sigma. Command line::

    python -m sph4foam.droplet laplace --case N25=dir --case N50=dir ... --sigma 1 --mu 0.2 \
        [--csv laplace_square_droplet.csv] [--out-csv X] [--out-png Y] [--tolerance 0.05 --check N50]
"""

from __future__ import annotations

import csv
import math
import sys

import numpy as np

from .particles import KIND_FLUID, read_particles, particle_series
from .runlog import cost_columns
from .common import cli
from .common.tables import read_table
from .common.plotting import pyplot

__all__ = ["laplace_of_case", "main"]


def _reference(path, dim):
    """(R/L, dp L/sigma) of the CSV's row for this dimension."""
    t = read_table(path, ("dim", "R_eq_over_L", "dp_L_over_sigma"))
    for d, r, dp in zip(t["dim"], t["R_eq_over_L"], t["dp_L_over_sigma"]):
        if int(d) == dim:
            return float(r), float(dp)
    raise cli.InputError(f"no row for dim {dim}", path, "give laplace_square_droplet.csv")


def laplace_of_case(case_dir, sigma, mu, drop_phase=0):
    t, path = particle_series(case_dir)[-1]
    p = read_particles(path)
    fluid = p["kind"] == KIND_FLUID
    dim = int(p["dimension"])
    dx = float(p["dx"])
    pts = p["points"][fluid][:, :dim]
    phase = p["phase"][fluid]
    drop = phase == drop_phase
    vol = p["volume"][fluid]
    centre = (pts[drop]*vol[drop, None]).sum(0)/vol[drop].sum()
    size = vol[drop].sum()
    R = math.sqrt(size/math.pi) if dim == 2 else (3*size/(4*math.pi))**(1/3)
    r = np.linalg.norm(pts - centre, axis=1)
    core = drop & (r < 0.5*R)
    far = (~drop) & (r > 1.5*R)
    dp = float(p["p"][fluid][core].mean() - p["p"][fluid][far].mean())
    exact = sigma/R if dim == 2 else 2*sigma/R
    umax = float(np.linalg.norm(p["U"][fluid], axis=1).max())
    # shape: spread of the drop boundary radius (particles of the drop with a gas neighbour
    # within 1.5 dx), relative to R
    from scipy.spatial import cKDTree
    tree = cKDTree(pts[~drop])
    edge = tree.query(pts[drop], k=1)[0] < 1.5*dx
    rb = r[drop][edge]
    return {"time": t, "dim": dim, "dx": dx, "R": R, "dp": dp, "dp_exact": exact,
            "error": dp/exact - 1, "Ca": umax*mu/sigma, "roundness": float(rb.std()/R), "n": int(fluid.sum())}


def cmd_laplace(args) -> int:
    rows = []
    for item in args.case:
        label, _, path = item.partition("=")
        r = laplace_of_case(path, args.sigma, args.mu)
        r["label"] = label
        r.update(cost_columns(path))
        rows.append(r)
    if args.csv:
        for r in rows:
            Rl, dpl = _reference(args.csv, r["dim"])
            r["reference"] = f"R/L {Rl}, dp L/sigma {dpl}"
    print("# Laplace pressure of the relaxed drop: core (r < R/2) minus far gas (r > 1.5 R);")
    print("# exact sigma/R (2D), 2 sigma/R (3D) with R from the drop's area/volume; Ca = |u|max mu/sigma")
    hdr = ["label", "dim", "dx", "particles", "time", "R", "dp", "dp_exact", "error", "Ca_max", "roundness",
           "kernel", "steps", "cpu_s"]
    print(" ".join(f"{h:>11s}" for h in hdr))
    for r in rows:
        vals = [r["label"], r["dim"], r["dx"], r["n"], r["time"], r["R"], r["dp"], r["dp_exact"], r["error"],
                r["Ca"], r["roundness"], r["kernel"], r["steps"], r["cpu_s"]]
        print(" ".join(f"{v:>11}" if isinstance(v, (str, int)) else f"{v:11.5g}" for v in vals))
    if args.out_csv:
        with open(args.out_csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(hdr)
            for r in rows:
                w.writerow([r["label"], r["dim"], r["dx"], r["n"], r["time"], r["R"], r["dp"], r["dp_exact"],
                            r["error"], r["Ca"], r["roundness"], r["kernel"], r["steps"], r["cpu_s"]])
    if args.out_png:
        plt = pyplot()
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        for dim, kern in sorted({(r["dim"], r["kernel"]) for r in rows}):
            sel = sorted((r for r in rows if r["dim"] == dim and r["kernel"] == kern), key=lambda r: r["dx"])
            dxs = [r["dx"] for r in sel]
            ax[0].plot(dxs, [abs(r["error"]) for r in sel], "o-", label=f"{dim}D {kern} |dp/dp_exact - 1|")
            ax[0].plot(dxs, [r["Ca"] for r in sel], "s--", label=f"{dim}D {kern} Ca = |u|max mu/sigma")
        if args.tolerance is not None:
            ax[0].axhline(args.tolerance, color="k", lw=0.8, ls=":", label="tolerance")
        ax[0].set_xscale("log"); ax[0].set_yscale("log"); ax[0].set_xlabel("dx"); ax[0].legend(fontsize=7)
        ax[0].set_title("Laplace-pressure error and spurious currents")
        # the finest 2D case (or the last case, a slice through its centre if 3D)
        pick = sorted((r["dx"], i) for i, r in enumerate(rows) if r["dim"] == 2 and r["kernel"] == rows[0]["kernel"])
        i = pick[0][1] if pick else len(rows) - 1
        t, path = particle_series(args.case[i].partition("=")[2])[-1]
        p = read_particles(path)
        fl = p["kind"] == KIND_FLUID
        if rows[i]["dim"] == 3:
            zc = np.median(p["points"][fl][:, 2])
            fl &= np.abs(p["points"][:, 2] - zc) < 0.5*rows[i]["dx"]
        c = p["points"][fl]
        sc = ax[1].scatter(c[:, 0], c[:, 1], c=p["p"][fl], s=4, cmap="viridis")
        fig.colorbar(sc, ax=ax[1], label="p")
        ax[1].set_aspect("equal"); ax[1].set_title(f"{rows[i]['label']} at t = {t:g}")
        fig.tight_layout()
        fig.savefig(args.out_png, dpi=120)
    if args.tolerance is not None:
        bad = [r for r in rows if (not args.check or r["label"] in args.check) and abs(r["error"]) > args.tolerance]
        for r in bad:
            print(f"FAIL {r['label']}: Laplace error {r['error']:+.3%} beyond {args.tolerance:.1%}", file=sys.stderr)
        return 1 if bad else 0
    return 0


@cli.guard
def main(argv=None) -> int:
    ap = cli.parser("sph4foam.droplet", __doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("laplace")
    c.add_argument("--case", action="append", required=True, type=cli.labelled, help="label=case_dir (coarse to fine)")
    c.add_argument("--sigma", type=float, required=True)
    c.add_argument("--mu", type=float, required=True)
    c.add_argument("--csv")
    c.add_argument("--out-csv")
    c.add_argument("--out-png")
    c.add_argument("--tolerance", type=float)
    c.add_argument("--check", action="append")
    return cmd_laplace(ap.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
