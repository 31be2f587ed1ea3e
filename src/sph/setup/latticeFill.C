#include "latticeFill.H"

#include <sys/resource.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <map>
#include <new>
#include <sstream>

namespace sph
{

namespace fs = std::filesystem;

namespace
{

struct fluidRegion
{
    word name;
    int phase = 0;
    std::unique_ptr<geometry> geom;
    Vec3 U;
    bool hydrostatic = false;
    scalar surfaceLevel = 0;
};

struct wallRegion
{
    const wallPatch* patch = nullptr;
    scalar thickness = 0;
};

//- Lattice sizes one fill may have: beyond them the fill would run for hours
//  (or the indices overflow) before memory runs out
constexpr double maxLatticePoints = 2147483648.0;    // 2^31
constexpr double maxLatticeIndex = 1e15;
//- Lattice points sampled to estimate the particle count of a large fill
constexpr double sampleSize = 2e5;
//- The fraction of the available memory a fill may plan to use
constexpr double memoryMargin = 0.8;
//- Particles below which a fluid region is reported as barely resolved
constexpr label fewParticles = 10;

//- A number of bytes with an optional K, M, G or T suffix (powers of 1024); -1 if not one
double parseBytes(const std::string& text)
{
    char* end = nullptr;
    double v = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || !(v >= 0)) return -1;
    const std::string unit(end);
    const std::string units = "KMGT";
    if (unit.size() == 1 && units.find(char(std::toupper(unit[0]))) != std::string::npos)
        v *= std::pow(1024.0, double(units.find(char(std::toupper(unit[0]))) + 1));
    else if (!unit.empty()) return -1;
    return v;
}

//- The first number of a file (a /proc or cgroup entry); -1 if absent or "max"
double readNumber(const std::string& file, const std::string& key = "")
{
    std::ifstream is(file);
    std::string line;
    while (std::getline(is, line))
    {
        if (!key.empty() && line.rfind(key, 0) != 0) continue;
        std::istringstream ls(key.empty() ? line : line.substr(key.size()));
        double v;
        std::string unit;
        if (!(ls >> v)) return -1;
        ls >> unit;
        return unit == "kB" ? 1024*v : v;
    }
    return -1;
}

//- The memory this process may still allocate: the least of the machine's
//  MemAvailable, the cgroup's limit less its usage and the address-space limit
//  (ulimit -v) less the process's size; SPH4FOAM_MEMORY_LIMIT (bytes, or with a
//  K, M, G suffix) replaces them all. 'source' says which one it is.
double availableMemory(std::string& source)
{
    if (const char* e = std::getenv("SPH4FOAM_MEMORY_LIMIT"))
    {
        const double v = parseBytes(e);
        if (v < 0)
            fatalError(std::string("SPH4FOAM_MEMORY_LIMIT=") + e + " is not a number of bytes (e.g. 2G, 500M)",
                       "sphSetParticles");
        source = std::string("SPH4FOAM_MEMORY_LIMIT=") + e;
        return v;
    }
    double avail = 1e300;
    source = "no limit found";
    auto consider = [&](double v, const std::string& what)
    {
        if (v >= 0 && v < avail) { avail = v; source = what; }
    };
    consider(readNumber("/proc/meminfo", "MemAvailable:"), "MemAvailable of /proc/meminfo");
    // the cgroup's usage counts the page cache, which the kernel reclaims: its
    // working set is the usage less the inactive file pages (what docker stats shows)
    const double cgMax = readNumber("/sys/fs/cgroup/memory.max");
    if (cgMax >= 0)
        consider(cgMax - std::max(readNumber("/sys/fs/cgroup/memory.current")
                                  - std::max(readNumber("/sys/fs/cgroup/memory.stat", "inactive_file "), 0.0), 0.0),
                 "cgroup memory.max");
    const double cg1 = readNumber("/sys/fs/cgroup/memory/memory.limit_in_bytes");
    if (cg1 >= 0 && cg1 < 1e18)
        consider(cg1 - std::max(readNumber("/sys/fs/cgroup/memory/memory.usage_in_bytes")
                                - std::max(readNumber("/sys/fs/cgroup/memory/memory.stat", "total_inactive_file "), 0.0),
                                0.0),
                 "cgroup memory limit");
    rlimit as{};
    if (getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY)
        consider(double(as.rlim_cur) - std::max(readNumber("/proc/self/status", "VmSize:"), 0.0),
                 "the address-space limit, ulimit -v");
    return std::max(avail, 0.0);
}

//- Seconds between the progress lines of a long fill (SPH4FOAM_PROGRESS_SECONDS, default 5)
double progressSeconds()
{
    static const double s = []
    {
        const char* e = std::getenv("SPH4FOAM_PROGRESS_SECONDS");
        return e && std::strtod(e, nullptr) > 0 ? std::strtod(e, nullptr) : 5.0;
    }();
    return s;
}

} // namespace

