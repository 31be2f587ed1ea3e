"""sphBreakupActivity: a known set of events gives the known N_phi in the right cells (3D crowns,
2D strips), the profiles, an oblique axis, the time window, and the VTK grid read back."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import numpy as np
import pytest

from sph4foam import breakupActivity
from sph4foam.common.tables import read_table, write_table


def write_events(path: Path, positions, kinds, times, span=(0.0, 0.5), dimension=3, axis="0.0 0.0 1.0",
                 origin="0.0 0.0 0.0") -> Path:
    """An events.csv as sphFragmentationTree writes it (the columns and comments read here)."""
    p = np.asarray(positions, float).reshape(-1, 3)
    path.parent.mkdir(parents=True, exist_ok=True)
    return write_table(path, {"event": np.arange(len(p)), "kind": kinds, "time": times,
                              "x": p[:, 0], "y": p[:, 1], "z": p[:, 2]},
                       [f"frames 6 timeSpan {span[0]!r} {span[1]!r} dimension {dimension}",
                        f"axis {axis} origin {origin}"])


def _run(case: Path, *args) -> tuple[dict, str]:
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = breakupActivity.main(["-case", str(case), *map(str, args)])
    assert rc == 0, buf.getvalue()
    out = case / "postProcessing" / "breakupActivity"
    return {n: read_table(out / f"{n}.csv") for n in ("activity_rz", "axial", "radial")}, buf.getvalue()


EVENTS = dict(positions=[[0.5, 0, 0.5], [0, 0.3, 0.7], [1.5, 0, 1.5], [0.2, 0, 0.2], [5, 5, 5]],
              kinds=[0, 0, 0, 1, 0], times=[0.1, 0.2, 0.3, 0.3, 0.4])


def _cells(t):
    return {(lo, z): (c, n) for lo, z, c, n in zip(t["rLo"], t["zLo"], t["count"], t["N_phi"])}


def test_known_crowns(tmp_path):
    write_events(tmp_path / "postProcessing" / "fragmentationTree" / "events.csv", **EVENTS)
    t, out = _run(tmp_path, "-nr", 2, "-nz", 2, "-rMax", 2, "-zMin", 0, "-zMax", 2)
    cells = _cells(t["activity_rz"])
    T = 0.5
    # two breakups in r [0, 1] x z [0, 1]: crown pi (1 - 0) 1; one in r [1, 2] x z [1, 2]: pi (4 - 1) 1
    assert cells[(0, 0)] == (2, pytest.approx(2 / (np.pi * T)))
    assert cells[(1, 1)] == (1, pytest.approx(1 / (3 * np.pi * T)))
    assert cells[(0, 1)][0] == 0 and cells[(1, 0)][0] == 0
    np.testing.assert_allclose(t["axial"]["N_phi"], [2 / (4 * np.pi * T), 1 / (4 * np.pi * T)])
    np.testing.assert_allclose(t["radial"]["N_phi"], [2 / (2 * np.pi * T), 1 / (6 * np.pi * T)])
    assert "3 breakup events in the grid (1 outside)" in out


def test_planar_and_kind(tmp_path):
    write_events(tmp_path / "postProcessing" / "fragmentationTree" / "events.csv", **EVENTS, dimension=2)
    t, out = _run(tmp_path, "-nr", 2, "-nz", 2, "-rMax", 2, "-zMin", 0, "-zMax", 2, "-kind", "all")
    # 2D: a cell is the two strips 2 dr dz per unit depth; the coalescence at r 0.2 z 0.2 counts too
    assert _cells(t["activity_rz"])[(0, 0)] == (3, pytest.approx(3 / (2 * 0.5)))
    assert "4 all events in the grid" in out


def test_axis_and_time(tmp_path):
    """The same events about the x axis through (0 0 1): r and z swap their roles."""
    p = [[0.5, 0, 1.5], [0.5, 0.5, 1], [1.5, 0, 2]]
    write_events(tmp_path / "postProcessing" / "fragmentationTree" / "events.csv", p, [0, 0, 0], [0.1, 0.2, 0.3],
                 axis="1.0 0.0 0.0", origin="0.0 0.0 1.0")
    t, _ = _run(tmp_path, "-nr", 1, "-nz", 2, "-rMax", 1, "-zMin", 0, "-zMax", 2, "-time", "0:0.25")
    # the window 0 to 0.25 holds the first two events (z = 0.5, r 0.5 and 0.5): T = 0.25
    np.testing.assert_array_equal(t["activity_rz"]["count"], [2, 0])
    np.testing.assert_allclose(t["activity_rz"]["N_phi"], [2 / (np.pi * 1 * 0.25), 0])


def test_vtk_grid(tmp_path):
    import pyvista as pv

    write_events(tmp_path / "postProcessing" / "fragmentationTree" / "events.csv", **EVENTS)
    t, _ = _run(tmp_path, "-nr", 2, "-nz", 3, "-rMax", 2, "-zMin", 0, "-zMax", 3)
    g = pv.read(tmp_path / "postProcessing" / "breakupActivity" / "activity.vtr")
    assert g.n_cells == 6
    centres = g.cell_centers().points
    by_cell = {(round(c[0], 6), round(c[1], 6)): n for c, n in zip(centres, g.cell_data["N_phi"])}
    for (lo, z), (c, n) in _cells(t["activity_rz"]).items():
        assert by_cell[(round(lo + 0.5, 6), round(z + 0.5, 6))] == pytest.approx(n)
    assert (tmp_path / "postProcessing" / "breakupActivity" / "activity.png").stat().st_size > 0
