"""What a run cost, read from its log.sphFoam: the figures of the speed/accuracy tables.

``run_cost(case_dir)`` returns a dict with the kernel, hByDx, the fluid particle count at
the end, the number of steps, the CPU seconds (the log's last ExecutionTime, all threads),
the clock seconds, the threads and the cost per particle-step per core. A log that holds
several runs (a restart appends to log.sphFoam only when the user does so) is read from
its last run summary.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

from .common import cli

__all__ = ["run_cost", "cost_columns", "main"]


_SUMMARY = re.compile(r"Run summary: (\d+) steps, ([0-9.eE+-]+) particle-steps, ([0-9.eE+-]+) us per "
                      r"particle-step per core \((?:\d+ ranks x )?(\d+) threads?\)")
_EXEC = re.compile(r"ExecutionTime = ([0-9.eE+-]+) s\s+ClockTime = ([0-9.eE+-]+) s")
_KERNEL = re.compile(r"^\s*kernel\s+(\w+) \(hByDx ([0-9.eE+-]+)")
_FLUID = re.compile(r"Particles: fluid (\d+)")


def run_cost(case_dir, log_name="log.sphFoam", missing_ok=False) -> dict:
    """The cost figures of a finished run; with missing_ok, a case without the log (or
    without a finished run in it) gives None for every figure instead of an error."""
    out = {"kernel": None, "hByDx": None, "particles": None, "steps": None, "cpu_s": None,
           "clock_s": None, "threads": None, "us_per_particle_step_core": None}
    log = Path(case_dir) / log_name
    if missing_ok and not log.is_file():
        return out
    text = log.read_text(errors="replace")
    for line in text.splitlines():
        m = _KERNEL.match(line)
        if m:
            out["kernel"], out["hByDx"] = m.group(1), float(m.group(2))
        m = _FLUID.search(line)
        if m:
            out["particles"] = int(m.group(1))
        m = _EXEC.search(line)
        if m:
            out["cpu_s"], out["clock_s"] = float(m.group(1)), float(m.group(2))
        m = _SUMMARY.search(line)
        if m:
            out["steps"] = int(m.group(1))
            out["us_per_particle_step_core"] = float(m.group(3))
            out["threads"] = int(m.group(4))
    if out["steps"] is None:
        if missing_ok:
            return out
        raise cli.InputError("no 'Run summary' line (the run did not finish)", Path(case_dir) / log_name,
                             "run the case to its end time (or give the log of a finished run)")
    return out


def cost_columns(case_dir) -> dict:
    """The speed/accuracy columns of an analysis table (kernel, steps, cpu_s) for a case,
    blank ("") where the case has no finished log (e.g. synthetic test data)."""
    c = run_cost(case_dir, missing_ok=True)
    return {k: ("" if c[k] is None else c[k]) for k in ("kernel", "steps", "cpu_s")}


@cli.guard
def main(argv=None) -> int:
    ap = cli.parser("sph4foam.runlog", __doc__, "What a run cost, from its log.\n\n"
                    "    python -m sph4foam.runlog CASE [CASE ...] [--log log.sphFoam]")
    ap.add_argument("case", nargs="+", help="case directories")
    ap.add_argument("--log", default="log.sphFoam", help="the log's name in each case (default log.sphFoam)")
    a = ap.parse_args(argv)
    for case in a.case:
        if not Path(case).is_dir():
            raise cli.InputError("no such case directory", case, "give the case directory")
        c = run_cost(case, a.log)
        print(f"{case}: " + ", ".join(f"{k} {v}" for k, v in c.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
