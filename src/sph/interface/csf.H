/*---------------------------------------------------------------------------*\
  sph4foam: the continuum surface force (Brackbill et al. 1992, in the SPH
  form of Adami et al. 2010, Eq. 6 and 14).

Description
    a_st = sigma kappa grad c / rho, with grad c the colour gradient of the
    other phase (colourGradient), kappa = -div n (curvature), sigma at the
    particle (the neighbour-weighted pair value, colourGradient).
\*---------------------------------------------------------------------------*/
#pragma once

#include "interfaceFields.H"

namespace sph
{

inline Vec3 csfAcceleration(const interfaceFields& f, std::size_t a, scalar rhoa)
{
    const scalar s = f.sigma[a]*f.kappa[a]/rhoa;
    return Vec3(s*f.gcx[a], s*f.gcy[a], s*f.gcz[a]);
}

} // namespace sph
