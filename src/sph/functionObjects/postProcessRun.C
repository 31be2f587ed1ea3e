#include "postProcessRun.H"
#include "error.H"
#include "particleIO.H"
#include "postProcessOptions.H"
#include "startState.H"
#include "timeSelection.H"

#include <iostream>

namespace sph
{

namespace fs = std::filesystem;

void checkPostProcessSerial(const argList& args)
{
    if (args.parallel() && args.found("postProcess"))
        fatalError("-postProcess runs in serial on the written (whole) times: run it without -parallel and mpirun",
                   "sphFoam");
}

int runPostProcess(const argList& args, const fs::path& caseDir, const runTime& rt, const sphModel& model)
{
    functionObjectList functions = postProcessFunctions(args, caseDir, rt.controlDict());
    const auto times = selectTimes(args, listTimes(caseDir), timeDefault::all);
    std::cout << "postProcess: " << functions.size() << " function objects on " << times.size()
              << " written times\n";
    bool first = true;
    for (const auto& [t, name] : times)
    {
        particleFields P;
        particleFileMeta meta;
        const fs::path file = caseDir / name / "particles.hdf";
        readParticleFile(file, P, meta);
        matchNames(meta, P, model, file);
        P.nOwned = P.size();
        const runState state{caseDir, model, P, meta.time, meta.timeIndex, meta.boundaryState, true};
        std::cout << "Time = " << name << "\n";
        if (first) functions.start(state);
        else functions.postProcessTime(state);
        first = false;
    }
    std::cout << "\n";
    functions.reportTiming(std::cout);
    std::cout << "\nEnd\n\n";
    return 0;
}

} // namespace sph
