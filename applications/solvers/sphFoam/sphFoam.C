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
#include "decomposition.H"
#include "dictionary.H"
#include "Pstream.H"
#include "error.H"
#include "functionObject.H"
#include "postProcessOptions.H"
#include "particleIO.H"
#include "restartChecks.H"
#include "runTime.H"
#include "sphModel.H"
#include "sphSolver.H"
#include "timeSelection.H"

#include <chrono>
#include <cmath>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <omp.h>
#include <streambuf>
#include <thread>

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

//- Where the output of ranks other than the master goes
struct nullBuffer : std::streambuf { int overflow(int c) override { return c; } };

//- Load balancing entries of system/decomposeParDict
struct balanceControls
{
    bool enabled = true;
    scalar maxImbalance = 1.1;
    label minInterval = 100;
};

//- A decomposition of the case and its dictionary, in a parallel run
struct parallelSetup
{
    dictionary dict;
    fs::path file;
    decomposition dec;
    balanceControls balance;
};

parallelSetup readParallelSetup(const fs::path& caseDir, const sphModel& model)
{
    parallelSetup ps;
    ps.file = caseDir / "system" / "decomposeParDict";
    if (!fs::exists(ps.file))
        fatalError("-parallel needs " + ps.file.string() + " (numberOfSubdomains, method): copy one from "
                   "tutorials/damBreak/freeSurfaceParallel/system", "sphFoam");
    ps.dict = dictionary::read(ps.file);
    ps.dec = decomposition::read(ps.dict, model.dim, model.domain.min, model.domain.max);
    if (ps.dec.nProcs() != Pstream::nProcs())
        fatalIOError(msg() << "numberOfSubdomains " << ps.dec.nProcs() << " differs from the " << Pstream::nProcs()
                     << " MPI ranks of this run: run mpirun -np " << ps.dec.nProcs() << ", or set numberOfSubdomains "
                     << Pstream::nProcs(), ps.dict.location("numberOfSubdomains"), ps.dict.scopedKey("numberOfSubdomains"));
    if (const dictionary* lb = ps.dict.findDict("loadBalancing"))
    {
        lb->checkKeys({"enabled", "maxImbalance", "minInterval"});
        if (lb->found("enabled")) ps.balance.enabled = readSwitch(valueString(lb->lookupEntry("enabled")));
        ps.balance.maxImbalance = lb->getOrDefault<scalar>("maxImbalance", 1.1);
        ps.balance.minInterval = lb->getOrDefault<label>("minInterval", 100);
        if (!(ps.balance.maxImbalance >= 1))
            fatalIOError("maxImbalance is max/mean of the ranks' particle weight: give a value >= 1 (e.g. 1.1)",
                         lb->location("maxImbalance"), lb->scopedKey("maxImbalance"));
        if (ps.balance.minInterval < 1)
            fatalIOError("minInterval counts time steps between rebalances: give a positive number",
                         lb->location("minInterval"), lb->scopedKey("minInterval"));
    }
    return ps;
}

//- The cuts of a parallel decomposition, computed by every rank alike from all
//  ranks' positions and weights (32 bytes per particle; the records themselves are
//  never held by one rank): the boxes of every rank, the new rank of each of this
//  rank's particles, and each rank's weight after the cut
struct gatheredCut
{
    std::vector<int> proc;
    std::vector<scalar> rankWeight;
    std::vector<Vec3> boxMin, boxMax;
};

