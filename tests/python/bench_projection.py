"""Speed figures of the meshProjection function object (not a test: prints what
sphProjectionBench prints).

    python tests/python/bench_projection.py [--particles 1e7] [--cells 1e6] [--dims 3,2]
                                            [--configs 1x1,1x2,2x1] [--repeat 2] [--keep DIR]

Makes a unit cube of --cells cells (3D: n^3; 2D: n^2 one cell thick, empty front and back) with
blockMesh (binary), then runs `sphProjectionBench` in each configuration RANKSxTHREADS: the
particles fill the mesh's box on a lattice, each rank a slab; the projection is timed for the
deposit and the kernel method, with and without the weighted sums of the means.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from projcase import block_mesh  # noqa: E402
from sphcase import MPIRUN_FLAGS, app, env  # noqa: E402


def mesh(root: Path, dim: int, cells: float) -> Path:
    if dim == 3:
        n = round(cells ** (1/3))
        return block_mesh(root / "mesh3d", (0, 0, 0), (1, 1, 1), (n, n, n),
                          {"walls": "xmin xmax ymin ymax zmin zmax"}, ascii=False)
    n = round(cells ** 0.5)
    return block_mesh(root / "mesh2d", (0, 0, -0.5/n), (1, 1, 0.5/n), (n, n, 1),
                      {"walls": "xmin xmax ymin ymax", "frontAndBack": "zmin zmax"}, {"frontAndBack": "empty"},
                      ascii=False)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=float, default=1e7)
    ap.add_argument("--cells", type=float, default=1e6)
    ap.add_argument("--dims", default="3,2")
    ap.add_argument("--configs", default="1x1,1x2,2x1", help="RANKSxTHREADS, comma-separated")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--keep", help="make the meshes here and keep them")
    a = ap.parse_args()
    root = Path(a.keep) if a.keep else Path(tempfile.mkdtemp(prefix="benchProjection"))
    try:
        for dim in (int(d) for d in a.dims.split(",")):
            case = mesh(root, dim, a.cells)
            for config in a.configs.split(","):
                ranks, threads = (int(v) for v in config.split("x"))
                cmd = [str(app("sphProjectionBench")), "-case", str(case), "-particles", str(a.particles),
                       "-dim", str(dim), "-repeat", str(a.repeat)]
                e = env(threads)
                if ranks > 1:
                    cmd = [shutil.which("mpirun"), *MPIRUN_FLAGS, "-x", f"OMP_NUM_THREADS={threads}",
                           "-np", str(ranks), cmd[0], "-parallel", *cmd[1:]]
                    e["OMPI_MCA_btl_vader_single_copy_mechanism"] = "none"
                print(f"--- {dim}D, {ranks} rank(s) x {threads} thread(s)", flush=True)
                print(subprocess.run(cmd, env=e, check=True, capture_output=True, text=True).stdout, flush=True)
    finally:
        if not a.keep:
            shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
