/*---------------------------------------------------------------------------*\
  sph4foam: the written times of a run.

Description
    At each write time: the solver's output fields updated, the time directory
    <case>/<time>/ written atomically with its particles (VTKHDF, and VTP when
    the controlDict asks; a parallel run writes one whole file with all ranks
    together, parallel HDF5), then the times beyond purgeWrite removed and the
    log told. The file's attributes (time, index, next id, open-boundary
    counters) are those a restart needs (restartChecks.H).
\*---------------------------------------------------------------------------*/
#pragma once

#include "particleFields.H"
#include "particleIO.H"
#include "runTime.H"

#include <filesystem>
#include <string>

namespace sph
{

class sphSolver;

class timeWriter
{
public:
    //- lastWrite starts as the start time (the blow-up message names it)
    timeWriter(const std::filesystem::path& caseDir, const std::string& startTime)
        : caseDir_(caseDir), lastWrite_(startTime) {}

    //- Write the time directory of rt's time (call when rt.writeTime())
    void write(runTime& rt, sphSolver& solver, particleFields& P, particleFileMeta& meta);

    //- The last time written (or the start time)
    const std::string& lastWrite() const { return lastWrite_; }

private:
    std::filesystem::path caseDir_;
    std::string lastWrite_;
};

} // namespace sph
