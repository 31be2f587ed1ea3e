"""The fragmentation tree's files: CSV tables, VTK PolyData with .pvd indexes, PNG figures.

Layout (docs/analysis.md, sphFragmentationTree), under the output directory:

    events.csv      one row per event (breakup, coalescence, mixed): Eq. 18 position, time
    links.csv       one row per mother-child link of an event: shared particles, diameters
    droplets.csv    one row per droplet (node): first/last appearance, fate, breakups before it
    breakups.csv    per number of breakups, the droplets that vanished (left) after that many
    spectrum.csv    the fragmentation intensity d_child / d_mother of the breakups, binned
    events.vtp      the events as points; links.vtp the links as lines in space;
    links_zt.vtp    the links and droplet tracks as lines in the (z, t) plane (x = z, y = t)
    events.pvd      a time series of events_<frame>.vtp (the events of one frame interval)
    spectrum.png, tree_zt.png
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .common.plotting import pyplot
from .common.tables import write_table
from .common.vtkfiles import write_pvd
from .common.vtkseries import write_points_vtp
from .fragmentationLinks import FATES, KINDS

__all__ = ["axial", "spectrum", "write_tree"]

MAX_LINES = 20000   # drawn in the (z, t) figure


def axial(position: np.ndarray, axis: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """z: the coordinate along the (unit) axis from the origin."""
    return (position - origin) @ axis


def spectrum(d_mother: np.ndarray, d_child: np.ndarray, bins: int) -> dict:
    """The fragmentation intensity d_child / d_mother binned on [0, 1] (a child larger than its
    mother, having gained particles, goes to the last bin); pdf integrates to 1."""
    ratio = np.minimum(d_child / d_mother, 1.0)
    edges = np.linspace(0.0, 1.0, bins + 1)
    count, _ = np.histogram(ratio, edges)
    pdf = count / (max(count.sum(), 1) * np.diff(edges))
    return {"lo": edges[:-1], "hi": edges[1:], "count": count, "pdf": pdf}


def _polydata(points, lines=None):
    import pyvista as pv

    pd = pv.PolyData(np.asarray(points, dtype=float).reshape(-1, 3))
    if lines is not None and len(lines):
        pairs = np.asarray(lines, dtype=np.int64).reshape(-1, 2)
        pd.verts = np.zeros(0, np.int64)
        pd.lines = np.column_stack([np.full(len(pairs), 2), pairs]).ravel()
    return pd


def _event_arrays(ev: dict, rows, z: np.ndarray) -> dict:
    """The point attributes of events: as in events.csv."""
    data = {name: np.asarray(ev[key][rows], dtype=np.int64 if key in ("kind", "frame") else float)
            for name, key in (("kind", "kind"), ("time", "time"), ("mass", "mass"), ("nMothers", "n_mothers"),
                              ("nChildren", "n_children"), ("lostFraction", "lost"),
                              ("gainedFraction", "gained"), ("partial", "partial"), ("frame", "frame"))}
    data["axial"] = z[rows]
    return data


def _link_lines(nodes: dict, lk: dict, coords_mother, coords_child):
    pts = np.concatenate([coords_mother, coords_child]) if len(lk["event"]) else np.zeros((0, 3))
    m = len(lk["event"])
    pd = _polydata(pts, np.column_stack([np.arange(m), m + np.arange(m)]))
    for name in ("event", "mother", "child", "shared"):
        pd.cell_data[name] = lk[name].astype(np.int64)
    pd.cell_data["ratio"] = lk["d_child"] / lk["d_mother"]
    return pd


def write_tree(out: Path, tree, axis: np.ndarray, origin: np.ndarray, bins: int, comments) -> dict:
    """Every file of the tree; returns {name: path}."""
    out.mkdir(parents=True, exist_ok=True)
    ev, nd, lk = tree.events.columns(), tree.nodes.columns(), tree.links.columns()
    z_event = axial(ev["position"], axis, origin)
    files = {}
    files["events"] = write_table(out / "events.csv", {
        "event": np.arange(len(z_event)), "kind": ev["kind"], "time": ev["time"], "x": ev["position"][:, 0],
        "y": ev["position"][:, 1], "z": ev["position"][:, 2], "axial": z_event, "mass": ev["mass"],
        "nMothers": ev["n_mothers"], "nChildren": ev["n_children"], "lostFraction": ev["lost"],
        "gainedFraction": ev["gained"], "partial": ev["partial"], "frame": ev["frame"]},
        [*comments, "kind: " + ", ".join(f"{k} {n}" for k, n in enumerate(KINDS)),
         "x y z: Eq. 18 barycentre of mothers and children, weighted by mass; time: half way between frames",
         "mass: of the mothers (volume: one phase); lostFraction: of the mothers' mass in no child"])
    files["links"] = write_table(out / "links.csv", {
        "event": lk["event"], "mother": lk["mother"], "child": lk["child"], "shared": lk["shared"],
        "dMother": lk["d_mother"], "dChild": lk["d_child"]}, comments)
    files["droplets"] = write_table(out / "droplets.csv", {
        "droplet": np.arange(tree.nodes.n), "firstTime": nd["first_time"], "lastTime": nd["last_time"],
        "firstIndex": nd["first_index"], "lastIndex": nd["last_index"], "nParticles": nd["n_particles"],
        "diameter": nd["diameter"], "fate": nd["fate"], "breakups": nd["breakups"],
        "parentEvent": nd["parent_event"], "endEvent": nd["end_event"]},
        [*comments, "fate: " + ", ".join(f"{k} {n}" for k, n in enumerate(FATES)),
         "breakups: breakup (and mixed) events on its line of ancestors; nParticles, diameter: first frame"])
    gone = nd["fate"] == FATES.index("vanished")
    hist = np.bincount(nd["breakups"][gone], minlength=1)
    files["breakups"] = write_table(out / "breakups.csv", {"breakups": np.arange(len(hist)), "droplets": hist},
                                    [*comments, "droplets that vanished (left the domain or fell below "
                                     "minParticles) after that many breakups"])
    brk = np.isin(lk["event"], np.flatnonzero(ev["kind"] == 0))
    spec = spectrum(lk["d_mother"][brk], lk["d_child"][brk], bins)
    files["spectrum"] = write_table(out / "spectrum.csv", spec,
                                    [*comments, "fragmentation intensity d_child / d_mother of the breakup events"])
    # VTK: the whole tree, then the events of each frame interval as a series
    # the whole tree through pyvista (binary); the series' small members as text (write_points_vtp)
    pd = _polydata(ev["position"])
    for name, v in _event_arrays(ev, slice(None), z_event).items():
        pd.point_data[name] = v
    pd.save(out / "events.vtp")
    files["events.vtp"] = out / "events.vtp"
    _link_lines(nd, lk, nd["centre_last"][lk["mother"]], nd["centre_first"][lk["child"]]).save(out / "links.vtp")
    files["links.vtp"] = out / "links.vtp"
    files["links_zt.vtp"] = _write_zt(out / "links_zt.vtp", nd, lk, axis, origin)
    series = out / "events"
    series.mkdir(exist_ok=True)
    entries = []
    for f in np.unique(ev["frame"]):
        rows = np.flatnonzero(ev["frame"] == f)
        name = series / f"events_{f}.vtp"
        write_points_vtp(name, ev["position"][rows], _event_arrays(ev, rows, z_event))
        entries.append((ev["time"][rows[0]], name.relative_to(out)))
    files["events.pvd"] = write_pvd(out / "events.pvd", entries)
    files["spectrum.png"] = _plot_spectrum(out / "spectrum.png", spec, int(brk.sum()))
    files["tree_zt.png"] = _plot_zt(out / "tree_zt.png", nd, lk, ev, z_event, axis, origin)
    return files


def _zt_segments(nd: dict, lk: dict, axis, origin):
    """Lines in (z, t): each droplet's track (first to last frame), each link mother (last) to child (first)."""
    zf, zl = axial(nd["centre_first"], axis, origin), axial(nd["centre_last"], axis, origin)
    tracks = np.stack([np.column_stack([zf, nd["first_time"]]), np.column_stack([zl, nd["last_time"]])], axis=1)
    links = np.stack([np.column_stack([zl[lk["mother"]], nd["last_time"][lk["mother"]]]),
                      np.column_stack([zf[lk["child"]], nd["first_time"][lk["child"]]])], axis=1)
    return tracks, links


