/*---------------------------------------------------------------------------*\
  sph4foam: connected components of a point set (connected-component
  labelling, Rosenfeld and Pfaltz 1966) and the points near another set.

Description
    Two points are connected when |x_a - x_b| <= d (in 2D z is ignored). The
    points are binned into cubes of side d (a radix sort of their cell keys and
    an open-addressing table of the occupied cells: no grid over the bounding
    box, so a sparse spray costs no more than a dense jet), every pair within d
    is found in the 3^dim neighbouring cells (half of the stencil, each pair
    once) and joined by a union-find with path halving. Linear in the number of
    points for a bounded number of points per cell (a liquid at spacing dx with
    d of a few dx).

    Periodic directions (a periodicBox): the pairs are found by the minimum
    image, |x_a - x_b - n L| <= d for the closest n; the cells along such a
    direction tile the period (L/floor(L/d) >= d wide) and the stencil wraps
    around it. d must not exceed L/2 (one image per pair); the points must lie
    in the box up to a period (they are binned by their wrapped coordinate).

    The partition does not depend on the order of the points; the component
    numbers do (the first point of each component in input order gets the
    lowest number): callers label components by their smallest particle id.
\*---------------------------------------------------------------------------*/
#pragma once

#include "primitives.H"

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace sph
{

//- The periodic directions of the labelling: origin and length of the period
struct periodicBox
{
    Vec3 min, length;
    std::array<bool, 3> periodic{false, false, false};
    bool any() const { return periodic[0] || periodic[1] || periodic[2]; }
    //- b - a by the minimum image along the periodic directions
    Vec3 minImage(const Vec3& a, const Vec3& b) const
    {
        Vec3 r = b - a;
        for (int k = 0; k < 3; ++k)
            if (periodic[k]) r[k] -= length[k]*std::nearbyint(r[k]/length[k]);
        return r;
    }
    //- x wrapped into [min, min + length) along the periodic directions
    Vec3 wrap(Vec3 x) const
    {
        for (int k = 0; k < 3; ++k)
            if (periodic[k])
            {
                x[k] -= length[k]*std::floor((x[k] - min[k])/length[k]);
                if (x[k] >= min[k] + length[k]) x[k] = min[k];     // rounding at the top face
            }
        return x;
    }
};

//- Points binned into cubes of side d: the neighbour search of the labelling
class pointBins
{
public:
    pointBins(const std::vector<Vec3>& pts, scalar d, int dim, const periodicBox& box = periodicBox());

    //- Call f(j) for every point j within d of p (p need not be one of the points)
    template<class F>
    void forNear(const Vec3& p, F&& f) const;

    //- Call f(a, b), a != b, once for every pair of points within d
    template<class F>
    void forPairs(F&& f) const;

private:
    std::int64_t keyOf(const Vec3& p, int ox = 0, int oy = 0, int oz = 0) const;
    //- The index of the occupied cell with that key, or -1
    std::int64_t findCell(std::int64_t key) const;
    bool within(const Vec3& a, const Vec3& b) const
    {
        if (periodic_)
        {
            const Vec3 r = box_.minImage(a, b);
            return r.x*r.x + r.y*r.y + (dim_ == 3 ? r.z*r.z : 0.0) <= d2_;
        }
        const scalar dx = a.x - b.x, dy = a.y - b.y, dz = dim_ == 3 ? a.z - b.z : 0.0;
        return dx*dx + dy*dy + dz*dz <= d2_;
    }

    const std::vector<Vec3>& pts_;
    scalar d_, d2_;
    int dim_;
    periodicBox box_;
    bool periodic_ = false;
    Vec3 lo_, cell_;                        // cell side per direction (d, or L/floor(L/d))
    std::array<std::int64_t, 3> nPeriod_{0, 0, 0};   // cells along a periodic direction (0: not)
    std::vector<std::uint32_t> order_;      // points sorted by cell
    std::vector<std::int64_t> cellKey_;     // occupied cells, in key order
    std::vector<std::uint32_t> cellStart_;  // their ranges in order_ (nCells + 1)
    std::vector<std::int64_t> table_;       // open addressing: cell index or -1
    std::uint64_t mask_ = 0;
    int shift_ = 60;                        // 64 - log2(table size)
};

//- Component number of every point (0 .. nComponents-1, numbered by first point)
std::vector<std::uint32_t> connectedComponents(const pointBins& bins, std::size_t n, std::uint32_t& nComponents);

//- For every point of pts: 1 if a point of others is within d (others' bins)
std::vector<std::uint8_t> nearAny(const std::vector<Vec3>& pts, const pointBins& others);

//- order stably sorted by key[order[i]] (LSD radix sort, 11-bit digits, as many
//  as the largest key needs): linear in the number of keys
std::vector<std::uint32_t> radixSorted(const std::vector<std::uint64_t>& key, std::vector<std::uint32_t> order);

} // namespace sph

#include "clusterLabellingI.H"
