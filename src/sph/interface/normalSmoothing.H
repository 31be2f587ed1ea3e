/*---------------------------------------------------------------------------*\
  sph4foam: the interface normals from a kernel-smoothed colour gradient.

Description
    The raw gradient of the sharp colour carries the staircase of a lattice
    interface, whose divergence biases the curvature
    (tests/unit/testSurfaceTension.C). Each smoothing pass replaces the
    gradient of a particle with a normal by the kernel average
        g_a <- W(0) g_a + sum_b W_ab s_ab g_b
    over its fluid neighbours, each neighbour's gradient read in a's
    convention (s_ab = -1 across the interface, whose colour is the
    complement); the normals are then the smoothed gradient's direction.
    The force keeps the raw gradient.
\*---------------------------------------------------------------------------*/
#pragma once

#include "cellList.H"
#include "interfaceFields.H"
#include "kernels.H"
#include "passDeclaration.H"

namespace sph
{

inline constexpr passDeclaration normalSmoothingDecl
{
    "normalSmoothing", haloField::smoothed, haloField::smoothed | haloField::normal
};

//- nPasses smoothing passes of f's colour gradient; f's normals become its direction
template<class K, int D>
void normalSmoothingPass(const cellList& cells, const particleFields& P, const boundKernel<K, D>& kern,
                         int nPasses, interfaceFields& f, haloTracker& halo);

} // namespace sph
