/*---------------------------------------------------------------------------*\
  sph4foam: the delta-SPH diffusive term of the continuity equation
  (pairTerms::densityDiffusion, coefficient 2 delta h c0): Molteni and
  Colagrossi (2009, Comput. Phys. Commun. 180), or with the hydrostatic
  density difference removed from rho_b - rho_a, Fourtakas et al. (2019,
  Comput. Fluids 190).

Description
    Within a phase only: across an interface the density jump is physical.
    The hydrostatic difference between b and a follows from
    p_b - p_a = rho0 g . (r_b - r_a) through the phase's equation of state
    (hydrostaticSeries.H, the owner's o.hydro).
\*---------------------------------------------------------------------------*/
#pragma once

#include "momentumTerm.H"

namespace sph
{

//- Hydrostatic: Fourtakas (true) or Molteni-Colagrossi, a compile-time choice
template<bool Hydrostatic>
struct deltaSPH
{
    template<class Seg>
    static void add(scalar& dr, const momentumOwner& o, const packedState& B, scalar dx, scalar dy, scalar dz,
                    scalar F, const momentumConstants& c)
    {
        if (!(Seg::value && B.phase == o.A.phase)) return;
        scalar drho = B.rho - o.A.rho;
        if constexpr (Hydrostatic) drho -= o.hydro(c.g.x*dx + c.g.y*dy + c.g.z*dz);
        dr += pairTerms::densityDiffusion(o.diffCoeff, B.V, drho, F);
    }
};

} // namespace sph
