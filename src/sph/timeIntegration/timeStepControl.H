/*---------------------------------------------------------------------------*\
  sph4foam: the time-step control (paper Eq. 17).

Description
    The time step from the state at the start of each step:
        min(C1 h/(|u| + c), C2 h^2/nu, C3 sqrt(rho h^3/(2 pi sigma)), C4 sqrt(h/|a|))
    bounded by maxDeltaT, over every rank; limiter names the criterion. The
    viscous and capillary limits scale with the particle spacing (min(h, dx)).
    A non-finite velocity or acceleration on any rank stops the run.
\*---------------------------------------------------------------------------*/
#pragma once

#include "particleFields.H"
#include "sphModel.H"

#include <string>
#include <vector>

namespace sph
{

//- nuOf, cOf: each phase's kinematic viscosity and speed of sound
scalar stableDeltaT(const sphModel& model, const particleFields& P, const std::vector<scalar>& nuOf,
                    const std::vector<scalar>& cOf, std::string& limiter);

} // namespace sph
