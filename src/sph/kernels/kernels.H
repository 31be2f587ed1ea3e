/*---------------------------------------------------------------------------*\
  sph4foam: smoothing kernels.

Description
    Each kernel is a small struct of static inline functions of the normalised
    distance q = r/h:
        w(q)      dimensionless shape, zero for q >= qMax
        dwdq(q)   its derivative
        alpha(d)  normalisation in d = 1, 2, 3 dimensions, so that
                  W(r, h) = alpha(d) / h^d * w(r/h) integrates to 1
    Pair loops are templates on the kernel struct: no virtual call per pair.

    quintic     Morris et al. (1997) quintic spline, qMax = 3 (reference paper Eq. 3)
    wendlandC2  Wendland (1995) C2, qMax = 2 (Dehnen and Aly 2012 normalisation)
    wendlandC4  Wendland (1995) C4, qMax = 2
    cubic       Monaghan and Lattanzio (1985) cubic B-spline, qMax = 2

    Wendland's functions depend on the dimension: in 1D they are psi_{3,1} and
    psi_{4,2}, in 2D/3D psi_{4,1} and psi_{5,2} (Wendland 1995); both are given.

Usage (system/sphSchemes)
    kernel      quintic;    // quintic | wendlandC2 | wendlandC4 | cubic
    hByDx       1.0;        // smoothing length over particle spacing
\*---------------------------------------------------------------------------*/
#pragma once

