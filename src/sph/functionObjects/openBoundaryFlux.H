/*---------------------------------------------------------------------------*\
  sph4foam: function object openBoundaryFlux, the mass flow through the open
  boundaries and the mass balance of the domain.

Description
    The solver counts, by mass, every particle event at the open boundaries:
    an inlet buffer particle that crosses the marker and becomes fluid (in), a
    fluid particle that enters an outlet buffer (out; one that moves back counts
    negative), an outlet buffer particle deleted at the buffer's end, and fluid
    removed after leaving the domain (lost). The counters are cumulative since
    time 0 and part of the restart state. Each row of

        postProcessing/<name>/<startTime>/massFlow.dat

    holds the mean rates since the previous row (kg/s; 2D: per unit depth):
        in_<inlet>               mass flow in through an inlet
        prescribed_<inlet>       rho0 ramp(t) Ubar A (the profile's mean times the footprint area)
        out_<outlet>_<phase>     mass flow out through an outlet's marker, per phase
        lost_<phase>             fluid lost through the domain box
    and, per phase, the mass M of the fluid particles in the domain, their
    number N, and the bookkeeping balance
        balance = M(t) - M(t0) - int_t0^t (in - out - lost) dt
    which is zero to round-off when no particle is created or lost outside the
    counted events (a consistency check, not a measure of accuracy). A steady
    flow has in = out and a steady M and N: that is the figure to look at.

Usage (system/controlDict)
    functions
    {
        flux { type openBoundaryFlux; writeControl timeStep; writeInterval 100; }
    }
    Runs in-run and with sphFoam -postProcess (rates between written times).
\*---------------------------------------------------------------------------*/
#pragma once

#include "functionObject.H"

namespace sph
{

class openBoundaryFlux : public functionObject
{
public:
    openBoundaryFlux(const word& name, const dictionary& d);
    void start(const runState& s) override;

protected:
    void write(const runState& s) override;

private:
    struct totals { std::vector<scalar> M, N; };
    totals measure(const runState& s) const;
    std::vector<double> lastState_;
    scalar lastTime_ = 0;
    std::vector<scalar> M0_;           // M at the start
    std::vector<double> state0_;       // counters at the start
};

} // namespace sph
