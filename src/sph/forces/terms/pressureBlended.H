/*---------------------------------------------------------------------------*\
  sph4foam: pressure force with the interface blending of the paper's Eq. 16
  (pairTerms::pressureBlended) against fluid neighbours, inside the transition
  band d < 3h of the interface distance; Eq. 8a against walls.
\*---------------------------------------------------------------------------*/
#pragma once

#include "momentumTerm.H"

namespace sph
{

struct pressureBlended
{
    template<class Seg>
    static scalar coefficient(const momentumOwner& o, const packedState& B, scalar VaVb, scalar F,
                              const momentumConstants& c)
    {
        return Seg::value ? pairTerms::pressureBlended(VaVb, o.A.p, B.p, o.A.dist, B.dist, c.inv3h, F)
                          : pairTerms::pressure(VaVb, o.A.p, B.p, F);
    }
};

} // namespace sph
