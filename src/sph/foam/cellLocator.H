/*---------------------------------------------------------------------------*\
  sph4foam: which cell of an OpenFOAM polyMesh holds a point.

Description
    A uniform grid of bins over the mesh's bounding box (about one bin per
    cell, sized from the mean cell volume) lists, per bin, the cells whose
    bounding box overlaps it; a query tests only the cells of the point's bin,
    first by bounding box, then exactly.

    The exact test is OpenFOAM's tet decomposition: the cell is the union of
    the tets (cell centre, face centre, two consecutive face points) over its
    faces, so non-planar faces, skewed hexahedra and general polyhedra are
    handled, and neighbouring cells share the same triangles (a point is in
    one cell, or on their common face). Points on a shared face (within a
    rounding tolerance) go to the lowest cell index; -1 is outside the mesh.

Usage
    const sph::foam::polyMesh mesh(caseDir);
    const sph::foam::cellLocator locator(mesh);
    label c = locator.findCell(p);                     // -1: outside
    std::vector<label> cs = locator.findCells(pts);    // OpenMP threads
\*---------------------------------------------------------------------------*/
#pragma once

#include "polyMesh.H"

#include <cstdint>
#include <vector>

namespace sph
{
namespace foam
{

class cellLocator
{
public:
    explicit cellLocator(const polyMesh& mesh);

    //- The cell holding p, or -1 outside the mesh
    label findCell(const Vec3& p) const;

    //- findCell for every point, in parallel
    std::vector<label> findCells(const std::vector<Vec3>& pts) const;

    //- The exact test: is p in cell c's tet decomposition?
    bool inCell(const Vec3& p, label c) const;

    //- Number of bins per direction (tests, messages)
    const std::int64_t* bins() const { return n_; }

private:
    const polyMesh& mesh_;
    Vec3 lo_, hi_;                       // mesh bounding box
    Vec3 inv_;                           // bins per unit length
    std::int64_t n_[3] = {1, 1, 1};
    std::vector<Vec3> cellLo_, cellHi_;
    std::vector<std::int64_t> binOffsets_;
    std::vector<std::int32_t> binCells_;  // cell labels, by bin
};

} // namespace foam
} // namespace sph
