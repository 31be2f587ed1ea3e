// sph4foam: template part of cellList (see cellList.H)
#pragma once

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#endif

namespace sph
{

// The candidates b0 .. b0+len-1 of particle a that lie within R (squared: R2),
// appended to the fluid group (candF/r2F: fluid and open-boundary buffer
// particles, every kind but walls) or, unless onlyFluid, the other group
// (candO/r2O), in index order. With AVX-512 eight candidates are tested and
// compressed at once; otherwise a branch-free scalar loop does it. Internal
// linkage: each translation unit keeps the variant it was compiled for.
static inline void compactRange(scalar xa, scalar ya, scalar za, std::uint32_t a, std::uint32_t b0, std::uint32_t len,
                         const scalar* __restrict xp, const scalar* __restrict yp, const scalar* __restrict zp,
                         const std::int32_t* __restrict kind, scalar R2, bool onlyFluid, scalar* __restrict d2,
                         std::uint32_t* __restrict candF, scalar* __restrict r2F, std::size_t& nF,
                         std::uint32_t* __restrict candO, scalar* __restrict r2O, std::size_t& nO)
{
    const std::int32_t wallKind = std::int32_t(particleKind::wall);
    std::uint32_t j = 0;
#if defined(__AVX512F__) && defined(__AVX512VL__)
    const __m512d vxa = _mm512_set1_pd(xa), vya = _mm512_set1_pd(ya), vza = _mm512_set1_pd(za);
    const __m512d vR2 = _mm512_set1_pd(R2);
    const __m256i vWall = _mm256_set1_epi32(wallKind), va = _mm256_set1_epi32(std::int32_t(a));
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __mmask8 otherAllowed = onlyFluid ? 0 : 0xFF;
    for (; j + 8 <= len; j += 8)
    {
        const std::uint32_t b = b0 + j;
        const __m512d dx = _mm512_sub_pd(vxa, _mm512_loadu_pd(xp + b));
        const __m512d dy = _mm512_sub_pd(vya, _mm512_loadu_pd(yp + b));
        const __m512d dz = _mm512_sub_pd(vza, _mm512_loadu_pd(zp + b));
        const __m512d r2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
        const __m256i idx = _mm256_add_epi32(_mm256_set1_epi32(std::int32_t(b)), lane);
        const __mmask8 in = _mm512_cmp_pd_mask(r2, vR2, _CMP_LT_OQ) & ~_mm256_cmpeq_epi32_mask(idx, va);
        const __mmask8 fl = _mm256_cmpneq_epi32_mask(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(kind + b)), vWall);
        const __mmask8 mF = in & fl, mO = in & ~fl & otherAllowed;
        _mm256_mask_compressstoreu_epi32(candF + nF, mF, idx);
        _mm512_mask_compressstoreu_pd(r2F + nF, mF, r2);
        nF += std::size_t(__builtin_popcount(mF));
        if (mO)
        {
            _mm256_mask_compressstoreu_epi32(candO + nO, mO, idx);
            _mm512_mask_compressstoreu_pd(r2O + nO, mO, r2);
            nO += std::size_t(__builtin_popcount(mO));
        }
    }
#endif
    // the rest (or everything without AVX-512): distances, then a branch-free compaction
    const std::uint32_t rest = len - j;
    #pragma omp simd
    for (std::uint32_t k = 0; k < rest; ++k)
    {
        const std::uint32_t b = b0 + j + k;
        const scalar dx = xa - xp[b], dy = ya - yp[b], dz = za - zp[b];
        // the AVX-512 body's formula exactly: a pair's r2 is the same bits
        // wherever it falls in a range (ranges differ between ranks)
        d2[k] = std::fma(dz, dz, std::fma(dy, dy, dx*dx));
    }
    for (std::uint32_t k = 0; k < rest; ++k)
    {
        const std::uint32_t b = b0 + j + k;
        const bool in = d2[k] < R2 && b != a;
        const bool fl = kind[b] != wallKind;
        candF[nF] = b; r2F[nF] = d2[k]; nF += in && fl;
        candO[nO] = b; r2O[nO] = d2[k]; nO += in && !fl && !onlyFluid;
    }
}

