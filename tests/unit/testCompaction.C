// The candidate compaction of the neighbour-list build (compactRange.H) has an
// AVX-512, an AVX2 and a portable scalar path. This file is compiled without AVX-512
// (see tests/unit/CMakeLists.txt), so it exercises the AVX2 path (with its scalar
// tail) on a machine with AVX2, else the scalar path, and compares the groups, their
// order and the distances with a direct selection.
#include "cellList.H"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

using namespace sph;

TEST(compactRange, scalarPathSelectsAndGroupsInOrder)
{
#if defined(__AVX512F__)
    GTEST_SKIP() << "built with AVX-512: the scalar path is not compiled in";
#endif
    std::mt19937 gen(7);
    std::uniform_real_distribution<scalar> u(-1, 1);
    const std::uint32_t n = 203;
    std::vector<scalar> x(n), y(n), z(n), d2(n);
    std::vector<std::int32_t> kind(n);
    for (std::uint32_t i = 0; i < n; ++i)
    {
        x[i] = u(gen); y[i] = u(gen); z[i] = u(gen);
        kind[i] = i % 3 == 0 ? std::int32_t(particleKind::wall) : std::int32_t(particleKind::fluid);
    }
    const std::uint32_t a = 17, b0 = 5, len = 190;
    const scalar R2 = 0.6;
    for (bool onlyFluid : {false, true})
    {
        std::vector<std::uint32_t> cF(n), cO(n);
        std::vector<scalar> rF(n), rO(n);
        std::size_t nF = 0, nO = 0;
        compactRange(x[a], y[a], z[a], a, b0, len, x.data(), y.data(), z.data(), kind.data(), R2, onlyFluid,
                     d2.data(), cF.data(), rF.data(), nF, cO.data(), rO.data(), nO);
        std::vector<std::uint32_t> eF, eO;
        for (std::uint32_t b = b0; b < b0 + len; ++b)
        {
            const scalar r2 = (x[a] - x[b])*(x[a] - x[b]) + (y[a] - y[b])*(y[a] - y[b]) + (z[a] - z[b])*(z[a] - z[b]);
            if (r2 >= R2 || b == a) continue;
            if (kind[b] == std::int32_t(particleKind::fluid)) eF.push_back(b);
            else if (!onlyFluid) eO.push_back(b);
        }
        ASSERT_EQ(nF, eF.size());
        ASSERT_EQ(nO, eO.size());
        for (std::size_t k = 0; k < nF; ++k) EXPECT_EQ(cF[k], eF[k]);
        for (std::size_t k = 0; k < nO; ++k) EXPECT_EQ(cO[k], eO[k]);
        EXPECT_GT(nF, 10u);
        if (!onlyFluid) { EXPECT_GT(nO, 5u); }
    }
}

// Every range length and start (the SIMD body and its scalar tail in every split),
// with candidates placed exactly on the support (r2 == R2: out), just inside, and a
// itself among them: the groups, their order and the r2 bits are those of the
// scalar formula fma(dz, dz, fma(dy, dy, dx dx)) < R2.
TEST(compactRange, everySplitMatchesTheScalarDecisionBitwise)
{
    std::mt19937 gen(11);
    std::uniform_real_distribution<scalar> u(-1, 1);
    const std::uint32_t n = 64;
    std::vector<scalar> x(n), y(n), z(n), d2(n);
    std::vector<std::int32_t> kind(n);
    const scalar R2 = 0.25;
    for (std::uint32_t i = 0; i < n; ++i)
    {
        x[i] = u(gen); y[i] = u(gen); z[i] = u(gen);
        kind[i] = std::int32_t(i % 5 == 0 ? particleKind::wall : (i % 7 == 0 ? particleKind::inletBuffer : particleKind::fluid));
    }
    const std::uint32_t a = 21;
    x[a] = 0.125; y[a] = -0.25; z[a] = 0.0;
    // on the support exactly (0.5^2 = R2) and one ulp inside it
    for (std::uint32_t i : {3u, 10u, 30u}) { x[i] = x[a] + 0.5; y[i] = y[a]; z[i] = z[a]; }
    for (std::uint32_t i : {4u, 11u, 31u}) { x[i] = x[a] + std::nextafter(0.5, 0.0); y[i] = y[a]; z[i] = z[a]; }
    for (std::uint32_t i : {5u, 12u}) { x[i] = x[a]; y[i] = y[a]; z[i] = z[a]; }   // coincident with a
    for (bool onlyFluid : {false, true})
        for (std::uint32_t b0 = 0; b0 < 24; ++b0)
            for (std::uint32_t len = 0; b0 + len <= n; ++len)
            {
                std::vector<std::uint32_t> cF(n + 8), cO(n + 8);
                std::vector<scalar> rF(n + 8), rO(n + 8);
                std::size_t nF = 0, nO = 0;
                compactRange(x[a], y[a], z[a], a, b0, len, x.data(), y.data(), z.data(), kind.data(), R2,
                             onlyFluid, d2.data(), cF.data(), rF.data(), nF, cO.data(), rO.data(), nO);
                std::vector<std::uint32_t> eF, eO;
                std::vector<scalar> sF, sO;
                for (std::uint32_t b = b0; b < b0 + len; ++b)
                {
                    const scalar dx = x[a] - x[b], dy = y[a] - y[b], dz = z[a] - z[b];
                    const scalar r2 = std::fma(dz, dz, std::fma(dy, dy, dx*dx));
                    if (!(r2 < R2) || b == a) continue;
                    if (kind[b] != std::int32_t(particleKind::wall)) { eF.push_back(b); sF.push_back(r2); }
                    else if (!onlyFluid) { eO.push_back(b); sO.push_back(r2); }
                }
                ASSERT_EQ(nF, eF.size()) << "b0 " << b0 << " len " << len;
                ASSERT_EQ(nO, eO.size()) << "b0 " << b0 << " len " << len;
                for (std::size_t k = 0; k < nF; ++k)
                {
                    EXPECT_EQ(cF[k], eF[k]);
                    EXPECT_EQ(std::memcmp(&rF[k], &sF[k], sizeof(scalar)), 0);
                }
                for (std::size_t k = 0; k < nO; ++k)
                {
                    EXPECT_EQ(cO[k], eO[k]);
                    EXPECT_EQ(std::memcmp(&rO[k], &sO[k], sizeof(scalar)), 0);
                }
            }
}
