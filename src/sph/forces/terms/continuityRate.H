/*---------------------------------------------------------------------------*\
  sph4foam: the continuity equation over all neighbours (Monaghan 1992),
  drho_a/dt = rho_a sum_b V_b u_ab . grad W_ab (pairTerms::continuity).
\*---------------------------------------------------------------------------*/
#pragma once

#include "momentumTerm.H"

namespace sph
{

struct continuityRate
{
    template<class Seg>
    static void add(scalar& dr, const momentumOwner& o, const packedState& B, scalar uabr, scalar F)
    {
        dr += pairTerms::continuity(o.A.rho, B.V, uabr, F);
    }
};

} // namespace sph