gatheredCut cutGathered(decomposition& dec, const particleFields& P, const std::vector<scalar>& weight)
{
    std::vector<char> buf;
    for (std::size_t i = 0; i < P.nOwned; ++i)
    {
        putBytes(buf, P.x[i]); putBytes(buf, P.y[i]); putBytes(buf, P.z[i]); putBytes(buf, weight[i]);
    }
    std::vector<long long> counts;
    const std::vector<char> g = Pstream::allGatherBytes(buf, &counts);
    const std::size_t rec = 4*sizeof(scalar), nAll = g.size()/rec;
    particleFields where;                   // positions only: what decompose reads, given weights
    where.x.resize(nAll); where.y.resize(nAll); where.z.resize(nAll);
    std::vector<scalar> wAll(nAll);
    const char* q = g.data();
    for (std::size_t i = 0; i < nAll; ++i)
    {
        where.x[i] = getBytes<scalar>(q); where.y[i] = getBytes<scalar>(q); where.z[i] = getBytes<scalar>(q);
        wAll[i] = getBytes<scalar>(q);
    }
    where.nOwned = nAll;
    const std::vector<int> proc = dec.decompose(where, &wAll);
    gatheredCut cut;
    cut.rankWeight.assign(Pstream::nProcs(), 0);
    for (std::size_t i = 0; i < nAll; ++i) cut.rankWeight[proc[i]] += wAll[i];
    std::size_t off = 0;                    // this rank's slice of the gather
    for (int r = 0; r < Pstream::myProcNo(); ++r) off += std::size_t(counts[r])/rec;
    cut.proc.assign(proc.begin() + off, proc.begin() + off + P.nOwned);
    for (const auto& b : dec.boxes()) { cut.boxMin.push_back(b.min); cut.boxMax.push_back(b.max); }
    return cut;
}

//- The particles of a whole start file, read in one slice per rank, sent to the
//  ranks that own them by the decomposeParDict's cut (fluid and buffers weigh 1,
//  walls 1/4); the boxes of every rank
void distribute(parallelSetup& ps, particleFields& P, std::vector<Vec3>& boxMin, std::vector<Vec3>& boxMax)
{
    std::vector<scalar> weight(P.nOwned);
    for (std::size_t i = 0; i < P.nOwned; ++i) weight[i] = decomposition::weight(P.kind[i]);
    const gatheredCut cut = cutGathered(ps.dec, P, weight);
    std::vector<std::vector<std::uint32_t>> to(Pstream::nProcs());
    for (std::size_t i = 0; i < P.nOwned; ++i) to[cut.proc[i]].push_back(std::uint32_t(i));
    std::vector<std::vector<char>> send(Pstream::nProcs());
    for (int r = 0; r < Pstream::nProcs(); ++r) P.pack(to[r], {}, send[r]);
    const auto recv = Pstream::allToAllBytes(send);
    particleFields mine;
    for (const auto& b : recv) mine.unpackAppend(b);
    P = std::move(mine);
    P.nOwned = P.size();
    boxMin = cut.boxMin;
    boxMax = cut.boxMax;
}

//- This rank's work: the sum of its particles' cost weights (sphSolver::costWeights,
//  whole numbers: the sum is exact, so every rank takes the same rebalance branch)
long long rankWeight(const std::vector<scalar>& cost)
{
    long long w = 0;
    for (scalar c : cost) w += (long long)c;
    return w;
}

} // namespace

