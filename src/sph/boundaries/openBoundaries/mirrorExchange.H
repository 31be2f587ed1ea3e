/*---------------------------------------------------------------------------*\
  sph4foam: the fluid's state at a buffer particle's mirror point, here or on
  the rank that holds it.

Description
    mirrorValues: the sums of openBoundary::mirrorSums over the fluid within
    the support of x_m, extrapolated by d = x_b - x_m (first order, or the
    mean where the moment matrix is singular). In parallel, a mirror point in
    another rank's box is evaluated there (the halo is one support deep, the
    mirror point up to two buffer depths away): exchangeMirrorRequests sends a
    request (x_m, d, nf, order) to the owner of x_m, which replies with the
    extrapolated values, computed over the same particles in the same order.
\*---------------------------------------------------------------------------*/
#pragma once

#include "Pstream.H"
#include "cellList.H"
#include "kernels.H"
#include "openBoundary.H"

#include <array>
#include <cmath>
#include <vector>

namespace sph
{

//- The mirror-point sums at xm, extrapolated by d; false: no fluid near xm
template<class K, int D>
bool mirrorValues(const cellList& cells, const particleFields& P, const boundKernel<K, D>& kern,
                  const Vec3& xm, const scalar (&d)[3], int nf, bool firstOrder, scalar (&out)[4])
{
    openBoundary::mirrorSums<D> ms;
    cells.forEachNear(xm.x, xm.y, xm.z, [&](std::uint32_t a, scalar r2)
    {
        if (P.kind[a] != std::int32_t(particleKind::fluid)) return;
        scalar W, F;
        kern.WF(std::sqrt(r2), W, F);
        const scalar r[3] = {P.xp[a] - xm.x, P.yp[a] - xm.y, D == 3 ? P.zp[a] - xm.z : scalar(0)};
        const scalar f[4] = {P.p[a], P.uxp[a], P.uyp[a], P.uzp[a]};
        ms.add(P.V[a], W, F, r, f, nf);
    });
    out[0] = out[1] = out[2] = out[3] = 0;
    return ms.extrapolate(d, out, nf, firstOrder);
}

//- Per owned buffer particle b whose mirror point another rank holds: anyOf[b]
//  = 3 (values found, in outOf[b]) or 2 (none); others untouched. Returns the
//  number of this rank's requests.
template<class K, int D>
long long exchangeMirrorRequests(const cellList& cells, const particleFields& P, const boundKernel<K, D>& kern,
                                 const std::vector<openBoundaryPatch>& obs, int nW,
                                 std::vector<std::array<scalar, 4>>& outOf, std::vector<std::uint8_t>& anyOf)
{
    const std::size_t n = P.nOwned;
    const int me = Pstream::myProcNo();
    std::vector<std::vector<char>> request(Pstream::nProcs());
    std::vector<std::vector<std::uint32_t>> requested(request.size());
    for (std::size_t b = 0; b < n; ++b)
    {
        const std::int32_t kb = P.kind[b];
        if (kb != std::int32_t(particleKind::inletBuffer) && kb != std::int32_t(particleKind::outletBuffer)) continue;
        const openBoundaryPatch& ob = obs[P.patch[b] - nW];
        const Vec3 xb(P.xp[b], P.yp[b], P.zp[b]);
        const Vec3 xm = xb - (2*ob.fp.s(xb))*ob.fp.normal;
        const int q = cells.ownerOf(xm.x, xm.y, xm.z);
        if (q == me) continue;
        const scalar rec[8] = {xm.x, xm.y, xm.z, xb.x - xm.x, xb.y - xm.y, xb.z - xm.z,
                               scalar(kb == std::int32_t(particleKind::inletBuffer) ? 1 : 4),
                               scalar(ob.firstOrder ? 1 : 0)};
        for (scalar v : rec) putBytes(request[q], v);
        requested[q].push_back(std::uint32_t(b));
        anyOf[b] = 2;                       // answered remotely
    }
    const auto asked = Pstream::allToAllBytes(request);
    std::vector<std::vector<char>> reply(asked.size());
    for (std::size_t q = 0; q < asked.size(); ++q)
    {
        const std::size_t nr = asked[q].size()/(8*sizeof(scalar));
        const scalar* r = reinterpret_cast<const scalar*>(asked[q].data());
        reply[q].resize(nr*5*sizeof(scalar));
        scalar* w = reinterpret_cast<scalar*>(reply[q].data());
        #pragma omp parallel for schedule(dynamic, 16)
        for (std::size_t k = 0; k < nr; ++k)
        {
            const scalar* rk = r + 8*k;
            const scalar d[3] = {rk[3], rk[4], rk[5]};
            scalar out[4];
            const bool any = mirrorValues(cells, P, kern, Vec3(rk[0], rk[1], rk[2]), d, int(rk[6]), rk[7] > 0, out);
            w[5*k] = any ? 1 : 0;
            for (int j = 0; j < 4; ++j) w[5*k + 1 + j] = out[j];
        }
    }
    const auto answered = Pstream::allToAllBytes(reply);
    long long nRequests = 0;
    for (std::size_t q = 0; q < answered.size(); ++q)
    {
        const scalar* r = reinterpret_cast<const scalar*>(answered[q].data());
        for (std::size_t k = 0; k < requested[q].size(); ++k)
        {
            const std::uint32_t b = requested[q][k];
            anyOf[b] = r[5*k] > 0 ? 3 : 2;
            for (int j = 0; j < 4; ++j) outOf[b][j] = r[5*k + 1 + j];
        }
        nRequests += (long long)requested[q].size();
    }
    return nRequests;
}

} // namespace sph
