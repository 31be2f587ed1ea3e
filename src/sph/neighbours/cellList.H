/*---------------------------------------------------------------------------*\
  sph4foam: cell-linked list, periodic ghosts and neighbour lists.

Description
    The domain box is covered by cells of size >= R/2 (R the support radius),
    with padding cells on every side to hold ghosts. sort() orders the owned
    particles by cell (a counting sort, stable), so that the five cells
    (ix-2 .. ix+2) of a row are one contiguous range of memory; ghosts are kept
    after the owned particles, sorted by cell among themselves.

    Periodic directions are handled by ghosts (images of the owned particles
    within R of a periodic face, shifted by the period), the same mechanism the
    MPI halo uses; pair loops never see a shift.

    buildNeighbourLists() keeps, for each owned particle, the indices of all
    particles (owned and ghost) within R, in a compressed-row list built fresh
    every step from the cells (no skin: the lists are exact and deterministic).
\*---------------------------------------------------------------------------*/
#pragma once

#include "particleFields.H"
#include "primitives.H"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>
#include <omp.h>

namespace sph
{

struct domainBox
{
    Vec3 min, max;
    std::array<bool, 3> periodic{false, false, false};
    Vec3 length() const { return max - min; }
};

class cellList
{
public:
    //- Cells per support radius: cells of size >= R/2 and a stencil of +-2 cells
    //  visit 6.25 R^2 (2D) or 15.6 R^3 (3D) of candidates instead of 9 R^2 or 27 R^3
    static constexpr int cellsPerSupport = 2;

    cellList() = default;
    cellList(const domainBox& box, scalar R, int dim);

    int dim() const { return dim_; }
    const domainBox& box() const { return box_; }
    scalar R() const { return R_; }

    std::int64_t nCells() const { return std::int64_t(n_[0])*n_[1]*n_[2]; }

    //- Cell coordinate along direction d (clamped into the grid)
    int cellCoord(scalar v, int d) const
    {
        int c = int((v - lo_[d])*invSize_[d]);
        return c < 0 ? 0 : (c >= n_[d] ? n_[d] - 1 : c);
    }
    std::int64_t cellIndex(scalar x, scalar y, scalar z) const
    {
        return cellCoord(x, 0) + std::int64_t(n_[0])*(cellCoord(y, 1) + std::int64_t(n_[1])*cellCoord(z, 2));
    }

    //- Sort owned particles [0, nOwned) by the cell of (xp, yp, zp); permutes all fields
    void sortOwned(particleFields& P);

    //- Append periodic images of owned particles (positions xp shifted) and index
    //  them by cell. Returns the number of ghosts. ghostSource()/ghostShift() say
    //  where each came from.
    std::size_t makePeriodicGhosts(particleFields& P);

    //- Copy the listed fields of every ghost from its source (forward communication)
    template<class... Vecs>
    void updateGhosts(Vecs&... fields) const
    {
        const std::size_t n0 = nOwned_;
        for (std::size_t g = 0; g < ghostSource_.size(); ++g)
        {
            const std::uint32_t s = ghostSource_[g];
            ((fields[n0 + g] = fields[s]), ...);
        }
    }
    //- Ghost predicted positions from their sources
    void updateGhostPositions(particleFields& P) const;

    const std::vector<std::uint32_t>& ghostSource() const { return ghostSource_; }

    //- The rows of cells of the +-cellsPerSupport stencil around the cell of
    //  (x, y, z), in row order: the index ranges [b0, b1) of the owned and of
    //  the ghost particles in each row's cells (the one walk of the stencil, for
    //  the neighbour lists and the point queries). Returns the number of rows.
    struct rowRanges { std::uint32_t owned[2], ghost[2]; };
    static constexpr int maxStencilRows = (2*cellsPerSupport + 1)*(2*cellsPerSupport + 1);
    int stencilRows(scalar x, scalar y, scalar z, rowRanges (&rows)[maxStencilRows]) const
    {
        const int k = cellsPerSupport, zr = dim_ == 3 ? k : 0;
        const int cx = cellCoord(x, 0), cy = cellCoord(y, 1), cz = cellCoord(z, 2);
        const int x0 = std::max(cx - k, 0), x1 = std::min(cx + k, n_[0] - 1);
        int m = 0;
        for (int dz = -zr; dz <= zr; ++dz)
        {
            const int iz = cz + dz;
            if (iz < 0 || iz >= n_[2]) continue;
            for (int dy = -k; dy <= k; ++dy)
            {
                const int iy = cy + dy;
                if (iy < 0 || iy >= n_[1]) continue;
                const std::int64_t row = std::int64_t(n_[0])*(iy + std::int64_t(n_[1])*iz);
                rows[m++] = {{ownedStart_[row + x0], ownedStart_[row + x1 + 1]},
                             {std::uint32_t(nOwned_ + ghostStart_[row + x0]),
                              std::uint32_t(nOwned_ + ghostStart_[row + x1 + 1])}};
            }
        }
        return m;
    }

