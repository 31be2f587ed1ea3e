"""Speed and memory of sphFragmentationTree (not a test: prints a table).

    python tests/python/bench_fragmentation_tree.py [--frames 250,500,1000] [--droplets 100] [--size 20]

Writes a steady synthetic spray (tests/python/test_fragmentation_tree.py random_history: about
--droplets droplets a frame of about --size particles, splitting, merging, entering and
leaving) as real droplet tables, then for the first N frames, in a fresh process each: the time
to read and link them (build_tree; wall and CPU time, CPU being the figure that holds on
a shared machine), to write the files (write_tree), the imports, the peak
resident memory (ru_maxrss), and the wall time of the whole command line (sphFragmentationTree,
figures included). Streamed reading shows as a peak that hardly grows with the frames.
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path[:0] = [str(Path(__file__).resolve().parent), str(ROOT / "python")]


def _child(case: str, t1: str, out: str) -> None:
    """One run, in this fresh process: the phases' times and the peak memory, as one line."""
    t = time.perf_counter()
    from sph4foam import fragmentationTree, fragmentationOutput   # the imports (numpy, scipy, h5py)
    imports = time.perf_counter() - t
    _, tables = fragmentationTree.find_tables(Path(case), None)
    files = [f for i, f in tables if fragmentationTree._table_time(f) <= float(t1)]
    t, cpu = time.perf_counter(), time.process_time()
    tree = fragmentationTree.build_tree(files)
    build, build_cpu = time.perf_counter() - t, time.process_time() - cpu
    t = time.perf_counter()
    fragmentationOutput.write_tree(Path(out), tree, np.array([0.0, 0, 1]), np.zeros(3), 20, [])
    write = time.perf_counter() - t
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"{imports} {build} {build_cpu} {write} {peak}")
    print(fragmentationTree.summary(tree))


def _tree(case: Path, out: Path, t1: float) -> tuple[list[float], str, float]:
    """(imports, read + link (wall, CPU), write [s], peak RSS [MB]), summary line, the command's wall."""
    p = subprocess.run([sys.executable, __file__, "--child", str(case), repr(t1), str(out)], capture_output=True,
                       text=True, cwd=ROOT / "python")
    if p.returncode:
        sys.exit(p.stderr)
    figures, line = p.stdout.strip().splitlines()[-2:]
    t = time.perf_counter()
    cmd = subprocess.run([sys.executable, "-m", "sph4foam.fragmentationTree", "-case", str(case), "-time",
                          f":{t1!r}", "-out", str(out)], capture_output=True, text=True, cwd=ROOT / "python")
    if cmd.returncode:
        sys.exit(cmd.stderr)
    return [float(x) for x in figures.split()], line, time.perf_counter() - t


def main() -> int:
    if sys.argv[1:2] == ["--child"]:
        _child(*sys.argv[2:5])
        return 0
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    from test_fragmentation_tree import random_history, write_frames   # not in the child: its imports are measured

    ap.add_argument("--frames", default="250,500,1000")
    ap.add_argument("--droplets", type=int, default=100, help="droplets a frame, about")
    ap.add_argument("--size", type=int, default=20, help="particles of a new blob")
    a = ap.parse_args()
    frames = sorted(int(n) for n in a.frames.split(","))
    with tempfile.TemporaryDirectory() as tmp:
        case = Path(tmp) / "case"
        made: dict = {}
        # inflow balances leaving: about a.droplets droplets a frame
        t = time.perf_counter()
        history = random_history(np.random.default_rng(1), frames[-1], blobs=a.droplets, size=a.size,
                                 inflow=max(a.droplets // 20, 1), leave=0.1, counts=made)
        d = write_frames(case, history)
        rows = sum(1 for _ in d.glob("droplets_*.h5"))
        print(f"wrote {rows} tables in {time.perf_counter() - t:.1f} s; made {made}")
        print(f"{'frames':>7} {'droplet rows':>13} {'read+link [s]':>14} {'CPU [s]':>8} {'CPU ms/frame':>13} "
              f"{'write [s]':>10} {'imports [s]':>12} {'command [s]':>12} {'peak RSS [MB]':>14}")
        for n in frames:
            import h5py

            n_rows = 0
            for k in range(n):
                with h5py.File(d / f"droplets_{2 * k}.h5", "r") as f:
                    n_rows += len(f["nParticles"])
            (imports, build, cpu, write, peak), line, wall = _tree(case, Path(tmp) / f"out{n}", 0.01 * (n - 1))
            print(f"{n:7d} {n_rows:13d} {build:14.2f} {cpu:8.2f} {1e3 * cpu / n:13.2f} {write:10.2f} {imports:12.2f} "
                  f"{wall:12.2f} {peak:14.0f}")
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
