"""sphFragmentationTree: the breakup and coalescence events of a spray, from the droplet tables.

The droplets function object writes one table per labelled step (droplets_<timeIndex>.h5,
src/sph/functionObjects/droplets.H). The tables of consecutive steps are linked through their
particle ids (fragmentationLinks.py): the same md5 key is the same droplet; one mother with
several children is a breakup, several mothers with one child a coalescence. Events are
placed at the mass-weighted barycentre of mothers and children (Eq. 18) half way between the
frames. Partial events (particles of the mothers in no child: dismissed or out of the domain)
are counted, and so are droplets that vanish whole. Two tables are held at a time.

    sphFragmentationTree [-case DIR] [-name drops] [-time RANGES | -latestTime] [-axis '(0 0 1)']
                         [-origin '(0 0 0)'] [-bins 20] [-partial 0] [-allowGaps] [-out DIR]

Output under postProcessing/fragmentationTree/ (fragmentationOutput.py; docs/analysis.md), and
one summary line: frames, droplets, breakup events, coalescence events, partial events.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from .common import cli
from .common.cli import InputError
from .droplets import droplet_tables, read_droplet_series, read_droplet_table
from .fragmentationLinks import TreeBuilder
from .fragmentationOutput import write_tree

__all__ = ["find_tables", "check_gaps", "build_tree", "summary", "main"]


def find_tables(case: Path, name: str | None) -> tuple[str, list[tuple[int, Path]]]:
    """The function object's name and its tables (timeIndex, path) in index order; a restart's
    later start directory replaces the earlier one's tables of the same index."""
    post = case / "postProcessing"
    if not case.is_dir():
        raise InputError("no such case directory", case, "give -case DIR")
    names = [name] if name else sorted(p.name for p in post.glob("*") if p.is_dir() and any(p.glob("*/droplets_*.h5")))
    if not names or not any((post / names[0]).glob("*/droplets_*.h5")):
        where = post / name if name else post
        raise InputError("no droplet tables (droplets_<timeIndex>.h5)", where,
                         "run sphFoam with a droplets function object (or sphFoam -postProcess)")
    if len(names) > 1:
        raise InputError(f"droplet tables of several function objects: {', '.join(names)}", post,
                         "choose one with -name")
    starts = sorted((p for p in (post / names[0]).glob("*") if p.is_dir()), key=lambda p: float(p.name))
    tables = {}
    for s in starts:
        for f in droplet_tables(s):
            tables[int(f.stem.split("_")[1])] = f
    return names[0], sorted(tables.items())


def check_gaps(tables: list[tuple[int, Path]]) -> list[str]:
    """The gaps in the labelled steps (tables: those selected), as sentences: a row of droplets.dat
    in their index range whose table is missing, or a step of timeIndex longer than 1.5 times the
    usual (most frequent) step."""
    gaps = []
    have = {i for i, _ in tables}
    first, last = min(have), max(have)
    for d in sorted({f.parent for _, f in tables}):
        dat = d / "droplets.dat"
        if dat.is_file():
            for i in read_droplet_series(dat)["timeIndex"].astype(np.int64):
                if first <= i <= last and int(i) not in have:
                    gaps.append(f"droplets.dat lists timeIndex {i} but {d / f'droplets_{i}.h5'} is missing")
    idx = np.array([i for i, _ in tables])
    if len(idx) > 2:
        steps, counts = np.unique(np.diff(idx), return_counts=True)
        usual = steps[np.argmax(counts)]
        for k in np.flatnonzero(np.diff(idx) > 1.5 * usual):
            gaps.append(f"no table between {tables[k][1].name} and {tables[k + 1][1].name} "
                        f"(the labelled steps are {usual} apart)")
    return gaps


def build_tree(tables, partial: float = 0.0, describe: str = "linking frames") -> TreeBuilder:
    """Stream the tables (paths) into a tree: one table read at a time, the previous one kept."""
    tree = TreeBuilder(partial)
    for f in cli.progress(tables, describe, total=len(tables)):
        tree.add(read_droplet_table(f))
    return tree


