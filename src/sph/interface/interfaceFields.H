/*---------------------------------------------------------------------------*\
  sph4foam: the interface fields of a multiphase evaluation.

Description
    Indexed like the particles (owned, then ghosts): the colour gradient (the
    gradient of the other phase's colour, pointing away from a's phase), the
    unit normal where the gradient is significant (else 0), the curvature,
    sigma at the particle and the distance to the interface; and the normal
    smoothing's work arrays (current and next gradient, x y z), kept between
    steps so that an evaluation allocates nothing.
\*---------------------------------------------------------------------------*/
#pragma once

#include "primitives.H"

#include <array>
#include <vector>

namespace sph
{

struct interfaceFields
{
    std::vector<scalar> gcx, gcy, gcz, nx, ny, nz, kappa, sigma, dist;
    std::array<std::vector<scalar>, 6> smooth;

    bool hasNormal(std::size_t i) const { return !(nx[i] == 0 && ny[i] == 0 && nz[i] == 0); }

    std::size_t bytes() const
    {
        std::size_t b = 0;
        for (const auto* v : {&gcx, &gcy, &gcz, &nx, &ny, &nz, &kappa, &sigma, &dist})
            b += v->capacity()*sizeof(scalar);
        for (const auto& v : smooth) b += v.capacity()*sizeof(scalar);
        return b;
    }
};

} // namespace sph
