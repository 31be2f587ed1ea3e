// sph4foam: the wall pass (wallPass.H).
#include "wallPass.H"
#include "pairLoop.H"
#include "passInstances.H"
#include "wallExtrapolation.H"

namespace sph
{

template<int D>
void wallPass(const cellList& cells, particleFields& P, const sphModel& model)
{
    const Vec3 g = model.g;
    const Vec3 zero;
    const taitEoS& eos0 = model.phases[0].eos;
    forEachPair<D>(cells, P, loopOptions{owners::wall, listSegment::allNeighbours, true, 256},
        [&](std::size_t) { return wallSums(); },
        [&](wallSums& sums, std::size_t, const neighbour& nb, auto)
        {
            // wall lists hold fluid neighbours only; (dx, dy, dz) = r_w - r_f
            const std::uint32_t f = nb.b;
            sums.add(nb.value, P.p[f], P.rhop[f], Vec3(nb.dx, nb.dy, nb.dz), Vec3(P.uxp[f], P.uyp[f], P.uzp[f]));
        },
        [&](std::size_t w, const wallSums& sums)
        {
            P.p[w] = sums.pressure(g, zero);
            const Vec3 uw = sums.noSlipVelocity(zero);
            P.uxp[w] = uw.x; P.uyp[w] = uw.y; P.uzp[w] = uw.z;
            P.rhop[w] = eos0.rho(P.p[w]);    // for output only
        });
}

#define SPH_INSTANCE(D) template void wallPass<D>(const cellList&, particleFields&, const sphModel&);
SPH_PASS_DIMS(SPH_INSTANCE)
#undef SPH_INSTANCE

} // namespace sph
