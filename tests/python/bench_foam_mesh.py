"""Speed figures of the OpenFOAM mesh reader and cell locator (not a test: prints a table).

    python tests/python/bench_foam_mesh.py [--cells 100] [--points 1000000] [--threads 2]
                                           [--forms binary,ascii,asciiGz]

Makes a --cells^3 skewed block with blockMesh (tests/data/meshes/skewedBlock) in each form and
runs `sphLocatePoints -random N`, which prints the times of reading the mesh (with its cell
centres and volumes), building the locator and locating N random points of the bounding box.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sphcase import app, env, skewed_block_case  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, default=100, help="cells per direction")
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--forms", default="binary,ascii,asciiGz")
    a = ap.parse_args()
    n = a.cells
    with tempfile.TemporaryDirectory() as tmp:
        for form in a.forms.split(","):
            case = skewed_block_case(Path(tmp) / form, form, f"({n} {n} {n})")
            t0 = time.time()
            subprocess.run(["blockMesh", "-case", str(case)], env=env(), check=True, capture_output=True)
            tb = time.time() - t0
            size = sum(f.stat().st_size for f in (case / "constant/polyMesh").iterdir()) / 1e6
            out = subprocess.run([str(app("sphLocatePoints")), "-case", str(case), "-random", str(a.points)],
                                 env=env(a.threads), check=True, capture_output=True, text=True).stdout
            print(f"{form:8s} {size:7.1f} MB  blockMesh {tb:5.1f} s  | {out.strip()}  [{a.threads} threads]",
                  flush=True)


if __name__ == "__main__":
    main()
