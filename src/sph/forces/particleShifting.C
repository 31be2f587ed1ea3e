// sph4foam: particle shifting after the corrector (particleShifting.H).
#include "particleShifting.H"

#include <cmath>

namespace sph
{

void shiftParticles(particleFields& P, const sphModel& model, const std::vector<scalar>& gradC, scalar dt)
{
    const scalar A = model.shifting.coefficient, h = model.h, maxDr = model.shifting.maxShift*model.dx;
    #pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P.nOwned; ++i)
    {
        if (P.kind[i] != std::int32_t(particleKind::fluid) || 3*i + 2 >= gradC.size()) continue;
        const scalar u = std::sqrt(P.ux[i]*P.ux[i] + P.uy[i]*P.uy[i] + P.uz[i]*P.uz[i]);
        const scalar D = A*h*u*dt;
        scalar sx = -D*gradC[3*i], sy = -D*gradC[3*i + 1], sz = model.dim == 3 ? -D*gradC[3*i + 2] : scalar(0);
        const scalar s = std::sqrt(sx*sx + sy*sy + sz*sz);
        if (s > maxDr) { const scalar f = maxDr/s; sx *= f; sy *= f; sz *= f; }
        P.x[i] += sx; P.y[i] += sy; P.z[i] += sz;
    }
}

} // namespace sph
