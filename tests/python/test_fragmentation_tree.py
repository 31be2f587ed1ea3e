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


def random_history(rng, n_frames: int, blobs: int = 20, size: int = 40, inflow: int = 0, leave: float = 0.0,
                   counts: dict | None = None):
    """Frames (yielded one by one) of random splits (into 2 or 3) and merges of pairs; ``inflow``
    new blobs a frame and a chance ``leave`` for a droplet to leave whole. ``counts`` gets the
    events as made: breakup, coalescence, vanished, born. Droplets keep >= 2 particles; ids are
    never reused."""
    counts = {} if counts is None else counts
    counts.update(breakup=0, coalescence=0, vanished=0, born=0)
    next_id = blobs * size
    drops = [R(k * size, (k + 1) * size) for k in range(blobs)]
    for f in range(n_frames):
        yield 0.01 * f, 2 * f, drops, rng.random((len(drops), 3))
        if f == n_frames - 1:
            return
        nxt, merging = [], []
        for d in drops:
            u = rng.random()
            if u < leave:
                counts["vanished"] += 1
                continue
            if u < leave + 0.15 and len(d) >= 6:
                cuts = np.sort(rng.choice(np.arange(2, len(d) - 1), size=rng.integers(1, 3), replace=False))
                if np.all(np.diff(np.r_[0, cuts, len(d)]) >= 2):
                    nxt += [np.sort(p) for p in np.split(rng.permutation(d), cuts)]
                    counts["breakup"] += 1
                    continue
            (merging if u > 0.9 else nxt).append(d)
        for k in range(0, len(merging) - 1, 2):
            nxt.append(np.concatenate([merging[k], merging[k + 1]]))
            counts["coalescence"] += 1
        if len(merging) % 2:
            nxt.append(merging[-1])
        for _ in range(inflow):
            nxt.append(R(next_id, next_id + size))
            next_id += size
        counts["born"] += inflow
        drops = nxt


@pytest.mark.parametrize("inflow, leave", [(0, 0.0), (3, 0.05)])
def test_random_history(tmp_path, inflow, leave):
    """An independent count: the events the generator made, none partial."""
    made = {}
    write_frames(tmp_path, random_history(np.random.default_rng(7), 12, inflow=inflow, leave=leave, counts=made))
    t, out = _run(tmp_path)
    assert made["breakup"] > 5 and made["coalescence"] > 3 and (made["vanished"] > 3 or not leave)
    assert (f"12 frames, {len(t['droplets']['droplet'])} droplets, {made['breakup']} breakup events, "
            f"{made['coalescence']} coalescence events, 0 partial events (0 mixed events, "
            f"{made['vanished']} droplets vanished, {made['born']} born)") in out
    assert np.sum(t["events"]["nChildren"][t["events"]["kind"] == 0]) == np.sum(t["spectrum"]["count"])


def test_time_selection(known, tmp_path):
    case, _, _ = known
    rc, out = _main("-case", case, "-time", "0.1:0.3", "-out", tmp_path / "o")
    assert rc == 0 and "3 frames, 6 droplets, 1 breakup events, 1 coalescence events" in out, out


def test_gap(tmp_path):
    write_frames(tmp_path, [KNOWN[0], KNOWN[1], KNOWN[3]])
    d = tmp_path / "postProcessing" / "drops" / "0"
    res = expect_fatal(run_python("fragmentationTree", "-case", str(tmp_path)), "droplets_10.h5",
                       "droplets_30.h5", "gap", fatal="error:")
    assert res.returncode == 2
    assert "3 frames" in _run(tmp_path, "-allowGaps")[1]
    assert "2 frames" in _run(tmp_path, "-time", "0:0.1")[1]   # the gap is outside the selection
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


def test_empty_frame(tmp_path):
    """A frame without droplets between two: everything vanishes, then is born."""
    write_frames(tmp_path, [KNOWN[0], (0.1, 10, [], np.zeros((0, 3))), (0.2, 20, [R(50, 60)], [[0, 0, 0]])])
    _, out = _run(tmp_path)
    assert "3 frames, 2 droplets, 0 breakup events" in out and "1 droplets vanished, 1 born" in out, out


def test_intact_no_events(tmp_path):
    """One droplet that only grows (an intact sheet fed by an inlet): no event, empty tables with
    their headers, and sphBreakupActivity on the given grid finds nothing."""
    from sph4foam import breakupActivity

    write_frames(tmp_path, [(0.1 * k, k, [R(0, 10 + 5 * k)], [[0, 0, 0.1 * k]]) for k in range(4)])
    t, out = _run(tmp_path)
    assert "4 frames, 1 droplets, 0 breakup events, 0 coalescence events, 0 partial events" in out
    assert len(t["events"]["event"]) == 0 and list(t["spectrum"]["count"]) == [0] * 20
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert breakupActivity.main(["-case", str(tmp_path), "-rMax", "1", "-zMin", "0", "-zMax", "1"]) == 0
    assert "0 breakup events in the grid" in buf.getvalue()


def test_mixed_event(tmp_path):
    """A (10) and B (10) exchange halves into C and D in one interval: one mixed event of 2 mothers and
    2 children, at the barycentre of all four, counted with its own kind and as a breakup in each child's line."""
    write_frames(tmp_path, [(0.0, 0, [R(0, 10), R(10, 20)], [[0, 0, 0], [0, 0, 2]]),
                            (0.2, 2, [np.r_[R(0, 5), R(10, 15)], np.r_[R(5, 10), R(15, 20)]],
                             [[0, 0, 1], [0, 0, 4]])])
    t, out = _run(tmp_path)
    ev = t["events"]
    np.testing.assert_array_equal(ev["kind"], [2])
    np.testing.assert_allclose(ev["z"], [(0 + 20 + 10 + 40) / 40])
    np.testing.assert_allclose(ev["time"], [0.1])
    assert "0 breakup events, 0 coalescence events, 0 partial events (1 mixed events" in out
    np.testing.assert_array_equal(t["droplets"]["breakups"], [0, 0, 1, 1])
    assert len(t["links"]["event"]) == 4


def test_streamed(tmp_path, monkeypatch):
    """build_tree holds no more than two tables at any time (a case larger than memory is not loaded)."""
    import gc
    import weakref

    from sph4foam import droplets

    write_frames(tmp_path, random_history(np.random.default_rng(3), 8))
    refs, most = [], [0]
    real = droplets.read_droplet_table

    def counted(path):
        gc.collect()
        most[0] = max(most[0], sum(r() is not None for r in refs))
        table = real(path)
        refs.append(weakref.ref(table))
        return table

    monkeypatch.setattr(fragmentationTree, "read_droplet_table", counted)
    _, tables = fragmentationTree.find_tables(tmp_path, None)
    fragmentationTree.build_tree([f for _, f in tables])
    assert most[0] == 1   # before each read, only the previous frame is still held
