/*---------------------------------------------------------------------------*\
  sph4foam: domain decomposition of the particles (system/decomposeParDict).

Description
    Splits the particles into numberOfSubdomains boxes. Every cut is a plane
    normal to a coordinate axis, so each processor owns an axis-aligned box
    (its subdomain), and the boxes tile the domain. A cut falls midway between
    two distinct particle coordinates, so that lattice planes are never split
    and a particle's processor follows from its position alone (what the
    parallel solver's migration uses).

    The cuts balance a weight: 1 per fluid or open-boundary buffer particle,
    1/4 per wall particle (a wall particle keeps only its fluid neighbours;
    the same estimate the neighbour search splits its threads by).

    Methods (OpenFOAM's keywords and coefficient syntax):
        simple        n (nx ny nz): nx slabs along x of equal weight over all the
                      particles, the same independently along y and z; processor
                      ix + nx (iy + ny iz)
        hierarchical  n (nx ny nz), order xyz: split into n1 slabs along the first
                      direction of 'order', each of them into n2 along the second,
                      and so on (equal weight within each parent); processor
                      i3 + n3 (i2 + n2 i1) for order's directions 1, 2, 3
        rcb           recursive coordinate bisection: split the set across its
                      longest extent into floor(N/2) and ceil(N/2) processors'
                      worth of weight, recursively (any N, balanced to the
                      granularity of one lattice plane)

Usage (system/decomposeParDict)
    numberOfSubdomains 4;
    method          hierarchical;       // simple | hierarchical | rcb
    simpleCoeffs        { n (2 2 1); delta 0.001; }
    hierarchicalCoeffs  { n (2 2 1); delta 0.001; order xyz; }
    (delta is OpenFOAM's rotation tolerance: read, not needed on axis-aligned cuts)
\*---------------------------------------------------------------------------*/
#pragma once

#include "dictionary.H"
#include "particleFields.H"
#include "primitives.H"

#include <array>
#include <vector>

namespace sph
{

struct subdomainBox
{
    Vec3 min, max;
};

class decomposition
{
public:
    //- From a decomposeParDict; dim 2 or 3; domain: the case's domain box
    static decomposition read(const dictionary& d, int dim, const Vec3& domainMin, const Vec3& domainMax);

    int nProcs() const { return nProcs_; }
    const word& method() const { return method_; }

    //- Processor of every particle [0, P.nOwned) (the cuts come from these
    //  particles' positions); fills boxes(). Weights: per particle (the parallel
    //  solver's cost estimate, whole numbers so that every sum is exact),
    //  default weight(kind)
    std::vector<int> decompose(const particleFields& P, const std::vector<scalar>* weights = nullptr);

    //- Subdomain of each processor (after decompose)
    const std::vector<subdomainBox>& boxes() const { return boxes_; }

    //- The processor whose box holds r (after decompose; the outer boxes reach
    //  past the domain box, so every point has one)
    int processorOf(const Vec3& r) const;

    //- A particle's weight in the balance: 1, a wall particle 1/4
    static scalar weight(std::int32_t kind) { return kind == std::int32_t(particleKind::wall) ? 0.25 : 1.0; }

private:
    int nProcs_ = 1, dim_ = 3;
    word method_ = "simple";
    std::array<int, 3> n_{1, 1, 1};
    std::array<int, 3> order_{0, 1, 2};
    Vec3 domainMin_, domainMax_;
    std::vector<subdomainBox> boxes_;
};

} // namespace sph
