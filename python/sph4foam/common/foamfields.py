"""OpenFOAM cell fields of a case: read, write (atomically), the time directories that hold
them, and the cells of a 2D (one cell thick) mesh as polygons for pictures.

Reading goes through foamlib (ascii and binary fields); writing is a plain ascii
``volScalarField`` that OpenFOAM, foamlib and ParaView read back.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from .cli import InputError

__all__ = ["read_cell_field", "patch_types", "write_scalar_field", "write_atomic", "time_fields", "plane_cells",
           "CONSTRAINT_TYPES"]

# patch types a field must repeat (the mesh's own constraint); any other patch gets zeroGradient
CONSTRAINT_TYPES = ("empty", "symmetryPlane", "symmetry", "wedge", "cyclic", "cyclicAMI", "processor")


def read_cell_field(path, n_cells: int) -> np.ndarray:
    """The internal field of a volScalarField (uniform expanded to n_cells)."""
    from foamlib import FoamFieldFile

    path = Path(path)
    if not path.is_file():
        raise InputError("no such field file", path, "write the field first (or check -phase)")
    a = np.asarray(FoamFieldFile(path).internal_field, dtype=float)
    if a.ndim == 0 or a.size == 1:
        a = np.full(n_cells, float(a.reshape(-1)[0]))
    if a.ndim != 1 or a.size != n_cells:
        raise InputError(f"the field has {a.size} values for a mesh of {n_cells} cells (or is not a scalar)",
                         path, "use a field of this case's mesh")
    return a


def patch_types(path) -> dict[str, str]:
    """``{patch: type}`` of a field file's boundaryField."""
    from foamlib import FoamFieldFile

    bf = FoamFieldFile(path).boundary_field
    return {str(name): str(entry["type"]) for name, entry in bf.items()}


def write_scalar_field(path, values, patches: dict[str, str], note: str = "") -> Path:
    """An ascii volScalarField (dimensionless) written through a temporary file and a rename,
    so a reader never sees half a file. Constraint patches keep their type, the others are
    zeroGradient (the field is a cell field; its patch values are only for viewing)."""
    path = Path(path)
    v = np.asarray(values, dtype=float)
    lines = ["/*--------------------------------*- C++ -*----------------------------------*\\",
             f"  sph4foam: {note}" if note else "  sph4foam",
             "\\*---------------------------------------------------------------------------*/",
             "FoamFile", "{", "    version     2.0;", "    format      ascii;", "    class       volScalarField;",
             f'    location    "{path.parent.name}";', f"    object      {path.name};", "}", "",
             "dimensions      [0 0 0 0 0 0 0];", "",
             f"internalField   nonuniform List<scalar>\n{v.size}\n("]
    lines += [f"{x:.10g}" for x in v]
    lines += [")", ";", "", "boundaryField", "{"]
    for name, typ in patches.items():
        lines += [f"    {name}", "    {", f"        type            {typ if typ in CONSTRAINT_TYPES else 'zeroGradient'};",
                  "    }"]
    lines += ["}", ""]
    return write_atomic(path, "\n".join(lines))


def write_atomic(path, text: str) -> Path:
    """Write a text file through a hidden temporary beside it and a rename: a reader (or a
    run that stops) never sees half a file."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        tmp.write_text(text)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def time_fields(case_dir, field: str) -> dict[str, float]:
    """``{time name: time}`` of the time directories of a case that hold ``field``."""
    out = {}
    for entry in os.scandir(case_dir):
        if entry.is_dir() and (Path(entry.path) / field).is_file():
            try:
                out[entry.name] = float(entry.name)
            except ValueError:
                continue
    return dict(sorted(out.items(), key=lambda kv: kv[1]))


def plane_cells(case_dir) -> tuple[list[np.ndarray], tuple[int, int]]:
    """The cells of a 2D mesh as polygons in its plane: its faces on one side of the
    'empty' patch, in cell order, and the two in-plane axes. A 3D mesh is an InputError."""
    from foamlib import FoamFile

    mesh = Path(case_dir) / "constant" / "polyMesh"
    boundary = FoamFile(mesh / "boundary")[None]       # [(name, {type, nFaces, startFace...}), ...]
    empty = [(name, d) for name, d in boundary if d.get("type") == "empty"]
    if not empty:
        raise InputError("the mesh has no 'empty' patch (not a 2D case)", mesh / "boundary",
                         "pictures of fields are drawn for 2D (one cell thick) meshes")
    points = np.asarray(FoamFile(mesh / "points")[None], dtype=float)
    faces = FoamFile(mesh / "faces")[None]
    owner = np.asarray(FoamFile(mesh / "owner")[None], dtype=np.int64).reshape(-1)
    start, n = int(empty[0][1]["startFace"]), int(empty[0][1]["nFaces"])
    normal_axis = int(np.argmin(np.ptp(points, axis=0)))
    axes = tuple(a for a in range(3) if a != normal_axis)
    lo = points[:, normal_axis].min()
    n_cells = int(owner.max()) + 1
    polys: list = [None] * n_cells
    for f in range(start, start + n):
        fv = np.asarray(faces[f], dtype=np.int64)
        p = points[fv]
        if np.all(np.abs(p[:, normal_axis] - lo) < 1e-9 * max(1.0, abs(lo)) + 1e-12):
            polys[owner[f]] = p[:, axes]
    if any(p is None for p in polys):
        raise InputError("some cells have no face on the 'empty' patch (not one cell thick)", mesh,
                         "pictures of fields are drawn for 2D (one cell thick) meshes")
    return polys, axes
