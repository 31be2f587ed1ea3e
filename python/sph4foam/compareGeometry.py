"""The measures of sphCompare on cell fields of one mesh: L1 difference, the distance between
two alpha = 0.5 interfaces, and the dam-break front and column height."""

from __future__ import annotations

import math

import numpy as np

from .front import _floor_row, vof_front_row

__all__ = ["l1_difference", "plane_axes", "triangulation", "interface_lines", "curve_distance", "interface_distance",
           "floor_front", "column_height"]


def l1_difference(a, b, volumes) -> tuple[float, float]:
    """``(sum |a-b| V / sum V, sum |a-b| V / sum b V)``: per unit mesh volume and per unit of b's liquid."""
    a, b, v = (np.asarray(x, dtype=float) for x in (a, b, volumes))
    diff = float(np.sum(np.abs(a - b) * v))
    liquid = float(np.sum(b * v))
    return diff / float(np.sum(v)), (diff / liquid if liquid > 0 else math.nan)


def plane_axes(centres) -> tuple[int, int] | None:
    """The two axes of a 2D mesh's plane (centres spread along exactly two), else None."""
    spread = np.ptp(np.asarray(centres, dtype=float), axis=0)
    flat = spread <= 1e-9 * max(float(spread.max()), 1e-300)
    if int(flat.sum()) != 1:
        return None
    return tuple(int(a) for a in np.nonzero(~flat)[0])


def triangulation(xy):
    """The Delaunay triangles of the points ``xy`` (n, 2), without the triangles much longer
    than the cells (they would bridge a concave boundary). Built once per mesh: on a
    structured mesh qhull takes about a second for 20 000 points."""
    import matplotlib.tri as mtri

    xy = np.asarray(xy, dtype=float)
    tri = mtri.Triangulation(xy[:, 0], xy[:, 1])
    p = xy[tri.triangles]
    edges = np.linalg.norm(p - np.roll(p, 1, axis=1), axis=2)
    tri.set_mask(edges.max(axis=1) > 3.0 * np.median(edges.min(axis=1)))
    return tri


def interface_lines(tri, alpha, level: float = 0.5) -> list[np.ndarray]:
    """The ``level`` contour of cell values at the points of ``tri`` (``triangulation``),
    linear on its triangles: a list of (m, 2) polylines."""
    from .common.plotting import pyplot

    plt = pyplot()
    fig, ax = plt.subplots()
    try:
        cs = ax.tricontour(tri, np.asarray(alpha, dtype=float), levels=[level])
        segs = [np.asarray(s) for s in cs.allsegs[0] if len(s) >= 2]
    except ValueError:      # a field that never reaches the level
        segs = []
    finally:
        plt.close(fig)
    return segs


def _resample(lines, ds: float) -> np.ndarray:
    """Points along the polylines, about ds apart (segment ends included)."""
    pts = []
    for ln in lines:
        for p, q in zip(ln[:-1], ln[1:]):
            k = max(1, int(math.ceil(np.linalg.norm(q - p) / ds)))
            s = (np.arange(k) / k)[:, None]
            pts.append(p + s * (q - p))
        pts.append(ln[-1:])
    return np.concatenate(pts) if pts else np.empty((0, 2))


def _to_segments(points, lines) -> np.ndarray:
    """Exact distance of each point to the nearest segment of the polylines."""
    a = np.concatenate([ln[:-1] for ln in lines])
    b = np.concatenate([ln[1:] for ln in lines])
    ab = b - a
    len2 = np.maximum(np.einsum("sd,sd->s", ab, ab), 1e-300)
    best = np.full(len(points), np.inf)
    for i in range(0, len(points), 512):          # chunks keep the (points x segments) array small
        p = points[i:i + 512, None, :]
        t = np.clip(np.einsum("psd,sd->ps", p - a, ab) / len2, 0.0, 1.0)
        d = np.linalg.norm(p - (a + t[..., None] * ab), axis=2)
        best[i:i + 512] = d.min(axis=1)
    return best


def curve_distance(lines_a, lines_b, ds: float) -> tuple[float, float]:
    """Symmetric distance of two sets of polylines: (mean over both, by arc length, of the
    distance to the other set; the largest, i.e. the Hausdorff distance). NaN when one is empty."""
    if not lines_a or not lines_b:
        return math.nan, math.nan
    pa, pb = _resample(lines_a, ds), _resample(lines_b, ds)
    da, db = _to_segments(pa, lines_b), _to_segments(pb, lines_a)
    both = np.concatenate([da, db])
    return float(both.mean()), float(both.max())


def interface_distance(centres, a, b, level: float = 0.5, tri=None) -> tuple[float, float]:
    """``curve_distance`` of the ``level`` contours of cell fields a and b on a 2D mesh
    (sampled at a tenth of the mean cell spacing); NaN on a 3D mesh. ``tri``: the mesh's
    ``triangulation`` of the in-plane centres, if already built."""
    axes = plane_axes(centres)
    if axes is None:
        return math.nan, math.nan
    xy = np.asarray(centres, dtype=float)[:, axes]
    tri = tri if tri is not None else triangulation(xy)
    area = float(np.prod(np.ptp(xy, axis=0)))
    ds = 0.1 * math.sqrt(area / max(len(xy), 1))
    return curve_distance(interface_lines(tri, a, level), interface_lines(tri, b, level), ds)


def floor_front(centres, alpha, level: float = 0.5, x0: float = 0.0) -> float:
    """Surge front: the largest x where alpha crosses level on the floor row (sph4foam.front)."""
    row = _floor_row(np.asarray(centres))
    return vof_front_row(np.asarray(centres)[row, 0], np.asarray(alpha)[row], level, x0)


def column_height(centres, alpha, level: float = 0.5, y0: float = 0.0) -> float:
    """Column height: the largest y where alpha crosses level on the cells along the left wall."""
    col = _floor_row(np.asarray(centres), vertical=0)
    return vof_front_row(np.asarray(centres)[col, 1], np.asarray(alpha)[col], level, y0)