#include "primitives.H"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace sph
{
namespace kernels
{

constexpr scalar pi = 3.14159265358979323846;

inline scalar pow4(scalar x) { const scalar x2 = x*x; return x2*x2; }
inline scalar pow5(scalar x) { const scalar x2 = x*x; return x2*x2*x; }
inline scalar pow6(scalar x) { const scalar x3 = x*x*x; return x3*x3; }

// The shapes are written without branches (max(0, .) terms), so that pair loops
// over many neighbours vectorise; values equal the piecewise definitions.

//- max(x, 0) as arithmetic: x + |x| is 2x or +0, both exact, so the same bits as
//  std::max for every x but -0 (which 1 - q/2 never is). GCC jump-threads the
//  powers of a std::max into a branch, and a branch with arithmetic is not
//  if-converted under trapping math: the batch loop of the list build did not
//  vectorise. Used in Wendland C2 only, whose products are by 2 and 1/2 (exact),
//  so contracting to fma cannot change its bits in any loop; the other shapes keep
//  std::max, their code (and so their contraction to fma) as before.
inline scalar clip0(scalar x) { return 0.5*(x + std::fabs(x)); }

struct quintic
{
    static constexpr const char* name = "quintic";
    static constexpr scalar qMax = 3;

    static scalar w(scalar q)
    {
        const scalar a = std::max(3 - q, scalar(0)), b = std::max(2 - q, scalar(0)), c = std::max(1 - q, scalar(0));
        return pow5(a) - 6*pow5(b) + 15*pow5(c);
    }
    static scalar dwdq(scalar q)
    {
        const scalar a = std::max(3 - q, scalar(0)), b = std::max(2 - q, scalar(0)), c = std::max(1 - q, scalar(0));
        return -5*pow4(a) + 30*pow4(b) - 75*pow4(c);
    }
    //- both at once, sharing the powers
    static void wAndDwdq(scalar q, scalar& w, scalar& dw)
    {
        const scalar a = std::max(3 - q, scalar(0)), b = std::max(2 - q, scalar(0)), c = std::max(1 - q, scalar(0));
        const scalar a4 = pow4(a), b4 = pow4(b), c4 = pow4(c);
        w = a4*a - 6*(b4*b) + 15*(c4*c);
        dw = -5*a4 + 30*b4 - 75*c4;
    }
    static scalar alpha(int d)
    {
        return d == 1 ? 1.0/120 : (d == 2 ? 7.0/(478*pi) : 1.0/(120*pi));
    }
};

struct wendlandC2
{
    static constexpr const char* name = "wendlandC2";
    static constexpr scalar qMax = 2;

    // 2D/3D: (1 - q/2)^4 (2q + 1); 1D: (1 - q/2)^3 (1.5q + 1)
    template<int D> static scalar wd(scalar q)
    {
        const scalar t = std::max(1 - 0.5*q, scalar(0));
        if constexpr (D == 1) return t*t*t*(1.5*q + 1);
        else return pow4(t)*(2*q + 1);
    }
    template<int D> static scalar dwdqd(scalar q)
    {
        const scalar t = std::max(1 - 0.5*q, scalar(0));
        if constexpr (D == 1) return -3*q*t*t;
        else return -5*q*t*t*t;
    }
    static scalar w(scalar q) { return wd<3>(q); }
    static scalar dwdq(scalar q) { return dwdqd<3>(q); }
    static void wAndDwdq(scalar q, scalar& w, scalar& dw)
    {
        const scalar t = clip0(1 - 0.5*q), t3 = t*t*t;
        w = t3*t*(2*q + 1);
        dw = -5*q*t3;
    }
    static scalar alpha(int d)
    {
        return d == 1 ? 5.0/8 : (d == 2 ? 7.0/(4*pi) : 21.0/(16*pi));
    }
};

struct wendlandC4
{
    static constexpr const char* name = "wendlandC4";
    static constexpr scalar qMax = 2;

    // 2D/3D: (1 - q/2)^6 (35/12 q^2 + 3q + 1); 1D: (1 - q/2)^5 (2q^2 + 2.5q + 1)
    template<int D> static scalar wd(scalar q)
    {
        const scalar t = std::max(1 - 0.5*q, scalar(0));
        if constexpr (D == 1) return pow5(t)*(2*q*q + 2.5*q + 1);
        else return pow6(t)*((35.0/12)*q*q + 3*q + 1);
    }
    template<int D> static scalar dwdqd(scalar q)
    {
        const scalar t = std::max(1 - 0.5*q, scalar(0));
        if constexpr (D == 1) return -3.5*q*(1 + 2*q)*pow4(t);
        else return -(14.0/3)*q*(1 + 2.5*q)*pow5(t);
    }
    static scalar w(scalar q) { return wd<3>(q); }
    static scalar dwdq(scalar q) { return dwdqd<3>(q); }
    static void wAndDwdq(scalar q, scalar& w, scalar& dw)
    {
        const scalar t = std::max(1 - 0.5*q, scalar(0)), t5 = pow5(t);
        w = t5*t*((35.0/12)*q*q + 3*q + 1);
        dw = -(14.0/3)*q*(1 + 2.5*q)*t5;
    }
    static scalar alpha(int d)
    {
        return d == 1 ? 3.0/4 : (d == 2 ? 9.0/(4*pi) : 495.0/(256*pi));
    }
};

struct cubic
{
    static constexpr const char* name = "cubic";
    static constexpr scalar qMax = 2;

    // 1/4 (2 - q)^3 - (1 - q)^3 with each bracket clipped at 0
    static scalar w(scalar q)
    {
        const scalar a = std::max(2 - q, scalar(0)), b = std::max(1 - q, scalar(0));
        return 0.25*a*a*a - b*b*b;
    }
    static scalar dwdq(scalar q)
    {
        const scalar a = std::max(2 - q, scalar(0)), b = std::max(1 - q, scalar(0));
        return -0.75*a*a + 3*b*b;
    }
    static void wAndDwdq(scalar q, scalar& w, scalar& dw)
    {
        const scalar a = std::max(2 - q, scalar(0)), b = std::max(1 - q, scalar(0));
        w = 0.25*a*a*a - b*b*b;
        dw = -0.75*a*a + 3*b*b;
    }
    static scalar alpha(int d)
    {
        return d == 1 ? 2.0/3 : (d == 2 ? 10.0/(7*pi) : 1.0/pi);
    }
};

//- The 1D forms where they differ (Wendland); the default is the 2D/3D shape
template<class K, int D> scalar wOf(scalar q) { return K::w(q); }
template<class K, int D> scalar dwdqOf(scalar q) { return K::dwdq(q); }
template<> inline scalar wOf<wendlandC2, 1>(scalar q) { return wendlandC2::wd<1>(q); }
template<> inline scalar dwdqOf<wendlandC2, 1>(scalar q) { return wendlandC2::dwdqd<1>(q); }
template<> inline scalar wOf<wendlandC4, 1>(scalar q) { return wendlandC4::wd<1>(q); }
template<> inline scalar dwdqOf<wendlandC4, 1>(scalar q) { return wendlandC4::dwdqd<1>(q); }

} // namespace kernels

//- A kernel bound to a dimension and smoothing length: the form pair loops use.
//  W(r) = aW * w(q); gradW = F(r) * r_ab with F = aF * dwdq(q) / q   (F <= 0)
template<class K, int D>
struct boundKernel
{
    scalar h = 1, invH = 1, R = 1, R2 = 1, aW = 1, aF = 1;

    explicit boundKernel(scalar hh)
        : h(hh), invH(1/hh), R(K::qMax*hh), R2(R*R)
    {
        scalar hd = 1;
        for (int i = 0; i < D; ++i) hd *= hh;
        aW = K::alpha(D)/hd;
        aF = aW/(hh*hh);
    }
    scalar W(scalar r) const { return aW*kernels::wOf<K, D>(r*invH); }
    //- (dW/dr)/r, finite at r = 0 for the kernels here (dw/dq ~ q near 0)
    scalar F(scalar r) const
    {
        const scalar q = r*invH;
        if (q < 1e-12) return aF*(kernels::dwdqOf<K, D>(1e-6)/1e-6);
        return aF*kernels::dwdqOf<K, D>(q)/q;
    }
    scalar W0() const { return aW*kernels::wOf<K, D>(0); }

    //- W and F together (2D/3D shapes), for r in (0, R]
    void WF(scalar r, scalar& W, scalar& F) const
    {
        const scalar q = r*invH;
        scalar w, dw;
        K::wAndDwdq(q, w, dw);
        W = aW*w;
        F = aF*dw/std::max(q, scalar(1e-12));   // coincident particles: no force
    }
};

//- Run-time selection: kernel names in the registry, and dispatch to a functor
//  templated on the kernel struct (the selection happens once, not per pair).
enum class kernelType { quintic, wendlandC2, wendlandC4, cubic };

const std::vector<std::string>& kernelNames();

//- Lattice sum S4 = sum_b F(r_b) x_b^2 y_b^2 / (r_b^2 + eta^2) over a unit
//  square/cubic lattice (dx = 1, V = 1, h = hByDx, eta = etaByH h), b != 0.
//  The continuum integral is -1/(dim + 2), so K = 2 (dim + 2) = -2/S4 makes
//  Cleary's operator exact for shear; on a coarse lattice (h = dx) the sum
//  falls short, which makes Cleary's viscous operator under-viscous in shear.
scalar latticeShearMoment(kernelType k, int dim, scalar hByDx, scalar etaByH);
kernelType kernelTypeFromName(const std::string& name);   // throws std::invalid_argument
scalar kernelSupport(kernelType k);                        // qMax

template<class Fn>
decltype(auto) withKernel(kernelType k, Fn&& fn)
{
    switch (k)
    {
        case kernelType::wendlandC2: return fn(kernels::wendlandC2{});
        case kernelType::wendlandC4: return fn(kernels::wendlandC4{});
        case kernelType::cubic: return fn(kernels::cubic{});
        case kernelType::quintic: default: return fn(kernels::quintic{});
    }
}

} // namespace sph
