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
    scalar V = 0, m = 0, speed = 0;

    particleValues() = default;
    particleValues(const projectionMesh& pm, const particleFields& P, std::size_t i)
    {
        const Vec3 x(P.x[i], P.y[i], P.z[i]), u0(P.ux[i], P.uy[i], P.uz[i]);
        u = pm.velocityToMesh(x, u0);
        m = P.m[i];
        V = m/P.rho[i];         // Eq. 6: a particle's volume is its mass over its density
        speed = mag(u0);
    }
};

//- The exact sums of one set (plain or weighted) of quantities; those not asked
//  for have no slots (and cost nothing)
struct exactSet
{
    bool volume, count, momentum;
    exactSums V, n, M, MU;      // MU: three slots per cell (x, y, z)

    exactSet(const projectionRequest& r, bool weighted, std::size_t nS, scalar bV, scalar bN, scalar bM, scalar bMU)
        : volume(r.alpha), count(r.alpha && (weighted || r.means)), momentum(r.U),
          V(volume ? nS : 0, bV), n(count ? nS : 0, bN), M(momentum ? nS : 0, bM), MU(momentum ? 3*nS : 0, bMU) {}
    exactSet(bool v, bool c, bool m, exactSums&& V_, exactSums&& n_, exactSums&& M_, exactSums&& MU_)
        : volume(v), count(c), momentum(m), V(std::move(V_)), n(std::move(n_)), M(std::move(M_)), MU(std::move(MU_)) {}

    //- Contribution f of particle t to slot s, scaled by w (1, or |u| for Eq. 22)
    void add(std::size_t s, scalar f, const particleValues& t, scalar w)
    {
        const scalar fw = f*w;
        if (volume) V.add(s, fw*t.V);
        if (count) n.add(s, fw);
        if (momentum)
        {
            M.add(s, fw*t.m);
            MU.add(3*s, fw*t.m*t.u.x);
            MU.add(3*s + 1, fw*t.m*t.u.y);
            MU.add(3*s + 2, fw*t.m*t.u.z);
        }
    }

    void reduce() { V.reduce(); n.reduce(); M.reduce(); MU.reduce(); }

    //- A thread's zero copy, and its sums added back (integers: any order gives the same)
    exactSet emptyCopy() const { return exactSet(volume, count, momentum, V.emptyCopy(), n.emptyCopy(),
                                                 M.emptyCopy(), MU.emptyCopy()); }
    void add(const exactSet& o) { V.add(o.V); n.add(o.n); M.add(o.M); MU.add(o.MU); }

