"""Speed and memory of sphFragmentationTree (not a test: prints a table).

    python tests/python/bench_fragmentation_tree.py [--frames 250,500,1000] [--droplets 100] [--size 20]

Writes a steady synthetic spray (tests/python/test_fragmentation_tree.py random_history: about
--droplets droplets a frame of about --size particles, splitting, merging, entering and
leaving) as real droplet tables, then runs the command line on the first N frames in a fresh
process for each N: its wall time, the time per frame and its peak resident memory (the
child's ru_maxrss). Streamed reading shows as a peak that does not grow with the frames.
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

sys.path[:0] = [str(Path(__file__).resolve().parent), str(Path(__file__).resolve().parents[2] / "python")]
from sphcase import ROOT  # noqa: E402
from test_fragmentation_tree import random_history, write_frames  # noqa: E402


def _tree(case: Path, out: Path, t1: float) -> tuple[float, float, str]:
    """Wall time, peak RSS [MB] and summary line of one run in a fresh process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    t = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "sph4foam.fragmentationTree", "-case", str(case), "-time", f":{t1!r}",
                        "-outputDir", str(out)], capture_output=True, text=True, cwd=ROOT / "python")
    wall = time.perf_counter() - t
    if p.returncode:
        sys.exit(p.stderr)
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return wall, max(peak, before) / 1024, p.stdout.strip().splitlines()[-1]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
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
        print(f"{'frames':>7} {'droplet rows':>13} {'wall [s]':>9} {'ms/frame':>9} {'peak RSS [MB]':>14}")
        for n in frames:
            import h5py

            n_rows = 0
            for k in range(n):
                with h5py.File(d / f"droplets_{2 * k}.h5", "r") as f:
                    n_rows += len(f["nParticles"])
            wall, peak, line = _tree(case, Path(tmp) / f"out{n}", 0.01 * (n - 1))
            print(f"{n:7d} {n_rows:13d} {wall:9.2f} {1e3 * wall / n:9.2f} {peak:14.0f}")
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
