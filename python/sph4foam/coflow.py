"""planarCoflowJet: a liquid sheet in a gas coflow, fed by inlets, drained by one outlet.

Measured on a case run by sphFoam (tutorials/planarCoflowJet), over t in [t0, t1]
(the last flow-through times), from the openBoundaryFlux rows
(postProcessing/massFlow/<start>/massFlow.dat) and the written particles:

per phase
    imbalance = |<in> - <out>| / <in>     the time means of the rates through all inlets
                                          of the phase and through the outlet: steady when
                                          the domain neither fills nor drains
    inflow    = <in> / <prescribed> - 1   what the inlets deliver
    count     = max |N(t) - <N>| / <N>    the fluid particles of the phase in the domain
    balance   = max |balance| / max M     the bookkeeping identity (round-off)
sheet
    thickness at x_mid: the liquid area within |x - x_mid| < 2 dx divided by 4 dx, per
    written time; mean, min and max over the window, against the inlet slot's width.

Command line::

    python -m sph4foam.coflow compare --case DIR --t0 0.02 --t1 0.04 --x-mid 0.003 --slot 4e-4
        [--tolerance-mass 0.01 --tolerance-count 0.01] [--out-csv F] [--out-png F]
"""

from __future__ import annotations

import csv
import sys

import numpy as np

from .massflow import inlet_phases, mass_failures, phase_rates, read_mass_flow
from .particles import KIND_FLUID, read_particles, particle_series
from .common import cli
from .common.plotting import pyplot

__all__ = ["phase_figures", "sheet_thickness", "main"]


def phase_figures(flow: dict, phase: str, t0: float, t1: float, inlets: list[str]) -> dict:
    """phase_rates of one phase (through its inlets), with the count's largest deviation from its mean."""
    f = phase_rates(flow, phase, t0, t1, inlets)
    N = flow["N_" + phase][f.pop("sel")]
    f["count"] = float(np.max(np.abs(N - N.mean())) / N.mean())
    f["N_mean"] = float(N.mean())
    return f


def sheet_thickness(case_dir, x_mid: float, t0: float, t1: float, liquid: int = 0):
    times, thick = [], []
    for t, path in particle_series(case_dir):
        if t < t0 - 1e-12 or t > t1 + 1e-12:
            continue
        d = read_particles(path)
        dx = float(d["dx"])
        sel = (d["kind"] == KIND_FLUID) & (d["phase"] == liquid) & (np.abs(d["points"][:, 0] - x_mid) < 2 * dx)
        area = float(np.sum(d["mass"][sel] / d["rho"][sel]))
        times.append(t)
        thick.append(area / (4 * dx))
    return np.array(times), np.array(thick)


def cmd_compare(a) -> int:
    flow = read_mass_flow(a.case)
    inlets = inlet_phases(a.case)
    phases = [k[2:] for k in flow if k.startswith("M_")]
    ok = True
    rows = []
    print(f"planarCoflowJet {a.case}: t in [{a.t0}, {a.t1}]")
    for ph in phases:
        f = phase_figures(flow, ph, a.t0, a.t1, inlets.get(ph, []))
        rows.append({"phase": ph, **f})
        print(f"  {ph:8s} in {f['in']:.6g}  out {f['out']:.6g}  prescribed {f['prescribed']:.6g}  imbalance "
              f"{f['imbalance']:.2e}  inflow {f['inflow']:+.2e}  N {f['N_mean']:.0f} (max dev {f['count']:.2e})  "
              f"bookkeeping {f['balance']:.1e}")
        for line in mass_failures(f, a.tolerance_mass, f"{ph} "):
            print(line)
            ok = False
        if a.tolerance_count is not None and not f["count"] <= a.tolerance_count:
            print(f"FAILED: {ph} particle count varies by {f['count']:.2e} > {a.tolerance_count}")
            ok = False
    t, h = sheet_thickness(a.case, a.x_mid, a.t0, a.t1)
    if len(h):
        print(f"  sheet thickness at x = {a.x_mid:g}: mean {h.mean():.4g} (min {h.min():.4g}, max {h.max():.4g}), "
              f"inlet slot {a.slot:g}")
    if a.out_csv:
        with open(a.out_csv, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    if a.out_png and len(h):
        plt = pyplot()
        fig, ax = plt.subplots(1, 2, figsize=(9, 3.5))
        for ph in phases:
            ax[0].plot(flow["Time"], flow["N_" + ph] / np.mean(flow["N_" + ph][-5:]), label=f"N {ph}")
        ax[0].set_xlabel("t [s]")
        ax[0].set_ylabel("N / final mean")
        ax[0].legend()
        ax[1].plot(t, h / a.slot, "o-")
        ax[1].set_xlabel("t [s]")
        ax[1].set_ylabel(f"sheet thickness at x = {a.x_mid:g} / slot")
        fig.tight_layout()
        fig.savefig(a.out_png, dpi=120)
    if ok and (a.tolerance_mass is not None or a.tolerance_count is not None):
        print("PASSED")
    return 0 if ok else 1


@cli.guard
def main(argv=None) -> int:
    p = cli.parser("sph4foam.coflow", __doc__)
    sub = p.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("compare")
    c.add_argument("--case", required=True)
    c.add_argument("--t0", type=float, required=True)
    c.add_argument("--t1", type=float, required=True)
    c.add_argument("--x-mid", type=float, default=0.003)
    c.add_argument("--slot", type=float, default=4e-4)
    c.add_argument("--out-csv")
    c.add_argument("--out-png")
    c.add_argument("--tolerance-mass", type=float)
    c.add_argument("--tolerance-count", type=float)
    return cmd_compare(p.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
