"""The fault-injection suite's one checker: a faulty input or a fault at run time must end
the program with a clear message and touch nothing written before.

    before = snapshot(case)
    proc = run_app("sphFoam", case)                   # or run_cmd([...])
    expect_fatal(proc, "particles.hdf", "rho")         # exit code, message, no signal
    assert_unchanged(case, before)                     # every earlier file byte-identical

Every test of tests/python/test_faults_*.py goes through these, so each fault case
asserts the same four things: a non-zero exit code, no signal (no segfault, abort or
uncaught exception), the message naming the cause (file, entry), and the files written
before the run left exactly as they were.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import signal
import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

from sphcase import MPIRUN_FLAGS, ROOT, app, env

# what a crash prints instead of a FOAM FATAL message
CRASH_MARKERS = ("Traceback (most recent call last)", "terminate called", "Segmentation fault",
                 "core dumped", "std::bad_alloc", "filesystem_error", "HDF5-DIAG", "what():",
                 "vector::_M_range_check", "Aborted", "signal 11", "Signal: Segmentation")


@dataclass
class Result:
    cmd: Sequence[str]
    returncode: int
    out: str

    def tail(self, n: int = 40) -> str:
        return f"$ {' '.join(map(str, self.cmd))}\n(exit {self.returncode})\n" + \
            "\n".join(self.out.splitlines()[-n:])


INDEX_SUFFIXES = (".series", ".pvd")   # time-series indices: they grow with every write


def _indexed_files(path: Path) -> set[str]:
    """The files a .series or .pvd index lists."""
    return set(re.findall(r'(?:"name"\s*:\s*"|file=")([^"]+)"', path.read_text(errors="replace")))


def snapshot(root: Path, skip: Iterable[str] = ("log.",)) -> dict[str, str]:
    """sha256 of every file below root (log.* left out: a new run writes its own log);
    for a time-series index, the files it lists."""
    skip = tuple(skip)
    found = {}
    for p in sorted(Path(root).rglob("*")):
        if p.is_file() and not p.name.startswith(skip):
            key = str(p.relative_to(root))
            found[key] = (sorted(_indexed_files(p)) if p.name.endswith(INDEX_SUFFIXES)
                          else hashlib.sha256(p.read_bytes()).hexdigest())
    return found


def assert_unchanged(root: Path, before: dict) -> None:
    """Every file of the snapshot is still there, byte for byte (new files may appear);
    an index may list more times than before, never fewer."""
    after = snapshot(root)
    lost = sorted(set(before) - set(after))
    changed = sorted(k for k in before if k in after and after[k] != before[k]
                     and not (k.endswith(INDEX_SUFFIXES) and set(before[k]) <= set(after[k])))
    assert not lost and not changed, f"files written before were lost {lost} or changed {changed}"


def run_cmd(cmd: Sequence[str], cwd: Path | None = None, timeout: float = 300, threads: int = 1,
            **extra_env) -> Result:
    proc = subprocess.run([str(c) for c in cmd], cwd=cwd, capture_output=True, text=True,
                          env=env(threads, **extra_env), timeout=timeout, stdin=subprocess.DEVNULL)
    return Result(cmd, proc.returncode, proc.stdout + proc.stderr)


def run_app(name: str, case: Path, *args, timeout: float = 300, threads: int = 1, **extra_env) -> Result:
    """An sph4foam application on a case (its output is returned, not written as log.<app>)."""
    return run_cmd([app(name), "-case", case, *args], timeout=timeout, threads=threads, **extra_env)


def run_parallel_app(name: str, case: Path, np: int, *args, timeout: float = 300, **extra_env) -> Result:
    mpirun = shutil.which("mpirun")
    assert mpirun, "mpirun missing: bin/setup installs openmpi-bin"
    cmd = [mpirun, *MPIRUN_FLAGS, "-x", "OMP_NUM_THREADS=1", "-np", str(np), app(name), "-parallel",
           "-case", case, *args]
    return run_cmd(cmd, timeout=timeout, OMPI_MCA_btl_vader_single_copy_mechanism="none",
                   OMPI_MCA_rmaps_base_oversubscribe="1", **extra_env)


def run_python(module: str, *args, cwd: Path | None = None, timeout: float = 120) -> Result:
    """python -m sph4foam.<module> with the project's venv (the one running the tests)."""
    import sys
    return run_cmd([sys.executable, "-m", f"sph4foam.{module}", *args], cwd=cwd, timeout=timeout,
                   PYTHONPATH=str(ROOT / "python"))


def expect_no_crash(res: Result) -> None:
    """No signal and none of a crash's marks in the output."""
    assert res.returncode >= 0, f"killed by signal {signal.Signals(-res.returncode).name}\n{res.tail()}"
    assert res.returncode < 128, f"exit {res.returncode} (a signal through a shell or mpirun)\n{res.tail()}"
    for mark in CRASH_MARKERS:
        assert mark not in res.out, f"crash marker {mark!r} in the output\n{res.tail()}"


def expect_fatal(res: Result, *needles: str, fatal: str = "FOAM FATAL") -> Result:
    """A clean failure: exit code non-zero, no signal, a FOAM FATAL message (or for the Python
    utilities, `fatal=''`: an 'error:' line) naming each of the needles, and no End after it."""
    expect_no_crash(res)
    assert res.returncode != 0, f"exit 0 on a fault\n{res.tail()}"
    if fatal:
        assert fatal in res.out, f"no {fatal!r} message\n{res.tail()}"
        after = res.out.split(fatal, 1)[1]
        assert not any(line.strip() == "End" for line in after.splitlines()), f"End after the error\n{res.tail()}"
    low = res.out.lower()
    for n in needles:
        assert n.lower() in low, f"the message does not name {n!r}\n{res.tail()}"
    return res


def expect_ok(res: Result) -> Result:
    expect_no_crash(res)
    assert res.returncode == 0, res.tail()
    return res


def tmpfs(path: Path, size: str = "3m") -> Path | None:
    """Mount a small tmpfs at path (root only); None where mounting is not allowed."""
    path.mkdir(parents=True, exist_ok=True)
    proc = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)],
                          capture_output=True, text=True)
    return path if proc.returncode == 0 else None


def umount(path: Path) -> None:
    subprocess.run(["umount", "-l", str(path)], capture_output=True)


def fill_disk(path: Path, leave: int = 0) -> None:
    """Fill the file system of path, leaving about `leave` bytes free."""
    stat = os.statvfs(path)
    free = stat.f_bavail*stat.f_frsize - leave
    if free > 0:
        with open(path / ".filler", "wb") as f:
            try:
                f.write(b"\0"*free)
            except OSError:
                pass
