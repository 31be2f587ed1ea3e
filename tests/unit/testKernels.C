/*---------------------------------------------------------------------------*\
  sph4foam unit test: smoothing kernels (src/sph/kernels/kernels.H).

  For each kernel (quintic, wendlandC2, wendlandC4, cubic) and dimension 1, 2, 3,
  with the dimension-specific shape wOf/dwdqOf<K, D> and alpha(D):
    - normalisation  int W dV = 1                 (Gauss-Legendre on each knot
                                                   interval: exact for the
                                                   piecewise polynomials, tol 1e-12)
    - int grad W dV = 0, component by component, by a Cartesian midpoint sum on a
      fine grid deliberately offset from the kernel centre (no symmetry helps it)
    - second moment int r^2 W dV: positive and finite; analytic where known
      (1D cubic/quintic B-splines = convolutions of 4/6 unit boxes: variance
      4/12 and 6/12; Wendland C2 (Beta-function integrals): 8/21, 5/9, 4/5 in 1, 2, 3D),
      otherwise Gauss against composite Simpson at two refinements
    - dwdq against a centred finite difference of w
    - compact support (w, dwdq exactly 0 for q >= qMax) and continuity at knots
    - W(0) values, boundKernel W/F/R/W0
    - lattice sums sum_b W_ab dx^d on a regular lattice with h = dx (measured
      deviations documented at the bound)
\*---------------------------------------------------------------------------*/
#include "kernels.H"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace sph;
using namespace sph::kernels;

