/*---------------------------------------------------------------------------*\
  sph4foam: the hydrostatic density difference of Fourtakas et al. (2019,
  Comput. Fluids 190) between two particles of a phase, for the delta-SPH term
  (deltaSPH.H): taitEoS::hydrostaticDensityDifference's binomial series with
  its divisions hoisted out of the pair loop.

Description
    rho_H(r_ab) = rho0 x (n + x (n (n - 1)/2 + x n (n - 1)(n - 2)/6)),
    x = dp/B, dp = p_b - p_a = -rho0 g . r_ab, n = 1/gamma:
    the phase's constants k = -rho0/B and the three coefficients are computed
    once per phase; per pair two products and the Horner polynomial remain.
\*---------------------------------------------------------------------------*/
#pragma once

#include "taitEoS.H"

namespace sph
{

struct hydrostaticSeries
{
    scalar k = 0;               // -rho0/B: x = k g . r_ab
    scalar rho0 = 0, c1 = 0, c2 = 0, c3 = 0;

    hydrostaticSeries() = default;

    explicit hydrostaticSeries(const taitEoS& e)
    {
        const scalar n = 1/e.gamma;
        k = -e.rho0/e.B(); rho0 = e.rho0;
        c1 = n; c2 = 0.5*n*(n - 1); c3 = n*(n - 1)*(n - 2)/6;
    }

    //- rho_H for g . r_ab
    scalar operator()(scalar gDotR) const
    {
        const scalar x = k*gDotR;
        return rho0*x*(c1 + x*(c2 + x*c3));
    }
};

} // namespace sph
