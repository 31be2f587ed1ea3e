/*---------------------------------------------------------------------------*\
  sph4foam: the colour gradient of a multiphase interface (Adami, Hu and Adams
  2010, J. Comput. Phys. 229, Eq. 14-15).

Description
    grad c_a = (1/V_a) sum_b (V_a^2 + V_b^2) c~_ab grad W_ab over the fluid
    neighbours (buffers included), with Adami's c~_ab = (rho_b c_a + rho_a c_b)
    /(rho_a + rho_b) and c = 1 in a's phase: 1 for a neighbour of the same
    phase, rho_b/(rho_a + rho_b) for another. The density weighting puts the
    force on the heavy side (twice the gradient there, none on a light side of
    a large density ratio, so that the integral across the interface stays 1).
    Stored as the gradient of the other phase's colour (the negative of a's
    own). In the same walk: the distance to the interface (interfaceDistance.H)
    and, with surface tension, sigma at a (the |w|-weighted mean of the pair
    sigmas) and the unit normal where |grad c| > threshold/h.
    Owners: fluid and buffers (the buffers' normals complete the fluid's
    curvature at an open boundary).
\*---------------------------------------------------------------------------*/
#pragma once

#include "cellList.H"
#include "interfaceFields.H"
#include "passDeclaration.H"
#include "sphModel.H"

namespace sph
{

inline constexpr passDeclaration colourGradientDecl
{
    "colourGradient", haloField::V | haloField::rhop,
    haloField::normal | haloField::dist
};

//- Sizes f's fields to the particles (owned and ghosts) and fills them for the owned
template<int D>
void colourGradientPass(const cellList& cells, const particleFields& P, const sphModel& model, interfaceFields& f);

} // namespace sph
