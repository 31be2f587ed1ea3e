/*---------------------------------------------------------------------------*\
  sph4foam: the wall pass (Adami, Hu and Adams 2012; wallExtrapolation.H).

Description
    Every wall particle takes its pressure and (no-slip) velocity from its
    fluid neighbours by the kernel-weighted extrapolation of
    wallExtrapolation.H, with the W stored for the pair by the list build;
    its density follows from the pressure by phase 0's equation of state
    (for output only: the force reads the density of a wall's images through
    the halo, as the HuAdams pressure term does).
\*---------------------------------------------------------------------------*/
#pragma once

#include "cellList.H"
#include "passDeclaration.H"
#include "sphModel.H"

namespace sph
{

inline constexpr passDeclaration wallDecl
{
    "walls", haloField::p | haloField::rhop | haloField::velocity,
    haloField::p | haloField::rhop | haloField::velocity
};

template<int D>
void wallPass(const cellList& cells, particleFields& P, const sphModel& model);

} // namespace sph
