#include "meshProjectionSums.H"
#include "error.H"
#include "exactSum.H"
#include "kernels.H"
#include "Pstream.H"

#include <algorithm>
#include <cmath>
#include <omp.h>

namespace sph
{

namespace
{

constexpr scalar twoPi = 2*kernels::pi;

Vec3 cross(const Vec3& a, const Vec3& b)
{
    return {a.y*b.z - a.z*b.y, a.z*b.x - a.x*b.z, a.x*b.y - a.y*b.x};
}

//- A selected particle: where it is in the mesh's frame (32 bytes: 10 million
//  particles take 320 MB; the rest is read from the particle fields when added)
struct particleTerm
{
    Vec3 x;
    std::uint32_t i;            // index in the particle fields
    std::int32_t slot;          // its phase's slot
};

//- What a particle adds to the sums
struct particleValues
{
    Vec3 u;                     // velocity in the mesh's frame
    scalar V, m, speed;

    particleValues(const projectionMesh& pm, const particleFields& P, std::size_t i)
    {
        const Vec3 x(P.x[i], P.y[i], P.z[i]), u0(P.ux[i], P.uy[i], P.uz[i]);
        u = pm.velocityToMesh(x, u0);
        m = P.m[i];
        V = m/P.rho[i];         // Eq. 6: a particle's volume is its mass over its density
        speed = mag(u0);
    }
};

//- The exact sums of one set (plain or weighted) of quantities
struct exactSet
{
    exactSums V, n, M, MU;      // MU: three slots per cell (x, y, z)

    exactSet(std::size_t nS, scalar bV, scalar bN, scalar bM, scalar bMU)
        : V(nS, bV), n(nS, bN), M(nS, bM), MU(3*nS, bMU) {}

    //- Contribution f of particle t to slot s, scaled by w (1, or |u| for Eq. 22)
    void add(std::size_t s, scalar f, const particleValues& t, scalar w)
    {
        const scalar fw = f*w;
        V.add(s, fw*t.V);
        n.add(s, fw);
        M.add(s, fw*t.m);
        MU.add(3*s, fw*t.m*t.u.x);
        MU.add(3*s + 1, fw*t.m*t.u.y);
        MU.add(3*s + 2, fw*t.m*t.u.z);
    }

    void reduce() { V.reduce(); n.reduce(); M.reduce(); MU.reduce(); }

    void values(std::vector<scalar>& v, std::vector<scalar>& nn, std::vector<scalar>& m, std::vector<Vec3>& mu) const
    {
        const std::size_t nS = V.size();
        v.resize(nS); nn.resize(nS); m.resize(nS); mu.resize(nS);
        for (std::size_t s = 0; s < nS; ++s)
        {
            v[s] = V.value(s); nn[s] = n.value(s); m[s] = M.value(s);
            mu[s] = Vec3(MU.value(3*s), MU.value(3*s + 1), MU.value(3*s + 2));
        }
    }
};

//- Bounds of the terms (every rank the same: an exact reduceMax), fMax the largest f
struct termBounds
{
    scalar V = 0, m = 0, mu = 0, speed = 0;

    termBounds(const projectionMesh& pm, const particleFields& P, const std::vector<particleTerm>& T)
    {
        for (const auto& pt : T)
        {
            const particleValues t(pm, P, pt.i);
            V = std::max(V, t.V);
            m = std::max(m, t.m);
            mu = std::max({mu, t.m*std::abs(t.u.x), t.m*std::abs(t.u.y), t.m*std::abs(t.u.z)});
            speed = std::max(speed, t.speed);
        }
        std::vector<double> b{V, m, mu, speed};
        Pstream::reduceMax(b);
        V = b[0]; m = b[1]; mu = b[2]; speed = b[3];
    }
    exactSet plain(std::size_t nS, scalar fMax) const { return exactSet(nS, fMax*V, fMax, fMax*m, fMax*mu); }
    exactSet weighted(std::size_t nS, scalar fMax) const
    {
        const scalar w = fMax*speed;
        return exactSet(nS, w*V, w, w*m, w*mu);
    }
};

std::vector<particleTerm> selectParticles(const projectionMesh& pm, const particleFields& P,
                                          const std::vector<int>& phaseSlot)
{
    std::vector<particleTerm> T;
    for (std::size_t i = 0; i < P.nOwned; ++i)
    {
        if (P.kind[i] != std::int32_t(particleKind::fluid)) continue;
        const int ph = P.phase[i];
        if (ph < 0 || ph >= int(phaseSlot.size()) || phaseSlot[ph] < 0) continue;
        T.push_back({pm.toMesh(Vec3(P.x[i], P.y[i], P.z[i])), std::uint32_t(i), phaseSlot[ph]});
    }
    return T;
}

//- Deposit: each particle into the cell that holds it
void deposit(const projectionMesh& pm, const particleFields& P, const std::vector<particleTerm>& T,
             exactSet& plain, exactSet* weighted, long long& nOutside)
{
    std::vector<Vec3> pts(T.size());
    for (std::size_t i = 0; i < T.size(); ++i) pts[i] = T[i].x;
    const std::vector<label> cell = pm.locator().findCells(pts);
    const std::size_t nC = std::size_t(pm.nCells());
    for (std::size_t i = 0; i < T.size(); ++i)
    {
        if (cell[i] < 0) { ++nOutside; continue; }
        const std::size_t s = std::size_t(T[i].slot)*nC + std::size_t(cell[i]);
        const particleValues v(pm, P, T[i].i);
        plain.add(s, 1, v, 1);
        if (weighted) weighted->add(s, 1, v, v.speed);
    }
}

//- The particles binned on a grid of spacing >= the kernel's support, for the
//  gather over each cell centre's neighbourhood
struct particleBins
{
    Vec3 lo;
    scalar inv = 1;
    std::int64_t n[3] = {1, 1, 1};
    std::vector<std::int64_t> start;
    std::vector<std::uint32_t> order;

