"""VTK files of the analysis modules: the ParaView ``.pvd`` index of a time series.

A ``.pvd`` (ParaView's "Collection" XML) lists one data file per time::

    <VTKFile type="Collection" version="1.0">
      <Collection>
        <DataSet timestep="0.1" part="0" file="0.1/water.vtp"/>
      </Collection>
    </VTKFile>

``file`` is relative to the ``.pvd``'s directory, so the series can be moved as a whole.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path

from .cli import InputError

__all__ = ["write_pvd", "read_pvd"]


def write_pvd(path, entries) -> Path:
    """Write ``path`` (a .pvd) listing ``entries``: ``(time, file)`` pairs, files relative to it.

    Written to a hidden temporary and renamed, so a reader never sees half an index."""
    path = Path(path)
    root = ET.Element("VTKFile", type="Collection", version="1.0")
    coll = ET.SubElement(root, "Collection")
    for t, f in sorted(entries, key=lambda e: e[0]):
        rel = Path(f)
        if rel.is_absolute():
            rel = Path(os.path.relpath(rel, path.parent))
        ET.SubElement(coll, "DataSet", timestep=repr(float(t)), part="0", file=rel.as_posix())
    ET.indent(root)
    tmp = path.with_name(f".{path.name}.tmp")
    path.parent.mkdir(parents=True, exist_ok=True)
    ET.ElementTree(root).write(tmp, encoding="utf-8", xml_declaration=True)
    os.replace(tmp, path)
    return path


def read_pvd(path) -> list[tuple[float, Path]]:
    """``[(time, absolute file path), ...]`` of a .pvd, in time order."""
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise InputError(f"not a .pvd index ({e})", path, "rewrite it (rerun the utility that wrote it)") from None
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        raise InputError("not a .pvd index (no VTKFile of type Collection)", path,
                         "give the .pvd written by the utility")
    out = []
    for ds in root.iter("DataSet"):
        if ds.get("file") is None or ds.get("timestep") is None:
            raise InputError("a DataSet without file or timestep", path, "rewrite it (rerun the utility)")
        out.append((float(ds.get("timestep")), path.parent / ds.get("file")))
    return sorted(out, key=lambda e: e[0])
