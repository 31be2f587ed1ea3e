/*---------------------------------------------------------------------------*\
  sph4foam: SPH differential operators on a scalar field (docs/formulation.md section 3,
  paper Eq. 4a/4b), written with the pair-loop engine (pairLoop.H).

Description
    Conventions as in pairTerms.H: r_ab = r_a - r_b, grad_a W_ab = F_ab r_ab with
    F = (dW/dr)/r <= 0 (boundKernel::F), so grad_a W_ab points from a towards b.
    Volumes are P.V, positions the predicted ones (xp, yp, zp), which is what the
    pair loop hands over. Only owned particles of the requested kind (default:
    fluid) are evaluated; results for other particles are set to zero. Neighbour
    lists must be current (cellList::buildNeighbourLists) and the field f must
    hold values for ghosts too (f.size() >= P.size()).

    sphGradient            (Eq. 4a as written)
        grad f_a = sum_b V_b (f_b + f_a) grad_a W_ab
      With the sign conventions above this IS +grad f (not -grad f): the f_b part
      is the derivative of the interpolant sum_b V_b f_b W(r - r_b), and the f_a
      part adds 2 f_a sum_b V_b grad_a W_ab, which vanishes only where the
      neighbourhood is symmetric (a full regular lattice). So Eq. 4a reproduces
      grad f in the bulk of a regular lattice, but it is not zeroth-order
      consistent: on a disordered distribution, or next to a free surface, it
      carries an error proportional to f_a itself (a constant field has a
      non-zero "gradient"). It is the form of the pressure force (Eq. 8a), where
      that symmetric form is wanted for momentum conservation.

    sphGradientDifference  (the difference form)
        grad f_a = sum_b V_b (f_b - f_a) grad_a W_ab
      Exact zero for a constant field on any particle distribution; identical to
      Eq. 4a on a symmetric lattice.

      For a linear field both give  C_g grad f  on a regular lattice, with the lattice
      constant C_g = -sum_b V_b F_ab x_ab^2 (the continuous limit of which is exactly 1:
      int F r (x) r dV = -I). C_g differs from 1 by the lattice quadrature error of that
      moment (measured in testOperators, quintic, h = dx: C_g - 1 = +8.0e-4 in 2D,
      +1.0e-3 in 3D), so on a lattice the gradient of a linear field is exact only up to
      that constant factor, not to round-off.

    sphLaplacian  (Brookshaw 1985 / Cleary and Monaghan 1999)
        lap f_a = 2 sum_b V_b (f_a - f_b) (r_ab . grad_a W_ab)/(r_ab^2 + eta^2),
        eta = 0.1 h by default
      Its continuous limit is C_L lap f with C_L = -(1/N) int F r^4/(r^2 + eta^2) dV,
      below 1 because of eta (the eta^2 regularisation removes a fixed fraction of the
      kernel moment; quintic: C_L - 1 = -9.3e-3 in 2D, -6.6e-3 in 3D); on a lattice the
      discrete C_L (the value obtained for lap(x^2) / 2) also carries the lattice
      quadrature error (quintic, h = dx: -6.0e-3 in 2D, -4.6e-3 in 3D). For h/dx fixed
      the operator therefore converges, as dx -> 0, to C_L lap f (at second order in
      k h for a Fourier mode k), not to lap f itself. This scalar form involves only the
      second moments of the lattice, which are isotropic on a square/cubic lattice; the
      vector Cleary term (Eq. 8b) for a shear flow involves the mixed fourth moment
      sum F x^2 y^2/(r^2 + eta^2), which on the h = dx lattice is 17 % (2D) / 12 % (3D)
      below its continuum value (testMomentum).

Usage
    sphGradient(cells, P, kern, f, grad);            // grad.size() becomes P.nOwned
    sphLaplacian(cells, P, kern, f, lap);            // lap.size() becomes P.nOwned
\*---------------------------------------------------------------------------*/
#pragma once

#include "kernels.H"
#include "pairLoop.H"

#include <cmath>
#include <vector>

namespace sph
{

namespace operatorsDetail
{
//- grad f_a = sum_b V_b (f_b + sign f_a) grad_a W_ab; sign = +1 (Eq. 4a) or -1 (difference)
template<class K, int D>
void gradientSigned(const cellList& cells, const particleFields& P, const boundKernel<K, D>& kern,
                    const std::vector<scalar>& f, std::vector<Vec3>& grad, scalar sign, particleKind kind)
{
    grad.assign(P.nOwned, Vec3());
    const scalar* __restrict V = P.V.data();
    const scalar* __restrict fv = f.data();
    pairLoop<D>(cells, P, kind,
        [&](std::size_t) { return Vec3(); },
        [&](Vec3& acc, std::size_t a, std::uint32_t b, scalar dx, scalar dy, scalar dz, scalar r2)
        {
            const scalar s = V[b]*(fv[b] + sign*fv[a])*kern.F(std::sqrt(r2));
            acc.x += s*dx; acc.y += s*dy; acc.z += s*dz;
        },
        [&](std::size_t a, const Vec3& acc) { grad[a] = acc; });
}
} // namespace operatorsDetail

//- Eq. 4a: grad f_a = sum_b V_b (f_b + f_a) grad_a W_ab (= +grad f on a regular lattice; see above)
template<class K, int D>
void sphGradient(const cellList& cells, const particleFields& P, const boundKernel<K, D>& kern,
                 const std::vector<scalar>& f, std::vector<Vec3>& grad,
                 particleKind kind = particleKind::fluid)
{
    operatorsDetail::gradientSigned(cells, P, kern, f, grad, scalar(1), kind);
}

//- Difference form: grad f_a = sum_b V_b (f_b - f_a) grad_a W_ab (zero for constants)
template<class K, int D>
void sphGradientDifference(const cellList& cells, const particleFields& P, const boundKernel<K, D>& kern,
                           const std::vector<scalar>& f, std::vector<Vec3>& grad,
                           particleKind kind = particleKind::fluid)
{
    operatorsDetail::gradientSigned(cells, P, kern, f, grad, scalar(-1), kind);
}

//- Brookshaw / Cleary-Monaghan Laplacian, eta = etaByH * h (default 0.1 h)
template<class K, int D>
void sphLaplacian(const cellList& cells, const particleFields& P, const boundKernel<K, D>& kern,
                  const std::vector<scalar>& f, std::vector<scalar>& lap,
                  particleKind kind = particleKind::fluid, scalar etaByH = 0.1)
{
    lap.assign(P.nOwned, scalar(0));
    const scalar eta2 = etaByH*etaByH*kern.h*kern.h;
    const scalar* __restrict V = P.V.data();
    const scalar* __restrict fv = f.data();
    pairLoop<D>(cells, P, kind,
        [&](std::size_t) { return scalar(0); },
        [&](scalar& acc, std::size_t a, std::uint32_t b, scalar, scalar, scalar, scalar r2)
        {
            // r_ab . grad_a W_ab = F r_ab^2
            acc += V[b]*(fv[a] - fv[b])*(kern.F(std::sqrt(r2))*r2)/(r2 + eta2);
        },
        [&](std::size_t a, scalar acc) { lap[a] = 2*acc; });
}

} // namespace sph
