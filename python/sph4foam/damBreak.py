"""Dam break (Martin & Moyce 1952): compare surge-front curves with the experiment.

::

    python -m sph4foam.damBreak compare \\
        [--experiment tutorials/resources/validation/dam_break_martin_moyce1952_front.csv] \\
        --series interFoam=tutorials/damBreak/interFoam/postProcessing/front.csv \\
        --series sph=front_sph.csv \\
        --shift 0.15 --Tmax 2.5 --out-csv compare.csv --out-png compare.png \\
        [--tolerance 0.05 --check sph]

Each series (CSV with columns ``t,T,Z_over_a``) is interpolated linearly in T to
the experiment's T points (no extrapolation: points outside the simulated range
are left out). Errors are relative to the experiment, ``(Z_sim - Z_exp)/Z_exp``.

Gate-shift convention: the experiment lags the simulations (the gate takes time to
open), so the *shifted* comparison takes the simulation at ``T - shift`` against
the experiment at ``T``; in the plot the shifted curve is the simulation drawn at
``T_sim + shift``.

Exit status: 0; 1 when ``--tolerance`` is given and a checked series (``--check
LABEL``, repeatable; all series when no ``--check`` is given) has a shifted max abs
relative error above it for T <= Tmax, or no comparable point; 2 on bad usage.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

import numpy as np

from .front import A_DEFAULT, G_DEFAULT, read_front_csv
from .runlog import run_cost
from .common import cli
from .common.tables import read_table
from .common.plotting import pyplot

__all__ = ["read_experiment", "compare_series", "summary", "main"]

# the validation data of the repository ($SPH4FOAM_VALIDATION, as bin/tools/RunFunctions sets it)
VALIDATION = Path(os.environ.get("SPH4FOAM_VALIDATION",
                                 Path(__file__).resolve().parents[2] / "tutorials" / "resources" / "validation"))
DEFAULT_EXPERIMENT = str(VALIDATION / "dam_break_martin_moyce1952_front.csv")


def read_experiment(path) -> dict:
    """Experiment CSV (``#`` comment lines, then a header): ``{"T", "Z_over_a", "comments"}``.

    The time column is ``T`` or ``T_MM`` (``T = t sqrt(2g/a)``), the front ``Z_over_a``.
    """
    cols = read_table(path, (("T", "T_MM"), "Z_over_a"))
    tcol = next(c for c in ("T", "T_MM") if c in cols)
    order = np.argsort(cols[tcol], kind="stable")
    return {"T": cols[tcol][order], "Z_over_a": cols["Z_over_a"][order], "comments": cols["comments"]}


def _interp(T_sim, Z_sim, T_query):
    T_sim = np.asarray(T_sim, dtype=float)
    Z_sim = np.asarray(Z_sim, dtype=float)
    T_query = np.asarray(T_query, dtype=float)
    if T_sim.size == 0:
        return np.full(T_query.shape, math.nan)
    out = np.interp(T_query, T_sim, Z_sim)
    outside = (T_query < T_sim[0] - 1e-12) | (T_query > T_sim[-1] + 1e-12)
    out[outside] = math.nan
    return out


def compare_series(T_exp, Z_exp, T_sim, Z_sim, shift: float = 0.0, Tmax: float = math.inf) -> dict:
    """Per-point comparison of one simulated curve with the experiment.

    Returns arrays over the experimental points with ``T_exp <= Tmax``: ``T``,
    ``Z_exp``, ``Z_sim`` (simulation at T), ``err`` (relative), ``Z_sim_shifted``
    (simulation at ``T - shift``), ``err_shifted``.
    """
    T_exp = np.asarray(T_exp, dtype=float)
    Z_exp = np.asarray(Z_exp, dtype=float)
    sel = T_exp <= Tmax + 1e-12
    T = T_exp[sel]
    Ze = Z_exp[sel]
    Zs = _interp(T_sim, Z_sim, T)
    Zss = _interp(T_sim, Z_sim, T - shift)
    return {
        "T": T,
        "Z_exp": Ze,
        "Z_sim": Zs,
        "err": (Zs - Ze) / Ze,
        "Z_sim_shifted": Zss,
        "err_shifted": (Zss - Ze) / Ze,
    }


def summary(cmp: dict) -> dict:
    """max and mean abs relative error (NaN points left out), and point counts."""
    out = {}
    for key, name in (("err", "unshifted"), ("err_shifted", "shifted")):
        e = np.abs(cmp[key])
        e = e[np.isfinite(e)]
        out[name] = {
            "max": float(e.max()) if e.size else math.nan,
            "mean": float(e.mean()) if e.size else math.nan,
            "n": int(e.size),
        }
    return out


def _fmt(v, spec="8.4f"):
    if np.isfinite(v):
        return format(v, spec)
    width = int("".join(ch for ch in spec.split(".")[0] if ch.isdigit()) or 0)
    return "nan".rjust(width)


def _csv(v):
    return f"{v:.6g}" if np.isfinite(v) else "nan"


def _plot(path, exp, curves, shift, Tmax, title):
    plt = pyplot()

    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(exp["T"], exp["Z_over_a"], "ko", mfc="none", label="Martin & Moyce (1952)")
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (label, c) in enumerate(curves.items()):
        col = colours[i % len(colours)]
        ax.plot(c["T"], c["Z_over_a"], "-", color=col, label=label)
        if shift:
            ax.plot(np.asarray(c["T"]) + shift, c["Z_over_a"], "--", color=col,
                    label=f"{label}, shifted +{shift:g} in T")
    if np.isfinite(Tmax):
        ax.axvline(Tmax, color="0.6", lw=0.8, ls=":")
    Tlim = max([float(np.max(exp["T"]))] + [float(np.max(c["T"])) + shift for c in curves.values() if len(c["T"])])
    ax.set_xlim(0, Tlim * 1.02)
    ax.set_xlabel(r"$T = t\,\sqrt{2g/a}$")
    ax.set_ylabel(r"$Z/a$ (surge front)")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize="small")
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _parse_series(items):
    out = {}
    for item in items:
        if "=" not in item:
            raise argparse.ArgumentTypeError(f"--series needs label=path, got {item!r}")
        label, path = item.split("=", 1)
        label = label.strip()
        if not label:
            raise argparse.ArgumentTypeError(f"--series needs a label: {item!r}")
        out[label] = path
    return out


def cmd_compare(args) -> int:
    try:
        series = _parse_series(args.series)
    except argparse.ArgumentTypeError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    unknown = [c for c in args.check if c not in series]
    if unknown:
        print(f"error: --check {unknown} not among the series {list(series)}", file=sys.stderr)
        return 2
    exp = read_experiment(args.experiment)
    curves = {label: read_front_csv(path, args.a, args.g) for label, path in series.items()}
    results = {label: compare_series(exp["T"], exp["Z_over_a"], c["T"], c["Z_over_a"], args.shift, args.Tmax)
               for label, c in curves.items()}
    sums = {label: summary(r) for label, r in results.items()}

    header = [
        f"dam break surge front vs Martin & Moyce (1952): {args.experiment}",
        "relative error = (Z_sim - Z_exp) / Z_exp at the experimental T points with T <= "
        f"{args.Tmax:g}; simulation linearly interpolated in T, no extrapolation (nan outside)",
        f"gate shift = {args.shift:g}: shifted columns compare the simulation at T - {args.shift:g} "
        "with the experiment at T (the experiment lags: gate opening)",
    ]
    for label, s in sums.items():
        u, sh = s["unshifted"], s["shifted"]
        header.append(
            f"{label}: unshifted max {u['max']:.4f} mean {u['mean']:.4f} (n={u['n']}); "
            f"shifted max {sh['max']:.4f} mean {sh['mean']:.4f} (n={sh['n']})"
        )

    # ---- stdout
    for h in header:
        print("# " + h)
    for label, r in results.items():
        print(f"\n[{label}]  {series[label]}")
        print(f"{'T':>6} {'Z_exp':>7} {'Z_sim':>8} {'err':>8} {'Z_sim(T-s)':>10} {'err_s':>8}")
        for i in range(len(r["T"])):
            print(f"{r['T'][i]:6.2f} {r['Z_exp'][i]:7.3f} {_fmt(r['Z_sim'][i])} {_fmt(r['err'][i], '+8.4f')} "
                  f"{_fmt(r['Z_sim_shifted'][i], '10.4f')} {_fmt(r['err_shifted'][i], '+8.4f')}")
        s = sums[label]
        print(f"  |err| unshifted: max {s['unshifted']['max']:.4f} mean {s['unshifted']['mean']:.4f};"
              f"  shifted by {args.shift:g}: max {s['shifted']['max']:.4f} mean {s['shifted']['mean']:.4f}")

    # ---- CSV
    if args.out_csv:
        p = Path(args.out_csv)
        p.parent.mkdir(parents=True, exist_ok=True)
        with open(p, "w") as fh:
            for h in header:
                fh.write("# " + h + "\n")
            fh.write("series,T_exp,Z_exp,Z_sim,rel_err,Z_sim_shifted,rel_err_shifted\n")
            for label, r in results.items():
                for i in range(len(r["T"])):
                    fh.write(",".join([label, _csv(r["T"][i]), _csv(r["Z_exp"][i]), _csv(r["Z_sim"][i]),
                                       _csv(r["err"][i]), _csv(r["Z_sim_shifted"][i]),
                                       _csv(r["err_shifted"][i])]) + "\n")
        print(f"\nwrote {p}")
    if args.out_png:
        title = args.title or f"Dam break surge front (gate shift {args.shift:g})"
        _plot(args.out_png, exp, curves, args.shift, args.Tmax, title)
        print(f"wrote {args.out_png}")

    # ---- speed/accuracy summary: one row per series, with the run's cost when the
    # front CSV sits in <case>/postProcessing/ beside the case's log.sphFoam
    rows = []
    for label, path in series.items():
        cost = run_cost(Path(path).resolve().parent.parent, missing_ok=True)   # blanks for interFoam
        s = sums[label]
        rows.append([label] + ["" if cost[k] is None else cost[k] for k in ("kernel", "particles", "steps", "cpu_s")]
                    + [f"{s['unshifted']['max']:.4f}", f"{s['unshifted']['mean']:.4f}",
                     f"{s['shifted']['max']:.4f}", f"{s['shifted']['mean']:.4f}"])
    cols = ["series", "kernel", "particles", "steps", "cpu_s", "max_err", "mean_err", "max_err_shifted",
            "mean_err_shifted"]
    print("\n# speed/accuracy (CPU seconds of sphFoam, all threads)")
    print(" ".join(f"{c:>16s}" for c in cols))
    for r in rows:
        print(" ".join(f"{str(v):>16s}" for v in r))
    if args.out_summary:
        with open(args.out_summary, "w") as fh:
            fh.write(",".join(cols) + "\n")
            for r in rows:
                fh.write(",".join(str(v) for v in r) + "\n")
        print(f"wrote {args.out_summary}")

    # ---- tolerance
    status = 0
    if args.tolerance is not None:
        checked = args.check or list(series)
        for label in checked:
            s = sums[label]["shifted"]
            if s["n"] == 0 or not (s["max"] <= args.tolerance):
                print(f"FAIL {label}: shifted max abs relative error {s['max']:.4f} > tolerance "
                      f"{args.tolerance:g} (T <= {args.Tmax:g}, n={s['n']})")
                status = 1
            else:
                print(f"PASS {label}: shifted max abs relative error {s['max']:.4f} <= tolerance "
                      f"{args.tolerance:g}")
    return status


def _parser():
    p = cli.parser("sph4foam.damBreak", __doc__)
    sub = p.add_subparsers(dest="command", required=True)
    c = sub.add_parser("compare", help="compare front curves (CSV t,T,Z_over_a) with the experiment")
    c.add_argument("--experiment", default=DEFAULT_EXPERIMENT,
                   help=f"experiment CSV (columns T_MM or T, Z_over_a; default {DEFAULT_EXPERIMENT})")
    c.add_argument("--series", action="append", default=[], required=True, metavar="LABEL=CSV",
                   help="a simulated front curve (repeatable)")
    c.add_argument("--shift", type=float, default=0.15,
                   help="gate shift in T: simulation at T - shift vs experiment at T (default 0.15)")
    c.add_argument("--Tmax", type=float, default=2.5, help="compare experimental points T <= Tmax (default 2.5)")
    c.add_argument("--out-csv", default=None, help="write the table to this CSV")
    c.add_argument("--out-png", default=None, help="write the plot to this PNG")
    c.add_argument("--out-summary", default=None,
                   help="write the speed/accuracy summary (cost from each case's log.sphFoam, errors) to this CSV")
    c.add_argument("--title", default=None, help="plot title")
    c.add_argument("--tolerance", type=float, default=None,
                   help="max allowed shifted abs relative error of checked series (exit 1 if exceeded)")
    c.add_argument("--check", action="append", default=[], metavar="LABEL",
                   help="series checked against --tolerance (repeatable; default: all)")
    c.add_argument("--a", type=float, default=A_DEFAULT, help="a [m], to derive T from t if a CSV lacks T")
    c.add_argument("--g", type=float, default=G_DEFAULT, help="g [m/s^2], likewise")
    c.set_defaults(func=cmd_compare)
    return p


@cli.guard
def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
