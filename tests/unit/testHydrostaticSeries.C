/*---------------------------------------------------------------------------*\
  sph4foam unit test: forces/terms/hydrostaticSeries.H, the Fourtakas density
  difference with its divisions hoisted per phase, against the equation of
  state's own series (taitEoS::hydrostaticDensityDifference, dp = -rho0 g.r):
  the same polynomial, so they differ at round-off only (a few ulp of the value).
\*---------------------------------------------------------------------------*/
#include "terms/hydrostaticSeries.H"

#include <gtest/gtest.h>

#include <cmath>

using namespace sph;

TEST(hydrostaticSeries, matchesEquationOfState)
{
    for (const auto& [rho0, c, gamma] : {std::tuple{1000.0, 20.0, 7.0}, {1.0, 20.0, 1.0}, {1.2, 30.0, 1.4},
                                         {1233.0, 340.0, 7.0}})
    {
        taitEoS e;
        e.rho0 = rho0; e.c = c; e.gamma = gamma;
        const hydrostaticSeries s(e);
        // g.r over a kernel support and beyond: |x| up to about 1e-2
        for (double gr : {-1.0, -0.3, -1e-2, -1e-5, 0.0, 1e-6, 1e-3, 0.05, 0.4, 1.0})
        {
            const double want = e.hydrostaticDensityDifference(-e.rho0*gr), got = s(gr);
            EXPECT_NEAR(got, want, 8e-16*std::abs(want)) << "gamma " << gamma << " g.r " << gr;
        }
    }
}
