/*---------------------------------------------------------------------------*\
  sph4foam: Cleary's viscous force (paper Eq. 8b, pairTerms::viscous), with the
  inter-particle viscosity of Eq. 9 between fluid particles and rho_a nu_a
  against a wall (B.nu = 1 no-slip, 0 free-slip: no viscous sum).
\*---------------------------------------------------------------------------*/
#pragma once

#include "momentumTerm.H"

namespace sph
{

struct clearyViscosity
{
    template<class Seg>
    static scalar coefficient(const momentumOwner& o, const packedState& B, scalar VaVb, scalar uabr, scalar r2,
                              scalar F, const momentumConstants& c)
    {
        const scalar mu = Seg::value ? pairTerms::meanViscosity(o.A.rho, B.rho, o.A.nu, B.nu) : o.muWall*B.nu;
        return pairTerms::viscous(c.Kv, VaVb, mu, uabr, r2, c.eta2, F);
    }
};

} // namespace sph
