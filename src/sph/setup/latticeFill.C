#include "latticeFill.H"

#include <cmath>
#include <iomanip>
#include <map>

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

} // namespace

void fillLattice(const fs::path& caseDir, const sphModel& model, particleFields& P, std::ostream& os)
{
    const dictionary setup = dictionary::read(caseDir / "system" / "sphSetParticlesDict");
    setup.checkKeys({"dimension", "dx", "origin", "domain", "walls", "fluids", "openBoundaries"});
    const int dim = model.dim;
    const scalar dx = model.dx;
    const Vec3 origin = setup.getOrDefault<Vec3>("origin", Vec3());

    // walls: thickness from 'layers'
    std::vector<wallRegion> walls;
    const scalar supportLayers = std::ceil(model.R/dx - 1e-9);
    // derived from dx and hByDx, so a bad value names them, not a 'layers' the case lacks
    if (!(supportLayers >= 1 && supportLayers < 1e6))
        fatalIOError(msg() << "the kernel support R = " << model.R << " is " << model.R/dx
                     << " dx (dx " << dx << "): no usable wall thickness; check dx here and hByDx in"
                     " system/sphSchemes", setup.location("dx"), setup.scopedKey("dx"));
    const int defaultLayers = int(supportLayers);
    for (const auto& w : model.walls)
    {
        const dictionary& wd = setup.subDict("walls").subDict(w.name);
        const int layers = wd.getOrDefault<int>("layers", defaultLayers);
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
            if (dim == 2) reg.U.z = 0;
            fluids.push_back(std::move(reg));
        }
    }
    if (fluids.empty())
        fatalIOError("no fluid regions: add a 'fluids' dictionary with at least one region",
                     setup.location(), setup.scope());

    // lattice index range covering the domain
    const domainBox& box = model.domain;
    long lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int d = 0; d < dim; ++d)
    {
        lo[d] = long(std::ceil((box.min[d] - origin[d])/dx - 0.5 - 1e-9));
        hi[d] = long(std::floor((box.max[d] - origin[d])/dx - 0.5 + 1e-9));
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
    std::map<int, label> countPhase, countWall, countOpen;
    std::map<int, scalar> massPhase;

    P.resize(0);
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

    for (long k = lo[2]; k <= hi[2]; ++k)
        for (long j = lo[1]; j <= hi[1]; ++j)
            for (long i = lo[0]; i <= hi[0]; ++i)
            {
                const Vec3 r(origin.x + (i + 0.5)*dx, origin.y + (j + 0.5)*dx,
                             dim == 3 ? origin.z + (k + 0.5)*dx : 0.0);
                bool inWall = false;
                bool placed = false;
                for (std::size_t w = 0; w < walls.size() && !placed; ++w)
                {
                    const scalar s = walls[w].patch->solid->distance(r);
                    if (s < 0)
                    {
                        inWall = true;
                        if (s >= -walls[w].thickness)
                        {
                            const auto& eos = model.phases[0].eos;
                            add(r, particleKind::wall, 0, int(w), Vec3(), eos.rho0, eos.pBack);
                            ++countWall[int(w)];
                            placed = true;
                        }
                    }
                }
                if (inWall) continue;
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
                if (pastOutlet) continue;
                const int patchOffset = int(model.walls.size());
                if (inletBuffer >= 0)
                {
                    const auto& ob = model.openBoundaries[inletBuffer];
                    const taitEoS& eos = model.phases[ob.phase].eos;
                    const scalar p = ob.pressurePrescribed ? ob.pressure.value(0) : eos.pBack;
                    add(r, particleKind::inletBuffer, ob.phase, patchOffset + inletBuffer,
                        ob.profile->velocity(r, 0, ob.ramp.value(0)), eos.rho(p), p);
                    ++countOpen[inletBuffer];
                    continue;
                }
                for (const auto& reg : fluids)
                {
                    if (!reg.geom->inside(r)) continue;
                    const taitEoS& eos = model.phases[reg.phase].eos;
                    scalar p = eos.pBack;
                    if (reg.hydrostatic && gmag > 0)
                    {
                        const scalar height = -dot(g, r)/gmag;
                        p += eos.rho0*gmag*std::max(reg.surfaceLevel - height, 0.0);
                    }
                    const scalar rho = eos.rho(p);
                    if (outletBuffer >= 0)
                    {
                        add(r, particleKind::outletBuffer, reg.phase, patchOffset + outletBuffer, reg.U, rho, p);
                        ++countOpen[outletBuffer];
                        break;
                    }
                    add(r, particleKind::fluid, reg.phase, -1, reg.U, rho, p);
                    ++countPhase[reg.phase];
                    massPhase[reg.phase] += rho*cellVolume;
                    break;
                }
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
    for (std::size_t ph = 0; ph < model.phases.size(); ++ph)
        if (countPhase[int(ph)] == 0)
            warning(os, "phase " + model.phases[ph].name + " received no particles");
}

} // namespace sph
