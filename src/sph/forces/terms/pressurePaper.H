/*---------------------------------------------------------------------------*\
  sph4foam: pressure force, the paper's symmetric form (Eq. 8a):
  -(V_a V_b)(p_a + p_b) F against every neighbour (pairTerms::pressure).
\*---------------------------------------------------------------------------*/
#pragma once

#include "momentumTerm.H"

namespace sph
{

struct pressurePaper
{
    template<class Seg>
    static scalar coefficient(const momentumOwner& o, const packedState& B, scalar VaVb, scalar F,
                              const momentumConstants&)
    {
        return pairTerms::pressure(VaVb, o.A.p, B.p, F);
    }
};

} // namespace sph