    //- fn(b, r2) for every particle b (owned and ghost, any kind) within R of the
    //  point (x, y, z), the owned ones first, each in index order (the open
    //  boundaries' mirror points)
    template<class Fn>
    void forEachNear(scalar x, scalar y, scalar z, Fn&& fn, const particleFields& P) const
    {
        const scalar R2 = R_*R_;
        auto scan = [&](const std::uint32_t (&rg)[2])
        {
            for (std::uint32_t b = rg[0]; b < rg[1]; ++b)
            {
                const scalar ddx = x - P.xp[b], ddy = y - P.yp[b], ddz = dim_ == 3 ? z - P.zp[b] : scalar(0);
                const scalar r2 = ddx*ddx + ddy*ddy + ddz*ddz;
                if (r2 < R2) fn(b, r2);
            }
        };
        rowRanges rows[maxStencilRows];
        const int m = stencilRows(x, y, z, rows);
        for (int r = 0; r < m; ++r) scan(rows[r].owned);
        for (int r = 0; r < m; ++r) scan(rows[r].ghost);
    }

    //- Neighbour lists of the owned particles: start_[a] .. start_[a+1] into nbr_.
    //  For wall particles only fluid neighbours are stored (walls interact with
    //  fluid only). Indices only; values(a) are left zero.
    void buildNeighbourLists(const particleFields& P);

    //- The same lists, with one value per pair computed while building. For
    //  every owned a: acc = init(a); batch(acc, a, r2, values, m) fills the m
    //  values from the m squared distances (called twice: the fluid neighbours,
    //  which come first in a's list, then the others); finish(a, acc).
    //  The solver uses it to evaluate the kernel once per pair (summing the
    //  density and keeping grad W for the force loop), in a loop that vectorises.
    template<class Init, class Batch, class Finish>
    void buildNeighbourLists(const particleFields& P, Init&& init, Batch&& batch, Finish&& finish);

    //- Number of fluid neighbours of a: they are the first ones of its list.
    //  "Fluid" here is every kind but walls: fluid and open-boundary buffer
    //  particles (buffers take part in every sum as particles of their phase)
    std::uint32_t nFluidNeighbours(std::size_t a) const { return nFluid_[a]; }

    const std::uint32_t* begin(std::size_t a) const { return nbr_.data() + start_[a]; }
    const std::uint32_t* end(std::size_t a) const { return nbr_.data() + start_[a + 1]; }
    //- The stored pair values of a, aligned with begin(a)
    const scalar* values(std::size_t a) const { return val_.data() + start_[a]; }
    std::size_t nPairs() const { return nbr_.size(); }
    std::size_t bytes() const;

private:
    int dim_ = 3;
    domainBox box_;
    scalar R_ = 0;
    Vec3 lo_;                       // grid origin (domain min minus one padding cell)
    std::array<scalar, 3> size_{1, 1, 1}, invSize_{1, 1, 1};
    std::array<int, 3> n_{1, 1, 1};

    std::size_t nOwned_ = 0;
    std::vector<std::uint32_t> ownedStart_, ghostStart_;   // per cell, size nCells + 1
    std::vector<std::uint32_t> ghostSource_;
    std::vector<std::uint32_t> fluidPrefix_;   // fluid particles before index i (owned, then ghosts)
    void indexGhostFluid(const particleFields& P);
    std::vector<Vec3> ghostShift_;

    std::vector<std::uint32_t> start_, nbr_;
    std::vector<scalar> val_;
    std::vector<std::uint32_t> nFluid_;
    std::vector<std::vector<std::uint32_t>> threadBuf_;
    std::vector<std::vector<scalar>> threadVal_;
    std::vector<std::uint32_t> countTmp_;

    void countingSort(const std::vector<std::int64_t>& cellOf, std::size_t n,
                      std::vector<std::uint32_t>& cellStart, std::vector<std::uint32_t>& order);
};

} // namespace sph

#include "cellListI.H"
