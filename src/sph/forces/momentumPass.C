// sph4foam: the momentum pass (momentumPass.H): the packed neighbour state and
// the force loop.
#include "momentumPass.H"
#include "passInstances.H"

namespace sph
{

namespace
{

template<int D>
void forceLoop(const cellList& cells, particleFields& P, const sphModel& model, const interfaceFields& iface,
               momentumState& out)
{
    const bool blending = model.interfaceBlending;
    const scalar inv3h = 1/(3*model.h);
    out.nearWall.assign(P.nOwned, 0);
    out.stranded.assign(P.nOwned, 0);
    const bool visc = model.viscosity;
    const bool continuity = model.density == densityMode::continuity;
    const bool diffusion = continuity && model.diffusion != densityDiffusion::none;
    const bool fourtakas = model.diffusion == densityDiffusion::fourtakas;
    // a model filled in code may leave K unset: the paper's continuum value then
    const scalar Kv = model.clearyK > 0 ? model.clearyK : pairTerms::clearyK(D);
    const scalar eta2 = 0.01*model.h*model.h;
    const Vec3 g = model.g;
    const bool huAdams = model.pressureForce == "HuAdams";
    const bool surfaceTension = model.surfaceTension.on;
    const scalar diffBase = 2*model.delta*model.h;
    const bool shifting = model.shifting.on;
    if (shifting) out.gradC.assign(3*P.nOwned, 0);
    const packedState* __restrict pk = out.pack.data();
    const std::size_t n = P.nOwned;

    // dynamic: walls and fluid differ in cost; each particle's sum is its own, so the
    // result does not depend on the schedule
    #pragma omp parallel for schedule(dynamic, 256)
    for (std::size_t a = 0; a < n; ++a)
    {
        if (P.kind[a] != std::int32_t(particleKind::fluid)) continue;
        const packedState A = pk[a];
        const taitEoS& eos = model.phases[P.phase[a]].eos;
        const scalar diffCoeff = diffBase*eos.c;
        const std::uint32_t* nb = cells.begin(a);
        const scalar* Fv = cells.values(a);
        const std::size_t m = std::size_t(cells.end(a) - nb), mF = cells.nFluidNeighbours(a);
        scalar fx = 0, fy = 0, fz = 0, dr = 0, cx = 0, cy = 0, cz = 0;
        label sameFluid = 0;

        // One body for both segments of a's list, each branch-free: the fluid
        // neighbours (pressure, viscosity, continuity, density diffusion), then the
        // walls (pressure, no-slip viscosity with B.nu = 1 no-slip / 0 free-slip,
        // continuity).
        const scalar muWall = A.rho*A.nu;
        auto segment = [&](std::size_t j0, std::size_t j1, auto fluidTag)
        {
            constexpr bool fluidB = decltype(fluidTag)::value;
            for (std::size_t j = j0; j < j1; ++j)
            {
                const packedState& B = pk[nb[j]];
                const scalar F = Fv[j];
                const scalar dx = A.x - B.x, dy = A.y - B.y, dz = D == 3 ? A.z - B.z : scalar(0);
                const scalar r2 = dx*dx + dy*dy + dz*dz;
                const scalar VaVb = A.V*B.V;
                scalar s = huAdams ? pairTerms::pressureHuAdams(A.V, B.V, A.rho, B.rho, A.p, B.p, F)
                         : (fluidB && blending)
                               ? pairTerms::pressureBlended(VaVb, A.p, B.p, A.dist, B.dist, inv3h, F)
                               : pairTerms::pressure(VaVb, A.p, B.p, F);
                const scalar uabr = (A.ux - B.ux)*dx + (A.uy - B.uy)*dy + (D == 3 ? (A.uz - B.uz)*dz : scalar(0));
                if (visc)
                {
                    const scalar mu = fluidB ? pairTerms::meanViscosity(A.rho, B.rho, A.nu, B.nu) : muWall*B.nu;
                    s += pairTerms::viscous(Kv, VaVb, mu, uabr, r2, eta2, F);
                }
                fx += s*dx; fy += s*dy; fz += s*dz;
                if (shifting) { const scalar c = B.V*F; cx += c*dx; cy += c*dy; cz += c*dz; }
                if (fluidB) sameFluid += B.phase == A.phase;
                if (continuity)
                {
                    dr += pairTerms::continuity(A.rho, B.V, uabr, F);
                    // delta-SPH within a phase only: across an interface the density jump is physical
                    if (fluidB && diffusion && B.phase == A.phase)
                    {
                        scalar drho = B.rho - A.rho;
                        // hydrostatic density difference between b and a: p_b - p_a = rho0 g.(r_b - r_a)
                        if (fourtakas) drho -= eos.hydrostaticDensityDifference(-eos.rho0*(g.x*dx + g.y*dy + g.z*dz));
                        dr += pairTerms::densityDiffusion(diffCoeff, B.V, drho, F);
                    }
                }
            }
        };
        segment(0, mF, std::true_type{});
        segment(mF, m, std::false_type{});
        const scalar invM = 1/P.m[a];
        scalar stx = 0, sty = 0, stz = 0;   // surface tension: sigma kappa grad c / rho
        if (surfaceTension)
        {
            const scalar f = iface.sigma[a]*iface.kappa[a]/A.rho;
            stx = f*iface.gcx[a]; sty = f*iface.gcy[a]; stz = f*iface.gcz[a];
        }
        P.ax[a] = fx*invM + g.x + stx;
        P.ay[a] = fy*invM + g.y + sty;
        P.az[a] = D == 3 ? fz*invM + g.z + stz : scalar(0);
        P.drho[a] = continuity ? dr : 0;
        out.nearWall[a] = m > mF;
        out.stranded[a] = mF > 0 && sameFluid == 0;
        if (shifting) { out.gradC[3*a] = cx; out.gradC[3*a + 1] = cy; out.gradC[3*a + 2] = cz; }
    }
}

} // namespace

template<int D>
void momentumPass(const cellList& cells, particleFields& P, const sphModel& model, const interfaceFields& iface,
                  const std::vector<scalar>& nuOf, momentumState& out)
{
    // the packed neighbour state; for walls 'nu' holds 1 for no-slip, 0 for free-slip
    const std::size_t nAll = P.size();
    const bool blending = model.interfaceBlending;
    out.pack.resize(nAll);
    std::vector<scalar> wallNoSlip(model.walls.size(), 1);
    for (std::size_t i = 0; i < model.walls.size(); ++i)
        wallNoSlip[i] = model.walls[i].type == wallBoundary::noSlip ? 1 : 0;
    #pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nAll; ++i)
    {
        const bool fluid = P.kind[i] != std::int32_t(particleKind::wall);   // buffers: their phase's nu
        out.pack[i] = {P.xp[i], P.yp[i], P.zp[i], P.uxp[i], P.uyp[i], P.uzp[i], P.p[i], P.V[i], P.rhop[i],
                       fluid ? nuOf[P.phase[i]] : (P.patch[i] >= 0 ? wallNoSlip[P.patch[i]] : 1),
                       blending ? iface.dist[i] : scalar(0), scalar(P.phase[i])};
    }
    forceLoop<D>(cells, P, model, iface, out);
}

#define SPH_INSTANCE(D) \
    template void momentumPass<D>(const cellList&, particleFields&, const sphModel&, const interfaceFields&, \
                                  const std::vector<scalar>&, momentumState&);
SPH_PASS_DIMS(SPH_INSTANCE)
#undef SPH_INSTANCE

} // namespace sph
