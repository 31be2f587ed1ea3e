/*---------------------------------------------------------------------------*\
  sph4foam: where a run starts: the start time, its particles, the solver set
  to them.

Description
    readStartState removes the leftovers of an interrupted write, lists the
    written times (a decomposed case's processor directories too, in a parallel
    run), selects the start time by the controlDict's startFrom, and reads its
    particles: every rank its processor file when each has one (sphDecomposePar),
    otherwise a slice of the whole file per rank, sent to their owners by the
    decomposeParDict's cut. The file is checked against the case
    (restartChecks.H) and its phase and patch indices mapped onto the model's
    order (matchNames). startSolver gives the solver the file's time, ids,
    open-boundary counters and decomposition, and evaluates the start state
    when the file does not hold an evaluated one (sphSetParticles' output).

Usage
    startState start = readStartState(caseDir, rt, model, ps);
    sphSolver solver(model, start.P);       // keeps a reference: start outlives it
    startSolver(solver, start, model);
\*---------------------------------------------------------------------------*/
#pragma once

#include "loadBalancer.H"
#include "particleFields.H"
#include "particleIO.H"
#include "runTime.H"
#include "sphModel.H"

#include <filesystem>
#include <string>
#include <vector>

namespace sph
{

class sphSolver;

//- The particles a run starts from, with their file's attributes
struct startState
{
    std::string timeName;
    particleFields P;
    particleFileMeta meta;
    //- every rank's subdomain (a parallel run)
    std::vector<Vec3> boxMin, boxMax;
};

//- Map the phase and patch indices of a particle file onto the model's order
//  (fatal for a phase, patch or dimension the case does not have)
void matchNames(particleFileMeta& meta, particleFields& P, const sphModel& model,
                const std::filesystem::path& file);

//- The start time's particles of this rank; sets rt to the file's time
startState readStartState(const std::filesystem::path& caseDir, runTime& rt, const sphModel& model,
                          parallelSetup& ps);

//- The solver set to the start state
void startSolver(sphSolver& solver, const startState& start, const sphModel& model);

} // namespace sph
