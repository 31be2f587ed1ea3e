/*---------------------------------------------------------------------------*\
  sph4foam: function object probes, fields sampled at points.

Description
    At each point x the kernel interpolation of the fluid particles with the
    model's kernel and smoothing length, Shepard-normalised (it reproduces a
    constant, and a linear field where the neighbours are symmetric):
        alpha.<phase>(x) = sum_b W(x - x_b) V_b [b in phase] / sum_b W(x - x_b) V_b
        U(x)             = sum_b W V_b u_b / sum_b W V_b      (all phases)
        U.<phase>(x)     = sum_{b in phase} W V_b u_b / sum_{b in phase} W V_b
        p(x), p.<phase>  likewise with p_b
    V_b = m_b/rho_b. Across a periodic side of the domain box the particles of
    the other side count (at their periodic image). A value is nan where no (such) particle is within the
    support radius of the point (e.g. a probe in the air of a freeSurface case,
    or U.air where there is no air). In a freeSurface case alpha.<liquid> is 1
    wherever there is liquid within the support.

    One file per field (OpenFOAM's probes format, probeFields.H):
        postProcessing/<name>/<startTime>/<field>
    A row at the start time when the writeControl writes there (in-run: time
    index a multiple of writeInterval with timeStep; always with writeTime and
    runTime; -postProcess: always), then as writeControl says.

Usage (system/controlDict)
    functions
    {
        probes1
        {
            type            probes;
            fields          (alpha.water U p);
            probeLocations  ((0.1 0.05 0) (0.2 0.05 0));
            writeControl    timeStep;
            writeInterval   10;
        }
    }

    | keyword        | description                                      | default  |
    | type           | probes                                           | -        |
    | fields         | alpha.<phase>, U, U.<phase>, p, p.<phase>        | -        |
    | probeLocations | the points; each inside the domain box of        | -        |
    |                | system/sphSetParticlesDict (2D: z ignored)       |          |
    | writeControl   | timeStep, writeTime or runTime                   | timeStep |
    | writeInterval  | steps or seconds between rows                    | 1        |
    | enabled        | switch the object off without removing it        | yes      |

    Fatal at the start, before anything is written: a point outside the
    domain box, an unknown field, a phase that does not exist.
\*---------------------------------------------------------------------------*/
#pragma once

#include "probeFields.H"

namespace sph
{

class probes : public fieldSampler
{
public:
    probes(const word& name, const dictionary& d);
    void check(const runState& s) override;
    std::vector<std::vector<Vec3>> sample(const runState& s) const override;

protected:
    std::vector<std::string> columnHeader() const override;

private:
    std::vector<Vec3> points_;
};

} // namespace sph