int main(int argc, char** argv)
try
{
    Pstream::start(argc, argv);
    static nullBuffer nullBuf;             // outlives main: cout is flushed at exit
    if (!Pstream::master()) std::cout.rdbuf(&nullBuf);
    argList args(argc, argv, "sphFoam", "Weakly-compressible multiphase SPH solver for liquid atomization");
    addPostProcessOptions(args);
    args.parse();
    checkPostProcessOptions(args);
    printBanner(std::cout, args);
    const auto clock0 = std::chrono::steady_clock::now();
    auto clockSeconds = [&]()
    { return std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count(); };

    try
    {
        const fs::path& caseDir = args.casePath();
        runTime rt(caseDir);
        const sphModel model = sphModel::read(caseDir);
        std::cout << "Threads: " << omp_get_max_threads() << " (OMP_NUM_THREADS)\n";
        if (Pstream::parRun()) std::cout << "Ranks: " << Pstream::nProcs() << " (MPI) x threads " << omp_get_max_threads() << "\n";
        std::cout << "\n";
        if (args.parallel() && args.found("postProcess"))
            fatalError("-postProcess runs in serial on the written (whole) times: run it without -parallel and mpirun",
                       "sphFoam");
        parallelSetup ps;
        if (Pstream::parRun()) ps = readParallelSetup(caseDir, model);
        model.report(std::cout);

        functionObjectList functions = args.found("postProcess") ? postProcessFunctions(args, caseDir, rt.controlDict())
                                                                 : functionObjectList(rt.controlDict());
        if (args.found("postProcess"))
        {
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

        if (Pstream::master())
            if (const int n = removeIncompleteWrites(caseDir))
                warning(std::cout, msg() << "removed or restored " << n
                        << " leftover(s) of an interrupted write (hidden .<time>.tmp/.old directories)");
        Pstream::barrier();
        auto times = listTimes(caseDir);
        // a decomposed case (sphDecomposePar): its processor directories' times too
        const fs::path proc0 = caseDir / "processor0";
        if (Pstream::parRun() && fs::is_directory(proc0))
        {
            for (const auto& t : listTimes(proc0))
                if (std::none_of(times.begin(), times.end(), [&](const auto& u) { return u.second == t.second; }))
                    times.push_back(t);
            std::sort(times.begin(), times.end());
        }
        const std::string startName = rt.selectStartTime(times);
        particleFields P;
        particleFileMeta meta;
        std::vector<Vec3> boxMin, boxMax;
        label nTotal = 0;
        const fs::path procFile = caseDir / ("processor" + std::to_string(Pstream::myProcNo())) / startName / "particles.hdf";
        const bool fromProcessors = Pstream::parRun()
            && Pstream::reduceMin(fs::exists(procFile) ? 1.0 : 0.0) > 0;
        if (fromProcessors)
        {
            // each rank reads its processor file and takes its subdomain
            readParticleFile(procFile, P, meta);
            checkStartState(caseDir, procFile, startName, P, meta, model, rt);
            matchNames(meta, P, model, procFile);
            if (meta.nProcessors != Pstream::nProcs() || meta.subdomain.size() != 6)
                fatalError(msg() << procFile << " belongs to a decomposition into " << meta.nProcessors
                           << " processors, not " << Pstream::nProcs() << ": re-run sphDecomposePar -force with "
                           "numberOfSubdomains " << Pstream::nProcs() << ", run sphReconstructPar, or use mpirun -np "
                           << meta.nProcessors, "sphFoam");
            const std::vector<double> all = Pstream::allGather(meta.subdomain);
            for (std::size_t r = 0; r + 5 < all.size(); r += 6)
            {
                boxMin.push_back(Vec3(all[r], all[r + 1], all[r + 2]));
                boxMax.push_back(Vec3(all[r + 3], all[r + 4], all[r + 5]));
            }
            P.nOwned = P.size();
            meta.nextId = label(Pstream::reduceMax(double(meta.nextId)));
            nTotal = label(Pstream::reduceSum((long long)P.size()));
            // the files this run writes are whole ones, not processor files
            meta.processor = -1;
            meta.nProcessors = 0;
            meta.subdomain.clear();
            std::cout << "Starting from the processor directories' time " << startName << " (sphDecomposePar)\n";
        }
        else
        {
            const fs::path file = caseDir / startName / "particles.hdf";
            readParticleFile(file, P, meta, std::size_t(Pstream::myProcNo()), std::size_t(Pstream::nProcs()));
            checkStartState(caseDir, file, startName, P, meta, model, rt);
            matchNames(meta, P, model, file);
            nTotal = label(P.size());
            if (Pstream::parRun())
            {
                nTotal = label(Pstream::reduceSum((long long)P.size()));
                meta.nextId = label(Pstream::reduceMax(double(meta.nextId)));
                distribute(ps, P, boxMin, boxMax);
                std::cout << "Decomposed " << nTotal << " particles into " << Pstream::nProcs() << " subdomains ("
                          << ps.dec.method() << ", " << ps.file.string() << "); each rank read a slice of the file\n";
            }
        }
        rt.setTime(meta.time, meta.timeIndex);
        std::cout << "Starting from time " << startName << " (time index " << meta.timeIndex << ", "
                  << nTotal << " particles)\n\n";

        sphSolver solver(model, P);
        if (Pstream::parRun()) solver.setDecomposition(boxMin, boxMax);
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
        std::cout << "Memory: " << solver.bytesPerParticle() << " bytes per particle" << (Pstream::parRun() ? " (master rank)" : "")
                  << "\n\n";
        std::cout << "Starting time loop\n\n";

        const scalar tStart = rt.value();
        label steps = 0;
        double particleSteps = 0;
        const double loopClock0 = clockSeconds();
        std::string limiter;
        scalar dtLast = 0, dtReference = 0;
        std::string lastWrite = startName;
        label lastCheck = 0, nBalances = 0;
        double commAtLog = 0, wallAtLog = clockSeconds(), haloAtLog = 0, haloWorkAtLog = 0;
        long long bytesAtLog = 0, haloBytesAtLog = 0;
        label stepsAtLog = 0;
        Pstream::resetCounters();
        while (rt.running())
        {
            const scalar dtStable = solver.stableDeltaT(limiter);
            const scalar dt = rt.adjustDeltaT(dtStable);
            if (!rt.adjustTimeStep() && dt > 1.0001*dtStable)
                fatalError(msg() << "Fixed deltaT " << dt << " exceeds the stable time step " << dtStable
                           << " (limited by " << limiter << "): the run would blow up. Set adjustTimeStep yes "
                           "or deltaT <= " << dtStable << " in system/controlDict", "sphFoam");
            if (steps == 0)
            {
                dtReference = dtStable;
                rt.checkWriteInterval(dtStable);
            }
            const std::string limitedBy = rt.limitedBy(dt, dtStable, limiter);
            solver.step(dt);
            rt.advance(dt);
            solver.setTime(rt.value());
            solver.checkStability(dtStable, dtReference, lastWrite);
            dtLast = dt;
            ++steps;
            particleSteps += double(solver.stats().nFluid);

            // dynamic load balancing on the ranks' work, max/mean, measured by the
            // particles' cost weights (1 + neighbours): checked after the first step
            // (the start's decomposition only counts particles), then every minInterval
            if (Pstream::parRun() && ps.balance.enabled && (steps == 1 || steps - lastCheck >= ps.balance.minInterval))
            {
                lastCheck = steps;
                const std::vector<scalar>& cost = solver.costWeights();
                const long long w = rankWeight(cost);
                const scalar wMax = Pstream::reduceMax(double(w)), wSum = double(Pstream::reduceSum(w));
                const scalar imbalance = wSum > 0 ? wMax*Pstream::nProcs()/wSum : 1;
                if (imbalance > ps.balance.maxImbalance)
                {
                    const double t0 = clockSeconds();
                    // every rank cuts the gathered positions alike (cuts between
                    // distinct coordinates: a particle's rank follows from its position);
                    // the particles migrate at the next evaluation
                    const gatheredCut cut = cutGathered(ps.dec, P, cost);
                    const scalar after = *std::max_element(cut.rankWeight.begin(), cut.rankWeight.end())
                                       *Pstream::nProcs()/std::max(wSum, 1e-300);
                    long long moved = 0;
                    for (int r : cut.proc) moved += r != Pstream::myProcNo();
                    moved = Pstream::reduceSum(moved);
                    boxMin = cut.boxMin;
                    boxMax = cut.boxMax;
                    solver.setDecomposition(boxMin, boxMax);
                    ++nBalances;
                    std::cout << "Load balancing at step " << rt.timeIndex() << ": imbalance " << imbalance << " > "
                              << ps.balance.maxImbalance << " (work max/mean; a particle's work 1 + its neighbours, "
                                 "a wall's a third of them): "
                              << ps.dec.method() << ", now " << after << "; " << moved << " particles move, "
                              << clockSeconds() - t0 << " s\n";
                }
            }

            const bool logNow = steps % rt.logInterval() == 0 || rt.writeTime() || !rt.running();
            if (logNow)
            {
                const auto& s = solver.stats();
                const double wall = clockSeconds();
                const double frac = (rt.value() - tStart)/std::max(rt.endTime() - tStart, 1e-300);
                const double eta = frac > 0 ? (wall - loopClock0)*(1 - frac)/frac : 0;
                std::cout << "Time = " << rt.timeName(rt.value()) << "  (step " << rt.timeIndex() << ")\n"
                          << "deltaT = " << dtLast << "  limited by " << limitedBy << "\n"
                          << "Particles: fluid " << s.nFluid << "  wall " << s.nWall << "  ghost " << s.nGhost
                          << "  pairs " << s.nPairs << "\n"
                          << "max|U| = " << s.maxU << "  max|a| = " << s.maxA << "  rho/rho0 in ["
                          << s.minRho << ", " << s.maxRho << "]  kinetic energy " << s.kineticEnergy << "\n";
                if (s.maxUOfPhase.size() > 1)
                {
                    // the light phase's spurious velocities, bounded by blowUp.maxMach
                    std::cout << "max|U| per phase:";
                    for (std::size_t k = 0; k < s.maxUOfPhase.size(); ++k)
                        std::cout << " " << model.phases[k].name << " " << s.maxUOfPhase[k] << " (Mach "
                                  << s.maxUOfPhase[k]/model.phases[k].eos.c << ")";
                    std::cout << "\n";
                }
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
                if (Pstream::parRun())
                {
                    const double wall = clockSeconds();
                    const long long bytes = Pstream::bytesSent(), hBytes = Pstream::haloBytesSent();
                    const double comm = Pstream::commSeconds(), halo = Pstream::haloSeconds();
                    const double haloWork = Pstream::haloWorkSeconds();
                    const label dSteps = std::max<label>(steps - stepsAtLog, 1);
                    const double owned = double(P.nOwned), span = std::max(wall - wallAtLog, 1e-300);
                    const double work = span - (comm - commAtLog);      // this rank's time outside MPI
                    std::vector<double> mx{owned, -owned, double(bytes - bytesAtLog)/dSteps,
                                           double(hBytes - haloBytesAtLog)/dSteps,
                                           (comm - commAtLog)/span, (halo - haloAtLog)/span, -(halo - haloAtLog)/span,
                                           work, (haloWork - haloWorkAtLog)/span};
                    Pstream::reduceMax(mx);
                    const double workMean = Pstream::reduceSumLog(work)/Pstream::nProcs();
                    const double total = double(s.nFluid + s.nWall + s.nInletBuffer + s.nOutletBuffer);
                    std::cout << "Parallel: owned per rank " << -mx[1] << " .. " << mx[0] << " (mean "
                              << total/Pstream::nProcs() << "), halo ghosts " << s.nRemoteGhosts
                              << " (all ranks, " << s.nRemoteGhosts/std::max(total, 1.0) << " per owned), sent per step "
                              << mx[2] << " B (halo " << mx[3] << " B; max rank), halo "
                              << 100*mx[5] << " % of the time, all communication " << 100*mx[4] << " % (max rank; "
                              << "halo on the least waiting rank " << -100*mx[6] << " %; choosing, packing and "
                              << "unpacking ghosts " << 100*mx[8] << " %), work imbalance "
                              << mx[7]/std::max(workMean, 1e-300) << " (time outside MPI, max/mean)";
                    if (!model.openBoundaries.empty()) std::cout << ", mirror requests " << s.nMirrorRequestsTotal << " (total)";
                    std::cout << ", rebalances " << nBalances << "\n";
                    bytesAtLog = bytes; commAtLog = comm; wallAtLog = wall; stepsAtLog = steps;
                    haloBytesAtLog = hBytes; haloAtLog = halo; haloWorkAtLog = haloWork;
                }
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
                if (Pstream::parRun())
                {
                    // one whole file per time, written by all ranks together (parallel HDF5, MPI-IO)
                    writeTimeDirectory(caseDir, name, P, meta, true, rt.writeVtp(), true);
                    if (Pstream::master()) removeTimes(caseDir, rt.purgeable(listTimes(caseDir)));
                    Pstream::barrier();
                }
                else
                {
                    writeTimeDirectory(caseDir, name, P, meta, true, rt.writeVtp());
                    removeTimes(caseDir, rt.purgeable(listTimes(caseDir)));
                }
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
                  << (particleSteps > 0 ? 1e6*loopWall*omp_get_max_threads()*Pstream::nProcs()/particleSteps : 0)
                  << " us per particle-step per core ("
                  << (Pstream::parRun() ? std::to_string(Pstream::nProcs()) + " ranks x " : std::string())
                  << omp_get_max_threads() << " threads)\n"
                  << "Wall check: " << s.nWallCrossingsTotal << " fluid particle-steps behind a wall surface, "
                  << s.nThroughWallLayerTotal << " past the first wall-particle layer; "
                  << s.nEscapedTotal << " particles left the domain\n";
        functions.reportTiming(std::cout);
        std::cout << "\n";
        std::cout << "ExecutionTime = " << cpuSeconds() << " s  ClockTime = " << std::lround(clockSeconds())
                  << " s\n\nEnd\n\n";
    }
    catch (...)
    {
        return Pstream::fatalExit();
    }
    Pstream::finalize();
    return 0;
}
catch (...)
{
    return Pstream::fatalExit();
}
