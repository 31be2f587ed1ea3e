"""The openBoundaryFlux function object's output: postProcessing/<name>/<start>/massFlow.dat.

read_mass_flow   every column of every start-time file, in time order (restarts joined)
inlet_phases     {phase: [inlet patch names]} from the '# patch' header lines
phase_rates      over the rows in (t0, t1], the time means of one phase's rates:
                     in          through its inlets (the columns in_<inlet>)
                     out         through the outlets (out_<outlet>_<phase>)
                     prescribed  rho0 ramp Ubar A of its inlets
                     imbalance = |in - out| / in,  inflow = in / prescribed - 1
                     balance   = max |balance_<phase>| / max M_<phase> (the bookkeeping, round-off)
                 and the selected rows (sel) for further figures
mass_failures    the messages of what phase_rates' figures fail: imbalance or inflow above a
                 tolerance (None: not checked), the bookkeeping above 1e-9 (always)
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from .common import cli
from .common.cli import InputError

__all__ = ["read_mass_flow", "inlet_phases", "phase_rates", "mass_failures"]


def _files(case_dir, name: str) -> list[Path]:
    if not Path(case_dir).is_dir():
        raise InputError("no such case directory", case_dir, "give the case directory")
    base = Path(case_dir) / "postProcessing" / name
    files = sorted((f for f in base.glob("*/massFlow.dat") if _time_or_none(f.parent.name) is not None),
                   key=lambda p: float(p.parent.name))
    if not files:
        raise InputError("no <start time>/massFlow.dat", base,
                         "add the openBoundaryFlux function object to controlDict and run the case")
    return files


def _time_or_none(name: str):
    try:
        return float(name)
    except ValueError:
        return None


def read_mass_flow(case_dir, name: str = "massFlow") -> dict:
    """Columns of every massFlow.dat of the function object, in time order (restarts joined)."""
    header, rows = None, []
    for f in _files(case_dir, name):
        for n, line in enumerate(f.read_text().splitlines(), 1):
            if line.startswith("# Time"):
                header = line[2:].split("\t")
            elif line and not line.startswith("#"):
                try:
                    rows.append([float(v) for v in line.split("\t")])
                except ValueError:
                    raise InputError(f"line {n} holds a value that is not a number", f,
                                     "the file is damaged: rerun the case") from None
                if header is None or len(rows[-1]) != len(header):
                    raise InputError(f"line {n} has {len(rows[-1])} values for the "
                                     f"{len(header or [])} columns of the '# Time' header", f,
                                     "the file is damaged or truncated: rerun the case")
    if not rows:
        raise InputError("no rows", f, "run the case further (the function object writes every step)")
    data = np.array(rows)
    data = data[np.argsort(data[:, 0], kind="stable")]
    return {k: data[:, i] for i, k in enumerate(header)}


def inlet_phases(case_dir, name: str = "massFlow") -> dict[str, list[str]]:
    """{phase: [inlet patch names]} from the '# patch <name> inlet, phase <phase>' header lines."""
    out: dict[str, list[str]] = {}
    for line in _files(case_dir, name)[0].read_text().splitlines():
        if line.startswith("# patch ") and " inlet, phase " in line:
            patch = line.split()[2]
            phase = line.split(" inlet, phase ")[1].split(",")[0].strip()
            out.setdefault(phase, []).append(patch)
    return out


def phase_rates(flow: dict, phase: str, t0: float, t1: float, inlets: list[str] | None = None) -> dict:
    """Time means over the rows in (t0, t1] (see the module docstring). inlets: the phase's
    inlet patches; None: every inlet (a single-phase case)."""
    t = flow["Time"]
    sel = (t > t0 + 1e-12) & (t <= t1 + 1e-12)
    if not sel.any():
        raise InputError(f"no massFlow rows in ({t0}, {t1}]", "postProcessing/massFlow",
                         f"the rows cover t in [{t.min():g}, {t.max():g}]: give --t0/--t1 inside it")
    dt = np.diff(np.concatenate([[t0], t[sel]]))
    mean = lambda k: float(np.sum(flow[k][sel] * dt) / np.sum(dt))
    patches = [k[3:] for k in flow if k.startswith("in_") and (inlets is None or k[3:] in inlets)]
    ins = sum(mean("in_" + p) for p in patches)
    prescribed = sum(mean("prescribed_" + p) for p in patches)
    outs = sum(mean(k) for k in flow if k.startswith("out_") and k.endswith("_" + phase))
    return {
        "in": ins, "out": outs, "prescribed": prescribed,
        "imbalance": abs(ins - outs) / ins if ins else float("nan"),
        "inflow": ins / prescribed - 1 if prescribed else float("nan"),
        "balance": float(np.max(np.abs(flow["balance_" + phase])) / np.max(flow["M_" + phase])),
        "sel": sel,
    }


def mass_failures(m: dict, tolerance: float | None, label: str = "") -> list[str]:
    """What of phase_rates' figures m fails (see the module docstring); [] when all hold."""
    out = []
    if tolerance is not None:
        for k in ("imbalance", "inflow"):
            if not abs(m[k]) <= tolerance:
                out.append(f"FAILED: {label}mass {k} {m[k]:.2e} > {tolerance}")
    if not m["balance"] <= 1e-9:
        out.append(f"FAILED: {label}bookkeeping balance {m['balance']:.1e}: a particle was created or lost uncounted")
    return out


@cli.guard
def main(argv=None) -> int:
    ap = cli.parser("sph4foam.massflow", __doc__,
                    "The mass flow of an open-boundary case, per phase, from the openBoundaryFlux rows.\n\n"
                    "    python -m sph4foam.massflow CASE [--name massFlow] [--t0 T0 --t1 T1] [--tolerance TOL]")
    ap.add_argument("case", help="case directory (postProcessing/<name>/<start>/massFlow.dat)")
    ap.add_argument("--name", default="massFlow", help="name of the function object (default massFlow)")
    ap.add_argument("--t0", type=float, help="window start (default: the first row)")
    ap.add_argument("--t1", type=float, help="window end (default: the last row)")
    ap.add_argument("--tolerance", type=float, help="on the imbalance and the inflow (exit 1 beyond it)")
    a = ap.parse_args(argv)
    flow = read_mass_flow(a.case, a.name)
    inlets = inlet_phases(a.case, a.name)
    t = flow["Time"]
    t0 = t[0] - 1e-12 if a.t0 is None else a.t0
    t1 = t[-1] if a.t1 is None else a.t1
    bad = []
    print(f"{a.case}: {len(t)} rows, t in [{t[0]:g}, {t[-1]:g}]; means over ({t0:g}, {t1:g}]")
    for ph in [k[2:] for k in flow if k.startswith("M_")]:
        m = phase_rates(flow, ph, t0, t1, inlets.get(ph) if inlets else None)
        print(f"  {ph:8s} in {m['in']:.6g}  out {m['out']:.6g}  prescribed {m['prescribed']:.6g}  imbalance "
              f"{m['imbalance']:.2e}  inflow {m['inflow']:+.2e}  bookkeeping {m['balance']:.1e}")
        bad += mass_failures(m, a.tolerance, f"{ph} ")
    for line in bad:
        print(line)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
