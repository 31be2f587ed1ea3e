"""sphFragmentationTree on synthetic droplet tables (written in the function object's layout by
sph4foam.droplets.write_droplet_table): the known answer of the issue (one blob splits into
two, one of those into three, then two merge), partial events, vanished and born droplets,
the intensity spectrum, the VTK files read back by pyvista, gaps, and a random history of
splits and merges whose events are known by construction. No solver runs."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import numpy as np
import pytest

from faults import expect_fatal, expect_ok, run_python
from sph4foam import fragmentationTree
from sph4foam.common.tables import read_table
from sph4foam.droplets import write_droplet_table

R = np.arange


def write_frames(case: Path, frames, name: str = "drops", start: str = "0", **kw) -> Path:
    """frames: (time, timeIndex, [ids per droplet], [centre per droplet]); the tables of one case."""
    d = case / "postProcessing" / name / start
    for t, i, drops, centres in frames:
        write_droplet_table(d / f"droplets_{i}.h5", t, i, drops, centre=centres, **kw)
    return d


# one blob A (30 particles) -> B (15) + C (15); C -> D, E, F (5 each); D + E -> G; dx = 1: volume = count
KNOWN = [
    (0.0, 0, [R(0, 30)], [[0, 0, 0]]),
    (0.1, 10, [R(0, 15), R(15, 30)], [[-1, 0, 1], [1, 0, 1]]),
    (0.2, 20, [R(0, 15), R(15, 20), R(20, 25), R(25, 30)], [[-1, 0, 2], [1, 0, 2], [2, 0, 2], [3, 0, 2]]),
    (0.3, 30, [R(0, 15), R(15, 25), R(25, 30)], [[-1, 0, 3], [1.5, 0, 3], [3, 0, 3]]),
]


def _main(*args) -> tuple[int, str]:
    """The command line in this process (a subprocess costs seconds of imports)."""
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = fragmentationTree.main([str(a) for a in args])
    return rc, buf.getvalue()


def _run(case: Path, *args) -> tuple[dict, str]:
    rc, out = _main("-case", case, *args)
    assert rc == 0, out
    post = case / "postProcessing" / "fragmentationTree"
    tables = {n: read_table(post / f"{n}.csv") for n in ("events", "links", "droplets", "breakups", "spectrum")}
    return tables, out


@pytest.fixture(scope="module")
def known(tmp_path_factory):
    """The known sequence, through the installed command line once (the others run in-process)."""
    case = tmp_path_factory.mktemp("known")
    write_frames(case, KNOWN)
    res = expect_ok(run_python("fragmentationTree", "-case", str(case)))
    return case, _run(case)[0], res.out


def test_known_tree(known):
    case, t, out = known
    ev = t["events"]
    # Eq. 18 by hand: (30 (0,0,0) + 15 (-1,0,1) + 15 (1,0,1)) / 60; (15 (1,0,1) + 5 (1+2+3, 0, 6)) / 30;
    # (5 (1,0,2) + 5 (2,0,2) + 10 (1.5,0,3)) / 20
    np.testing.assert_array_equal(ev["kind"], [0, 0, 1])
    np.testing.assert_allclose(np.column_stack([ev["x"], ev["y"], ev["z"]]),
                               [[0, 0, 0.5], [1.5, 0, 1.5], [1.5, 0, 2.5]], atol=1e-15)
    np.testing.assert_allclose(ev["time"], [0.05, 0.15, 0.25], rtol=1e-15)
    np.testing.assert_array_equal(ev["nMothers"], [1, 1, 2])
    np.testing.assert_array_equal(ev["nChildren"], [2, 3, 1])
    np.testing.assert_array_equal(ev["partial"], [0, 0, 0])
    lk = t["links"]
    np.testing.assert_array_equal(lk["shared"], [15, 15, 5, 5, 5, 5, 5])
    # A, B, C, D, E, F, G: B and F live to the end, G is born of the merge
    dr = t["droplets"]
    np.testing.assert_array_equal(dr["nParticles"], [30, 15, 15, 5, 5, 5, 10])
    np.testing.assert_array_equal(dr["breakups"], [0, 1, 1, 2, 2, 2, 2])
    np.testing.assert_array_equal(dr["fate"], [2, 0, 2, 3, 3, 0, 0])
    np.testing.assert_array_equal(dr["lastTime"], [0, 0.3, 0.1, 0.2, 0.2, 0.3, 0.3])
    assert ("fragmentationTree: 4 frames, 7 droplets, 2 breakup events, 1 coalescence events, "
            "0 partial events") in out


def test_spectrum(known):
    _, t, _ = known
    s = t["spectrum"]
    # A -> B, C: (1/2)^(1/3) = 0.794 (bin 15 of 20); C -> D, E, F: (1/3)^(1/3) = 0.693 (bin 13)
    expect = np.zeros(20)
    expect[15], expect[13] = 2, 3
    np.testing.assert_array_equal(s["count"], expect)
    assert np.sum(s["pdf"] * (s["hi"] - s["lo"])) == pytest.approx(1.0)


def test_vtk_read_back(known):
    import pyvista as pv

    case, t, _ = known
    out = case / "postProcessing" / "fragmentationTree"
    events = pv.read(out / "events.vtp")
    np.testing.assert_allclose(events.points, [[0, 0, 0.5], [1.5, 0, 1.5], [1.5, 0, 2.5]])
    np.testing.assert_array_equal(events.point_data["kind"], [0, 0, 1])
    links = pv.read(out / "links.vtp")
    assert links.n_lines == 7
    # A's last centre to B's first: (0 0 0) -> (-1 0 1)
    np.testing.assert_allclose(links.extract_cells(0).points, [[0, 0, 0], [-1, 0, 1]])
    zt = pv.read(out / "links_zt.vtp")
    assert zt.n_lines == 7 + 7   # a track per droplet, a line per link
    # G's track in (z, t): (3, 0.3) to (3, 0.3); the merge link D -> G: (2, 0.2) -> (3, 0.3)
    np.testing.assert_allclose(zt.extract_cells(13).points[:, :2], [[2, 0.2], [3, 0.3]])
    series = pv.get_reader(out / "events.pvd")
    assert list(series.time_values) == pytest.approx([0.05, 0.15, 0.25])
    series.set_active_time_point(1)
    np.testing.assert_allclose(series.read()[0].points, [[1.5, 0, 1.5]])
    assert (out / "spectrum.png").stat().st_size > 0 and (out / "tree_zt.png").stat().st_size > 0


def test_partial_vanished_born(tmp_path):
    """A (30) -> B (10) + C (10), its last 10 particles dismissed: partial, 1/3 of its mass lost;
    D (8) leaves the domain whole; E (6) forms from dismissed particles."""
    write_frames(tmp_path, [
        (0.0, 0, [R(0, 30), R(100, 108)], [[0, 0, 0], [0, 0, 9]]),
        (0.5, 5, [R(0, 10), R(10, 20), R(200, 206)], [[0, 0, 1], [0, 0, 2], [0, 0, 5]]),
    ])
    t, out = _run(tmp_path)
    ev = t["events"]
    np.testing.assert_array_equal(ev["partial"], [1])
    np.testing.assert_allclose(ev["lostFraction"], [1 / 3])
    # the lost particles are in no child: Eq. 18 over what is there, 30 at z 0, 10 at 1 and 10 at 2
    np.testing.assert_allclose(ev["z"], [30 / 50])
    assert "1 breakup events, 0 coalescence events, 1 partial events" in out
    assert "1 droplets vanished, 1 born" in out
    np.testing.assert_array_equal(t["breakups"]["droplets"], [1])   # D left after 0 breakups


def test_partial_threshold(tmp_path):
    write_frames(tmp_path, [(0.0, 0, [R(0, 30)], [[0, 0, 0]]),
                            (0.5, 5, [R(0, 10), R(10, 20)], [[0, 0, 1], [0, 0, 2]])])
    _, out = _run(tmp_path, "-partial", "0.5")
    assert "0 partial events" in out


def random_history(rng, n_frames: int, blobs: int = 20, size: int = 40):
    """Frames of random splits (into 2 or 3) and merges of pairs, their events counted as made.
    Every droplet keeps at least 2 particles; ids are never reused."""
    drops = [R(k * size, (k + 1) * size) for k in range(blobs)]
    frames, n_break, n_merge = [], 0, 0
    for f in range(n_frames):
        frames.append((0.01 * f, 2 * f, drops, [[0, 0, 0]] * len(drops)))
        if f == n_frames - 1:
            break
        nxt, merging = [], []
        for d in drops:
            u = rng.random()
            if u < 0.15 and len(d) >= 6:
                cuts = np.sort(rng.choice(np.arange(2, len(d) - 1), size=rng.integers(1, 3), replace=False))
                if np.all(np.diff(np.r_[0, cuts, len(d)]) >= 2):
                    perm = rng.permutation(d)
                    nxt += [np.sort(p) for p in np.split(perm, cuts)]
                    n_break += 1
                    continue
            (merging if u > 0.9 else nxt).append(d)
        for k in range(0, len(merging) - 1, 2):
            nxt.append(np.concatenate([merging[k], merging[k + 1]]))
            n_merge += 1
        if len(merging) % 2:
            nxt.append(merging[-1])
        drops = nxt
    return frames, n_break, n_merge


def test_random_history(tmp_path):
    """An independent count: the events the generator made, none partial."""
    frames, n_break, n_merge = random_history(np.random.default_rng(7), 12)
    write_frames(tmp_path, frames)
    t, out = _run(tmp_path)
    assert n_break > 5 and n_merge > 3
    assert (f"12 frames, {len(t['droplets']['droplet'])} droplets, {n_break} breakup events, "
            f"{n_merge} coalescence events, 0 partial events (0 mixed events, 0 droplets vanished, 0 born)") in out
    assert np.sum(t["events"]["nChildren"][t["events"]["kind"] == 0]) == np.sum(t["spectrum"]["count"])


def test_time_selection(known, tmp_path):
    case, _, _ = known
    rc, out = _main("-case", case, "-time", "0.1:0.3", "-outputDir", tmp_path / "o")
    assert rc == 0 and "3 frames, 6 droplets, 1 breakup events, 1 coalescence events" in out, out


def test_gap(tmp_path):
    write_frames(tmp_path, [KNOWN[0], KNOWN[1], KNOWN[3]])
    d = tmp_path / "postProcessing" / "drops" / "0"
    res = expect_fatal(run_python("fragmentationTree", "-case", str(tmp_path)), "droplets_10.h5",
                       "droplets_30.h5", "gap", fatal="error:")
    assert res.returncode == 2
    assert "3 frames" in _run(tmp_path, "-allowGaps")[1]
    # droplets.dat names a step whose table is missing
    (d / "droplets.dat").write_text("# Time\ttimeIndex\tnDroplets\tnDismissed\tdismissedParticles\tvolume\t"
                                    "intactLength\n0 0 1 0 0 30 0\n0.1 10 2 0 0 30 0\n0.2 20 4 0 0 30 0\n"
                                    "0.3 30 3 0 0 30 0\n")
    with contextlib.redirect_stderr(io.StringIO()) as err:
        assert _main("-case", tmp_path)[0] == 2
    assert "timeIndex 20" in err.getvalue() and str(d / "droplets_20.h5") in err.getvalue(), err.getvalue()


def test_library_matches_command_line(known):
    """build_tree (the library call) gives the tree the command line wrote."""
    case, t, _ = known
    _, tables = fragmentationTree.find_tables(case, None)
    tree = fragmentationTree.build_tree([f for _, f in tables])
    np.testing.assert_array_equal(tree.events["time"], t["events"]["time"])
