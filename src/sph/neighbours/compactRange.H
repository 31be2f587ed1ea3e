/*---------------------------------------------------------------------------*\
  sph4foam: the candidate test and compaction of the neighbour-list build.

Description
    compactRange() tests the candidates b0 .. b0+len-1 of particle a against
    the support (r2 < R2) and appends those within it, in index order, to the
    fluid group (every kind but walls) or the other group. Three variants, each
    with the same arithmetic for r2 (fma(dz, dz, fma(dy, dy, dx*dx)) in double),
    so a pair's r2 and its in/out decision are the same bits whichever variant
    or lane it falls in (ranges differ between ranks):
        AVX-512   8 lanes, compress-store
        AVX2      4 lanes, a 16-entry permutation table per mask (the left-pack
                  of Lemire's "compress" idiom; store-then-advance by popcount)
        scalar    branch-free store-then-advance (and every tail)
    Internal linkage: each translation unit keeps the variant it was compiled for.
\*---------------------------------------------------------------------------*/
#pragma once

#include "particleFields.H"
#include "primitives.H"

#include <cmath>
#include <cstdint>

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

namespace sph
{
namespace compaction
{

#if defined(__AVX2__) && defined(__FMA__) && !(defined(__AVX512F__) && defined(__AVX512VL__))
//- For each 4-bit mask, the lanes of its set bits first (lane order), as 32-bit
//  lane numbers (idx) and as pairs of 32-bit halves of a double (dbl)
struct leftPackTable
{
    alignas(16) std::int32_t idx[16][4];
    alignas(32) std::int32_t dbl[16][8];
    constexpr leftPackTable() : idx(), dbl()
    {
        for (int m = 0; m < 16; ++m)
        {
            int k = 0;
            for (int l = 0; l < 4; ++l)
                if (m & (1 << l)) { idx[m][k] = l; dbl[m][2*k] = 2*l; dbl[m][2*k + 1] = 2*l + 1; ++k; }
            for (; k < 4; ++k) { idx[m][k] = 0; dbl[m][2*k] = 0; dbl[m][2*k + 1] = 1; }
        }
    }
};
inline constexpr leftPackTable leftPack{};

//- Append the lanes of mask m of (b + lane, r2) at cand + n, r2s + n; n += popcount.
//  Writes four entries whatever m: the caller's buffers hold len more than n.
static inline void packStore(int m, __m128i idx, __m256d r2, std::uint32_t* __restrict cand,
                             scalar* __restrict r2s, std::size_t& n)
{
    const __m128i lanes = _mm_load_si128(reinterpret_cast<const __m128i*>(leftPack.idx[m]));
    const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(leftPack.dbl[m]));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cand + n), _mm_add_epi32(idx, lanes));
    _mm256_storeu_pd(r2s + n, _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(_mm256_castpd_si256(r2), perm)));
    n += std::size_t(__builtin_popcount(unsigned(m)));
}
#endif

} // namespace compaction

// The candidates b0 .. b0+len-1 of particle a within R (squared: R2), appended
// to (candF, r2F, nF) if not walls, else, unless onlyFluid, to (candO, r2O, nO).
// d2 is scratch of len entries; the groups hold len entries past nF and nO.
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
#elif defined(__AVX2__) && defined(__FMA__)
    const __m256d vxa = _mm256_set1_pd(xa), vya = _mm256_set1_pd(ya), vza = _mm256_set1_pd(za);
    const __m256d vR2 = _mm256_set1_pd(R2);
    const __m128i vWall = _mm_set1_epi32(wallKind);
    const int otherAllowed = onlyFluid ? 0 : 0xF;
    for (; j + 4 <= len; j += 4)
    {
        const std::uint32_t b = b0 + j;
        const __m256d dx = _mm256_sub_pd(vxa, _mm256_loadu_pd(xp + b));
        const __m256d dy = _mm256_sub_pd(vya, _mm256_loadu_pd(yp + b));
        const __m256d dz = _mm256_sub_pd(vza, _mm256_loadu_pd(zp + b));
        const __m256d r2 = _mm256_fmadd_pd(dz, dz, _mm256_fmadd_pd(dy, dy, _mm256_mul_pd(dx, dx)));
        const std::uint32_t self = a - b;              // a's own lane, if a is among these four
        const int notSelf = self < 4 ? 0xF & ~(1 << self) : 0xF;
        const int in = _mm256_movemask_pd(_mm256_cmp_pd(r2, vR2, _CMP_LT_OQ)) & notSelf;
        const __m128i kb = _mm_loadu_si128(reinterpret_cast<const __m128i*>(kind + b));
        const int wall = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(kb, vWall)));
        const int mF = in & ~wall, mO = in & wall & otherAllowed;
        const __m128i idx = _mm_set1_epi32(std::int32_t(b));
        compaction::packStore(mF, idx, r2, candF, r2F, nF);
        if (mO) compaction::packStore(mO, idx, r2, candO, r2O, nO);
    }
#endif
    // the rest (or everything without SIMD): distances, then a branch-free compaction
    const std::uint32_t rest = len - j;
    #pragma omp simd
    for (std::uint32_t k = 0; k < rest; ++k)
    {
        const std::uint32_t b = b0 + j + k;
        const scalar dx = xa - xp[b], dy = ya - yp[b], dz = za - zp[b];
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

} // namespace sph
