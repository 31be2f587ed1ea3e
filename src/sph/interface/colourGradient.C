// sph4foam: the colour-gradient pass (colourGradient.H).
#include "colourGradient.H"
#include "interfaceDistance.H"
#include "pairLoop.H"
#include "passInstances.H"

namespace sph
{

template<int D>
void colourGradientPass(const cellList& cells, const particleFields& P, const sphModel& model, interfaceFields& f)
{
    const std::size_t nAll = P.size();
    for (auto* v : {&f.gcx, &f.gcy, &f.gcz, &f.nx, &f.ny, &f.nz, &f.kappa, &f.sigma}) v->assign(nAll, 0);
    const scalar band = 3*model.h;
    f.dist.assign(nAll, band);
    const scalar threshold = model.surfaceTension.threshold/model.h;
    const auto& sig = model.surfaceTension.sigma;
    const bool st = model.surfaceTension.on;
    struct sums { scalar gx = 0, gy = 0, gz = 0, sw = 0, sws = 0; interfaceDistance d; };
    forEachPair<D>(cells, P, loopOptions{owners::notWall, listSegment::fluidNeighbours, true, 0},
        [&](std::size_t) { return sums(); },
        [&](sums& s, std::size_t a, const neighbour& nb, auto)
        {
            const std::uint32_t b = nb.b;
            const int pa = P.phase[a], pb = P.phase[b];
            const scalar Va = P.V[a], rhoa = P.rhop[a];
            const scalar dx = nb.dx, dy = nb.dy, dz = nb.dz;
            const scalar ct = pb == pa ? scalar(1) : P.rhop[b]/(rhoa + P.rhop[b]);
            const scalar w = (Va*Va + P.V[b]*P.V[b])*ct*nb.value;
            s.gx += w*dx; s.gy += w*dy; s.gz += w*dz;
            if (pb == pa) return;
            s.d.add(dx*dx + dy*dy + dz*dz);
            if (st) { s.sw += std::abs(w); s.sws += std::abs(w)*sig[pa][pb]; }
        },
        [&](std::size_t a, const sums& s)
        {
            const scalar Va = P.V[a];
            f.dist[a] = s.d.value(model.dx, band, f.dist[a]);
            // that is the gradient of a's own colour; the convention here is the
            // gradient of the other phase's, pointing away from a's phase
            scalar gx = s.gx, gy = s.gy, gz = s.gz;
            gx /= -Va; gy /= -Va; gz /= -Va;
            f.gcx[a] = gx; f.gcy[a] = gy; f.gcz[a] = gz;
            f.sigma[a] = s.sw > 0 ? s.sws/s.sw : 0;
            const scalar g = std::sqrt(gx*gx + gy*gy + gz*gz);
            if (st && g > threshold) { f.nx[a] = gx/g; f.ny[a] = gy/g; f.nz[a] = gz/g; }
        });
}

#define SPH_INSTANCE(D) \
    template void colourGradientPass<D>(const cellList&, const particleFields&, const sphModel&, interfaceFields&);
SPH_PASS_DIMS(SPH_INSTANCE)
#undef SPH_INSTANCE

} // namespace sph
