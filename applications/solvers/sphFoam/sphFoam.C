/*---------------------------------------------------------------------------*\
Application
    sphFoam

Description
    Weakly-compressible multiphase SPH solver (Chaussonnet, Braun, Dauch et al.,
    virtual spray test-rig): summation density, per-phase Cole/Tait equation of
    state, pressure, Cleary viscosity, gravity, wall particles, periodic
    boundaries, predictor-corrector with the adaptive time step of Eq. 17.
    A single-phase free-surface mode integrates the density with delta-SPH.

    The solver is thin: it creates the run control, the model and the
    particles, then runs the time loop; physics is in src/sph.
\*---------------------------------------------------------------------------*/
#include "argList.H"
#include "error.H"
#include "functionObject.H"
#include "particleIO.H"
#include "runTime.H"
#include "sphModel.H"
#include "sphSolver.H"

#include <chrono>
#include <cmath>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <omp.h>

using namespace sph;
namespace fs = std::filesystem;

namespace
{

double cpuSeconds() { return double(std::clock())/CLOCKS_PER_SEC; }

std::string hms(double s)
{
    const long t = long(s + 0.5);
    std::ostringstream os;
    os << t/3600 << ':' << std::setw(2) << std::setfill('0') << (t/60)%60 << ':' << std::setw(2) << t%60;
    return os.str();
}

//- Map the phase and patch indices of a particle file onto the model's order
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

} // namespace