namespace
{

// ---------------------------------------------------------------- quadrature

//- Gauss-Legendre nodes/weights on [-1, 1] (Newton on P_n; exact to degree 2n-1)
struct gaussLegendre
{
    std::vector<double> x, w;
    explicit gaussLegendre(int n)
    {
        x.resize(n); w.resize(n);
        for (int i = 0; i < n; ++i)
        {
            double z = std::cos(pi*(i + 0.75)/(n + 0.5)), pp = 0;
            for (int it = 0; it < 100; ++it)
            {
                double p1 = 1, p2 = 0;
                for (int j = 1; j <= n; ++j)
                {
                    const double p3 = p2; p2 = p1;
                    p1 = ((2*j - 1)*z*p2 - (j - 1)*p3)/j;
                }
                pp = n*(z*p1 - p2)/(z*z - 1);
                const double dz = p1/pp;
                z -= dz;
                if (std::abs(dz) < 1e-16) break;
            }
            x[i] = z;
            w[i] = 2/((1 - z*z)*pp*pp);
        }
    }
};

//- Surface of the unit sphere in d dimensions (1D: the two points +-1)
double sphereSurface(int d) { return d == 1 ? 2 : (d == 2 ? 2*pi : 4*pi); }

//- int_0^qMax g(q) dq, Gauss on every unit interval (the knots of all kernels are integers)
template<class G>
double radialGauss(G&& g, double qMax)
{
    static const gaussLegendre gl(16);
    double s = 0;
    for (int seg = 0; seg < int(std::ceil(qMax - 1e-12)); ++seg)
    {
        const double a = seg, b = std::min(seg + 1.0, qMax);
        for (std::size_t i = 0; i < gl.x.size(); ++i)
            s += 0.5*(b - a)*gl.w[i]*g(0.5*(a + b) + 0.5*(b - a)*gl.x[i]);
    }
    return s;
}

//- Composite Simpson, nInt intervals on [0, qMax]
template<class G>
double radialSimpson(G&& g, double qMax, int nInt)
{
    const double hq = qMax/nInt;
    double s = g(0) + g(qMax);
    for (int i = 1; i < nInt; ++i) s += (i % 2 ? 4 : 2)*g(i*hq);
    return s*hq/3;
}

// ---------------------------------------------------------------- per-kernel/dim moments

template<class K, int D>
double normIntegral()
{
    return K::alpha(D)*sphereSurface(D)*radialGauss([](double q) { return wOf<K, D>(q)*std::pow(q, D - 1); }, K::qMax);
}

template<class K, int D>
double secondMomentGauss()
{
    return K::alpha(D)*sphereSurface(D)*radialGauss([](double q) { return wOf<K, D>(q)*std::pow(q, D + 1); }, K::qMax);
}

template<class K, int D>
double secondMomentSimpson(int nInt)
{
    return K::alpha(D)*sphereSurface(D)*radialSimpson([](double q) { return wOf<K, D>(q)*std::pow(q, D + 1); }, K::qMax, nInt);
}

//- Cartesian midpoint sum of grad W over a grid of spacing s offset by 'off' (per
//  direction) from the kernel centre; h = 1. Returns the D components.
template<class K, int D>
std::array<double, 3> gradIntegralCartesian(double s, const std::array<double, 3>& off)
{
    const boundKernel<K, D> bk(1.0);
    const int n = int(std::ceil(K::qMax/s)) + 2;
    std::array<double, 3> g{0, 0, 0};
    const int nz = D >= 3 ? n : 0, ny = D >= 2 ? n : 0;
    double vol = 1;
    for (int d = 0; d < D; ++d) vol *= s;
    for (int k = -nz; k <= nz; ++k)
        for (int j = -ny; j <= ny; ++j)
            for (int i = -n; i <= n; ++i)
            {
                const double x = (i + off[0])*s;
                const double y = D >= 2 ? (j + off[1])*s : 0.0;
                const double z = D >= 3 ? (k + off[2])*s : 0.0;
                const double r = std::sqrt(x*x + y*y + z*z);
                if (r >= bk.R) continue;
                const double F = bk.F(r);       // grad W = F * r_vec
                g[0] += F*x*vol; g[1] += F*y*vol; g[2] += F*z*vol;
            }
    return g;
}

//- Lattice sum sum_b W(|r_b|) dx^D over the regular lattice Z^D dx, h = hByDx*dx
template<class K, int D>
double latticeSum(double hByDx)
{
    const double dx = 1.0, h = hByDx*dx;
    const boundKernel<K, D> bk(h);
    const int n = int(std::ceil(bk.R/dx)) + 1;
    const int nz = D >= 3 ? n : 0, ny = D >= 2 ? n : 0;
    double s = 0;
    for (int k = -nz; k <= nz; ++k)
        for (int j = -ny; j <= ny; ++j)
            for (int i = -n; i <= n; ++i)
            {
                const double r = std::sqrt(double(i*i + j*j + k*k))*dx;
                if (r < bk.R) s += bk.W(r);
            }
    double vol = 1;
    for (int d = 0; d < D; ++d) vol *= dx;
    return s*vol;
}

// ---------------------------------------------------------------- typed test over kernels

template<class K> class kernelTest : public ::testing::Test {};
using kernelTypes = ::testing::Types<quintic, wendlandC2, wendlandC4, cubic>;
TYPED_TEST_SUITE(kernelTest, kernelTypes);

template<class F>
void forEachDim(F&& f)
{
    f(std::integral_constant<int, 1>{});
    f(std::integral_constant<int, 2>{});
    f(std::integral_constant<int, 3>{});
}

} // namespace


// Normalisation: int W dV = alpha(D) S_D int w q^(D-1) dq = 1. Gauss with 16 points per
// unit interval integrates the piecewise polynomials (degree <= 11 including q^2) exactly,
// so only round-off remains: tolerance 1e-12 (a wrong alpha is off by O(1)).
TYPED_TEST(kernelTest, normalisation)
{
    using K = TypeParam;
    forEachDim([](auto dTag)
    {
        constexpr int D = decltype(dTag)::value;
        const auto w = &wOf<K, D>;
        const auto dw = &dwdqOf<K, D>;
        (void)w; (void)dw;
        const double I = normIntegral<K, D>();
        EXPECT_NEAR(I, 1.0, 1e-12) << K::name << " " << D << "D";
        // cross-check the quadrature itself with Simpson (independent rule, converging)
        const double Is = K::alpha(D)*sphereSurface(D)
            *radialSimpson([w](double q) { return w(q)*std::pow(q, D - 1); }, K::qMax, 6000);
        EXPECT_NEAR(Is, 1.0, 1e-9) << K::name << " " << D << "D (Simpson)";
    });
}

