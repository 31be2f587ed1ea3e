#include "probes.H"
#include "error.H"
#include "kernels.H"

#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace sph
{

namespace
{


//- A probe point, or its periodic image (at) across a periodic side of the domain
struct pointImage { std::size_t k; Vec3 at; };

//- The probe points, and their images within R of a periodic side (so that a
//  point near it sees the particles across), binned in cells as wide as the
//  support radius R: a particle visits only the points of the 3^d cells around it
class pointGrid
{
public:
    pointGrid(const std::vector<Vec3>& pts, scalar R, int dim, const domainBox& box)
        : dim_(dim), invR_(1/R)
    {
        std::vector<pointImage> all;
        for (std::size_t k = 0; k < pts.size(); ++k)
        {
            std::vector<Vec3> images{pts[k]};
            for (int i = 0; i < dim; ++i)
            {
                if (!box.periodic[i]) continue;
                const scalar L = box.max[i] - box.min[i];
                for (std::size_t j = 0, n = images.size(); j < n; ++j)
                {
                    Vec3 a = images[j];
                    if (a[i] - box.min[i] < R) { a[i] += L; images.push_back(a); }
                    else if (box.max[i] - a[i] < R) { a[i] -= L; images.push_back(a); }
                }
            }
            for (const Vec3& a : images) all.push_back({k, a});
        }
        lo_ = hi_ = all.front().at;
        for (const auto& p : all)
            for (int i = 0; i < 3; ++i) { lo_[i] = std::min(lo_[i], p.at[i]); hi_[i] = std::max(hi_[i], p.at[i]); }
        lo_ -= Vec3(R, R, R);
        hi_ += Vec3(R, R, R);
        for (const auto& p : all) cells_[key(cellOf(p.at))].push_back(p);
    }

    //- fn(point) for every point (or image) of the cells around x (some beyond the support)
    template<class Fn> void near(const Vec3& x, Fn&& fn) const
    {
        for (int i = 0; i < dim_; ++i) if (x[i] < lo_[i] || x[i] > hi_[i]) return;
        const std::array<long, 3> c = cellOf(x);
        const int dz = dim_ == 3 ? 1 : 0;
        for (int a = -1; a <= 1; ++a)
            for (int b = -1; b <= 1; ++b)
                for (int e = -dz; e <= dz; ++e)
                {
                    const auto it = cells_.find(key({c[0] + a, c[1] + b, c[2] + e}));
                    if (it != cells_.end()) for (const pointImage& p : it->second) fn(p);
                }
    }

private:
    std::array<long, 3> cellOf(const Vec3& x) const
    {
        std::array<long, 3> c{0, 0, 0};
        for (int i = 0; i < dim_; ++i) c[i] = long(std::floor((x[i] - lo_[i])*invR_));
        return c;
    }
    static long long key(const std::array<long, 3>& c)
    {
        // cells of the points' bounding box (+1 layer): small, non-negative after the shift
        return ((long long)(c[0] + 1) << 42) | ((long long)(c[1] + 1) << 21) | (long long)(c[2] + 1);
    }
    int dim_;
    scalar invR_;
    Vec3 lo_, hi_;
    std::unordered_map<long long, std::vector<pointImage>> cells_;
};

//- Sum groups: kernel-weighted volume, volume x velocity (3 slots), volume x pressure;
//  slot (point k, phase j) = k nPhases + j (the mixture: the phases' sums added in
//  phase order, as rank-independent as they are)
enum group { gV = 0, gVu = 1, gVp = 2 };

//- The sums at the points; maxV, maxVu, maxVp: this rank's largest |V|, |V u_i|, |V p|
template<class K, int D>
groupedSums accumulate(const runState& s, const std::vector<Vec3>& pts, scalar maxV, scalar maxVu, scalar maxVp)
{
    const boundKernel<K, D> kern(s.model.h);
    const pointGrid grid(pts, kern.R, D, s.model.domain);
    const particleFields& P = s.P;
    const std::size_t nP = s.model.phases.size();
    // W <= W(0) for every kernel here: the terms' bounds
    const scalar W0 = kern.W0();
    groupedSums sums(3*pts.size()*nP, {W0*maxV, W0*maxVu, W0*maxVp});
    sums.addOver(P.nOwned, [&](std::size_t i, groupedSums& mine)
    {
        if (P.kind[i] != sampledKind) return;
        const Vec3 x(P.x[i], P.y[i], D == 3 ? P.z[i] : 0);
        const scalar V = P.m[i]/P.rho[i];
        grid.near(x, [&](const pointImage& q)
        {
            const scalar r = mag(x - q.at);
            if (r >= kern.R) return;
            const scalar wV = kern.W(r)*V;
            const std::size_t slot = q.k*nP + std::size_t(P.phase[i]);
            mine[gV].add(slot, wV);
            mine[gVu].add(3*slot, wV*P.ux[i]);
            mine[gVu].add(3*slot + 1, wV*P.uy[i]);
            mine[gVu].add(3*slot + 2, wV*P.uz[i]);
            mine[gVp].add(slot, wV*P.p[i]);
        });
    });
    return sums;
}

} // namespace

//- type probes; in controlDict's functions
const functionObjectTable::add<probes> addProbes("probes");

probes::probes(const word& name, const dictionary& d)
    : fieldSampler(name, d)
{
    d.checkKeys({"type", "fields", "probeLocations", "writeControl", "writeInterval", "enabled"});
    points_ = d.get<std::vector<Vec3>>("probeLocations");
    if (points_.empty())
        fatalIOError("probeLocations is empty: give at least one point, e.g. ((0.1 0.05 0))",
                     d.location("probeLocations"), d.scopedKey("probeLocations"));
    d.lookupEntry("fields");
}

void probes::check(const runState& s)
{
    fields_ = readProbeFields(dict_, s.model);
    const domainBox& box = s.model.domain;
    for (std::size_t k = 0; k < points_.size(); ++k)
    {
        if (s.model.dim == 2) points_[k].z = 0;
        for (int i = 0; i < s.model.dim; ++i)
            if (!(points_[k][i] >= box.min[i] && points_[k][i] <= box.max[i]))
                fatalIOError(msg() << "Probe " << k << " " << foamVector(points_[k]) << " is outside the domain box "
                             << foamVector(box.min) << " " << foamVector(box.max)
                             << " of system/sphSetParticlesDict: no particle can be there",
                             dict_.location("probeLocations"), dict_.scopedKey("probeLocations"));
    }
}

std::vector<std::vector<Vec3>> probes::sample(const runState& s) const
{
    const particleFields& P = s.P;
    double maxV = 0, maxVu = 0, maxVp = 0;
    #pragma omp parallel for reduction(max: maxV, maxVu, maxVp)
    for (std::size_t i = 0; i < P.nOwned; ++i)
    {
        if (P.kind[i] != sampledKind) continue;
        const scalar V = P.m[i]/P.rho[i];
        maxV = std::max(maxV, std::abs(V));
        maxVu = std::max({maxVu, std::abs(V*P.ux[i]), std::abs(V*P.uy[i]), std::abs(V*P.uz[i])});
        maxVp = std::max(maxVp, std::abs(V*P.p[i]));
    }
    const std::size_t nP = s.model.phases.size(), n = points_.size();
    const groupedSums sums = withKernel(s.model.kernel, [&](auto k)
    {
        using K = decltype(k);
        if (s.model.dim == 1) return accumulate<K, 1>(s, points_, maxV, maxVu, maxVp);
        if (s.model.dim == 2) return accumulate<K, 2>(s, points_, maxV, maxVu, maxVp);
        return accumulate<K, 3>(s, points_, maxV, maxVu, maxVp);
    });
    const phaseTotals T(sums, nP);

    const scalar nan = std::numeric_limits<scalar>::quiet_NaN();
    std::vector<std::vector<Vec3>> out;
    for (const probeField& f : fields_)
    {
        std::vector<Vec3> v(n);
        for (std::size_t k = 0; k < n; ++k)
        {
            const scalar Vall = T(gV, k, -1), Vown = T(gV, k, f.phase);
            if (f.what == probeField::kind::alpha) v[k].x = Vall > 0 ? Vown/Vall : nan;
            else if (f.what == probeField::kind::p) v[k].x = Vown > 0 ? T(gVp, k, f.phase)/Vown : nan;
            else
                for (int c = 0; c < 3; ++c) v[k][c] = Vown > 0 ? T(gVu, k, f.phase, c)/Vown : nan;
        }
        out.push_back(std::move(v));
    }
    return out;
}

std::vector<std::string> probes::columnHeader() const
{
    std::vector<std::string> h;
    for (std::size_t k = 0; k < points_.size(); ++k) h.push_back("# Probe " + std::to_string(k) + " " + foamVector(points_[k]));
    return h;
}

} // namespace sph