int main(int argc, char** argv)
{
    argList args(argc, argv, "sphFoam", "Weakly-compressible multiphase SPH solver for liquid atomization");
    args.addBoolOption("postProcess", "Execute function objects on the written times and exit");
    args.parse();
    printBanner(std::cout, args);
    const auto clock0 = std::chrono::steady_clock::now();
    auto clockSeconds = [&]()
    { return std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count(); };

    try
    {
        const fs::path& caseDir = args.casePath();
        if (args.parallel())
            fatalError("-parallel: this build runs in serial (the MPI engine is not part of it yet); "
                       "run without -parallel", "sphFoam");
        runTime rt(caseDir);
        const sphModel model = sphModel::read(caseDir);
        std::cout << "Threads: " << omp_get_max_threads() << " (OMP_NUM_THREADS)\n\n";
        model.report(std::cout);

        functionObjectList functions(rt.controlDict());
        if (args.found("postProcess"))
        {
            const auto times = listTimes(caseDir);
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
                const runState state{caseDir, model, P, meta.time, meta.timeIndex, meta.boundaryState};
                std::cout << "Time = " << name << "\n";
                if (first) functions.start(state);
                else functions.postProcessTime(state);
                first = false;
            }
            std::cout << "\nEnd\n\n";
            return 0;
        }

        if (const int n = removeIncompleteWrites(caseDir))
            warning(std::cout, msg() << "removed or restored " << n
                    << " leftover(s) of an interrupted write (hidden .<time>.tmp/.old directories)");
        const auto times = listTimes(caseDir);
        const std::string startName = rt.selectStartTime(times);
        const fs::path file = caseDir / startName / "particles.hdf";
        particleFields P;
        particleFileMeta meta;
        readParticleFile(file, P, meta);
        matchNames(meta, P, model, file);
        rt.setTime(meta.time, meta.timeIndex);
        std::cout << "Starting from time " << startName << " (time index " << meta.timeIndex << ", "
                  << P.size() << " particles)\n\n";

        sphSolver solver(model, P);
        solver.setTime(meta.time);
        if (meta.nextId >= 0) solver.setNextId(meta.nextId);
        solver.setBoundaryState(meta.boundaryState);
        for (std::size_t o = 0; o < model.openBoundaries.size(); ++o)
            if (model.openBoundaries[o].isInlet())
                std::cout << "Inlet " << model.openBoundaries[o].name << ": profile scaled by "
                          << solver.inletScale()[o] << " so that its buffer's lattice columns deliver rho0 Ubar A "
                          "exactly\n";
        if (!meta.evaluated) solver.initialise();
        std::vector<double> boundaryState = solver.boundaryState();
        auto state = [&]() { return runState{caseDir, model, P, rt.value(), rt.timeIndex(), boundaryState}; };
        functions.start(state());
        std::cout << "Memory: " << solver.bytesPerParticle() << " bytes per particle\n\n";
        std::cout << "Starting time loop\n\n";

        const scalar tStart = rt.value();
        label steps = 0;
        double particleSteps = 0;
        const double loopClock0 = clockSeconds();
        std::string limiter;
        scalar dtLast = 0, dtReference = 0;
        std::string lastWrite = startName;
        while (rt.running())
        {
            const scalar dtStable = solver.stableDeltaT(limiter);
            const scalar dt = rt.adjustDeltaT(dtStable);
            if (!rt.adjustTimeStep() && dt > 1.0001*dtStable)
                fatalError(msg() << "Fixed deltaT " << dt << " exceeds the stable time step " << dtStable
                           << " (limited by " << limiter << "): the run would blow up. Set adjustTimeStep yes "
                           "or deltaT <= " << dtStable << " in system/controlDict", "sphFoam");
            if (steps == 0) dtReference = dtStable;
            solver.step(dt);
            rt.advance(dt);
            solver.setTime(rt.value());
            solver.checkStability(dtStable, dtReference, lastWrite);
            dtLast = dt;
            ++steps;
            particleSteps += double(solver.stats().nFluid);

            const bool logNow = steps % rt.logInterval() == 0 || rt.writeTime() || !rt.running();
            if (logNow)
            {
                const auto& s = solver.stats();
                const double wall = clockSeconds();
                const double frac = (rt.value() - tStart)/std::max(rt.endTime() - tStart, 1e-300);
                const double eta = frac > 0 ? (wall - loopClock0)*(1 - frac)/frac : 0;
                std::cout << "Time = " << rt.timeName(rt.value()) << "  (step " << rt.timeIndex() << ")\n"
                          << "deltaT = " << dtLast << "  limited by " << (dt < dtStable ? "write/end time alignment" : limiter) << "\n"
                          << "Particles: fluid " << s.nFluid << "  wall " << s.nWall << "  ghost " << s.nGhost
                          << "  pairs " << s.nPairs << "\n"
                          << "max|U| = " << s.maxU << "  max|a| = " << s.maxA << "  rho/rho0 in ["
                          << s.minRho << ", " << s.maxRho << "]  kinetic energy " << s.kineticEnergy << "\n";
                if (s.nStranded.size() > 1)
                {
                    label total = 0;
                    for (label k : s.nStranded) total += k;
                    if (total)
                    {
                        std::cout << "Stranded in another phase:";
                        for (std::size_t k = 0; k < s.nStranded.size(); ++k)
                            std::cout << " " << model.phases[k].name << " " << s.nStranded[k];
                        std::cout << "\n";
                    }
                }
                if (!model.openBoundaries.empty())
                {
                    const auto& c = solver.boundaryCounters();
                    std::cout << "Open boundaries: inlet buffer " << s.nInletBuffer << "  outlet buffer "
                              << s.nOutletBuffer << "  next id " << solver.nextId() << "\n";
                    if (s.nInletBackflow)
                        warning(std::cout, msg() << s.nInletBackflow << " fluid particles have flowed back into an "
                                "inlet's buffer (they overlap its particles): the pressure downstream of the inlet "
                                "exceeds what the inflow can carry. Check the outlet pressure, the inlet velocity "
                                "and its ramp");
                    for (std::size_t b = 0; b < model.openBoundaries.size(); ++b)
                    {
                        const auto& ob = model.openBoundaries[b];
                        scalar in = 0, out = 0;
                        for (std::size_t k = 0; k < model.phases.size(); ++k) { in += c.in[b][k]; out += c.toOutlet[b][k]; }
                        std::cout << "    " << ob.name << (ob.isInlet() ? "  mass in " : "  mass out ")
                                  << (ob.isInlet() ? in : out) << " (total)\n";
                    }
                }
                if (s.nInsideWalls || s.nEscapedTotal)
                    std::cout << "Boundary check: " << s.nInsideWalls << " fluid particles behind a wall surface ("
                              << s.nThroughWallLayer << " past the first wall-particle layer), "
                              << s.nEscapedTotal << " removed after leaving the domain (total)\n";
                std::cout << "Progress " << std::fixed << std::setprecision(1) << 100*frac << " %  ETA "
                          << hms(eta) << std::defaultfloat << std::setprecision(6) << "\n"
                          << "ExecutionTime = " << cpuSeconds() << " s  ClockTime = " << std::lround(wall)
                          << " s\n" << std::endl;
            }
            if (rt.writeTime())
            {
                solver.updateOutputFields();
                meta.time = rt.value();
                meta.timeIndex = rt.timeIndex();
                meta.evaluated = true;
                meta.nextId = solver.nextId();
                meta.boundaryState = solver.boundaryState();
                const std::string name = rt.writeTimeName(rt.value());
                writeTimeDirectory(caseDir, name, P, meta, true, rt.writeVtp());
                rt.purge(listTimes(caseDir));
                writeSeriesIndices(caseDir);
                lastWrite = name;
                std::cout << "Writing time " << name << "\n" << std::endl;
            }
            if (functions.size())
            {
                boundaryState = solver.boundaryState();
                functions.afterStep(state(), rt.writeTime());
            }
        }

        const auto& s = solver.stats();
        const double loopWall = clockSeconds() - loopClock0;
        std::cout << "Run summary: " << steps << " steps, " << particleSteps << " particle-steps, "
                  << (particleSteps > 0 ? 1e6*loopWall*omp_get_max_threads()/particleSteps : 0)
                  << " us per particle-step per core (" << omp_get_max_threads() << " threads)\n"
                  << "Wall check: " << s.nWallCrossingsTotal << " fluid particle-steps behind a wall surface, "
                  << s.nThroughWallLayerTotal << " past the first wall-particle layer; "
                  << s.nEscapedTotal << " particles left the domain\n\n";
        std::cout << "ExecutionTime = " << cpuSeconds() << " s  ClockTime = " << std::lround(clockSeconds())
                  << " s\n\nEnd\n\n";
    }
    catch (const FatalError& e)
    {
        std::cout.flush();
        e.report(std::cerr);
        return 1;
    }
    return 0;
}
