/*---------------------------------------------------------------------------*\
  sph4foam: sphFoam -postProcess, the function objects on written times.

Description
    In serial, on the whole particles.hdf of every selected written time (-time,
    -latestTime; all by default), in time order: start() on the first, then
    postProcessTime() on each later one, then each object's timing and End
    (the Post-processing block of functionObject.H). -parallel is fatal: the
    written times are whole files.
\*---------------------------------------------------------------------------*/
#pragma once

#include "argList.H"
#include "runTime.H"
#include "sphModel.H"

#include <filesystem>

namespace sph
{

//- Fatal for -postProcess with -parallel
void checkPostProcessSerial(const argList& args);

//- Run the -postProcess function objects on the selected times; the exit code
int runPostProcess(const argList& args, const std::filesystem::path& caseDir, const runTime& rt,
                   const sphModel& model);

} // namespace sph
