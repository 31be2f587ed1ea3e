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

from pathlib import Path

import numpy as np

__all__ = ["read_mass_flow", "inlet_phases", "phase_rates", "mass_failures"]


def _files(case_dir, name: str) -> list[Path]:
    base = Path(case_dir) / "postProcessing" / name
    files = sorted(base.glob("*/massFlow.dat"), key=lambda p: float(p.parent.name))
    if not files:
        raise SystemExit(f"{base}: no massFlow.dat (is the openBoundaryFlux function object in controlDict?)")
    return files


def read_mass_flow(case_dir, name: str = "massFlow") -> dict:
    """Columns of every massFlow.dat of the function object, in time order (restarts joined)."""
    header, rows = None, []
    for f in _files(case_dir, name):
        for line in f.read_text().splitlines():
            if line.startswith("# Time"):
                header = line[2:].split("\t")
            elif line and not line.startswith("#"):
                rows.append([float(v) for v in line.split("\t")])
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
        raise SystemExit(f"no massFlow rows in ({t0}, {t1}]")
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
