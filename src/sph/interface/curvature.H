/*---------------------------------------------------------------------------*\
  sph4foam: the interface curvature kappa = -div n (Adami, Hu and Adams 2010,
  J. Comput. Phys. 229, Eq. 20).

Description
    Over the neighbours with a normal, with n_b read in a's convention
    (flipped for a neighbour of another phase, whose colour is the
    complement): the reproducing divergence
        div n = D sum (n_a - n_b).grad W V_b / sum r_ab.grad W V_b
    (with the sign of sum_b (f_b - f_a) grad W V_b = +grad f). Corrected form
    (correctedCurvature): grad n = G M^-1 with M = sum V F r (x) r and
    G = sum V F (n_a - n_b) (x) r, first-order consistent on any neighbour
    set; div n = tr(G M^-1), the plain form where M is singular.
\*---------------------------------------------------------------------------*/
#pragma once

#include "cellList.H"
#include "interfaceFields.H"
#include "passDeclaration.H"

namespace sph
{

inline constexpr passDeclaration curvatureDecl
{
    "curvature", haloField::normal | haloField::V, 0
};

template<int D>
void curvaturePass(const cellList& cells, const particleFields& P, bool corrected, interfaceFields& f);

} // namespace sph
