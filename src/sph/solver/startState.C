#include "startState.H"
#include "error.H"
#include "Pstream.H"
#include "restartChecks.H"
#include "sphSolver.H"

#include <algorithm>
#include <iostream>

namespace sph
{

namespace fs = std::filesystem;

namespace
{

//- The written times; in a parallel run those of processor0 too (sphDecomposePar)
std::vector<std::pair<scalar, std::string>> startTimes(const fs::path& caseDir)
{
    auto times = listTimes(caseDir);
    const fs::path proc0 = caseDir / "processor0";
    if (Pstream::parRun() && fs::is_directory(proc0))
    {
        for (const auto& t : listTimes(proc0))
            if (std::none_of(times.begin(), times.end(), [&](const auto& u) { return u.second == t.second; }))
                times.push_back(t);
        std::sort(times.begin(), times.end());
    }
    return times;
}

//- Each rank reads its processor file and takes its subdomain; returns the
//  particle count over all ranks
label readProcessorFiles(const fs::path& caseDir, const fs::path& procFile, runTime& rt, const sphModel& model,
                         startState& s)
{
    readParticleFile(procFile, s.P, s.meta);
    checkStartState(caseDir, procFile, s.timeName, s.P, s.meta, model, rt);
    matchNames(s.meta, s.P, model, procFile);
    if (s.meta.nProcessors != Pstream::nProcs() || s.meta.subdomain.size() != 6)
        fatalError(msg() << procFile << " belongs to a decomposition into " << s.meta.nProcessors
                   << " processors, not " << Pstream::nProcs() << ": re-run sphDecomposePar -force with "
                   "numberOfSubdomains " << Pstream::nProcs() << ", run sphReconstructPar, or use mpirun -np "
                   << s.meta.nProcessors, "sphFoam");
    const std::vector<double> all = Pstream::allGather(s.meta.subdomain);
    for (std::size_t r = 0; r + 5 < all.size(); r += 6)
    {
        s.boxMin.push_back(Vec3(all[r], all[r + 1], all[r + 2]));
        s.boxMax.push_back(Vec3(all[r + 3], all[r + 4], all[r + 5]));
    }
    s.P.nOwned = s.P.size();
    s.meta.nextId = label(Pstream::reduceMax(double(s.meta.nextId)));
    const label nTotal = label(Pstream::reduceSum((long long)s.P.size()));
    // the files this run writes are whole ones, not processor files
    s.meta.processor = -1;
    s.meta.nProcessors = 0;
    s.meta.subdomain.clear();
    std::cout << "Starting from the processor directories' time " << s.timeName << " (sphDecomposePar)\n";
    return nTotal;
}

//- Each rank reads a slice of the whole file; in parallel the slices go to their
//  owners. Returns the particle count over all ranks
label readWholeFile(const fs::path& caseDir, runTime& rt, const sphModel& model, parallelSetup& ps, startState& s)
{
    const fs::path file = caseDir / s.timeName / "particles.hdf";
    readParticleFile(file, s.P, s.meta, std::size_t(Pstream::myProcNo()), std::size_t(Pstream::nProcs()));
    checkStartState(caseDir, file, s.timeName, s.P, s.meta, model, rt);
    matchNames(s.meta, s.P, model, file);
    label nTotal = label(s.P.size());
    if (Pstream::parRun())
    {
        nTotal = label(Pstream::reduceSum((long long)s.P.size()));
        s.meta.nextId = label(Pstream::reduceMax(double(s.meta.nextId)));
        distribute(ps, s.P, s.boxMin, s.boxMax);
        std::cout << "Decomposed " << nTotal << " particles into " << Pstream::nProcs() << " subdomains ("
                  << ps.dec.method() << ", " << ps.file.string() << "); each rank read a slice of the file\n";
    }
    return nTotal;
}

} // namespace

void matchNames(particleFileMeta& meta, particleFields& P, const sphModel& model, const fs::path& file)
{
    std::vector<int> phaseMap(meta.phases.size(), -1), patchMap(meta.patches.size(), -1);
    for (std::size_t i = 0; i < meta.phases.size(); ++i)
    {
        phaseMap[i] = model.phaseIndex(meta.phases[i]);
        if (phaseMap[i] < 0)
            fatalError("Particle file " + file.string() + " holds phase '" + meta.phases[i]
                       + "' that constant/phaseProperties does not list: add it, or re-run sphSetParticles",
                       "sphFoam");
    }
    for (std::size_t i = 0; i < meta.patches.size(); ++i)
    {
        patchMap[i] = model.patchIndex(meta.patches[i]);
        if (patchMap[i] < 0)
            fatalError("Particle file " + file.string() + " holds patch '" + meta.patches[i]
                       + "' that system/sphSetParticlesDict does not define (walls, openBoundaries): re-run "
                       "sphSetParticles", "sphFoam");
    }
    if (meta.dimension != model.dim)
        fatalError(msg() << "Particle file " << file << " is " << meta.dimension << "D but the case is "
                   << model.dim << "D: re-run sphSetParticles", "sphFoam");
    for (std::size_t i = 0; i < P.size(); ++i)
    {
        if (P.patch[i] >= 0) P.patch[i] = patchMap.at(P.patch[i]);
        if (P.kind[i] != std::int32_t(particleKind::wall)) P.phase[i] = phaseMap.at(P.phase[i]);
        const bool buffer = P.kind[i] == std::int32_t(particleKind::inletBuffer)
                         || P.kind[i] == std::int32_t(particleKind::outletBuffer);
        if (buffer && (P.patch[i] < int(model.walls.size())))
            fatalError(msg() << "Particle file " << file << " holds an open-boundary buffer particle (id " << P.id[i]
                       << ") whose patch is not an open boundary of system/sphSetParticlesDict: re-run sphSetParticles",
                       "sphFoam");
    }
    meta.phases.clear();
    for (const auto& ph : model.phases) meta.phases.push_back(ph.name);
    meta.patches = model.patchNames();
}

startState readStartState(const fs::path& caseDir, runTime& rt, const sphModel& model, parallelSetup& ps)
{
    if (Pstream::master())
        if (const int n = removeIncompleteWrites(caseDir))
            warning(std::cout, msg() << "removed or restored " << n
                    << " leftover(s) of an interrupted write (hidden .<time>.tmp/.old directories)");
    Pstream::barrier();
    startState s;
    s.timeName = rt.selectStartTime(startTimes(caseDir));
    const fs::path procFile = caseDir / ("processor" + std::to_string(Pstream::myProcNo())) / s.timeName
                            / "particles.hdf";
    const bool fromProcessors = Pstream::parRun() && Pstream::reduceMin(fs::exists(procFile) ? 1.0 : 0.0) > 0;
    const label nTotal = fromProcessors ? readProcessorFiles(caseDir, procFile, rt, model, s)
                                        : readWholeFile(caseDir, rt, model, ps, s);
    rt.setTime(s.meta.time, s.meta.timeIndex);
    std::cout << "Starting from time " << s.timeName << " (time index " << s.meta.timeIndex << ", "
              << nTotal << " particles)\n\n";
    return s;
}

void startSolver(sphSolver& solver, const startState& start, const sphModel& model)
{
    if (Pstream::parRun()) solver.setDecomposition(start.boxMin, start.boxMax);
    solver.setTime(start.meta.time);
    if (start.meta.nextId >= 0) solver.setNextId(start.meta.nextId);
    solver.setBoundaryState(start.meta.boundaryState);
    for (std::size_t o = 0; o < model.openBoundaries.size(); ++o)
        if (model.openBoundaries[o].isInlet())
            std::cout << "Inlet " << model.openBoundaries[o].name << ": profile scaled by "
                      << solver.inletScale()[o] << " so that its buffer's lattice columns deliver rho0 Ubar A "
                      "exactly\n";
    if (!start.meta.evaluated) solver.initialise();
}

} // namespace sph
