// sph4foam: the density pass (densityPass.H).
#include "densityPass.H"
#include "passInstances.H"

#include <algorithm>
#include <cmath>
#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace sph
{

template<class K, int D>
void densityPass(cellList& cells, particleFields& P, const sphModel& model, const boundKernel<K, D>& kern)
{
    constexpr std::int32_t fluidKind = std::int32_t(particleKind::fluid);
    constexpr std::int32_t wallKind = std::int32_t(particleKind::wall);
    const bool summation = model.density == densityMode::summation;
    const scalar W0 = kern.W0();
    const auto& phases = model.phases;
    cells.buildNeighbourLists(P,
        [&](std::size_t) { return W0; },
        [&](scalar& sumW, std::size_t a, const scalar* __restrict r2, scalar* __restrict out, std::size_t m)
        {
            // a wall keeps W (its extrapolation), a fluid particle grad W's factor F
            // the sum in 8 fixed lanes combined in a fixed tree: the same bits for
            // the same list whatever the vectoriser or the buffers' alignment
            const bool wall = P.kind[a] == wallKind;
            scalar lane[8] = {0, 0, 0, 0, 0, 0, 0, 0};
            std::size_t k = 0;
            for (; k + 8 <= m; k += 8)
            {
                // the roots first, vectorised by hand: std::sqrt keeps errno, whose branch
                // stops the loop below vectorising (IEEE sqrt is exact: the same bits)
                alignas(32) scalar r[8];
#if defined(__AVX__)
                _mm256_store_pd(r, _mm256_sqrt_pd(_mm256_loadu_pd(r2 + k)));
                _mm256_store_pd(r + 4, _mm256_sqrt_pd(_mm256_loadu_pd(r2 + k + 4)));
#else
                for (int j = 0; j < 8; ++j) r[j] = std::sqrt(r2[k + j]);
#endif
                #pragma omp simd
                for (int j = 0; j < 8; ++j)
                {
                    scalar W, F;
                    kern.WF(r[j], W, F);
                    out[k + j] = wall ? W : F;
                    lane[j] += W;
                }
            }
            for (int j = 0; k < m; ++k, ++j)
            {
                scalar W, F;
                kern.WF(std::sqrt(r2[k]), W, F);
                out[k] = wall ? W : F;
                lane[j] += W;
            }
            sumW += ((lane[0] + lane[1]) + (lane[2] + lane[3])) + ((lane[4] + lane[5]) + (lane[6] + lane[7]));
        },
        [&](std::size_t a, scalar sumW)
        {
            const std::int32_t k = P.kind[a];
            if (k == std::int32_t(particleKind::inletBuffer) || k == std::int32_t(particleKind::outletBuffer))
            {
                P.V[a] = P.m[a]/P.rhop[a];     // bufferPass sets p and rho
                return;
            }
            if (k != fluidKind) return;
            if (summation)
            {
                P.V[a] = 1/sumW;
                P.rhop[a] = P.m[a]*sumW;
            }
            else P.V[a] = P.m[a]/P.rhop[a];
            const phaseModel& ph = phases[P.phase[a]];
            P.p[a] = std::max(ph.eos.p(P.rhop[a]), ph.pMin);
        });
}

#define SPH_INSTANCE(K, D) \
    template void densityPass<K, D>(cellList&, particleFields&, const sphModel&, const boundKernel<K, D>&);
SPH_PASS_KERNELS_DIMS(SPH_INSTANCE)
#undef SPH_INSTANCE

} // namespace sph