// int grad W dV = 0.
// (a) 1D, exactly: int_0^qMax dwdq dq = w(qMax) - w(0) = -w(0) (Gauss exact on each
//     polynomial piece): the derivative is consistent with the shape and the support is
//     compact, so the odd integrand dW/dx integrates to zero over the line. Tol 1e-12 w(0).
// (b) every D, every component: midpoint sum of grad W on a Cartesian grid offset from
//     the kernel centre by non-symmetric fractions of the spacing s (so no lattice
//     symmetry cancels it). The residual is pure quadrature error, set by the kernel's
//     smoothness (Poisson summation: the Fourier transform of grad W at 2 pi/s). Measured
//     max |component| (h = 1; s = h/20 in 1D/2D, h/16 in 3D -> s/2), 1D / 2D / 3D:
//       quintic     2e-16 -> 6e-17 / 7.7e-11 -> 2.1e-12 / 3.8e-11 -> 2.0e-13
//       wendlandC2  9.4e-6 -> 1.2e-6 / 6.1e-7 -> 3.9e-8 / 3.3e-8 -> 1.0e-9
//                   (1D psi_31 has a |x|^3 term at the origin: only s^3 convergence)
//       wendlandC4  1.4e-8 -> 4.2e-10 / 2.4e-9 -> 3.7e-11 / 4.8e-10 -> 3.8e-12
//       cubic       1e-16 -> 1e-16 / 5.5e-7 -> 6.2e-8 / 2.3e-7 -> 7.3e-9
//     Required: the s/2 residual below 2e-6 and not above the s residual. grad W = F r is
//     odd by construction, so (b) mainly checks that it is smooth and bounded: a jump of
//     dwdq at a knot or at qMax (or F blowing up at r -> 0) leaves an O(s) residual
//     ~1e-2 here. The consistency of dwdq with w is (a) and the finite-difference test.
TYPED_TEST(kernelTest, gradientIntegralVanishes)
{
    using K = TypeParam;
    {
        const double I = radialGauss([](double q) { return dwdqOf<K, 1>(q); }, K::qMax);
        const double w0 = wOf<K, 1>(0.0);
        EXPECT_NEAR(I, -w0, 1e-12*w0) << K::name;
    }
    forEachDim([](auto dTag)
    {
        constexpr int D = decltype(dTag)::value;
        const std::array<double, 3> off{0.3137, 0.1721, 0.4419};
        const double s = D == 3 ? 1.0/16 : 1.0/20;
        const auto g1 = gradIntegralCartesian<K, D>(s, off);
        const auto g2 = gradIntegralCartesian<K, D>(s/2, off);
        double w1 = 0, w2 = 0;
        for (int d = 0; d < D; ++d)
        {
            w1 = std::max(w1, std::abs(g1[d]));
            w2 = std::max(w2, std::abs(g2[d]));
        }
        std::printf("[ measure  ] %-10s %dD |int grad W| offset grid: s=h/%g %.3e, s=h/%g %.3e\n",
                    K::name, D, 1/s, w1, 2/s, w2);
        EXPECT_LT(w2, 2e-6) << K::name << " " << D << "D";
        EXPECT_LE(w2, std::max(w1, 1e-13)) << K::name << " " << D << "D: not converging";
        // guard against a trivially zero gradient
        const boundKernel<K, D> bk(1.0);
        EXPECT_LT(bk.F(0.5), 0.0);
    });
}