    void values(std::vector<scalar>& v, std::vector<scalar>& nn, std::vector<scalar>& m, std::vector<Vec3>& mu) const
    {
        v.resize(V.size()); nn.resize(n.size()); m.resize(M.size()); mu.resize(M.size());
        for (std::size_t s = 0; s < V.size(); ++s) v[s] = V.value(s);
        for (std::size_t s = 0; s < n.size(); ++s) nn[s] = n.value(s);
        for (std::size_t s = 0; s < M.size(); ++s)
        {
            m[s] = M.value(s);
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
    exactSet plain(const projectionRequest& r, std::size_t nS, scalar fMax) const
    {
        return exactSet(r, false, nS, fMax*V, fMax, fMax*m, fMax*mu);
    }
    exactSet weighted(const projectionRequest& r, std::size_t nS, scalar fMax) const
    {
        const scalar w = fMax*speed;
        return exactSet(r, true, nS, w*V, w, w*m, w*mu);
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
    auto addRange = [&](exactSet& p, exactSet* w, std::size_t i0, std::size_t i1)
    {
        long long outside = 0;
        for (std::size_t i = i0; i < i1; ++i)
        {
            if (cell[i] < 0) { ++outside; continue; }
            const std::size_t s = std::size_t(T[i].slot)*nC + std::size_t(cell[i]);
            const particleValues v(pm, P, T[i].i);
            p.add(s, 1, v, 1);
            if (w) w->add(s, 1, v, v.speed);
        }
        return outside;
    };
    const int nThreads = omp_get_max_threads();
    if (nThreads == 1) { nOutside += addRange(plain, weighted, 0, T.size()); return; }
    // each thread into its own copy of the sums (a cell's particles are anywhere
    // in the list), added together at the end
    long long outside = 0;
    #pragma omp parallel num_threads(nThreads) reduction(+:outside)
    {
        exactSet p = plain.emptyCopy();
        std::unique_ptr<exactSet> w;
        if (weighted) w = std::make_unique<exactSet>(weighted->emptyCopy());
        const std::size_t t = std::size_t(omp_get_thread_num()), nt = std::size_t(omp_get_num_threads());
        outside += addRange(p, w.get(), T.size()*t/nt, T.size()*(t + 1)/nt);
        #pragma omp critical(projectionDeposit)
        {
            plain.add(p);
            if (w) weighted->add(*w);
        }
    }
    nOutside += outside;
}

//- A particle's values as the kernel gather adds them, stored in bin order
struct binnedParticle
{
    particleValues v;
    std::int32_t slot;
};

//- The particles binned on a grid of spacing >= half the kernel's support (fewer
//  candidates per cell centre than bins of the support), copied in bin order so
//  that a cell's neighbours are contiguous in memory (positions apart: the
//  distance test reads only them)
struct particleBins
{
    Vec3 lo;
    scalar inv = 1;
    std::int64_t n[3] = {1, 1, 1};
    std::vector<std::int64_t> start;
    std::vector<Vec3> x;
    std::vector<binnedParticle> sorted;

    particleBins(const projectionMesh& pm, const particleFields& P, const std::vector<particleTerm>& T, scalar R,
                 int dim)
    {
        Vec3 hi(-1e300, -1e300, -1e300);
        lo = Vec3(1e300, 1e300, 1e300);
        for (const auto& t : T)
            for (int d = 0; d < dim; ++d) { lo[d] = std::min(lo[d], t.x[d]); hi[d] = std::max(hi[d], t.x[d]); }
        scalar b = 0.5*R;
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
        std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
        x.resize(T.size());
        sorted.resize(T.size(), binnedParticle{particleValues(), 0});
        for (std::size_t i = 0; i < T.size(); ++i)
        {
            const std::size_t j = std::size_t(fill[std::size_t(bin[i])]++);
            x[j] = T[i].x;
            sorted[j] = {particleValues(pm, P, T[i].i), T[i].slot};
        }
    }
};

//- Kernel: at each cell centre, sum_p W(x_c - x_p, h) over the particles within
//  the support; one thread per cell, so a slot is only ever added by one thread
template<class K, int D>
void kernelSums(const projectionMesh& pm, const sphModel& model, const particleFields& P,
                const std::vector<particleTerm>& T, exactSet& plain, exactSet* weighted)
{
    const boundKernel<K, D> W(model.h);
    const particleBins bins(pm, P, T, W.R, D);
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
        const scalar b = 1/bins.inv;
        // the gap between xc and bin k's interval in direction d (0 inside)
        auto gap = [&](int d, std::int64_t k)
        {
            const scalar a = bins.lo[d] + scalar(k)*b;
            return std::max({a - xc[d], xc[d] - (a + b), scalar(0)});
        };
        for (std::int64_t kz = k0[2]; kz <= k1[2]; ++kz)
            for (std::int64_t ky = k0[1]; ky <= k1[1]; ++ky)
            {
                // a row of bins is contiguous in the sorted particles; only the part
                // of it within the support's sphere (circle) is visited
                const scalar gy = gap(1, ky), gz = D == 3 ? gap(2, kz) : 0;
                const scalar rem = W.R2 - gy*gy - gz*gz;
                if (rem < 0) continue;
                const scalar xr = std::sqrt(rem);
                const std::int64_t a0 = std::max(k0[0], std::int64_t(std::floor((xc.x - xr - bins.lo.x)*bins.inv)));
                const std::int64_t a1 = std::min(k1[0], std::int64_t(std::floor((xc.x + xr - bins.lo.x)*bins.inv)));
                if (a0 > a1) continue;
                const std::size_t row = std::size_t((kz*bins.n[1] + ky)*bins.n[0]);
                for (std::int64_t j = bins.start[row + std::size_t(a0)]; j < bins.start[row + std::size_t(a1) + 1]; ++j)
                {
                    const Vec3& xp = bins.x[std::size_t(j)];
                    scalar r2 = 0;
                    for (int d = 0; d < D; ++d) r2 += (xc[d] - xp[d])*(xc[d] - xp[d]);
                    if (r2 >= W.R2) continue;
                    const binnedParticle& t = bins.sorted[std::size_t(j)];
                    const scalar f = W.W(std::sqrt(r2));
                    const std::size_t s = std::size_t(t.slot)*std::size_t(nC) + std::size_t(c);
                    plain.add(s, f, t.v, 1);
                    if (weighted) weighted->add(s, f, t.v, t.v.speed);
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

bool projectionMesh::oneCellThick() const
{
    const scalar tol = 1e-9*std::max(thickness_, 1e-300);
    for (const Vec3& p : mesh_.points())
        if (std::abs(p.z - lo_.z) > tol && std::abs(p.z - hi_.z) > tol) return false;
    return true;
}

projectionSums projectParticles(const projectionMesh& pm, const sphModel& model, const particleFields& P,
                                const std::vector<int>& phaseSlot, int nSlotPhases, projectionMethod method,
                                const projectionRequest& request)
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
    exactSet plain = b.plain(request, nS, fMax);
    std::unique_ptr<exactSet> w;
    if (request.means) w = std::make_unique<exactSet>(b.weighted(request, nS, fMax));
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
