"""The log's Profile block (src/sph/passes/passProfile.H): the time loop's wall time per stage.

On short runs: the block follows the Run summary; its stages and "other" add up to the loop,
"other" (the loop outside every stage) is a few per cent of it; every stage listed has a
positive time; its us column adds up to the Run summary's figure; a case without interface
passes lists none, a surface-tension case lists them; a 2-rank run adds the maximum over the
ranks. Timing only reads the clock: with $SPH4FOAM_REFERENCE_BUILD naming a build without the
profile (e.g. the pre-profile main), the particles are the same bit for bit at every written
time (bin/tools/compareBuilds checks the same on every tutorial).
"""

import os
import re
import subprocess
from pathlib import Path

import pytest

from sph4foam.particles import particle_series
from sph4foam.sameState import differences
from sphcase import TUTORIALS, copy_case, dambreak_case, env, run, run_parallel, write
from test_parallel import SLABS, _clone, decompose_dict

NUM = r"[0-9.eE+-]+"
ROW = re.compile(rf"^    (\S+)\s+({NUM})\s+({NUM})\s+({NUM})(?:\s+({NUM}))?$")
INTERFACE = {"colourGradient", "smoothing", "curvature"}
# what every run of a closed case with walls times
ALWAYS = {"predict", "sort+migrate", "ghosts", "lists+density", "walls", "momentum", "halo", "correct",
          "events", "statistics", "timeStep", "log", "output"}


def profile(log):
    """{stage: (seconds, % of loop, us per particle-step per core, max rank s or None)}."""
    lines = log.splitlines()
    head = next(i for i, l in enumerate(lines) if l.startswith("Profile: stage"))
    assert any(l.startswith("Run summary:") for l in lines[:head]), "the block comes after the Run summary"
    rows = {}
    for line in lines[head + 1:]:
        m = ROW.match(line)
        if not m:
            break
        rows[m.group(1)] = tuple(float(x) if x is not None else None for x in m.groups()[1:])
    assert lines[head + 1 + len(rows)] == "", "a blank line ends the block"
    return rows


def summary_us(log):
    return float(re.search(rf"^Run summary: .* ({NUM}) us per particle-step per core", log, re.M).group(1))


def check_block(log):
    rows = profile(log)
    loop = rows.pop("loop")[0]
    other = rows["other"][0]
    assert loop > 0
    for name, (s, pct, us, _) in rows.items():
        assert s > 0 or name == "other", f"{name}: {s} s"
        assert pct == pytest.approx(100 * s / loop, abs=0.06)
    assert sum(r[0] for r in rows.values()) == pytest.approx(loop, rel=1e-4)
    assert other < 0.05 * loop, f"the loop outside every stage: {other} s of {loop} s"
    assert sum(r[2] for r in rows.values()) == pytest.approx(summary_us(log), rel=0.01)
    return rows


@pytest.fixture(scope="module")
def dambreak(tmp_path_factory):
    """The free-surface dam break at a/10, run serially (2 threads): (case, log)."""
    case = dambreak_case(tmp_path_factory.mktemp("profile") / "damBreak")
    write(case, "system/controlDict.quick", "endTime 0.02; writeInterval 0.005;\n")
    run("sphSetParticles", case)
    return case, run("sphFoam", case, threads=2)


def test_free_surface_lists_no_interface_pass(dambreak):
    rows = check_block(dambreak[1])
    assert ALWAYS <= set(rows), set(rows)
    assert not INTERFACE & set(rows)
    assert "buffers" not in rows and "functionObjects" not in rows
    assert all(r[3] is None for r in rows.values())       # serial: no max-rank column


def test_surface_tension_lists_the_interface_passes(tmp_path):
    case = copy_case(TUTORIALS / "squareDroplet" / "2D", tmp_path / "squareDroplet")
    write(case, "system/resolution", "spacing 0.04;\n")
    write(case, "system/controlDict.quick", "endTime 0.004; writeInterval 0.002;\n")
    run("sphSetParticles", case)
    rows = check_block(run("sphFoam", case, threads=2))
    assert {"colourGradient", "curvature"} <= set(rows) and ALWAYS - {"walls"} <= set(rows), set(rows)


def test_parallel_adds_the_maximum_over_ranks(dambreak):
    case = _clone(dambreak[0], "np2")
    decompose_dict(case, 2, "simple", SLABS[2])
    log = run_parallel("sphFoam", case, 2)
    assert re.search(r"^Profile: stage .*  max rank s$", log, re.M)
    rows = check_block(log)
    assert all(r[3] is not None and r[3] >= r[0] for r in rows.values()), rows


REFERENCE = os.environ.get("SPH4FOAM_REFERENCE_BUILD")


@pytest.mark.skipif(not REFERENCE, reason="$SPH4FOAM_REFERENCE_BUILD (a build without the profile) not given")
def test_results_are_those_of_the_reference_build(dambreak):
    ref = _clone(dambreak[0], "reference")
    proc = subprocess.run([str(Path(REFERENCE) / "bin" / "sphFoam"), "-case", str(ref)], capture_output=True,
                          text=True, env=env(2), timeout=600)
    assert proc.returncode == 0 and "Profile:" not in proc.stdout, proc.stdout[-2000:]
    mine, theirs = dict(particle_series(dambreak[0])), dict(particle_series(ref))
    assert len(mine) >= 4 and sorted(mine) == sorted(theirs)
    for t in mine:
        assert not differences(theirs[t], mine[t]), f"time {t}"


def test_benchmark_prints_and_writes_the_profile(tmp_path):
    """bin/sphBenchmark: the per-pass profile after the table, and as profile_<stage>_pct in the CSV."""
    import csv
    from sphcase import BUILD, ROOT
    out = tmp_path / "bench.csv"
    p = subprocess.run([str(ROOT / "bin" / "sphBenchmark"), str(tmp_path / "bench"), "--quick", "--no-peer",
                        "--build", str(BUILD), "--dims", "2", "--kernels", "wendlandC2", "--out", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-2000:]
    text = p.stdout.split("Per-pass profile:")[1]
    assert re.search(r"damBreak2D-20k\s+wendlandC2 T1: predict [0-9.]+, ", text), text
    (rec,) = list(csv.DictReader(open(out)))
    shares = {k[len("profile_"):-len("_pct")]: float(v) for k, v in rec.items() if k.startswith("profile_")}
    assert ALWAYS <= set(shares) and not INTERFACE & set(shares), shares
    assert sum(shares.values()) == pytest.approx(100, abs=0.01)
    assert shares["momentum"] > 0 and shares["lists+density"] > 0
