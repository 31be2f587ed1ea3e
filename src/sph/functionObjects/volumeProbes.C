#include "volumeProbes.H"
#include "error.H"

#include <cmath>
#include <limits>

namespace sph
{

namespace
{

//- Sum groups: volume, mass, momentum (3 slots), volume x pressure; slots per
//  (region, phase) as phaseTotals reads them
enum group { gV = 0, gM = 1, gMu = 2, gVp = 3 };

//- Volume of {x in [0, L] : n.x <= c} (n_i >= 0), dim dimensions: the
//  inclusion-exclusion sum over the box's corners v of (-1)^|v| max(0, c - n.v)^m
//  / (m! prod n_i) over the m directions with n_i > 0, times the other lengths
scalar boxBelowPlane(const Vec3& L, Vec3 n, scalar c, int dim)
{
    scalar other = 1, prodN = 1, fact = 1;
    std::vector<scalar> steps;              // n_i L_i of the directions the plane cuts
    for (int i = 0; i < dim; ++i)
    {
        // a direction the plane is (nearly) parallel to: its extent multiplies
        if (std::abs(n[i]) < 1e-9) { other *= L[i]; continue; }
        steps.push_back(n[i]*L[i]);
        prodN *= n[i];
        fact *= scalar(steps.size());
    }
    const int m = int(steps.size());
    if (m == 0) return c >= 0 ? other : 0;
    scalar sum = 0;
    for (unsigned v = 0; v < (1u << m); ++v)
    {
        scalar corner = 0;
        int bits = 0;
        for (int i = 0; i < m; ++i) if (v & (1u << i)) { corner += steps[i]; ++bits; }
        const scalar t = std::max(c - corner, scalar(0));
        sum += (bits % 2 ? -1 : 1)*std::pow(t, m);
    }
    return other*sum/(fact*prodN);
}

} // namespace

scalar volumeProbes::slabVolume(const Vec3& lo, const Vec3& hi, const Vec3& point, const Vec3& n,
                                scalar thickness, int dim)
{
    // in the box's frame, every n_i made >= 0 by mirroring the axis
    Vec3 L, m;
    scalar c = dot(point - lo, n);
    for (int i = 0; i < dim; ++i)
    {
        L[i] = hi[i] - lo[i];
        m[i] = std::abs(n[i]);
        if (n[i] < 0) c += m[i]*L[i];
    }
    for (int i = dim; i < 3; ++i) c -= n[i]*(point[i] - lo[i]);
    return boxBelowPlane(L, m, c + thickness/2, dim) - boxBelowPlane(L, m, c - thickness/2, dim);
}

bool volumeProbes::region::inside(const Vec3& x) const
{
    for (int i = 0; i < 3; ++i) if (x[i] < lo[i] || x[i] > hi[i]) return false;
    if (shape) return shape->inside(x);
    return std::abs(dot(x - point, normal)) < halfThickness;
}

//- type volumeProbes; in controlDict's functions
const functionObjectTable::add<volumeProbes> addVolumeProbes("volumeProbes");

volumeProbes::volumeProbes(const word& name, const dictionary& d)
    : fieldSampler(name, d)
{
    d.checkKeys({"type", "fields", "regions", "writeControl", "writeInterval", "enabled"});
    d.lookupEntry("fields");
    if (d.subDict("regions").toc().empty())
        fatalIOError("regions is empty: give at least one, e.g. regions { a { type box; min (...); max (...); } }",
                     d.location("regions"), d.scopedKey("regions"));
}

void volumeProbes::readRegion(const word& name, const dictionary& r, const runState& s)
{
    const int dim = s.model.dim;
    const domainBox& box = s.model.domain;
    region g;
    g.name = name;
    g.type = r.getWord("type", {"box", "cylinder", "annulus", "slice"});
    auto outside = [&](const std::string& why, const word& key)
    {
        fatalIOError(msg() << "Region " << g.name << " (" << g.type << ") " << why << " the domain box "
                     << foamVector(box.min) << " " << foamVector(box.max) << " of system/sphSetParticlesDict",
                     r.location(key), r.scopedKey(key));
    };
    if (g.type == "slice")
    {
        r.checkKeys({"type", "point", "normal", "thickness"});
        g.point = r.get<Vec3>("point");
        g.normal = r.get<Vec3>("normal");
        if (dim == 2) { g.point.z = 0; g.normal.z = 0; }
        if (!(mag(g.normal) > 0))
            fatalIOError("normal must be a non-zero vector" + std::string(dim == 2 ? " in the xy-plane (2D)" : ""),
                         r.location("normal"), r.scopedKey("normal"));
        g.normal = g.normal/mag(g.normal);
        const scalar t = r.get<scalar>("thickness");
        if (!(t > 0)) fatalIOError("thickness must be positive", r.location("thickness"), r.scopedKey("thickness"));
        g.halfThickness = t/2;
        g.volume = slabVolume(box.min, box.max, g.point, g.normal, t, dim);
        if (!(g.volume > 0)) outside("lies outside", "point");
    }
    else
    {
        g.shape = geometry::New(r, dim);    // fatal on sizes <= 0, with the entry
        if (g.type == "box")
        {
            const Vec3 lo = r.get<Vec3>("min"), hi = r.get<Vec3>("max");
            g.volume = 1;
            for (int i = 0; i < dim; ++i)
            {
                g.lo[i] = std::max(lo[i], box.min[i]);
                g.hi[i] = std::min(hi[i], box.max[i]);
                g.volume *= std::max(g.hi[i] - g.lo[i], scalar(0));
            }
            if (!(g.volume > 0)) outside("lies outside", "min");
        }
        else
        {
            const Vec3 a = r.get<Vec3>("point1"), b = r.get<Vec3>("point2");
            const scalar ro = r.get<scalar>(g.type == "annulus" ? "outerRadius" : "radius");
            const scalar ri = g.type == "annulus" ? r.get<scalar>("innerRadius") : 0;
            g.volume = kernels::pi*(ro*ro - ri*ri)*mag(b - a);
            // the end discs reach ro sqrt(1 - axis_i^2) from the axis in direction i
            const Vec3 axis = (b - a)/mag(b - a);
            for (int i = 0; i < 3; ++i)
            {
                const scalar e = ro*std::sqrt(std::max(1 - axis[i]*axis[i], scalar(0)));
                const scalar tol = 1e-12*std::max(box.max[i] - box.min[i], scalar(1));
                g.lo[i] = std::min(a[i], b[i]) - e;
                g.hi[i] = std::max(a[i], b[i]) + e;
                if (g.lo[i] < box.min[i] - tol || g.hi[i] > box.max[i] + tol) outside("reaches out of", "point1");
            }
        }
    }
    regions_.push_back(std::move(g));
}

void volumeProbes::check(const runState& s)
{
    fields_ = readProbeFields(dict_, s.model);
    regions_.clear();
    const dictionary& regs = dict_.subDict("regions");
    for (const word& k : regs.toc()) readRegion(k, regs.subDict(k), s);
}

std::vector<std::vector<Vec3>> volumeProbes::sample(const runState& s) const
{
    const particleFields& P = s.P;
    const int dim = s.model.dim;
    double maxV = 0, maxM = 0, maxMu = 0, maxVp = 0;
    #pragma omp parallel for reduction(max: maxV, maxM, maxMu, maxVp)
    for (std::size_t i = 0; i < P.nOwned; ++i)
    {
        if (P.kind[i] != sampledKind) continue;
        const scalar V = P.m[i]/P.rho[i];
        maxV = std::max(maxV, std::abs(V));
        maxM = std::max(maxM, std::abs(P.m[i]));
        maxMu = std::max({maxMu, std::abs(P.m[i]*P.ux[i]), std::abs(P.m[i]*P.uy[i]), std::abs(P.m[i]*P.uz[i])});
        maxVp = std::max(maxVp, std::abs(V*P.p[i]));
    }
    const std::size_t nP = s.model.phases.size(), n = regions_.size();
    groupedSums sums(3*n*nP, {maxV, maxM, maxMu, maxVp});
    sums.addOver(P.nOwned, [&](std::size_t i, groupedSums& mine)
    {
        if (P.kind[i] != sampledKind) return;
        const Vec3 x(P.x[i], P.y[i], dim == 3 ? P.z[i] : 0);
        const scalar V = P.m[i]/P.rho[i], m = P.m[i];
        for (std::size_t k = 0; k < n; ++k)
        {
            if (!regions_[k].inside(x)) continue;
            const std::size_t slot = k*nP + std::size_t(P.phase[i]);
            mine[gV].add(slot, V);
            mine[gM].add(slot, m);
            mine[gMu].add(3*slot, m*P.ux[i]);
            mine[gMu].add(3*slot + 1, m*P.uy[i]);
            mine[gMu].add(3*slot + 2, m*P.uz[i]);
            mine[gVp].add(slot, V*P.p[i]);
        }
    });

    const phaseTotals T(sums, nP);
    const scalar nan = std::numeric_limits<scalar>::quiet_NaN();
    std::vector<std::vector<Vec3>> out;
    for (const probeField& f : fields_)
    {
        std::vector<Vec3> v(n);
        for (std::size_t k = 0; k < n; ++k)
        {
            const scalar Vown = T(gV, k, f.phase), Mown = T(gM, k, f.phase);
            if (f.what == probeField::kind::alpha) v[k].x = Vown/regions_[k].volume;
            else if (f.what == probeField::kind::p) v[k].x = Vown > 0 ? T(gVp, k, f.phase)/Vown : nan;
            else
                for (int c = 0; c < 3; ++c) v[k][c] = Mown > 0 ? T(gMu, k, f.phase, c)/Mown : nan;
        }
        out.push_back(std::move(v));
    }
    return out;
}

std::vector<std::string> volumeProbes::columnHeader() const
{
    std::vector<std::string> h;
    for (std::size_t k = 0; k < regions_.size(); ++k)
        h.push_back(msg() << "# Region " << k << " " << regions_[k].name << " " << regions_[k].type
                    << " volume " << regions_[k].volume);
    return h;
}

} // namespace sph
