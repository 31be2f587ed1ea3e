/*---------------------------------------------------------------------------*\
  sph4foam: explicit instantiation of a pass for every kernel and dimension.

Description
    A pass templated on the kernel and dimension is defined in its own .C file
    and instantiated there for every combination dispatch can select
    (sphSolver.H::dispatch): SPH_PASS_KERNELS_DIMS(MACRO) expands MACRO(K, D)
    for the four kernels and D = 2, 3; SPH_PASS_DIMS(MACRO) expands MACRO(D).
\*---------------------------------------------------------------------------*/
#pragma once

#include "kernels.H"

#define SPH_PASS_DIMS(MACRO) MACRO(2) MACRO(3)

#define SPH_PASS_KERNELS_DIMS(MACRO) \
    MACRO(kernels::wendlandC2, 2) MACRO(kernels::wendlandC2, 3) \
    MACRO(kernels::wendlandC4, 2) MACRO(kernels::wendlandC4, 3) \
    MACRO(kernels::cubic, 2) MACRO(kernels::cubic, 3) \
    MACRO(kernels::quintic, 2) MACRO(kernels::quintic, 3)