// Second moment: finite, positive, and equal to the analytic value where known.
// Measured int r^2 W dV / h^2 (1D / 2D / 3D):
//   quintic 0.5 / 0.966179 / 1.4      wendlandC2 8/21 / 5/9 / 4/5
//   wendlandC4 4/15 / 14/33 / 8/13    cubic 1/3 / 31/49 / 0.9
// Gauss is exact for the polynomials (tol 1e-12); Simpson with 3000 and 6000 intervals
// converges towards it (the C2 cubic knots limit Simpson to O(s^3) at worst: tol 1e-8).
TYPED_TEST(kernelTest, secondMoment)
{
    using K = TypeParam;
    forEachDim([](auto dTag)
    {
        constexpr int D = decltype(dTag)::value;
        const auto w = &wOf<K, D>;
        const auto dw = &dwdqOf<K, D>;
        (void)w; (void)dw;
        const double m2 = secondMomentGauss<K, D>();
        EXPECT_TRUE(std::isfinite(m2));
        EXPECT_GT(m2, 0.0);
        const double s1 = secondMomentSimpson<K, D>(3000), s2 = secondMomentSimpson<K, D>(6000);
        EXPECT_NEAR(s1, m2, 1e-8*m2) << K::name << " " << D << "D";
        EXPECT_NEAR(s2, m2, 1e-8*m2) << K::name << " " << D << "D";
        EXPECT_LE(std::abs(s2 - m2), std::abs(s1 - m2) + 1e-14) << "Simpson not converging";
        std::printf("[ measure  ] %-10s %dD int r^2 W dV = %.12f h^2\n", K::name, D, m2);

        double exact = -1;
        if constexpr (std::is_same_v<K, cubic>) { if (D == 1) exact = 4.0/12; }
        if constexpr (std::is_same_v<K, quintic>) { if (D == 1) exact = 6.0/12; }
        if constexpr (std::is_same_v<K, wendlandC2>) exact = D == 1 ? 8.0/21 : (D == 2 ? 5.0/9 : 4.0/5);
        if (exact > 0) { EXPECT_NEAR(m2, exact, 1e-12) << K::name << " " << D << "D analytic"; }
    });
}

// dwdq against a centred difference (w(q+e) - w(q-e))/(2e), e = 1e-5: truncation
// e^2 |w'''|/6 ~ 1e-9 and round-off eps |w|/e ~ 1e-9 for the quintic (w(0) = 66), so
// rel 1e-6 with an absolute floor of 1e-8 max|w'| where dwdq -> 0 (q -> 0, q -> qMax).
TYPED_TEST(kernelTest, derivativeMatchesFiniteDifference)
{
    using K = TypeParam;
    forEachDim([](auto dTag)
    {
        constexpr int D = decltype(dTag)::value;
        const auto w = &wOf<K, D>;
        const auto dw = &dwdqOf<K, D>;
        (void)w; (void)dw;
        double maxD = 0;
        for (int i = 0; i <= 1000; ++i) maxD = std::max(maxD, std::abs(dw(i*K::qMax/1000)));
        const double e = 1e-5;
        double worst = 0;
        for (int i = 1; i < 997; ++i)
        {
            const double q = 1e-3 + i*(K::qMax - 2e-3)/997;
            const double fd = (w(q + e) - w(q - e))/(2*e);
            const double d = dw(q);
            EXPECT_NEAR(d, fd, 1e-6*std::abs(d) + 1e-8*maxD) << K::name << " " << D << "D q=" << q;
            if (std::abs(d) > 1e-3*maxD) worst = std::max(worst, std::abs(d - fd)/std::abs(d));
        }
        std::printf("[ measure  ] %-10s %dD max rel |dwdq - FD| = %.2e\n", K::name, D, worst);
    });
}

// Compact support: exactly zero at and beyond qMax; continuous at the interior knots
// (quintic: q = 1, 2; cubic: q = 1) and at qMax, for w and dwdq: the jump across
// q = k +- 1e-10 must be below 1e-7 (Lipschitz constants of w, w' < 400 for the quintic).
TYPED_TEST(kernelTest, compactSupportAndContinuity)
{
    using K = TypeParam;
    forEachDim([](auto dTag)
    {
        constexpr int D = decltype(dTag)::value;
        const auto w = &wOf<K, D>;
        const auto dw = &dwdqOf<K, D>;
        (void)w; (void)dw;
        for (double q : {K::qMax, std::nextafter(K::qMax, 1e9), K::qMax + 1e-12, K::qMax + 0.5, 10.0, 1e6})
        {
            EXPECT_EQ(w(q), 0.0) << K::name << " " << D << "D q=" << q;
            EXPECT_EQ(dw(q), 0.0) << K::name << " " << D << "D q=" << q;
        }
        std::vector<double> knots;
        for (int k = 1; k <= int(K::qMax); ++k) knots.push_back(k);
        const double e = 1e-10;   // jump <= 2 e max|w'|, |w''| (< 400) = 8e-8 if continuous
        for (double k : knots)
        {
            EXPECT_NEAR(w(k - e), w(k + e), 1e-7) << K::name << " " << D << "D knot " << k;
            EXPECT_NEAR(dw(k - e), dw(k + e), 1e-7) << K::name << " " << D << "D knot " << k;
            // the value at the knot itself sits between
            EXPECT_NEAR(w(k), w(k - e), 1e-7);
        }
        // shape positive and decreasing inside the support
        for (int i = 0; i < 300; ++i)
        {
            const double q = i*K::qMax/300;
            EXPECT_GT(w(q), 0.0);
            if (i > 0) { EXPECT_LT(dw(q), 0.0) << K::name << " q=" << q; }
        }
        EXPECT_EQ(dw(0.0), 0.0);
    });
}

