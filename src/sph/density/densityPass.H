/*---------------------------------------------------------------------------*\
  sph4foam: the density pass, run while the neighbour lists are built.

Description
    One kernel evaluation per pair: a fluid owner sums W for the summation
    density (paper Eq. 5: 1/V_a = sum_b W_ab, rho_a = m_a sum_b W_ab) and keeps
    F (grad W = F r_ab) for the force pass; a wall owner keeps W for its
    extrapolation (wallPass). Continuity mode: V_a = m_a/rho_a with the
    integrated rho. The pressure follows from the phase's equation of state
    (Tait, taitEoS.H), bounded below by pMin. Buffer particles get V only
    (their p and rho come from bufferPass).
\*---------------------------------------------------------------------------*/
#pragma once

#include "cellList.H"
#include "kernels.H"
#include "passDeclaration.H"
#include "sphModel.H"

namespace sph
{

inline constexpr passDeclaration densityDecl
{
    "density", 0, haloField::rhop | haloField::V | haloField::p
};

template<class K, int D>
void densityPass(cellList& cells, particleFields& P, const sphModel& model, const boundKernel<K, D>& kern);

} // namespace sph
