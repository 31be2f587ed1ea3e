// exactSums (src/sph/parallel/exactSum.H): the total does not depend on the
// order of the terms or on how they are split, and it is as close to the true
// sum as a double's rounding of the largest term.
#include "exactSum.H"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

using namespace sph;

TEST(exactSum, orderAndSplitDoNotMatter)
{
    std::mt19937_64 gen(7);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> terms(100000);
    for (auto& t : terms) t = u(gen)*std::pow(10.0, 6*u(gen));     // magnitudes 1e-6 .. 1e6
    double bound = 0;
    for (double t : terms) bound = std::max(bound, std::abs(t));

    exactSums a(1, bound);
    for (double t : terms) a.add(0, t);
    std::shuffle(terms.begin(), terms.end(), gen);
    // the same terms in another order, in three 'ranks' added together
    exactSums b(1, bound), part1 = b.emptyCopy(), part2 = b.emptyCopy();
    for (std::size_t i = 0; i < terms.size(); ++i) (i % 3 == 0 ? b : i % 3 == 1 ? part1 : part2).add(0, terms[i]);
    b.add(part1);
    b.add(part2);
    EXPECT_EQ(a.value(0), b.value(0));                             // bit for bit

    // against a long double reference: error within a few quanta per term
    long double ref = 0;
    for (double t : terms) ref += t;
    const double quantum = std::ldexp(1.0, std::ilogb(bound) + 1 - 52);
    EXPECT_NEAR(double(ref), a.value(0), 0.5*quantum*std::sqrt(double(terms.size()))*4 + 1e-9*std::abs(double(ref)));
}

TEST(exactSum, exactForRepresentableTerms)
{
    exactSums s(2, 8.0);
    for (int i = 0; i < 1000; ++i) { s.add(0, 0.125); s.add(1, -3.5); }
    EXPECT_EQ(s.value(0), 125.0);
    EXPECT_EQ(s.value(1), -3500.0);
    exactSums z(1, 0.0);                                           // a zero bound is allowed
    z.add(0, 0.0);
    EXPECT_EQ(z.value(0), 0.0);
}
