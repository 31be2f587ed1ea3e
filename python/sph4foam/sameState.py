"""Compare the particle states of two runs of one case, particle by particle (by id).

A parallel run and the serial run of the same case agree bit for bit (the solver's
sums do not depend on the decomposition: see docs/design/mpi.md), so the default
test is exact equality of every point array, the positions, the time, ``nextId``
and ``boundaryState``. ``--rtol`` relaxes it for runs that are not meant to agree
exactly (e.g. a different build).

Usage::

    python -m sph4foam.sameState CASE_A CASE_B [--times all|latest|T1,T2] [--rtol R]

Exit status 0 when every compared time agrees, 1 otherwise; one line per time.
"""

from __future__ import annotations

import sys
from pathlib import Path

import h5py
import numpy as np

from .particles import read_particles, time_series
from .common import cli


def state_by_id(path) -> tuple[dict, float]:
    """Every point array, the points and the restart attributes, sorted by particle id."""
    p = read_particles(path)
    order = np.argsort(p["point_data"]["id"], kind="stable")
    out = {"points": p["points"][order]}
    out.update({k: v[order] for k, v in p["point_data"].items()})
    with h5py.File(path, "r") as f:
        a = f["sph4foam"].attrs
        out["nextId"] = np.asarray(a["nextId"]) if "nextId" in a else np.asarray(-1)
        out["boundaryState"] = np.asarray(a["boundaryState"]) if "boundaryState" in a else np.zeros(0)
    return out, p["time"]


def differences(a_path, b_path, rtol: float = 0.0) -> list[str]:
    """What differs between two particle files (empty: the same state)."""
    a, ta = state_by_id(a_path)
    b, tb = state_by_id(b_path)
    out = []
    if ta != tb:
        out.append(f"time {ta!r} vs {tb!r}")
    if a.keys() != b.keys():
        out.append(f"arrays {sorted(a.keys() ^ b.keys())} in one file only")
    for k in sorted(a.keys() & b.keys()):
        x, y = a[k], b[k]
        if x.shape != y.shape:
            out.append(f"{k}: shape {x.shape} vs {y.shape}")
            continue
        same = np.array_equal(x, y) if rtol == 0 else np.allclose(x, y, rtol=rtol, atol=0)
        if not same:
            d = np.max(np.abs(x.astype(float) - y.astype(float))) if x.size else 0.0
            out.append(f"{k}: max |diff| {d:.3e} (scale {np.max(np.abs(x)) if x.size else 0:.3e})")
    return out


@cli.guard
def main(argv=None) -> int:
    ap = cli.parser("sph4foam.sameState", __doc__)
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    ap.add_argument("--times", default="all", help="all (the times both cases hold), latest, or a list T1,T2")
    ap.add_argument("--rtol", type=float, default=0.0, help="relative tolerance (default 0: bit for bit)")
    args = ap.parse_args(argv)
    ta = {round(t, 12): p for t, p in time_series(args.a)}
    tb = {round(t, 12): p for t, p in time_series(args.b)}
    common = sorted(set(ta) & set(tb))
    if args.times == "latest":
        common = common[-1:]
    elif args.times != "all":
        want = [round(float(t), 12) for t in args.times.split(",")]
        missing = [t for t in want if t not in common]
        if missing:
            print(f"times {missing} are not written in both {args.a} and {args.b}", file=sys.stderr)
            return 1
        common = want
    if not common:
        print(f"no written time common to {args.a} and {args.b}", file=sys.stderr)
        return 1
    bad = 0
    for t in common:
        d = differences(ta[t], tb[t], args.rtol)
        n = read_particles(ta[t], validate=False)["n_points"]
        what = "bit for bit" if args.rtol == 0 else f"within rtol {args.rtol:g}"
        print(f"time {t:g}: {n} particles, " + (f"the same {what}" if not d else "DIFFERENT: " + "; ".join(d)))
        bad += bool(d)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
