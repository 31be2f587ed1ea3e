/*---------------------------------------------------------------------------*\
  sph4foam: initial particles on a lattice (sphSetParticles).

Description
    Lattice points origin + (i + 1/2) dx (each direction) inside the domain box
    are given, in order:
      1. to a wall, if inside its solid within 'layers' dx of its surface
         (default: the kernel support R deep, every site a fluid particle can reach);
      2. to the first fluid region (in dictionary order) that contains them and
         is not inside any wall;
      3. inside an open boundary's buffer (inlet: its phase; outlet: the fluid
         region's, as outlet buffer particles); points past an outlet's
         buffer across its footprint stay empty;
    other points stay empty. A fluid particle gets its phase, velocity U and a
    density from the region's pressure (uniform: pBack; hydrostatic: pBack +
    rho0 |g| depth below surfaceLevel, measured against gravity), and mass rho dx^N,
    so that the summation density reproduces it. Ids are 0..N-1. Starting a drop
    or bubble at its Laplace pressure: docs/caseSetup.md section 2.

    Size checks, before anything is allocated or written (FOAM FATAL naming dx):
      - a lattice of more than 2^31 points in the domain box (a dx far too small);
      - an estimated particle count (the domain's lattice points, or a sample of
        them classified as below when those do not fit) whose fields, twice (the
        .vtp writer copies them), exceed 80 % of the available memory: the least
        of MemAvailable (/proc/meminfo), the cgroup's memory.max less its usage,
        and the address-space limit (ulimit -v) less the process's size. The
        environment variable SPH4FOAM_MEMORY_LIMIT (bytes, or 500M, 2G...)
        replaces them (tests; a share of a node). An allocation that fails anyway
        is a FOAM FATAL error too.
    A fill reports its progress every 5 s (SPH4FOAM_PROGRESS_SECONDS). A fluid
    region that receives no particle (dx larger than it or than the domain, or
    the geometry outside the domain or inside walls) is a FOAM FATAL error naming
    fluids.<region>; one with fewer than 10 particles a warning.

Usage (system/sphSetParticlesDict)
    dimension   2;
    dx          0.001;
    origin      (0 0 0);            // lattice origin (default: (0 0 0))
    domain      { min (-0.01 -0.01 0); max (0.3 0.15 0); periodic (); }
    walls
    {
        tank { boundary noSlip; side outside; geometry { type box; min (0 0 0); max (0.29 0.14 0); } }
    }
    fluids
    {
        column { phase water; U (0 0 0); pressure hydrostatic; surfaceLevel 0.1143;
                 geometry { type box; min (0 0 0); max (0.057 0.1143 0); } }
        gas    { phase air; geometry { type box; min (0 0 0); max (0.29 0.14 0); } }
    }

    | entry (fluid)  | description                                 | default  |
    | phase          | a phase of constant/phaseProperties         | -        |
    | geometry       | region (see geometry.H)                     | -        |
    | U              | initial velocity                            | (0 0 0)  |
    | pressure       | uniform or hydrostatic                      | uniform  |
    | surfaceLevel   | free-surface height for hydrostatic         | -        |
\*---------------------------------------------------------------------------*/
#pragma once

#include "particleFields.H"
#include "sphModel.H"

#include <filesystem>
#include <ostream>

namespace sph
{

//- Fill particles from the case's sphSetParticlesDict; reports counts on os
void fillLattice(const std::filesystem::path& caseDir, const sphModel& model, particleFields& P,
                 std::ostream& os);

} // namespace sph