// W(0): quintic w(0) = 3^5 - 6*2^5 + 15 = 66 (paper Eq. 3 form); Wendland and cubic w(0) = 1.
TYPED_TEST(kernelTest, centralValue)
{
    using K = TypeParam;
    const double w0 = std::is_same_v<K, quintic> ? 66.0 : 1.0;
    forEachDim([&](auto dTag)
    {
        constexpr int D = decltype(dTag)::value;
        const auto w = &wOf<K, D>;
        const auto dw = &dwdqOf<K, D>;
        (void)w; (void)dw;
        EXPECT_EQ(w(0.0), w0) << K::name;
        for (double h : {1.0, 0.37, 2e-3})
        {
            const boundKernel<K, D> bk(h);
            EXPECT_NEAR(bk.W0(), K::alpha(D)*w0/std::pow(h, D), 1e-13*bk.W0());
            EXPECT_NEAR(bk.W(0.0), bk.W0(), 1e-14*bk.W0());
        }
    });
    if constexpr (std::is_same_v<K, quintic>)
    {
        // alpha_N of docs/formulation.md section 2: 1/120, 7/(478 pi), 1/(120 pi)
        EXPECT_DOUBLE_EQ(K::alpha(1), 1.0/120);
        EXPECT_DOUBLE_EQ(K::alpha(2), 7.0/(478*pi));
        EXPECT_DOUBLE_EQ(K::alpha(3), 1.0/(120*pi));
    }
}

// boundKernel: W(r) = alpha/h^D w(r/h); F(r) r = dW/dr = alpha/h^(D+1) dwdq(r/h) (checked
// against the formula to 1e-13 relative and against a finite difference of W to 1e-6);
// R = qMax h; F finite and continuous as r -> 0.
TYPED_TEST(kernelTest, boundKernel)
{
    using K = TypeParam;
    forEachDim([](auto dTag)
    {
        constexpr int D = decltype(dTag)::value;
        const auto w = &wOf<K, D>;
        const auto dw = &dwdqOf<K, D>;
        (void)w; (void)dw;
        for (double h : {1.0, 0.37, 2.5e-3})
        {
            const boundKernel<K, D> bk(h);
            EXPECT_NEAR(bk.R, K::qMax*h, 1e-15*bk.R);
            EXPECT_NEAR(bk.R2, bk.R*bk.R, 1e-15*bk.R2);
            const double aW = K::alpha(D)/std::pow(h, D);
            for (int i = 1; i < 200; ++i)
            {
                const double r = i*bk.R/200;
                EXPECT_NEAR(bk.W(r), aW*w(r/h), 1e-13*aW*w(0));
                const double dWdr = aW/h*dw(r/h);
                EXPECT_NEAR(bk.F(r)*r, dWdr, 1e-12*std::abs(dWdr) + 1e-14*aW/h);
                const double e = 1e-6*h;
                const double fd = (bk.W(r + e) - bk.W(r - e))/(2*e);
                EXPECT_NEAR(bk.F(r)*r, fd, 1e-6*std::abs(fd) + 1e-8*aW/h) << K::name << " r/h=" << r/h;
            }
            // at r = R, R*invH may round to qMax - 1 ulp: then w ~ ulp^5 ~ 1e-79, harmless
            // (pair lists use r^2 < R^2); require it to be negligible, not bitwise 0
            EXPECT_LE(std::abs(bk.W(bk.R)), 1e-50*aW);
            EXPECT_LE(std::abs(bk.F(bk.R)), 1e-40*aW/(h*h));
            EXPECT_EQ(bk.W(std::nextafter(bk.R, 1e300)*(1 + 1e-15)), 0.0);
            // F(r) = (dW/dr)/r tends to a finite (negative) limit a W''(0)
            const double F0 = bk.F(0.0), Fs = bk.F(1e-4*h);
            EXPECT_TRUE(std::isfinite(F0));
            EXPECT_LT(F0, 0.0);
            EXPECT_NEAR(F0, Fs, 1e-3*std::abs(F0));
        }
    });
}

