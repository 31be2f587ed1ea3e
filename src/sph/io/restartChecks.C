#include "restartChecks.H"
#include "error.H"
#include "Pstream.H"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace sph
{

namespace fs = std::filesystem;

namespace
{

std::string listText(const std::vector<std::string>& names)
{
    std::string s = "(";
    for (std::size_t i = 0; i < names.size(); ++i) s += (i ? " " : "") + names[i];
    return s + ")";
}

//- Does the file's time give the directory name (at any number of digits: the
//  timePrecision of the run that wrote it may differ from today's)?
bool timeMatchesName(scalar t, const std::string& name)
{
    const scalar tName = std::strtod(name.c_str(), nullptr);
    if (std::abs(t - tName) <= 1e-12*std::max(1.0, std::abs(tName))) return true;
    for (int p = 1; p <= 17; ++p)     // also when timePrecision was raised since the write
        if (runTime::timeName(t, p) == name) return true;
    return false;
}

//- One per-particle check: how many particles fail it and the smallest such id
struct particleCheck
{
    const char* array;
    std::string what;       // the cause, for the message
    double count = 0;
    double firstId = std::numeric_limits<double>::infinity();
    double value = 0;       // the value of the particle with firstId
    double rank = 0;        // the rank that read it
    void fail(label id, double v)
    {
        ++count;
        if (double(id) < firstId) { firstId = double(id); value = v; rank = Pstream::myProcNo(); }
    }
};

//- Reduce the checks over ranks: counts summed, the smallest id and its value
void reduceChecks(std::vector<particleCheck>& checks)
{
    if (!Pstream::parRun()) return;
    std::vector<double> mine;
    for (const auto& c : checks) { mine.push_back(c.count); mine.push_back(c.firstId); mine.push_back(c.value); }
    const std::vector<double> all = Pstream::allGather(mine);
    for (auto& c : checks) c = particleCheck{c.array, c.what};
    for (std::size_t r = 0; r < all.size(); r += mine.size())
        for (std::size_t k = 0; k < checks.size(); ++k)
        {
            auto& c = checks[k];
            c.count += all[r + 3*k];
            if (all[r + 3*k + 1] < c.firstId)
            {
                c.firstId = all[r + 3*k + 1];
                c.value = all[r + 3*k + 2];
                c.rank = double(r/mine.size());
            }
        }
}

//- Ids that occur more than once over all ranks: their number and the smallest
//  (each id goes to rank id % nProcs, which sorts what it receives)
std::pair<double, double> duplicateIds(const particleFields& P)
{
    std::vector<label> ids;
    if (!Pstream::parRun()) ids.assign(P.id.begin(), P.id.begin() + P.nOwned);
    else
    {
        const int nProcs = Pstream::nProcs();
        std::vector<std::vector<char>> send(nProcs);
        for (std::size_t i = 0; i < P.nOwned; ++i)
            if (P.id[i] >= 0) putBytes(send[std::size_t(P.id[i] % nProcs)], P.id[i]);
        for (const auto& b : Pstream::allToAllBytes(send))
            for (const char* q = b.data(); q < b.data() + b.size();) ids.push_back(getBytes<label>(q));
    }
    std::sort(ids.begin(), ids.end());
    double n = 0, first = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < ids.size(); ++i)
        if (ids[i] == ids[i - 1] && ids[i] >= 0 && (i < 2 || ids[i - 2] != ids[i]))
        {
            ++n;
            first = std::min(first, double(ids[i]));
        }
    if (Pstream::parRun())
    {
        n = double(Pstream::reduceSum((long long)n));
        first = Pstream::reduceMin(first);
    }
    return {n, first};
}

void checkAll(const fs::path& caseDir, const fs::path& file, const std::string& timeName,
              const particleFields& P, const particleFileMeta& meta, const sphModel& model,
              const runTime& rt)
{
    const std::string f = file.string();
    const std::string redo = "run sphSetParticles again (a new start), or restart from another written time";

    // ---- the file's attributes against the case's dictionaries: alike on every rank
    //      for a whole file, each rank's own for processor files, so in parallel the
    //      first rank's complaint is shared and every rank stops with it
    const dictionary setup = dictionary::read(caseDir / "system" / "sphSetParticlesDict");
    auto attributes = [&]
    {
    if (meta.dimension != model.dim)
        fatalIOError(msg() << "Particle file " << f << " is " << meta.dimension << "D (attribute /sph4foam/dimension) "
                     << "but system/sphSetParticlesDict has dimension " << model.dim << ": run sphSetParticles "
                     "again, or restore dimension " << meta.dimension << " in system/sphSetParticlesDict",
                     setup.location("dimension"), setup.scopedKey("dimension"), {}, "checkStartState");
    if (!(std::abs(meta.dx - model.dx) <= 1e-12*model.dx))
        fatalIOError(msg() << "Particle file " << f << " was set up with dx " << meta.dx << " (attribute "
                     "/sph4foam/dx) but system/sphSetParticlesDict has dx " << model.dx << " (the particles' "
                     "spacing and mass follow dx): run sphSetParticles again, or restore dx " << meta.dx
                     << " in system/sphSetParticlesDict", setup.location("dx"), setup.scopedKey("dx"), {},
                     "checkStartState");
    std::vector<std::string> casePhases;
    for (const auto& ph : model.phases) casePhases.push_back(ph.name);
    if (meta.phases != casePhases)
    {
        const dictionary props = dictionary::read(caseDir / "constant" / "phaseProperties");
        fatalIOError(msg() << "Particle file " << f << " holds the phases " << listText(meta.phases)
                     << " (attribute /sph4foam/phases) but constant/phaseProperties lists " << listText(casePhases)
                     << " (a phase renamed, added, removed or reordered: the particles' phase indices refer "
                        "to the file's list): restore phases " << listText(meta.phases) << " in "
                        "constant/phaseProperties, or run sphSetParticles again",
                     props.location("phases"), props.scopedKey("phases"), {}, "checkStartState");
    }
    const int precision = rt.controlDict().getOrDefault<int>("timePrecision", 6);
    if (!timeMatchesName(meta.time, timeName))
        fatalError(msg() << "Particle file " << f << " holds time " << runTime::timeName(meta.time, 17)
                   << " (attribute /sph4foam/time) but its directory is time " << timeName << ": the run would "
                   "start from " << runTime::timeName(meta.time, 17) << " and overwrite the times after it. "
                   "The file was copied or the directory renamed: rename the directory to "
                   << runTime::timeName(meta.time, precision) << ", or start from another time (startFrom, "
                   "startTime in system/controlDict)", "checkStartState");
    };
    if (!Pstream::parRun()) attributes();
    else
    {
        std::string mine;
        try { attributes(); }
        catch (const FatalError& e) { mine = e.message() + (e.entry().empty() ? "" : " (entry " + e.entry() + ")"); }
        const std::string first = Pstream::firstError(mine);
        if (!first.empty()) fatalError(first, "checkStartState");
    }

    // ---- every particle (this rank's rows; reduced over the ranks)
    const int nPhases = int(meta.phases.size()), nPatches = int(meta.patches.size());
    std::vector<particleCheck> checks{
        {"kind", "a kind that is not fluid 0, wall 1, inletBuffer 2 or outletBuffer 3"},
        {"phase", "a phase index outside the file's " + std::to_string(nPhases) + " phases " + listText(meta.phases)},
        {"patch", "a patch index outside the file's " + std::to_string(nPatches) + " patches "
                  + listText(meta.patches) + " (or none for a wall or buffer particle)"},
        {"id", "a negative id"},
        {"Points", "a non-finite position"},
        {"U", "a non-finite velocity"},
        {"acceleration", "a non-finite acceleration"},
        {"drho", "a non-finite density rate"},
        {"rho", "a non-finite or non-positive density"},
        {"mass", "a non-finite or non-positive mass"}};
    double nMoving = 0;     // fluid and buffer particles
    for (std::size_t i = 0; i < P.nOwned; ++i)
    {
        const label id = P.id[i];
        const std::int32_t k = P.kind[i];
        if (k < 0 || k > std::int32_t(particleKind::outletBuffer)) checks[0].fail(id, k);
        if (P.phase[i] < 0 || P.phase[i] >= nPhases) checks[1].fail(id, P.phase[i]);
        const bool needsPatch = k != std::int32_t(particleKind::fluid);
        if (P.patch[i] < -1 || P.patch[i] >= nPatches || (needsPatch && P.patch[i] < 0)) checks[2].fail(id, P.patch[i]);
        if (id < 0) checks[3].fail(id, double(id));
        for (double v : {P.x[i], P.y[i], P.z[i]}) if (!std::isfinite(v)) { checks[4].fail(id, v); break; }
        for (double v : {P.ux[i], P.uy[i], P.uz[i]}) if (!std::isfinite(v)) { checks[5].fail(id, v); break; }
        for (double v : {P.ax[i], P.ay[i], P.az[i]}) if (!std::isfinite(v)) { checks[6].fail(id, v); break; }
        if (!std::isfinite(P.drho[i])) checks[7].fail(id, P.drho[i]);
        if (!(std::isfinite(P.rho[i]) && P.rho[i] > 0)) checks[8].fail(id, P.rho[i]);
        if (!(std::isfinite(P.m[i]) && P.m[i] > 0)) checks[9].fail(id, P.m[i]);
        nMoving += k != std::int32_t(particleKind::wall);
    }
    reduceChecks(checks);
    // a decomposed case's ranks read their own processor files: name the bad one
    auto fileOf = [&](double rank)
    {
        return meta.processor < 0 ? f : (caseDir / ("processor" + std::to_string(int(rank))) / timeName
                                         / file.filename()).string();
    };
    for (const auto& c : checks)
        if (c.count > 0)
            fatalError(msg() << "Particle file " << fileOf(c.rank) << ", array '" << c.array << "': " << label(c.count)
                       << " particle(s) with " << c.what << " (the first: id " << label(c.firstId) << ", "
                       << c.array << " " << c.value << "). The file is damaged or was edited: " << redo,
                       "checkStartState");
    if (Pstream::parRun()) nMoving = double(Pstream::reduceSum((long long)nMoving));
    if (nMoving == 0)
        fatalError(msg() << "Particle file " << f << " holds no fluid or open-boundary buffer particles: there is "
                   "nothing to simulate. Check the fluids of system/sphSetParticlesDict (dx against the size of "
                   "their geometry) and run sphSetParticles again", "checkStartState");

    const auto [nDup, firstDup] = duplicateIds(P);
    if (nDup > 0)
        fatalError(msg() << "Particle file " << (meta.processor < 0 ? f : fileOf(0) + " (and the other processors')")
                   << ", array 'id': " << label(nDup) << " id(s) held by more than "
                   "one particle (the first: id " << label(firstDup) << "); ids must be unique. The file is damaged "
                   "or was merged from two runs: " << redo, "checkStartState");
    label maxId = -1;
    for (std::size_t i = 0; i < P.nOwned; ++i) maxId = std::max(maxId, P.id[i]);
    double nextId = double(meta.nextId);
    if (Pstream::parRun())
    {
        maxId = label(Pstream::reduceMax(double(maxId)));
        nextId = Pstream::reduceMax(nextId);
    }
    if (!(nextId > double(maxId)))
        fatalError(msg() << "Particle file " << f << ", attribute /sph4foam/nextId " << label(nextId)
                   << " is not above the largest particle id " << maxId << ": new particles (open boundaries) "
                   "would reuse ids. The file is damaged or was edited: set nextId to " << maxId + 1
                   << " or more, or " << redo, "checkStartState");
}

} // namespace

void checkStartState(const fs::path& caseDir, const fs::path& file, const std::string& timeName,
                     const particleFields& P, const particleFileMeta& meta, const sphModel& model,
                     const runTime& rt)
{
    // every test is on attributes alike on all ranks or on reduced counts: an error
    // is met by every rank together, and reported once
    Pstream::everyRank([&] { checkAll(caseDir, file, timeName, P, meta, model, rt); });
}

} // namespace sph
