"""Figures of the analysis modules: matplotlib without a display."""

from __future__ import annotations


def pyplot():
    """matplotlib.pyplot on the Agg back end (the figures are files; no display is needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
