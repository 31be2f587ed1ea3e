"""Drop-size statistics of a spray (paper section 2.4; FORMULATION.md section 5): the Sauter
mean diameter, the volume-weighted size distribution and a fitted Rosin-Rammler law.

Rosin-Rammler (volume cumulative): Q(d) = 1 - exp(-(d/X)^q), a Weibull law of the sizes
of the liquid volume. It is fitted by weighted maximum likelihood, each droplet's size
weighted by its volume: the droplets are a sample of the number distribution, and the
volume weights make the weighted log-likelihood that of the volume distribution (an
importance-weighted estimate, consistent as the sample grows). Unlike least squares on a
binned cumulative it needs no bins and weighs every droplet once; with equal weights it is
scipy.stats.weibull_min.fit(d, floc=0) (the test checks both).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["sauter_mean_diameter", "volume_distribution", "RosinRammler", "rosin_rammler_cdf",
           "rosin_rammler_fit", "weighted_cdf"]


MIN_DROPLETS = 5  # fewer droplets give no distribution worth a fit


def sauter_mean_diameter(d) -> float:
    """SMD = sum d^3 / sum d^2 (nan without droplets)."""
    d = np.asarray(d, float)
    return float((d**3).sum() / (d**2).sum()) if len(d) and (d**2).sum() > 0 else math.nan


def volume_distribution(d, V, edges):
    """(q3, Q3) on the bins: q3 = V in the bin / (sum V x width), Q3 its cumulative at the
    upper edges (monotone, 1 at the last bin; zeros without droplets)."""
    V = np.asarray(V, float)
    h, _ = np.histogram(np.asarray(d, float), bins=edges, weights=V)
    total = h.sum()
    if total <= 0:
        return np.zeros(len(h)), np.zeros(len(h))
    return h / (total * np.diff(edges)), np.cumsum(h) / total


def rosin_rammler_cdf(d, X: float, q: float):
    """Q(d) = 1 - exp(-(d/X)^q)."""
    return -np.expm1(-(np.asarray(d, float) / X) ** q)


@dataclass
class RosinRammler:
    X: float      # size parameter [m]: Q(X) = 1 - 1/e
    q: float      # spread exponent
    ks: float     # Kolmogorov-Smirnov distance: max |F_weighted - Q|
    r2: float     # R^2 of Q against F_weighted at the samples
    n: int


def weighted_cdf(d, w):
    """(sorted d, F below, F at): the weighted empirical cumulative either side of each step."""
    order = np.argsort(d)
    ds, ws = np.asarray(d, float)[order], np.asarray(w, float)[order]
    at = np.cumsum(ws) / ws.sum()
    return ds, at - ws / ws.sum(), at


def _shape_equation(q: float, lnd, w) -> float:
    """The weighted Weibull likelihood's profile equation in q (decreasing, zero at the MLE):
    1/q + <ln d>_w - sum w d^q ln d / sum w d^q."""
    x = np.exp(q * (lnd - lnd.max()))   # d^q scaled: no overflow at large q
    return 1.0 / q + np.average(lnd, weights=w) - (w * x * lnd).sum() / (w * x).sum()


def rosin_rammler_fit(d, w=None) -> RosinRammler:
    """The weighted maximum-likelihood Rosin-Rammler law of sizes d (weights w, e.g. the
    droplets' volumes; None: equal); nan parameters with fewer than MIN_DROPLETS droplets
    or 2 distinct sizes."""
    from scipy.optimize import brentq

    d = np.asarray(d, float)
    w = np.ones(len(d)) if w is None else np.asarray(w, float)
    keep = (d > 0) & (w > 0)
    d, w = d[keep], w[keep]
    if len(d) < MIN_DROPLETS or len(np.unique(d)) < 2:
        return RosinRammler(math.nan, math.nan, math.nan, math.nan, len(d))
    g = math.exp(np.average(np.log(d), weights=w))   # sizes scaled by their geometric mean
    lnd = np.log(d / g)
    lo, hi = 1e-3, 1.0
    while _shape_equation(hi, lnd, w) > 0 and hi < 1e4:
        hi *= 2
    q = brentq(_shape_equation, lo, hi, args=(lnd, w), xtol=1e-12, rtol=1e-12)
    X = g * float(np.average(np.exp(q * lnd), weights=w)) ** (1.0 / q)
    ds, below, at = weighted_cdf(d, w)
    Q = rosin_rammler_cdf(ds, X, q)
    ks = float(max(np.abs(at - Q).max(), np.abs(below - Q).max()))
    mid = 0.5 * (below + at)
    r2 = float(1 - ((mid - Q) ** 2).sum() / ((mid - mid.mean()) ** 2).sum())
    return RosinRammler(float(X), float(q), ks, r2, len(d))