def _write_zt(path: Path, nd, lk, axis, origin) -> Path:
    tracks, links = _zt_segments(nd, lk, axis, origin)
    seg = np.concatenate([tracks, links]).reshape(-1, 2)
    pts = np.column_stack([seg, np.zeros(len(seg))])
    n = len(tracks) + len(links)
    pd = _polydata(pts, np.arange(2 * n).reshape(-1, 2))
    pd.cell_data["link"] = np.r_[np.zeros(len(tracks), np.int64), np.ones(len(links), np.int64)]
    pd.cell_data["droplet"] = np.r_[np.arange(len(tracks)), lk["child"]].astype(np.int64)
    pd.save(path)
    return path


def _plot_spectrum(path: Path, spec: dict, n: int) -> Path:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.bar(spec["lo"], spec["pdf"], width=spec["hi"] - spec["lo"], align="edge", edgecolor="k", lw=0.5)
    ax.set_xlabel(r"$d_{child} / d_{mother}$")
    ax.set_ylabel("pdf")
    ax.set_title(f"fragmentation intensity ({n} fragments)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _plot_zt(path: Path, nd, lk, ev, z_event, axis, origin) -> Path:
    from matplotlib.collections import LineCollection

    plt = pyplot()
    tracks, links = _zt_segments(nd, lk, axis, origin)
    # Agg draws segment by segment: beyond MAX_LINES, every k-th (the VTK file has them all)
    step = max(1, -(-(len(tracks) + len(links)) // MAX_LINES))
    tracks, links = tracks[::step], links[::step]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.add_collection(LineCollection(tracks, colors="0.4", lw=0.8))
    ax.add_collection(LineCollection(links, colors="C0", lw=0.6))
    for k, name in enumerate(KINDS):
        sel = ev["kind"] == k
        if sel.any():
            ax.plot(z_event[sel], ev["time"][sel], "o", ms=3, label=name)
    ax.autoscale()
    ax.set_xlabel("z [m]")
    ax.set_ylabel("t [s]")
    if len(z_event):
        ax.legend(fontsize=8)
    ax.set_title("fragmentation tree in (z, t)" + (f", every {step}th line" if step > 1 else ""))
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
