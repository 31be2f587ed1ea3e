// sph4foam: the curvature pass (curvature.H).
#include "curvature.H"
#include "pairLoop.H"
#include "passInstances.H"

#include <cmath>

namespace sph
{

namespace
{
//- Inverse of a symmetric D x D matrix (D = 2, 3); false when (near) singular
template<int D>
bool invertSymmetric(const scalar (&M)[3][3], scalar (&Mi)[3][3])
{
    if (D == 2)
    {
        const scalar det = M[0][0]*M[1][1] - M[0][1]*M[1][0];
        const scalar scale = M[0][0]*M[0][0] + M[1][1]*M[1][1];
        if (!(std::abs(det) > 1e-6*scale)) return false;
        Mi[0][0] = M[1][1]/det; Mi[1][1] = M[0][0]/det;
        Mi[0][1] = -M[0][1]/det; Mi[1][0] = -M[1][0]/det;
        return true;
    }
    const scalar c00 = M[1][1]*M[2][2] - M[1][2]*M[2][1];
    const scalar c01 = M[1][2]*M[2][0] - M[1][0]*M[2][2];
    const scalar c02 = M[1][0]*M[2][1] - M[1][1]*M[2][0];
    const scalar det = M[0][0]*c00 + M[0][1]*c01 + M[0][2]*c02;
    const scalar tr = std::abs(M[0][0]) + std::abs(M[1][1]) + std::abs(M[2][2]);
    if (!(std::abs(det) > 1e-9*tr*tr*tr)) return false;
    Mi[0][0] = c00/det; Mi[1][0] = c01/det; Mi[2][0] = c02/det;
    Mi[0][1] = (M[0][2]*M[2][1] - M[0][1]*M[2][2])/det;
    Mi[1][1] = (M[0][0]*M[2][2] - M[0][2]*M[2][0])/det;
    Mi[2][1] = (M[0][1]*M[2][0] - M[0][0]*M[2][1])/det;
    Mi[0][2] = (M[0][1]*M[1][2] - M[0][2]*M[1][1])/det;
    Mi[1][2] = (M[0][2]*M[1][0] - M[0][0]*M[1][2])/det;
    Mi[2][2] = (M[0][0]*M[1][1] - M[0][1]*M[1][0])/det;
    return true;
}
}

template<int D>
void curvaturePass(const cellList& cells, const particleFields& P, bool corrected, interfaceFields& f)
{
    struct sums { scalar num = 0, den = 0; scalar M[3][3] = {}, G[3][3] = {}; };
    forEachPair<D>(cells, P, loopOptions{owners::notWall, listSegment::fluidNeighbours, true, 0},
        arrayPositions(P), [&](std::size_t a) { return f.hasNormal(a); },
        [&](std::size_t) { return sums(); },
        [&](sums& s, std::size_t a, const neighbour& nb, auto)
        {
            const std::uint32_t b = nb.b;
            if (!f.hasNormal(b)) return;
            const scalar sb = P.phase[b] == P.phase[a] ? 1 : -1;
            const scalar dx = nb.dx, dy = nb.dy, dz = nb.dz;
            const scalar FV = nb.value*P.V[b];
            const scalar dn[3] = {f.nx[a] - sb*f.nx[b], f.ny[a] - sb*f.ny[b], f.nz[a] - sb*f.nz[b]};
            const scalar r[3] = {dx, dy, dz};
            s.num += (dn[0]*dx + dn[1]*dy + dn[2]*dz)*FV;
            s.den += (dx*dx + dy*dy + dz*dz)*FV;
            if (corrected)
                for (int i = 0; i < D; ++i)
                    for (int k = 0; k < D; ++k) { s.M[i][k] += FV*r[i]*r[k]; s.G[i][k] += FV*dn[i]*r[k]; }
        },
        [&](std::size_t a, const sums& s)
        {
            // sum (n_a - n_b).grad W V = -div n (times the normalisation), sum r.grad W V = -N
            f.kappa[a] = s.den != 0 ? -D*s.num/s.den : 0;
            if (!corrected) return;
            scalar Mi[3][3] = {};
            if (invertSymmetric<D>(s.M, Mi))
            {
                scalar divn = 0;
                for (int i = 0; i < D; ++i) for (int k = 0; k < D; ++k) divn += s.G[i][k]*Mi[k][i];
                f.kappa[a] = -divn;
            }
        });
}

#define SPH_INSTANCE(D) template void curvaturePass<D>(const cellList&, const particleFields&, bool, interfaceFields&);
SPH_PASS_DIMS(SPH_INSTANCE)
#undef SPH_INSTANCE

} // namespace sph
