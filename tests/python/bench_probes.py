"""Speed figures of the probes and volumeProbes function objects (not a test: prints a table).

    python tests/python/bench_probes.py [--particles 1000000] [--probes 100] [--threads 1] [--np 2]

Sets up the liquid cylinder of tests/python/test_probes.py (3D, periodic) at about
--particles particles, with --probes points along a line through the column and four
regions (annulus, cylinder, box, slice), then reads each object's timing line
("functionObject <name>: N calls, R rows, S s") from
  - sphFoam -postProcess on the set-up time (serial; one row), and
  - a run of two steps on --np ranks (a row at the start and after each step; --np 0:
    none), with the solver's cost per particle-step from its run summary for comparison.
The cost per row is linear in the particle count (one pass over the particles).
"""

from __future__ import annotations

import argparse
import re
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sphcase import run, run_parallel, write  # noqa: E402
from test_parallel import decompose_dict  # noqa: E402
from test_probes import C, L, R, cylinder_case, functions_dict  # noqa: E402


def objects(n_probes: int) -> str:
    pts = " ".join(f"({0.002 + 0.036*k/max(n_probes - 1, 1):.6g} {C} {L/2})" for k in range(n_probes))
    return functions_dict(f"""
    points {{ type probes; fields (alpha.liquid U p); probeLocations ({pts}); }}
    regions {{ type volumeProbes; fields (alpha.liquid U p);
        regions {{
            ring {{ type annulus; point1 ({C} {C} 0); point2 ({C} {C} {L}); innerRadius {R/2}; outerRadius {1.5*R}; }}
            core {{ type cylinder; point1 ({C} {C} 0); point2 ({C} {C} {L}); radius {R/2}; }}
            side {{ type box; min (0 0 0); max ({L/4} {L} {L}); }}
            cut {{ type slice; point ({C} {C} {L/2}); normal (1 1 1); thickness {L/20}; }}
        }} }}
    """)


def timing(log: str) -> dict[str, tuple[int, float]]:
    return {m[0]: (int(m[1]), float(m[2]))
            for m in re.findall(r"functionObject (\w+): \d+ calls, (\d+) rows, ([0-9.e+-]+) s", log)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=float, default=1e6)
    ap.add_argument("--probes", type=int, default=100)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--np", type=int, default=2)
    a = ap.parse_args()
    n = max(int(round(a.particles ** (1/3))), 10)
    dx = L/n
    with tempfile.TemporaryDirectory() as tmp:
        case = cylinder_case(Path(tmp), dx=dx, lz=L)
        # two steps, below the acoustic bound of Eq. 17 (C1 h/c = 0.05 dx / (1 m/s) here)
        write(case, "system/controlDict.test", f"endTime {0.08*dx:.6g}; deltaT {0.04*dx:.6g}; adjustTimeStep no;\n"
              + objects(a.probes))
        decompose_dict(case, max(a.np, 1), "simple", f"simpleCoeffs {{ n ({max(a.np, 1)} 1 1); delta 0.001; }}")
        t0 = time.time()
        run("sphSetParticles", case, threads=a.threads)
        print(f"{n**3} particles ({n}^3), set up in {time.time() - t0:.1f} s; {a.probes} probes, 4 regions; "
              f"{a.threads} thread(s) per rank", flush=True)
        runs = [("postProcess, serial", lambda: run("sphFoam", case, "-postProcess", threads=a.threads))]
        if a.np > 0:
            runs.append((f"run, {a.np} ranks", lambda: run_parallel("sphFoam", case, a.np, threads=a.threads)))
        for what, go in runs:
            log = go()
            step = re.findall(r"Run summary: (\d+) steps, .* ([0-9.e+-]+) us per particle-step per core", log)
            if step:
                print(f"{what:20s} solver   {step[0][0]} steps  {1e-6*float(step[0][1])*n**3/a.np/a.threads:8.4f} s "
                      f"per step  ({step[0][1]} us per particle-step per core)", flush=True)
            for name, (rows, s) in timing(log).items():
                print(f"{what:20s} {name:8s} {rows} rows  {s/rows:8.4f} s per row  "
                      f"{1e9*s/rows/n**3:6.2f} ns per particle-row", flush=True)


if __name__ == "__main__":
    main()
