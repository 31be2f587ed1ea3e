// clusterLabelling (src/sph/functionObjects/clusterLabelling.H): the components and the
// near-flags against a brute-force O(n^2) reference, in 2D and 3D, and the partition
// independent of the order of the points; with periodic directions against a brute
// force over the 27 images (down to two cells across a period).
#include "clusterLabelling.H"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <tuple>

using namespace sph;

namespace
{

std::vector<Vec3> randomPoints(std::size_t n, int dim, std::mt19937_64& gen)
{
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Vec3> p(n);
    for (auto& x : p) x = Vec3(u(gen), u(gen), dim == 3 ? u(gen) : 0.0);
    return p;
}

bool close(const Vec3& a, const Vec3& b, double d, int dim)
{
    const double dz = dim == 3 ? a.z - b.z : 0;
    return (a.x - b.x)*(a.x - b.x) + (a.y - b.y)*(a.y - b.y) + dz*dz <= d*d;
}

//- Close through any image: b shifted by -L, 0, +L along each periodic direction
bool closePeriodic(const Vec3& a, const Vec3& b, double d, int dim, const periodicBox& box)
{
    for (int i = -1; i <= 1; ++i)
        for (int j = -1; j <= 1; ++j)
            for (int k = -1; k <= 1; ++k)
            {
                const int o[3] = {i, j, k};
                Vec3 s = b;
                bool skip = false;
                for (int c = 0; c < 3; ++c)
                {
                    if (o[c] && !box.periodic[c]) skip = true;
                    s[c] += o[c]*box.length[c];
                }
                if (!skip && close(a, s, d, dim)) return true;
            }
    return false;
}

//- Brute force: the smallest index of each point's component
std::vector<std::size_t> reference(const std::vector<Vec3>& p, double d, int dim,
                                   const periodicBox* box = nullptr)
{
    std::vector<std::size_t> lab(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) lab[i] = i;
    for (bool changed = true; changed;)
    {
        changed = false;
        for (std::size_t i = 0; i < p.size(); ++i)
            for (std::size_t j = 0; j < p.size(); ++j)
                if (lab[j] < lab[i] && (box ? closePeriodic(p[i], p[j], d, dim, *box) : close(p[i], p[j], d, dim)))
                { lab[i] = lab[j]; changed = true; }
    }
    return lab;
}

} // namespace

class clusterLabelling : public testing::TestWithParam<int> {};

TEST_P(clusterLabelling, componentsMatchBruteForce)
{
    const int dim = GetParam();
    std::mt19937_64 gen(dim);
    const double d = dim == 3 ? 0.18 : 0.05;         // near the percolation threshold: many clusters
    const std::vector<Vec3> p = randomPoints(1500, dim, gen);
    const pointBins bins(p, d, dim);
    std::uint32_t nComp = 0;
    const auto comp = connectedComponents(bins, p.size(), nComp);
    const auto ref = reference(p, d, dim);
    std::map<std::size_t, std::uint32_t> map;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        const auto [it, inserted] = map.emplace(ref[i], comp[i]);
        EXPECT_EQ(it->second, comp[i]) << "point " << i;
    }
    EXPECT_EQ(map.size(), nComp);
    EXPECT_GT(nComp, 50u);
    EXPECT_LT(nComp, 1400u);
}

TEST_P(clusterLabelling, nearAnyMatchesBruteForce)
{
    const int dim = GetParam();
    std::mt19937_64 gen(10 + dim);
    const std::vector<Vec3> a = randomPoints(800, dim, gen), b = randomPoints(300, dim, gen);
    const double d = 0.1;
    const pointBins bins(b, d, dim);
    const auto near = nearAny(a, bins);
    int n = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
    {
        bool any = false;
        for (const Vec3& q : b) any = any || close(a[i], q, d, dim);
        EXPECT_EQ(bool(near[i]), any) << "point " << i;
        n += any;
    }
    EXPECT_GT(n, 50);
}