void fillLattice(const fs::path& caseDir, const sphModel& model, particleFields& P, std::ostream& os)
{
    const dictionary setup = dictionary::read(caseDir / "system" / "sphSetParticlesDict");
    setup.checkKeys({"dimension", "dx", "origin", "domain", "walls", "fluids", "openBoundaries"});
    const int dim = model.dim;
    const scalar dx = model.dx;
    const Vec3 origin = setup.getOrDefault<Vec3>("origin", Vec3());

    // walls: thickness from 'layers', by default the support R itself. Fluid stays in front of
    // the surface, so a wall site deeper than R never has a fluid neighbour: a shell R deep holds
    // every site that does, whatever the lattice's offset from the surface. On a lattice with the
    // surface half-way between sites ((k - 1/2) dx deep) that is ceil(R/dx + 1/2) - 1 layers: 3 for
    // R = 3.46 dx (wendlandC2 in 3D), where whole layers ceil(R/dx) = 4 put one layer out of reach.
    std::vector<wallRegion> walls;
    const scalar supportLayers = std::ceil(model.R/dx + 0.5 - 1e-9) - 1;
    // derived from dx and hByDx, so a bad value names them, not a 'layers' the case lacks
    if (!(supportLayers >= 1 && supportLayers < 1e6))
        fatalIOError(msg() << "the kernel support R = " << model.R << " is " << model.R/dx
                     << " dx (dx " << dx << "): no usable wall thickness; check dx here and hByDx in"
                     " system/sphSchemes", setup.location("dx"), setup.scopedKey("dx"));
    const int defaultLayers = int(supportLayers);
    for (const auto& w : model.walls)
    {
        const dictionary& wd = setup.subDict("walls").subDict(w.name);
        if (!wd.found("layers")) { walls.push_back({&w, model.R}); continue; }
        const int layers = wd.get<int>("layers");
        if (layers < 1)
            fatalIOError("layers must be at least 1", wd.location("layers"), wd.scopedKey("layers"));
        if (layers < defaultLayers)
            warning(os, msg() << "wall " << w.name << " has " << layers << " layers, fewer than the "
                    << defaultLayers << " that cover the kernel support: fluid near it sees a truncated kernel");
        walls.push_back({&w, layers*dx});
    }

    // fluid regions
    std::vector<fluidRegion> fluids;
    if (const dictionary* fd = setup.findDict("fluids"))
    {
        for (const word& name : fd->toc())
        {
            const dictionary& r = fd->subDict(name);
            r.checkKeys({"phase", "geometry", "U", "pressure", "surfaceLevel"});
            fluidRegion reg;
            reg.name = name;
            std::vector<word> phaseNames;
            for (const auto& ph : model.phases) phaseNames.push_back(ph.name);
            reg.phase = model.phaseIndex(r.getWord("phase", phaseNames));
            reg.geom = geometry::New(r.subDict("geometry"), dim);
            reg.U = r.getOrDefault<Vec3>("U", Vec3());
            reg.hydrostatic = r.getWord("pressure", {"uniform", "hydrostatic"}, "uniform") == "hydrostatic";
            if (reg.hydrostatic) reg.surfaceLevel = r.get<scalar>("surfaceLevel");
            // an entry that would do nothing is a case error, not a silent no-op
            if (!reg.hydrostatic && r.found("surfaceLevel"))
                fatalIOError("surfaceLevel is used only with 'pressure hydrostatic' (the region's pressure is uniform, "
                             "pBack): set pressure hydrostatic, or remove surfaceLevel", r.location("surfaceLevel"),
                             r.scopedKey("surfaceLevel"));
            if (reg.hydrostatic && !(std::sqrt(model.g.x*model.g.x + model.g.y*model.g.y + model.g.z*model.g.z) > 0))
                fatalIOError("pressure hydrostatic needs gravity, but constant/g is (0 0 0): the pressure would be "
                             "uniform. Set the gravity in constant/g, or pressure uniform", r.location("pressure"),
                             r.scopedKey("pressure"));
            if (dim == 2) reg.U.z = 0;
            fluids.push_back(std::move(reg));
        }
    }
    if (fluids.empty())
        fatalIOError("no fluid regions: add a 'fluids' dictionary with at least one region",
                     setup.location(), setup.scope());

    // lattice index range covering the domain (in double first: a tiny dx would
    // overflow the integers)
    const domainBox& box = model.domain;
    long lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    double lattice = 1;                     // lattice points in the domain box
    for (int d = 0; d < dim; ++d)
    {
        const double loD = std::ceil((box.min[d] - origin[d])/dx - 0.5 - 1e-9);
        const double hiD = std::floor((box.max[d] - origin[d])/dx - 0.5 + 1e-9);
        lattice *= std::max(hiD - loD + 1, 0.0);
        if (!(std::abs(loD) < maxLatticeIndex && std::abs(hiD) < maxLatticeIndex && lattice <= maxLatticePoints))
            fatalIOError(msg() << "dx " << dx << " puts " << std::setprecision(3) << lattice
                         << " lattice points or more into the domain (" << (box.max[d] - box.min[d])/dx << " in "
                         << "direction " << "xyz"[d] << "), beyond the " << maxLatticePoints << " one run can "
                         "fill: give a larger dx, or a smaller domain", setup.location("dx"), setup.scopedKey("dx"));
        lo[d] = long(loD);
        hi[d] = long(hiD);
        if (box.periodic[d])
        {
            const scalar cells = (box.max[d] - box.min[d])/dx;
            if (std::abs(cells - std::round(cells)) > 1e-6*cells)
                fatalIOError(msg() << "periodic length " << box.max[d] - box.min[d] << " in direction "
                             << "xyz"[d] << " is not a whole number of dx (" << cells
                             << "): the lattice would not join itself", setup.location("domain"),
                             setup.scopedKey("domain"));
            // points in [min, max): drop one that would duplicate its image
            if (origin[d] + (hi[d] + 0.5)*dx >= box.max[d] - 1e-9*dx) --hi[d];
        }
    }

    const Vec3 g = model.g;
    const scalar gmag = mag(g);
    const scalar cellVolume = std::pow(dx, dim);
    std::map<int, label> countPhase, countWall, countOpen, countRegion;
    std::map<int, scalar> massPhase;

    // what a lattice point becomes: a wall's (index), an inlet's or outlet's
    // buffer particle (index), a fluid region's particle (region), or nothing
    enum class slot { none, wall, inlet, outlet, fluid };
    struct site { slot what = slot::none; int index = -1, region = -1; };
    auto classify = [&](const Vec3& r)
    {
        bool inWall = false;
        for (std::size_t w = 0; w < walls.size(); ++w)
        {
            const scalar s = walls[w].patch->solid->distance(r);
            if (s < 0)
            {
                inWall = true;
                if (s >= -walls[w].thickness) return site{slot::wall, int(w)};
            }
        }
        if (inWall) return site{};
        // open-boundary buffers: an inlet's own phase; an outlet takes the
        // fluid that fills it
        int inletBuffer = -1, outletBuffer = -1;
        bool pastOutlet = false;    // past an outlet's buffer, across its footprint: left empty
        for (std::size_t o = 0; o < model.openBoundaries.size() && inletBuffer < 0 && outletBuffer < 0
                                && !pastOutlet; ++o)
        {
            const auto& ob = model.openBoundaries[o];
            const scalar sn = ob.fp.s(r);
            if (!ob.fp.inside(r)) continue;
            if (ob.isInlet()) { if (sn < 0 && sn >= -ob.depth) inletBuffer = int(o); }
            else if (sn >= ob.depth) pastOutlet = true;
            else if (sn >= 0) outletBuffer = int(o);
        }
        if (pastOutlet) return site{};
        if (inletBuffer >= 0) return site{slot::inlet, inletBuffer};
        for (std::size_t reg = 0; reg < fluids.size(); ++reg)
            if (fluids[reg].geom->inside(r))
                return outletBuffer >= 0 ? site{slot::outlet, outletBuffer, int(reg)} : site{slot::fluid, -1, int(reg)};
        return site{};
    };
    auto point = [&](long i, long j, long k)
    {
        return Vec3(origin.x + (i + 0.5)*dx, origin.y + (j + 0.5)*dx, dim == 3 ? origin.z + (k + 0.5)*dx : 0.0);
    };

    // refuse a fill that does not fit in memory, before allocating it: the
    // particle count from the domain's lattice (a sample of it when that does not
    // fit), at the fields' bytes per particle twice (the .vtp writer copies them)
    P.resize(0);
    const double bytesPerParticle = 2.0*P.bytesPerParticle();
    std::string memorySource;
    const double available = availableMemory(memorySource);
    double estimate = lattice;
    if (estimate*bytesPerParticle > memoryMargin*available)
    {
        const long stride = std::max(1L, long(std::ceil(std::pow(lattice/sampleSize, 1.0/dim))));
        double hit = 0, tried = 0;
        long first[3], step[3];
        for (int d = 0; d < 3; ++d) { first[d] = d < dim ? lo[d] + stride/2 : lo[d]; step[d] = d < dim ? stride : 1; }
        for (long k = first[2]; k <= hi[2]; k += step[2])
            for (long j = first[1]; j <= hi[1]; j += step[1])
                for (long i = first[0]; i <= hi[0]; i += step[0])
                {
                    ++tried;
                    hit += classify(point(i, j, k)).what != slot::none;
                }
        estimate = tried > 0 ? lattice*hit/tried : lattice;
        if (estimate*bytesPerParticle > memoryMargin*available)
            fatalIOError(msg() << std::setprecision(3) << "dx " << dx << " gives about " << estimate
                         << " particles (" << lattice << " lattice points in the domain, " << 100*hit/tried
                         << " % of a sample of them filled), which need about " << estimate*bytesPerParticle/1e9
                         << " GB to set up (" << bytesPerParticle << " bytes per particle) and more to run (see "
                         "sphFoam's Memory line); " << available/1e9 << " GB are available (" << memorySource
                         << "). Give a larger dx, or a smaller domain, or set up and run on a machine with more "
                         "memory (sphFoam -parallel on more ranks shares the particles)",
                         setup.location("dx"), setup.scopedKey("dx"));
    }

    try
    {
        P.reserve(std::size_t(std::min(estimate, lattice)));
        label nextId = 0;
        auto add = [&](const Vec3& r, particleKind kind, int phase, int patch, const Vec3& U, scalar rho, scalar p)
        {
            const std::size_t i = P.size();
            P.resize(i + 1);
            P.id[i] = nextId++;
            P.kind[i] = std::int32_t(kind);
            P.phase[i] = phase;
            P.patch[i] = patch;
            P.x[i] = r.x; P.y[i] = r.y; P.z[i] = r.z;
            P.ux[i] = U.x; P.uy[i] = U.y; P.uz[i] = U.z;
            P.rho[i] = rho; P.p[i] = p;
            P.m[i] = rho*cellVolume;
            P.V[i] = cellVolume;
        };

        const int patchOffset = int(model.walls.size());
        const double rows = double(hi[2] - lo[2] + 1)*double(hi[1] - lo[1] + 1);
        auto lastReport = std::chrono::steady_clock::now();
        for (long k = lo[2]; k <= hi[2]; ++k)
            for (long j = lo[1]; j <= hi[1]; ++j)
            {
                // the row's y apart from its product (in another block): with
                // -march=native an a*b + c in one block becomes an fma, which would
                // move some lattice points by an ulp from what earlier versions placed
                const scalar yOff = (j + 0.5)*dx;
                // a long fill says how far it is
                const auto now = std::chrono::steady_clock::now();
                if (now - lastReport > std::chrono::duration<double>(progressSeconds()))
                {
                    lastReport = now;
                    os << "    filling: " << std::fixed << std::setprecision(1)
                       << 100*(double(k - lo[2])*double(hi[1] - lo[1] + 1) + double(j - lo[1]))/rows
                       << std::defaultfloat << std::setprecision(6) << " % of the lattice, " << P.size()
                       << " particles" << std::endl;
                }
                const scalar y = origin.y + yOff;
                for (long i = lo[0]; i <= hi[0]; ++i)
                {
                    const Vec3 r(origin.x + (i + 0.5)*dx, y, dim == 3 ? origin.z + (k + 0.5)*dx : 0.0);
                    const site s = classify(r);
                    if (s.what == slot::none) continue;
                    if (s.what == slot::wall)
                    {
                        const auto& eos = model.phases[0].eos;
                        add(r, particleKind::wall, 0, s.index, Vec3(), eos.rho0, eos.pBack);
                        ++countWall[s.index];
                        continue;
                    }
                    if (s.what == slot::inlet)
                    {
                        const auto& ob = model.openBoundaries[s.index];
                        const taitEoS& eos = model.phases[ob.phase].eos;
                        const scalar p = ob.pressurePrescribed ? ob.pressure.value(0) : eos.pBack;
                        add(r, particleKind::inletBuffer, ob.phase, patchOffset + s.index,
                            ob.profile->velocity(r, 0, ob.ramp.value(0)), eos.rho(p), p);
                        ++countOpen[s.index];
                        continue;
                    }
                    const fluidRegion& reg = fluids[s.region];
                    const taitEoS& eos = model.phases[reg.phase].eos;
                    scalar p = eos.pBack;
                    if (reg.hydrostatic && gmag > 0)
                    {
                        const scalar height = -dot(g, r)/gmag;
                        p += eos.rho0*gmag*std::max(reg.surfaceLevel - height, 0.0);
                    }
                    const scalar rho = eos.rho(p);
                    ++countRegion[s.region];
                    if (s.what == slot::outlet)
                    {
                        add(r, particleKind::outletBuffer, reg.phase, patchOffset + s.index, reg.U, rho, p);
                        ++countOpen[s.index];
                        continue;
                    }
                    add(r, particleKind::fluid, reg.phase, -1, reg.U, rho, p);
                    ++countPhase[reg.phase];
                    massPhase[reg.phase] += rho*cellVolume;
                }
            }
    }
    catch (const std::bad_alloc&)
    {
        const std::size_t n = P.size();
        P = particleFields();
        fatalIOError(msg() << std::setprecision(3) << "out of memory after " << n << " particles (about "
                     << estimate << " expected, " << bytesPerParticle << " bytes per particle; " << available/1e9
                     << " GB seemed available: " << memorySource << "): give a larger dx, or a smaller domain, or "
                     "raise the memory limit (ulimit -v, the job's memory)", setup.location("dx"), setup.scopedKey("dx"));
    }
    P.nOwned = P.size();

    os << "Lattice: dx " << dx << ", origin (" << origin.x << " " << origin.y << " " << origin.z << ")\n";
    for (std::size_t ph = 0; ph < model.phases.size(); ++ph)
        os << "    phase " << std::left << std::setw(12) << model.phases[ph].name << std::right
           << std::setw(10) << countPhase[int(ph)] << " particles, mass " << massPhase[int(ph)] << "\n";
    for (std::size_t w = 0; w < walls.size(); ++w)
        os << "    wall  " << std::left << std::setw(12) << walls[w].patch->name << std::right
           << std::setw(10) << countWall[int(w)] << " particles\n";
    for (std::size_t o = 0; o < model.openBoundaries.size(); ++o)
    {
        const auto& ob = model.openBoundaries[o];
        os << "    " << (ob.isInlet() ? "inlet " : "outlet") << " " << std::left << std::setw(11) << ob.name
           << std::right << std::setw(10) << countOpen[int(o)] << " buffer particles (" << ob.layers
           << " layers), footprint " << ob.fp.shapeName() << " area " << ob.fp.area();
        if (ob.isInlet())
        {
            const scalar rho0 = model.phases[ob.phase].eos.rho0;
            os << ", phase " << model.phases[ob.phase].name << ", prescribed mass flow " << rho0*ob.profile->mean()*ob.fp.area()
               << (dim == 2 ? " per unit depth" : "") << " (x ramp)";
        }
        os << "\n";
        if (countOpen[int(o)] == 0)
            fatalError("open boundary " + ob.name + " received no buffer particles: its footprint and buffer ("
                       + std::to_string(ob.depth) + " deep, " + (ob.isInlet() ? "upstream" : "downstream")
                       + " of the centre along the normal) contain no lattice point inside the domain; check centre, "
                       "normal and extents in system/sphSetParticlesDict", "sphSetParticles");
    }
    os << "    total " << std::setw(22) << P.size() << " particles\n";
    // a declared fluid region that got no particle is a case error (dx larger
    // than its geometry, the geometry outside the domain or inside a wall)
    const dictionary& fd = setup.subDict("fluids");
    for (std::size_t reg = 0; reg < fluids.size(); ++reg)
    {
        const label n = countRegion[int(reg)];
        if (n == 0)
            fatalIOError(msg() << "fluid region " << fluids[reg].name << " received no particles: no lattice point (dx "
                         << dx << ", " << lattice << " points in the domain" << (lattice < 1 ? ": dx is larger than "
                         "the domain" : "") << ") lies inside its geometry and outside the walls and the regions "
                         "before it. Give a dx smaller than the region, or correct its geometry",
                         fd.location(fluids[reg].name), fd.scopedKey(fluids[reg].name));
        if (n < fewParticles)
            warning(os, msg() << "fluid region " << fd.scopedKey(fluids[reg].name) << " has only " << n
                    << " particles (dx " << dx << "): it is not resolved; give a smaller dx");
    }
    // a declared wall that got no particle: a leak when no wall got any (the fluid is
    // unbounded); beside other walls it may lie inside an earlier wall's shell, which
    // takes the points first, so there it is a warning
    label nWallParticles = 0;
    for (std::size_t w = 0; w < walls.size(); ++w) nWallParticles += countWall[int(w)];
    for (std::size_t w = 0; w < walls.size(); ++w)
        if (countWall[int(w)] == 0 && nWallParticles > 0)
            warning(os, "wall " + walls[w].patch->name + " received no particles: its shell lies outside the "
                    "domain or inside an earlier wall's");
        else if (countWall[int(w)] == 0)
        {
            const dictionary& wd = setup.subDict("walls");
            fatalIOError("wall " + walls[w].patch->name + " received no particles: no lattice point (dx "
                         + std::to_string(dx) + ") lies in its shell of " + std::to_string(walls[w].thickness)
                         + " inside the domain. Give a dx smaller than the geometry, check that the wall lies "
                         "inside the domain box, or remove the wall", wd.location(walls[w].patch->name),
                         wd.scopedKey(walls[w].patch->name));
        }
    for (std::size_t ph = 0; ph < model.phases.size(); ++ph)
        if (countPhase[int(ph)] == 0)
            warning(os, "phase " + model.phases[ph].name + " received no particles");
}

} // namespace sph