template<class Init, class Batch, class Finish>
void cellList::buildNeighbourLists(const particleFields& P, Init&& init, Batch&& batch, Finish&& finish)
{
    const std::size_t n = nOwned_;
    start_.assign(n + 1, 0);
    nFluid_.assign(n, 0);
    const int nt = omp_get_max_threads();
    threadBuf_.resize(nt);
    threadVal_.resize(nt);
    std::vector<std::size_t> threadCount(nt + 1, 0);
    const scalar R2 = R_*R_;
    const std::int32_t wallKind = std::int32_t(particleKind::wall);
    // candidates come from the canonical cell index (entries, not particles)
    const scalar* __restrict xp = mx_.data();
    const scalar* __restrict yp = my_.data();
    const scalar* __restrict zp = mz_.data();
    const std::int32_t* __restrict mkind = mkind_.data();
    const std::int32_t* __restrict kind = P.kind.data();
    const std::uint32_t* __restrict mmap = mmap_.data();

    // thread ranges of equal estimated work: a fluid particle keeps every
    // neighbour, a wall only fluid ones and skips cells without fluid (weight 4 : 1)
    std::vector<std::size_t> split(nt + 1, n);
    split[0] = 0;
    {
        std::size_t total = 0;
        for (std::size_t a = 0; a < n; ++a) total += kind[a] != wallKind ? 4 : 1;
        std::size_t acc = 0;
        int t = 1;
        for (std::size_t a = 0; a < n && t < nt; ++a)
        {
            acc += kind[a] != wallKind ? 4 : 1;
            while (t < nt && acc*nt >= total*std::size_t(t)) split[t++] = a + 1;
        }
    }

    #pragma omp parallel num_threads(nt)
    {
        const int t = omp_get_thread_num();
        const std::size_t lo = split[t], hi = split[t + 1];
        auto& buf = threadBuf_[t];
        auto& vals = threadVal_[t];
        buf.clear();
        vals.clear();
        // candidates of one particle, fluid neighbours first: indices, squared distances
        std::vector<std::uint32_t> candF(256), candO(256);
        std::vector<scalar> r2F(256), r2O(256), rowR2(64);
        for (std::size_t a = lo; a < hi; ++a)
        {
            start_[a] = std::uint32_t(buf.size());   // local offset for now
            const std::uint32_t ea = minv_[a];
            const scalar xa = xp[ea], ya = yp[ea], za = zp[ea];
            const bool onlyFluid = kind[a] == wallKind;
            std::size_t nF = 0, nO = 0;
            rowRanges rows[maxStencilRows];
            const int nRows = stencilRows(xa, ya, za, rows);
            for (int r = 0; r < nRows; ++r)
                {
                    const std::uint32_t* rg = rows[r].r;
                    const std::uint32_t b0 = rg[0], len = rg[1] - rg[0];
                    if (len == 0) continue;
                    // a wall keeps fluid neighbours only: skip ranges without fluid
                    if (onlyFluid && fluidPrefix_[rg[1]] == fluidPrefix_[b0]) continue;
                    if (rowR2.size() < len) rowR2.resize(2*len);
                    if (candF.size() < nF + len) { candF.resize(2*(nF + len)); r2F.resize(2*(nF + len)); }
                    if (candO.size() < nO + len) { candO.resize(2*(nO + len)); r2O.resize(2*(nO + len)); }
                    compactRange(xa, ya, za, ea, b0, len, xp, yp, zp, mkind, R2, onlyFluid,
                                 rowR2.data(), candF.data(), r2F.data(), nF, candO.data(), r2O.data(), nO);
                }
            const std::size_t mF = nF, mO = nO;
            const std::size_t off = buf.size();
            buf.resize(off + mF + mO);
            vals.resize(off + mF + mO);
            for (std::size_t k = 0; k < mF; ++k) buf[off + k] = mmap[candF[k]];
            for (std::size_t k = 0; k < mO; ++k) buf[off + mF + k] = mmap[candO[k]];
            nFluid_[a] = std::uint32_t(mF);
            auto acc = init(a);
            batch(acc, a, r2F.data(), vals.data() + off, mF);
            batch(acc, a, r2O.data(), vals.data() + off + mF, mO);
            finish(a, acc);
        }
        threadCount[t + 1] = buf.size();
        #pragma omp barrier
        #pragma omp single
        {
            for (int i = 0; i < nt; ++i) threadCount[i + 1] += threadCount[i];
            nbr_.resize(threadCount[nt]);
            val_.resize(threadCount[nt]);
        }
        for (std::size_t a = lo; a < hi; ++a) start_[a] += std::uint32_t(threadCount[t]);
        std::copy(buf.begin(), buf.end(), nbr_.begin() + threadCount[t]);
        std::copy(vals.begin(), vals.end(), val_.begin() + threadCount[t]);
    }
    start_[n] = std::uint32_t(nbr_.size());
}

} // namespace sph
