// clusterLabelling (src/sph/functionObjects/clusterLabelling.H): the components and the
// near-flags against a brute-force O(n^2) reference, in 2D and 3D, and the partition
// independent of the order of the points.
#include "clusterLabelling.H"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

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

//- Brute force: the smallest index of each point's component
std::vector<std::size_t> reference(const std::vector<Vec3>& p, double d, int dim)
{
    std::vector<std::size_t> lab(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) lab[i] = i;
    for (bool changed = true; changed;)
    {
        changed = false;
        for (std::size_t i = 0; i < p.size(); ++i)
            for (std::size_t j = 0; j < p.size(); ++j)
                if (close(p[i], p[j], d, dim) && lab[j] < lab[i]) { lab[i] = lab[j]; changed = true; }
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
