"""Small VTK XML files written as text: the members of a .pvd series (common/vtkfiles.py)."""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

__all__ = ["write_points_vtp"]


def write_points_vtp(path, points, point_data: dict) -> Path:
    """A small VTK XML PolyData of vertices with point arrays, written as ASCII text: one member
    of a series (pyvista costs ~10 ms a file in object set-up; this a fraction of one)."""
    import numpy as np

    path = Path(path)
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    n = len(p)

    def array(name, a, comps=1):
        a = np.asarray(a)
        kind = "Float64" if a.dtype.kind == "f" else "Int64"
        text = " ".join(repr(float(v)) if kind == "Float64" else str(int(v)) for v in a.ravel())
        return (f'        <DataArray type="{kind}" Name={quoteattr(name)} NumberOfComponents="{comps}" '
                f'format="ascii">{text}</DataArray>')

    body = ['<?xml version="1.0"?>',
            '<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian" header_type="UInt64">',
            "  <PolyData>", f'    <Piece NumberOfPoints="{n}" NumberOfVerts="{n}" NumberOfLines="0" '
            'NumberOfStrips="0" NumberOfPolys="0">',
            "      <Points>", array("Points", p, 3), "      </Points>",
            "      <PointData>", *(array(k, v) for k, v in point_data.items()), "      </PointData>",
            "      <Verts>", array("connectivity", np.arange(n)), array("offsets", np.arange(1, n + 1)),
            "      </Verts>", "    </Piece>", "  </PolyData>", "</VTKFile>", ""]
    path.write_text("\n".join(body))
    return path
