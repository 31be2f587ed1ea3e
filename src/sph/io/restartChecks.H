/*---------------------------------------------------------------------------*\
  sph4foam: the start state a run reads must be the state of this case.

Description
    sphFoam reads its start time's particles.hdf (written by sphSetParticles or
    by an earlier run) and continues from it. A file that does not belong to the
    case as it is now, or that is damaged, would run on silently with other
    physics or stop later without naming the cause; so before the first step the
    file is checked against the case, and any difference is a FOAM FATAL error
    naming the file, the attribute or array, what differs and the fix:

      /sph4foam attributes
        dimension, dx   equal to dimension and dx of system/sphSetParticlesDict
                        (the particles' spacing and mass follow dx)
        phases          the names of constant/phaseProperties' phases list, in
                        the same order (a renamed, added, removed or reordered
                        phase names both lists)
        time            gives the time directory's name at the controlDict's
                        timePrecision or more digits (or equals its number
                        within 1e-12): a file copied into another time directory
                        would restart at the wrong time and overwrite later ones
        nextId          above the largest id (ids are never reused)
      point arrays (each particle)
        kind            fluid 0, wall 1, inletBuffer 2, outletBuffer 3
        phase           an index of the file's phase list
        patch           -1 (fluid) or an index of the file's patch list; walls
                        and buffers need one
        id              >= 0 and unique over the whole file (a sort)
        Points, U, acceleration, drho   finite
        rho, mass       finite and positive
      and at least one fluid or open-boundary buffer particle.
    A per-particle error names the array, the number of bad particles and the
    smallest bad id. Missing arrays, arrays of the wrong length or type are
    refused by readParticleFile.

    Parallel: each rank checks the rows it read (a slice of a whole file or its
    processor file); the counts are reduced, so that every rank stops with the
    same message, printed once by the master. Ids are checked across ranks by
    sending each id to rank id % nProcs, which sorts what it receives (exact).
\*---------------------------------------------------------------------------*/
#pragma once

#include "particleFields.H"
#include "particleIO.H"
#include "runTime.H"
#include "sphModel.H"

#include <filesystem>
#include <string>

namespace sph
{

//- Check the start state read from 'file' of time directory 'timeName' against
//  the case (before its phase and patch indices are mapped onto the model's);
//  collective in a parallel run. Throws FatalError naming what differs.
void checkStartState(const std::filesystem::path& caseDir, const std::filesystem::path& file,
                     const std::string& timeName, const particleFields& P, const particleFileMeta& meta,
                     const sphModel& model, const runTime& rt);

} // namespace sph
