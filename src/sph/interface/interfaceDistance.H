/*---------------------------------------------------------------------------*\
  sph4foam: the distance of a particle to the phase interface.

Description
    d_a = min over other-phase neighbours |r_ab| - dx/2, clamped to [0, 3h]
    (3h: no other phase within the support). It feeds the pressure blending
    across the interface (paper Eq. 16, pairTerms::pressureBlended). Summed in
    the colour-gradient pass's loop: the same neighbours, one list walk.
\*---------------------------------------------------------------------------*/
#pragma once

#include "primitives.H"

#include <algorithm>
#include <cmath>

namespace sph
{

struct interfaceDistance
{
    scalar r2min = 1e300;
    void add(scalar r2) { r2min = std::min(r2min, r2); }
    //- The distance, or band when no other-phase neighbour was seen
    scalar value(scalar dx, scalar band, scalar current) const
    {
        return r2min < 1e299 ? std::clamp(std::sqrt(r2min) - 0.5*dx, scalar(0), band) : current;
    }
};

} // namespace sph
