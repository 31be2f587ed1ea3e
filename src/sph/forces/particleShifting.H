/*---------------------------------------------------------------------------*\
  sph4foam: particle shifting (Skillen et al. 2013, Comput. Methods Appl.
  Mech. Engrg. 265), opt-in (particleShifting in system/sphSchemes).

Description
    grad C_a = sum_b V_b grad W_ab over all neighbours, summed in the momentum
    pass at the predicted state (shiftingGradient::add per pair); after the
    corrector each fluid particle moves by dr = -A h |u| dt grad C, limited to
    maxShift dx.
\*---------------------------------------------------------------------------*/
#pragma once

#include "particleFields.H"
#include "sphModel.H"

#include <vector>

namespace sph
{

struct shiftingGradient
{
    scalar cx = 0, cy = 0, cz = 0;
    void add(scalar Vb, scalar F, scalar dx, scalar dy, scalar dz)
    {
        const scalar c = Vb*F;
        cx += c*dx; cy += c*dy; cz += c*dz;
    }
};

//- The shift of the owned fluid particles by gradC (3 per particle, x y z)
void shiftParticles(particleFields& P, const sphModel& model, const std::vector<scalar>& gradC, scalar dt);

} // namespace sph