// Lattice sums sum_b W_ab dx^D over the regular lattice (the summation density of a
// particle in a uniform bulk is rho0 times this). Not exactly 1: the error is the kernel's
// Fourier transform at the reciprocal lattice vectors (Poisson summation). Measured
// sum - 1:
//                 h = dx                              h = 1.3 dx
//   quintic     1D 0 (M6 B-spline: partition of unity)  1D +1.26e-4
//               2D +6.32e-5  3D -2.00e-5                2D -4.52e-5  3D -1.24e-4
//   wendlandC2  1D +1.56e-2  2D +3.76e-2  3D +3.38e-2   1D +2.49e-3  2D +1.05e-2  3D +9.50e-3
//   wendlandC4  1D +7.81e-3  2D +4.58e-2  3D +6.67e-2   1D +2.33e-3  2D +8.46e-3  3D +8.55e-3
//   cubic       1D 0 (M4 B-spline)                      1D +3.47e-3
//               2D +8.62e-4  3D -2.75e-5                2D -5.32e-5  3D -2.74e-3
// The q_max = 2 kernels with h = dx have only two lattice spacings of support, hence the
// per-cent errors (they want hByDx >= 1.3). Bounds are ~1.3x the measured |sum - 1|
// (1e-13 where it is round-off), so a change of normalisation, shape or dimension (per-cent
// to O(1) effects) fails.
TYPED_TEST(kernelTest, latticeSum)
{
    using K = TypeParam;
    std::array<double, 3> b10, b13;     // [D-1]
    if constexpr (std::is_same_v<K, quintic>) { b10 = {1e-13, 8.5e-5, 2.7e-5}; b13 = {1.7e-4, 6e-5, 1.65e-4}; }
    else if constexpr (std::is_same_v<K, wendlandC2>) { b10 = {2.1e-2, 4.9e-2, 4.4e-2}; b13 = {3.3e-3, 1.4e-2, 1.25e-2}; }
    else if constexpr (std::is_same_v<K, wendlandC4>) { b10 = {1.05e-2, 6e-2, 8.7e-2}; b13 = {3.1e-3, 1.1e-2, 1.1e-2}; }
    else { b10 = {1e-13, 1.15e-3, 3.6e-5}; b13 = {4.6e-3, 7e-5, 3.6e-3}; }
    forEachDim([&](auto dTag)
    {
        constexpr int D = decltype(dTag)::value;
        const double s = latticeSum<K, D>(1.0);
        const double s13 = latticeSum<K, D>(1.3);
        std::printf("[ measure  ] %-10s %dD lattice sum - 1: h = dx %+.3e, h = 1.3 dx %+.3e\n",
                    K::name, D, s - 1, s13 - 1);
        EXPECT_NEAR(s, 1.0, b10[D - 1]) << K::name << " " << D << "D, h = dx";
        EXPECT_NEAR(s13, 1.0, b13[D - 1]) << K::name << " " << D << "D, h = 1.3 dx";
    });
}

// Run-time selection round trip
TEST(kernelSelection, namesAndSupport)
{
    for (const auto& n : kernelNames())
    {
        const kernelType k = kernelTypeFromName(n);
        const std::string back = withKernel(k, [](auto K) { return std::string(decltype(K)::name); });
        EXPECT_EQ(back, n);
        EXPECT_EQ(kernelSupport(k), withKernel(k, [](auto K) { return decltype(K)::qMax; }));
    }
    EXPECT_EQ(kernelSupport(kernelType::quintic), 3.0);
    EXPECT_THROW(kernelTypeFromName("gaussian"), std::invalid_argument);
}
