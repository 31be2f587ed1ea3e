// sph4foam: the buffers' state at the predicted positions (openBoundaryBuffers.H).
//
// Each buffer particle b takes what it does not prescribe from the fluid at its
// mirror point x_m = x_b - 2 s n, extrapolated to x_b to first order
// (openBoundary::mirrorSums, mirrorExchange.H). Inlet: velocity prescribed,
// pressure extrapolated (or prescribed). Outlet: velocity extrapolated, pressure
// prescribed (with the characteristic correction by default).
#include "openBoundaryBuffers.H"
#include "mirrorExchange.H"
#include "passInstances.H"

#include <algorithm>

namespace sph
{

template<class K, int D>
void openBoundaryBuffers::bufferPass(const cellList& cells, particleFields& P, const boundKernel<K, D>& kern, scalar t)
{
    const auto& obs = model_.openBoundaries;
    const int nW = int(model_.walls.size());
    const std::size_t n = P.nOwned;
    constexpr std::int32_t inletKind = std::int32_t(particleKind::inletBuffer);
    constexpr std::int32_t outletKind = std::int32_t(particleKind::outletBuffer);
    mirrorUn_.assign(n, 0);
    std::vector<std::array<scalar, 4>> outOf(n);
    std::vector<std::uint8_t> anyOf(n, 0);
    if (Pstream::parRun())
        mirrorRequests_ += exchangeMirrorRequests(cells, P, kern, obs, nW, outOf, anyOf);

    #pragma omp parallel for schedule(dynamic, 64)
    for (std::size_t b = 0; b < n; ++b)
    {
        const std::int32_t kb = P.kind[b];
        if (kb != inletKind && kb != outletKind) continue;
        const openBoundaryPatch& ob = obs[P.patch[b] - nW];
        const phaseModel& ph = model_.phases[P.phase[b]];
        const Vec3 nrm = ob.fp.normal;
        const Vec3 xb(P.xp[b], P.yp[b], P.zp[b]);
        const Vec3 xm = xb - (2*ob.fp.s(xb))*nrm;
        const int nf = kb == inletKind ? 1 : 4;
        const scalar d[3] = {xb.x - xm.x, xb.y - xm.y, xb.z - xm.z};
        scalar out[4] = {0, 0, 0, 0};
        bool any;
        if (anyOf[b] >= 2)
        {
            any = anyOf[b] == 3;
            for (int j = 0; j < 4; ++j) out[j] = outOf[b][j];
        }
        else any = mirrorValues(cells, P, kern, xm, d, nf, ob.firstOrder, out);
        scalar p;
        if (kb == inletKind)
        {
            const Vec3 u = ob.profile->velocity(xb, t, inletFactor(ob, t));
            P.uxp[b] = u.x; P.uyp[b] = u.y; P.uzp[b] = D == 3 ? u.z : scalar(0);
            p = ob.pressurePrescribed ? ob.pressure.value(t) : (any ? out[0] : ph.eos.p(P.rho[b]));
        }
        else
        {
            const scalar pOut = ob.pressure.value(t);
            Vec3 u = any ? Vec3(out[1], out[2], out[3]) : Vec3(P.ux[b], P.uy[b], P.uz[b]);
            const scalar un = dot(u, nrm);
            mirrorUn_[b] = un;
            p = pOut;
            const scalar uRef = uRef_[ob.binOffset + std::size_t(ob.binOf(xb))];
            if (ob.treatment == openBoundaryPatch::outletTreatment::characteristic && any && !std::isnan(uRef))
            {
                scalar unB;
                openBoundary::characteristicOutlet(out[0], un, pOut, uRef, ph.eos.rho0, ph.eos.c, p, unB);
                u += (unB - un)*nrm;
            }
            P.uxp[b] = u.x; P.uyp[b] = u.y; P.uzp[b] = D == 3 ? u.z : scalar(0);
        }
        p = std::max(p, ph.pMin);
        P.p[b] = p;
        P.rhop[b] = ph.eos.rho(p);
        P.V[b] = P.m[b]/P.rhop[b];
    }
}

#define SPH_INSTANCE(K, D) \
    template void openBoundaryBuffers::bufferPass<K, D>(const cellList&, particleFields&, const boundKernel<K, D>&, scalar);
SPH_PASS_KERNELS_DIMS(SPH_INSTANCE)
#undef SPH_INSTANCE

} // namespace sph