    particleBins(const std::vector<particleTerm>& T, scalar R, int dim)
    {
        Vec3 hi(-1e300, -1e300, -1e300);
        lo = Vec3(1e300, 1e300, 1e300);
        for (const auto& t : T)
            for (int d = 0; d < dim; ++d) { lo[d] = std::min(lo[d], t.x[d]); hi[d] = std::max(hi[d], t.x[d]); }
        scalar b = R;
        // no more bins than a few per particle (a sparse spray in a big box)
        for (;;)
        {
            double total = 1;
            for (int d = 0; d < dim; ++d) total *= std::floor((T.empty() ? 0 : hi[d] - lo[d])/b) + 1;
            if (total <= 4.0*double(T.size()) + 64) break;
            b *= 1.5;
        }
        inv = 1/b;
        for (int d = 0; d < dim; ++d) n[d] = T.empty() ? 1 : std::int64_t((hi[d] - lo[d])*inv) + 1;
        const std::size_t nB = std::size_t(n[0]*n[1]*n[2]);
        start.assign(nB + 1, 0);
        std::vector<std::int64_t> bin(T.size());
        for (std::size_t i = 0; i < T.size(); ++i)
        {
            std::int64_t k[3] = {0, 0, 0};
            for (int d = 0; d < dim; ++d) k[d] = std::min(std::int64_t((T[i].x[d] - lo[d])*inv), n[d] - 1);
            bin[i] = (k[2]*n[1] + k[1])*n[0] + k[0];
            ++start[std::size_t(bin[i]) + 1];
        }
        for (std::size_t k = 0; k < nB; ++k) start[k + 1] += start[k];
        order.resize(T.size());
        std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
        for (std::size_t i = 0; i < T.size(); ++i) order[std::size_t(fill[std::size_t(bin[i])]++)] = std::uint32_t(i);
    }
};

//- Kernel: at each cell centre, sum_p W(x_c - x_p, h) over the particles within
//  the support; one thread per cell, so a slot is only ever added by one thread
template<class K, int D>
void kernelSums(const projectionMesh& pm, const sphModel& model, const particleFields& P,
                const std::vector<particleTerm>& T, exactSet& plain, exactSet* weighted)
{
    const boundKernel<K, D> W(model.h);
    const particleBins bins(T, W.R, D);
    const auto& centres = pm.mesh().cellCentres();
    const std::int64_t nC = pm.nCells();
    #pragma omp parallel for schedule(dynamic, 256)
    for (std::int64_t c = 0; c < nC; ++c)
    {
        const Vec3& xc = centres[std::size_t(c)];
        std::int64_t k0[3] = {0, 0, 0}, k1[3] = {0, 0, 0};
        bool empty = T.empty();
        for (int d = 0; d < D; ++d)
        {
            k0[d] = std::max<std::int64_t>(0, std::int64_t(std::floor((xc[d] - W.R - bins.lo[d])*bins.inv)));
            k1[d] = std::min<std::int64_t>(bins.n[d] - 1, std::int64_t(std::floor((xc[d] + W.R - bins.lo[d])*bins.inv)));
            empty = empty || k0[d] > k1[d];
        }
        if (empty) continue;
        for (std::int64_t kz = k0[2]; kz <= k1[2]; ++kz)
            for (std::int64_t ky = k0[1]; ky <= k1[1]; ++ky)
                for (std::int64_t kx = k0[0]; kx <= k1[0]; ++kx)
                {
                    const std::size_t b = std::size_t((kz*bins.n[1] + ky)*bins.n[0] + kx);
                    for (std::int64_t j = bins.start[b]; j < bins.start[b + 1]; ++j)
                    {
                        const particleTerm& t = T[bins.order[std::size_t(j)]];
                        scalar r2 = 0;
                        for (int d = 0; d < D; ++d) r2 += (xc[d] - t.x[d])*(xc[d] - t.x[d]);
                        if (r2 >= W.R2) continue;
                        const scalar f = W.W(std::sqrt(r2));
                        const std::size_t s = std::size_t(t.slot)*std::size_t(nC) + std::size_t(c);
                        const particleValues v(pm, P, t.i);
                        plain.add(s, f, v, 1);
                        if (weighted) weighted->add(s, f, v, v.speed);
                    }
                }
    }
}

} // namespace


projectionMesh::projectionMesh(const foam::polyMesh& mesh, int dim, bool axisymmetric, const Vec3& origin,
                               const Vec3& axis)
    : mesh_(mesh), locator_(std::make_unique<foam::cellLocator>(mesh)), dim_(dim), axisymmetric_(axisymmetric),
      origin_(origin), axis_(axis/std::max(mag(axis), 1e-300))
{
    lo_ = Vec3(1e300, 1e300, 1e300);
    hi_ = Vec3(-1e300, -1e300, -1e300);
    for (const Vec3& p : mesh.points())
        for (int d = 0; d < 3; ++d) { lo_[d] = std::min(lo_[d], p[d]); hi_[d] = std::max(hi_[d], p[d]); }
    thickness_ = hi_.z - lo_.z;
    zMid_ = 0.5*(lo_.z + hi_.z);
    measure_ = mesh.cellVolumes();
    length_.resize(measure_.size());
    const bool planar2D = axisymmetric_ || dim_ == 2;
    for (std::size_t c = 0; c < measure_.size(); ++c)
    {
        // a one-cell-thick mesh: the cell's section is its volume over the thickness
        if (planar2D) measure_[c] /= thickness_;
        length_[c] = planar2D ? std::sqrt(measure_[c]) : std::cbrt(measure_[c]);
        // Pappus: the crown swept by the section about the axis (paper Eq. 21's dV)
        if (axisymmetric_) measure_[c] *= twoPi*mesh.cellCentres()[c].x;
    }
}

Vec3 projectionMesh::toMesh(const Vec3& x) const
{
    if (axisymmetric_)
    {
        const Vec3 d = x - origin_;
        const scalar z = dot(d, axis_);
        return Vec3(mag(d - z*axis_), z, zMid_);
    }
    return dim_ == 2 ? Vec3(x.x, x.y, zMid_) : x;
}

Vec3 projectionMesh::velocityToMesh(const Vec3& x, const Vec3& u) const
{
    if (!axisymmetric_) return u;
    const Vec3 d = x - origin_;
    const Vec3 radial = d - dot(d, axis_)*axis_;
    const scalar r = mag(radial);
    // on the axis itself the radial direction is undefined: all of u_perp is radial
    const Vec3 uPerp = u - dot(u, axis_)*axis_;
    const Vec3 er = r > 0 ? radial/r : (mag(uPerp) > 0 ? uPerp/mag(uPerp) : Vec3());
    return Vec3(dot(u, er), dot(u, axis_), dot(u, cross(axis_, er)));
}

bool projectionMesh::inBox(const Vec3& p) const
{
    for (int d = 0; d < 3; ++d)
        if (p[d] < lo_[d] || p[d] > hi_[d]) return false;
    return true;
}

projectionSums projectParticles(const projectionMesh& pm, const sphModel& model, const particleFields& P,
                                const std::vector<int>& phaseSlot, int nSlotPhases, projectionMethod method,
                                bool weighted)
{
    const std::vector<particleTerm> T = selectParticles(pm, P, phaseSlot);
    const termBounds b(pm, P, T);
    const std::size_t nS = std::size_t(nSlotPhases)*std::size_t(pm.nCells());
    scalar fMax = 1;
    if (method == projectionMethod::kernel)
        fMax = withKernel(model.kernel, [&](auto k)
        {
            using K = decltype(k);
            return model.dim == 2 ? boundKernel<K, 2>(model.h).W0() : boundKernel<K, 3>(model.h).W0();
        });
    exactSet plain = b.plain(nS, fMax);
    std::unique_ptr<exactSet> w;
    if (weighted) w = std::make_unique<exactSet>(b.weighted(nS, fMax));
    projectionSums out;
    if (method == projectionMethod::deposit) deposit(pm, P, T, plain, w.get(), out.nOutside);
    else
    {
        withKernel(model.kernel, [&](auto k)
        {
            using K = decltype(k);
            if (model.dim == 2) kernelSums<K, 2>(pm, model, P, T, plain, w.get());
            else kernelSums<K, 3>(pm, model, P, T, plain, w.get());
        });
        // the kernel reaches a particle outside the mesh from the cells near it:
        // only those outside the mesh's box are counted
        for (const auto& t : T) out.nOutside += !pm.inBox(t.x);
    }
    plain.reduce();
    plain.values(out.V, out.n, out.M, out.MU);
    if (w)
    {
        w->reduce();
        w->values(out.wV, out.wn, out.wM, out.wMU);
    }
    out.nProjected = Pstream::reduceSum((long long)T.size());
    out.nOutside = Pstream::reduceSum(out.nOutside);
    return out;
}

} // namespace sph
