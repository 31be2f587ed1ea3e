/*---------------------------------------------------------------------------*\
  sph4foam: pressure force with the density-weighted inter-particle pressure of
  Hu and Adams (2006, J. Comput. Phys. 213) against every neighbour
  (pairTerms::pressureHuAdams).
\*---------------------------------------------------------------------------*/
#pragma once

#include "momentumTerm.H"

namespace sph
{

struct pressureHuAdams
{
    template<class Seg>
    static scalar coefficient(const momentumOwner& o, const packedState& B, scalar, scalar F,
                              const momentumConstants&)
    {
        return pairTerms::pressureHuAdams(o.A.V, B.V, o.A.rho, B.rho, o.A.p, B.p, F);
    }
};

} // namespace sph
