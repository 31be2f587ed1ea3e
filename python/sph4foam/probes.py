"""Reader of OpenFOAM-style probe files: the probes and volumeProbes function objects'
output (src/sph/functionObjects/probeFields.H), which is OpenFOAM v1912's probes layout::

    postProcessing/<name>/<startTime>/<field>
    # Probe 0 (0.1 0.05 0)                 (volumeProbes: # Region 0 ring annulus volume ...)
    # Probe 1 (0.2 0.05 0)
    #           Probe                 0                 1
    #            Time
                    0             0.998                 1
                1e-05     (0.1 0 -0.02)           (0 0 0)

A vector column is ``(x y z)``; ``nan`` where nothing was sampled. A restart writes a new
``<startTime>`` directory: ``read_probe_series`` joins them, the later run's rows replacing
the earlier run's from its start time on (what the restarted run recomputed).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .common.cli import InputError

__all__ = ["ProbeFile", "read_probe_file", "start_directories", "probe_fields", "read_probe_series"]


@dataclass
class ProbeFile:
    time: np.ndarray               # (nt,)
    values: np.ndarray             # (nt, nProbes) or (nt, nProbes, 3)
    labels: list[str] = field(default_factory=list)   # a line per probe: '(x y z)' or 'ring annulus ...'
    path: Path | None = None

    @property
    def n_probes(self) -> int:
        return self.values.shape[1]

    @property
    def is_vector(self) -> bool:
        return self.values.ndim == 3


# '# Probe 0 (x y z)' or '# Region 0 name type ...', not the column line '# Probe 0 1 2'
_LABEL = re.compile(r"#\s*(?:Probe\s+(\d+)\s+(\(.*\))|Region\s+(\d+)\s+(.*\S))\s*$")


def read_probe_file(path) -> ProbeFile:
    """One probe file; a row cut short, a value that is not a number or no probe column is
    an InputError naming the file and the line."""
    path = Path(path)
    if not path.is_file():
        raise InputError("no probe file", path, "run sphFoam with a probes or volumeProbes function object")
    labels, times, rows, width, vector = {}, [], [], None, None
    for n, line in enumerate(path.read_text().splitlines(), 1):
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            m = _LABEL.match(s)
            if m:
                labels[int(m.group(1) or m.group(3))] = m.group(2) or m.group(4)
            continue
        is_vec = "(" in s
        tokens = s.replace("(", " ").replace(")", " ").split()
        if width is None:
            width, vector = len(tokens), is_vec
            if width < 2:
                raise InputError(f"line {n} has one column (Time) and no probe values", path,
                                 "the function object has no probe or region: give it probeLocations or regions")
            if vector and (width - 1) % 3:
                raise InputError(f"line {n}: {width - 1} vector components are not whole vectors", path,
                                 "fix or remove the line")
        if len(tokens) != width or is_vec != vector:
            raise InputError(f"line {n} has {len(tokens)} values where the first row has {width}", path,
                             "a run stopped while writing it? remove the line")
        try:
            rows.append([float(x) for x in tokens])
        except ValueError:
            raise InputError(f"line {n} holds a value that is not a number: {s[:60]!r}", path,
                             "fix or remove the line") from None
    if not rows:
        raise InputError("no rows (an empty probe file)", path, "run the case longer or check writeControl")
    a = np.array(rows)
    values = a[:, 1:].reshape(len(a), -1, 3) if vector else a[:, 1:]
    return ProbeFile(time=a[:, 0], values=values,
                     labels=[labels.get(k, str(k)) for k in range(values.shape[1])], path=path)


def start_directories(case, name: str) -> list[Path]:
    """postProcessing/<name>/<startTime>/ of a case, by start time (several after restarts)."""
    root = Path(case) / "postProcessing" / name
    dirs = []
    for p in root.glob("*") if root.is_dir() else []:
        try:
            dirs.append((float(p.name), p))
        except ValueError:
            continue
    if not dirs:
        raise InputError(f"no output of the function object '{name}'", root,
                         "run sphFoam with that function object (or check its name)")
    return [p for _, p in sorted(dirs)]


def probe_fields(case, name: str) -> list[str]:
    """The fields written by the function object (the file names, over every start time)."""
    return sorted({p.name for d in start_directories(case, name) for p in d.iterdir() if p.is_file()})


def read_probe_series(case, name: str, field_name: str) -> ProbeFile:
    """A field's probe file over every start time, restarts joined (the later run wins from
    its start time on); a start time without the file is skipped, none at all is an error."""
    dirs = start_directories(case, name)
    parts = [read_probe_file(d / field_name) for d in dirs if (d / field_name).is_file()]
    if not parts:
        raise InputError(f"no probe file '{field_name}'", dirs[0].parent,
                         f"the function object wrote {probe_fields(case, name) or 'nothing'}; check -field")
    out = parts[0]
    for nxt in parts[1:]:
        if nxt.values.shape[1:] != out.values.shape[1:]:
            raise InputError(f"{nxt.values.shape[1]} probe columns where the earlier run has {out.values.shape[1]}",
                             nxt.path, "the probes changed at the restart: select one run with -time")
        keep = out.time < nxt.time[0] - 1e-12 * max(1.0, abs(nxt.time[0]))
        out = ProbeFile(np.concatenate([out.time[keep], nxt.time]), np.concatenate([out.values[keep], nxt.values]),
                        out.labels, nxt.path)
    bad = np.nonzero(np.diff(out.time) <= 0)[0]
    if len(bad):
        raise InputError(f"times not increasing at t = {out.time[bad[0] + 1]:g}", out.path,
                         "a repeated or out-of-order row: remove it")
    return out
