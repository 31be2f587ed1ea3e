// sph4foam: the normal smoothing pass (normalSmoothing.H).
#include "normalSmoothing.H"
#include "pairLoop.H"
#include "passInstances.H"

namespace sph
{

template<class K, int D>
void normalSmoothingPass(const cellList& cells, const particleFields& P, const boundKernel<K, D>& kern,
                         int nPasses, interfaceFields& f, haloTracker& halo)
{
    const std::size_t nAll = P.size(), n = P.nOwned;
    auto& [sx, sy, sz, ox, oy, oz] = f.smooth;
    sx.assign(f.gcx.begin(), f.gcx.end()); sy.assign(f.gcy.begin(), f.gcy.end()); sz.assign(f.gcz.begin(), f.gcz.end());
    for (auto* v : {&ox, &oy, &oz}) v->resize(nAll);
    halo.after(normalSmoothingDecl);
    struct sums { scalar x, y, z; };
    const scalar W0 = kern.W0();
    for (int pass = 0; pass < nPasses; ++pass)
    {
        halo.before(normalSmoothingDecl);
        std::fill(ox.begin(), ox.end(), 0);
        std::fill(oy.begin(), oy.end(), 0);
        std::fill(oz.begin(), oz.end(), 0);
        forEachPair<D>(cells, P, loopOptions{owners::notWall, listSegment::fluidNeighbours, false, 256},
            arrayPositions(P), [&](std::size_t a) { return f.hasNormal(a); },
            [&](std::size_t a) { return sums{W0*sx[a], W0*sy[a], W0*sz[a]}; },
            [&](sums& s, std::size_t a, const neighbour& nb, auto)
            {
                const std::uint32_t b = nb.b;
                const scalar dx = nb.dx, dy = nb.dy, dz = nb.dz;
                const scalar w = kern.W(std::sqrt(dx*dx + dy*dy + dz*dz))*(P.phase[b] == P.phase[a] ? 1 : -1);
                s.x += w*sx[b]; s.y += w*sy[b]; s.z += w*sz[b];
            },
            [&](std::size_t a, const sums& s) { ox[a] = s.x; oy[a] = s.y; oz[a] = s.z; });
        sx.swap(ox); sy.swap(oy); sz.swap(oz);
        halo.after(normalSmoothingDecl);
    }
    if (nPasses > 0)
        for (std::size_t a = 0; a < n; ++a)
        {
            if (!f.hasNormal(a)) continue;
            const scalar g = std::sqrt(sx[a]*sx[a] + sy[a]*sy[a] + sz[a]*sz[a]);
            if (g > 0) { f.nx[a] = sx[a]/g; f.ny[a] = sy[a]/g; f.nz[a] = sz[a]/g; }
        }
}

#define SPH_INSTANCE(K, D) \
    template void normalSmoothingPass<K, D>(const cellList&, const particleFields&, const boundKernel<K, D>&, \
                                            int, interfaceFields&, haloTracker&);
SPH_PASS_KERNELS_DIMS(SPH_INSTANCE)
#undef SPH_INSTANCE

} // namespace sph