def summary(tree: TreeBuilder) -> str:
    ev = tree.events
    kinds = np.bincount(ev["kind"], minlength=3)
    return (f"fragmentationTree: {len(tree.frames)} frames, {tree.nodes.n} droplets, {kinds[0]} breakup events, "
            f"{kinds[1]} coalescence events, {int(ev['partial'].sum())} partial events "
            f"({kinds[2]} mixed events, {tree.counts['vanished']} droplets vanished, {tree.counts['born']} born)")


@cli.guard
def main(argv=None) -> int:
    ap = cli.parser("sph4foam.fragmentationTree", __doc__)
    cli.add_case_options(ap)
    cli.add_time_options(ap)
    ap.add_argument("-name", "--name", default=None,
                    help="the droplets function object (default: the only one with droplet tables)")
    ap.add_argument("-axis", "--axis", type=cli.vector, default=None,
                    help="the spray axis, for z = (x - origin).axis (default (0 0 1); 2D: (1 0 0))")
    ap.add_argument("-origin", "--origin", type=cli.vector, default=(0.0, 0.0, 0.0), help="the origin of z (default (0 0 0))")
    ap.add_argument("-bins", "--bins", type=int, default=20, help="bins of the intensity spectrum (default 20)")
    ap.add_argument("-partial", "--partial", type=float, default=0.0,
                    help="an event is partial when more than this fraction of its mothers' mass is lost (default 0)")
    ap.add_argument("-allowGaps", "--allowGaps", action="store_true",
                    help="link across gaps in the labelled steps instead of stopping")
    ap.add_argument("-out", "--out", type=Path, default=None,
                    help="default CASE/postProcessing/fragmentationTree")
    a = ap.parse_args(argv)
    if a.bins < 1:
        raise InputError(f"-bins {a.bins}: not a positive number", None, "give e.g. -bins 20")
    origin = np.asarray(a.origin, dtype=float)
    name, tables = find_tables(a.case, a.name)
    timed = [(_table_time(f), i, f) for i, f in tables]
    chosen = cli.select_times(timed, a, "labelled steps", a.case / "postProcessing" / name)
    if not a.allowGaps:
        gaps = check_gaps([(i, f) for _, i, f in chosen])
        if gaps:
            raise InputError(f"a gap in the labelled steps: {gaps[0]}" + (f" (and {len(gaps) - 1} more)" if
                             len(gaps) > 1 else ""), a.case / "postProcessing" / name,
                             "relabel the missing steps (sphFoam -postProcess) or pass -allowGaps")
    tree = build_tree([f for _, _, f in chosen], a.partial)
    dim = read_droplet_table(chosen[0][2], ids=False).dimension
    axis = np.asarray(a.axis, dtype=float) if a.axis else np.array([0.0, 0, 1] if dim == 3 else [1.0, 0, 0])
    if not np.linalg.norm(axis):
        raise InputError("-axis is the zero vector", None, "give the spray axis, e.g. -axis '(0 0 1)'")
    axis = axis / np.linalg.norm(axis)
    t0, t1 = tree.frames[0][0], tree.frames[-1][0]
    comments = [f"sphFragmentationTree of {a.case.resolve()} (function object {name})",
                f"frames {len(tree.frames)} timeSpan {t0!r} {t1!r} dimension {dim}",
                f"axis {' '.join(repr(float(v)) for v in axis)} origin {' '.join(repr(float(v)) for v in origin)}"]
    out = a.out or a.case / "postProcessing" / "fragmentationTree"
    write_tree(out, tree, axis, origin, a.bins, comments)
    print(f"wrote {out}: events.csv, links.csv, droplets.csv, breakups.csv, spectrum.csv, "
          "events.vtp, links.vtp, links_zt.vtp, events.pvd, spectrum.png, tree_zt.png")
    print(summary(tree))
    return 0


def _table_time(path: Path) -> float:
    """The time of one table, read alone (the selection opens every table but reads one number)."""
    import h5py

    try:
        with h5py.File(path, "r") as f:
            return float(f["time"][0])
    except (OSError, KeyError):
        read_droplet_table(path)   # raises the InputError that names the file and the fault
        raise


if __name__ == "__main__":
    sys.exit(main())
