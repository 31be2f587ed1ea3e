/*---------------------------------------------------------------------------*\
  sph4foam: the size of each time step of a run.

Description
    The solver's stable step (the paper's Eq. 17, sphSolver::stableDeltaT)
    through runTime's adjustment (adjustTimeStep, maxDeltaT, landing on write
    and end times). A fixed deltaT above the stable step is fatal: the run would
    blow up. The first step's stable step is the reference of the blow-up
    check on a collapsing step (blowUp.deltaTCollapse), and checks the
    controlDict's writeInterval against it; the log says what limited each step.
\*---------------------------------------------------------------------------*/
#pragma once

#include "primitives.H"
#include "runTime.H"

#include <string>

namespace sph
{

class sphSolver;

class stepSize
{
public:
    //- The step to take next (called once per step, before the solver's step)
    scalar next(const runTime& rt, const sphSolver& solver);

    //- The last step's stable step, its first, and what limited the last step
    scalar stable() const { return stable_; }
    scalar reference() const { return reference_; }
    const std::string& limitedBy() const { return limitedBy_; }

private:
    bool first_ = true;
    scalar stable_ = 0, reference_ = 0;
    std::string limiter_, limitedBy_;
};

} // namespace sph