TEST_P(clusterLabelling, partitionIndependentOfOrder)
{
    const int dim = GetParam();
    std::mt19937_64 gen(20 + dim);
    std::vector<Vec3> p = randomPoints(2000, dim, gen);
    const double d = dim == 3 ? 0.15 : 0.06;
    std::uint32_t n1 = 0, n2 = 0;
    const auto c1 = connectedComponents(pointBins(p, d, dim), p.size(), n1);
    std::vector<std::size_t> perm(p.size());
    for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), gen);
    std::vector<Vec3> q(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) q[i] = p[perm[i]];
    const auto c2 = connectedComponents(pointBins(q, d, dim), q.size(), n2);
    ASSERT_EQ(n1, n2);
    std::map<std::uint32_t, std::uint32_t> map;
    for (std::size_t i = 0; i < q.size(); ++i)
    {
        const auto [it, inserted] = map.emplace(c1[perm[i]], c2[i]);
        EXPECT_EQ(it->second, c2[i]);
    }
}

//- Periodic in x and y (3D: not z) over the points' box [-1, 1): d from many cells
//  across the period down to two (L/d = 2.2: the stencil's two sides are one cell)
class clusterLabellingPeriodic : public testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(clusterLabellingPeriodic, componentsMatchBruteForce)
{
    const auto [dim, d] = GetParam();
    std::mt19937_64 gen(30 + dim);
    const std::size_t n = d > 0.5 ? 60 : (dim == 3 ? 1500 : 1200);
    const std::vector<Vec3> p = randomPoints(n, dim, gen);
    periodicBox box;
    box.min = Vec3(-1, -1, -1);
    box.length = Vec3(2, 2, 2);
    box.periodic = {true, true, false};
    std::uint32_t nComp = 0;
    const auto comp = connectedComponents(pointBins(p, d, dim, box), p.size(), nComp);
    const auto ref = reference(p, d, dim, &box);
    std::map<std::size_t, std::uint32_t> map;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        const auto [it, inserted] = map.emplace(ref[i], comp[i]);
        EXPECT_EQ(it->second, comp[i]) << "point " << i;
    }
    EXPECT_EQ(map.size(), nComp);
    // the periodic pairs matter: fewer components than without them
    std::uint32_t nOpen = 0;
    connectedComponents(pointBins(p, d, dim), p.size(), nOpen);
    if (d < 0.5) { EXPECT_LT(nComp, nOpen); }
    // nearAny by the minimum image too
    const std::vector<Vec3> q = randomPoints(200, dim, gen);
    const auto near = nearAny(q, pointBins(p, d, dim, box));
    for (std::size_t i = 0; i < q.size(); ++i)
    {
        bool any = false;
        for (const Vec3& x : p) any = any || closePeriodic(q[i], x, d, dim, box);
        EXPECT_EQ(bool(near[i]), any) << "point " << i;
    }
}

INSTANTIATE_TEST_SUITE_P(dimsAndReach, clusterLabellingPeriodic,
                         testing::Values(std::make_tuple(2, 0.05), std::make_tuple(3, 0.18),
                                         std::make_tuple(2, 0.9), std::make_tuple(3, 0.9)));

TEST(clusterLabellingEdge, periodicReachOverHalfThePeriod)
{
    std::vector<Vec3> p{Vec3(0, 0, 0)};
    periodicBox box;
    box.length = Vec3(1, 1, 1);
    box.periodic = {false, true, false};
    EXPECT_ANY_THROW(pointBins(p, 0.51, 3, box));
    EXPECT_NO_THROW(pointBins(p, 0.5, 3, box));
}

TEST(clusterLabellingEdge, emptyAndSingle)
{
    std::vector<Vec3> none;
    std::uint32_t n = 7;
    EXPECT_TRUE(connectedComponents(pointBins(none, 1, 3), 0, n).empty());
    EXPECT_EQ(n, 0u);
    std::vector<Vec3> one{Vec3(1, 2, 3)};
    EXPECT_EQ(nearAny(one, pointBins(none, 1, 3))[0], 0);
    EXPECT_EQ(connectedComponents(pointBins(one, 1, 3), 1, n)[0], 0u);
    EXPECT_EQ(n, 1u);
}

INSTANTIATE_TEST_SUITE_P(dims, clusterLabelling, testing::Values(2, 3));
