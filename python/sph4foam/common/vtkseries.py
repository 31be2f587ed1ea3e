"""ParaView's collection format (.pvd): one index of VTK XML files by time."""

from __future__ import annotations

import os
from pathlib import Path
from xml.sax.saxutils import quoteattr

__all__ = ["write_pvd"]


def write_pvd(path, entries) -> Path:
    """Write ``path`` (.pvd) indexing ``entries``: (time, file) pairs, files relative to it or absolute."""
    path = Path(path)
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">', "  <Collection>"]
    for t, f in entries:
        rel = os.path.relpath(Path(f), path.parent) if Path(f).is_absolute() else str(f)
        lines.append(f'    <DataSet timestep="{float(t)!r}" group="" part="0" file={quoteattr(rel)}/>')
    lines += ["  </Collection>", "</VTKFile>", ""]
    path.write_text("\n".join(lines))
    return path
