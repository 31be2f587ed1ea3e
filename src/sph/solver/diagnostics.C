// sph4foam: the step statistics and the blow-up checks (diagnostics.H).
#include "diagnostics.H"
#include "Pstream.H"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sph
{

void computeStatistics(const sphModel& model, const particleFields& P, const std::vector<std::uint8_t>& stranded,
                       const std::vector<scalar>& cOf, long long mirrorRequests, stepStatistics& stats)
{
    const std::size_t n = P.nOwned;
    label nF = 0, nW = 0, nBad = 0, nIn = 0, nOut = 0;
    long long firstBad = std::numeric_limits<long long>::max();     // the lowest id of a bad state
    scalar maxU2 = 0, maxA2 = 0, ke = 0, minR = 1e300, maxR = -1e300, maxMa = 0;
    #pragma omp parallel for reduction(+ : nF, nW, ke, nBad, nIn, nOut) reduction(max : maxU2, maxA2, maxR, maxMa) \
        reduction(min : minR, firstBad)
    for (std::size_t i = 0; i < n; ++i)
    {
        if (P.kind[i] == std::int32_t(particleKind::wall)) { ++nW; continue; }
        if (P.kind[i] == std::int32_t(particleKind::inletBuffer)) { ++nIn; continue; }
        if (P.kind[i] == std::int32_t(particleKind::outletBuffer))
        {
            // an outlet buffer particle moves freely: a non-finite one is a blow-up too
            ++nOut;
            if (!std::isfinite(P.x[i] + P.y[i] + P.z[i] + P.ux[i] + P.uy[i] + P.uz[i]))
            {
                ++nBad;
                firstBad = std::min<long long>(firstBad, P.id[i]);
            }
            continue;
        }
        if (P.kind[i] != std::int32_t(particleKind::fluid)) continue;
        ++nF;
        const scalar u2 = P.ux[i]*P.ux[i] + P.uy[i]*P.uy[i] + P.uz[i]*P.uz[i];
        const scalar a2 = P.ax[i]*P.ax[i] + P.ay[i]*P.ay[i] + P.az[i]*P.az[i];
        const scalar rr = P.rho[i]/model.phases[P.phase[i]].eos.rho0;
        if (!std::isfinite(u2 + a2 + rr + P.m[i] + P.x[i] + P.y[i] + P.z[i]) || !(rr > 0) || !(P.m[i] > 0))
        {
            ++nBad;
            firstBad = std::min<long long>(firstBad, P.id[i]);
            continue;
        }
        maxU2 = std::max(maxU2, u2);
        maxA2 = std::max(maxA2, a2);
        maxMa = std::max(maxMa, std::sqrt(u2)/cOf[P.phase[i]]);
        ke += 0.5*P.m[i]*u2;
        minR = std::min(minR, rr);
        maxR = std::max(maxR, rr);
    }
    const std::size_t nPh = model.phases.size();
    std::vector<long long> cnt(9 + 2*nPh, 0);
    cnt[0] = nF; cnt[1] = nW; cnt[2] = nBad; cnt[3] = nIn; cnt[4] = nOut;
    cnt[5] = stats.nGhost; cnt[6] = (long long)stats.nPairs; cnt[7 + 2*nPh] = stats.nRemoteGhosts;
    cnt[8 + 2*nPh] = mirrorRequests;
    std::vector<double> ext(6 + nPh, 0);    // extrema: reduced together below
    for (std::size_t i = 0; i < n; ++i)
    {
        if (P.kind[i] != std::int32_t(particleKind::fluid)) continue;
        ++cnt[7 + P.phase[i]];
        if (i < stranded.size() && stranded[i]) ++cnt[7 + nPh + P.phase[i]];
        const scalar u2 = P.ux[i]*P.ux[i] + P.uy[i]*P.uy[i] + P.uz[i]*P.uz[i];
        if (std::isfinite(u2)) ext[6 + P.phase[i]] = std::max(ext[6 + P.phase[i]], u2);
    }
    // over all ranks: counts exactly, extrema exactly, the kinetic energy (a
    // logged figure) in MPI's order
    Pstream::reduceSum(cnt);
    ext[0] = maxU2; ext[1] = maxA2; ext[2] = maxR; ext[3] = maxMa; ext[4] = -minR;
    ext[5] = nBad ? -double(firstBad) : -1e300;     // the lowest id, as a max
    Pstream::reduceMax(ext);
    stats.maxUOfPhase.assign(nPh, 0);
    for (std::size_t k = 0; k < nPh; ++k) stats.maxUOfPhase[k] = std::sqrt(ext[6 + k]);
    stats.firstNonFinite = ext[5] > -1e300 ? label(-ext[5]) : -1;
    maxU2 = ext[0]; maxA2 = ext[1]; maxR = ext[2]; maxMa = ext[3]; minR = -ext[4];
    ke = Pstream::reduceSumLog(ke);
    nF = label(cnt[0]);
    stats.nFluid = nF; stats.nWall = label(cnt[1]); stats.nNonFinite = label(cnt[2]);
    stats.nInletBuffer = label(cnt[3]); stats.nOutletBuffer = label(cnt[4]);
    stats.nGhost = label(cnt[5]); stats.nPairs = std::size_t(cnt[6]);
    stats.nRemoteGhosts = label(cnt[7 + 2*nPh]);
    stats.nMirrorRequestsTotal += label(cnt[8 + 2*nPh]);
    stats.nStranded.assign(nPh, 0);
    stats.nOfPhase.assign(nPh, 0);
    for (std::size_t k = 0; k < nPh; ++k)
    {
        stats.nOfPhase[k] = label(cnt[7 + k]);
        stats.nStranded[k] = label(cnt[7 + nPh + k]);
    }
    stats.maxU = std::sqrt(maxU2); stats.maxA = std::sqrt(maxA2);
    stats.kineticEnergy = ke;
    stats.minRho = nF ? minR : 1; stats.maxRho = nF ? maxR : 1;
    stats.maxMach = maxMa;
}

label fastestParticle(const particleFields& P, const std::vector<scalar>& cOf, scalar maxMach)
{
    label found = -1;
    for (std::size_t i = 0; i < P.nOwned && found < 0; ++i)
        if (P.kind[i] == std::int32_t(particleKind::fluid)
            && std::sqrt(P.ux[i]*P.ux[i] + P.uy[i]*P.uy[i] + P.uz[i]*P.uz[i])/cOf[P.phase[i]] == maxMach)
            found = P.id[i];
    return label(Pstream::reduceMax(double(found)));
}

void checkStability(const sphModel& model, const particleFields& P, const stepStatistics& stats,
                    const std::vector<scalar>& cOf, scalar time, scalar dtStable, scalar dtReference,
                    const std::string& lastWrite)
{
    const auto& bu = model.blowUp;
    const std::string restart = "The last complete time is " + lastWrite + " (written before the blow-up, "
        "intact): restart from it (startFrom latestTime) after the change.";
    if (stats.nNonFinite)
        fatalError(msg() << stats.nNonFinite << " fluid particles (the first: id " << stats.firstNonFinite
                   << ") have a NaN, infinite or non-positive state (position, velocity, acceleration, density "
                   "or mass) at time " << time << ": the run has blown up. Reduce C1..C4 or maxDeltaT in "
                   "system/sphSchemes, check the speeds of sound and gravity in constant/ against the flow "
                   "(c >= 10 |u|max), and the start file. " << restart, "sphSolver::checkStability");
    if (stats.nLeftStep)
    {
        const auto& l = stats.firstLeaver;
        static const char* faces[6] = {"x min", "x max", "y min", "y max", "z min", "z max"};
        const scalar u = std::sqrt(l.ux*l.ux + l.uy*l.uy + l.uz*l.uz);
        fatalError(msg() << stats.nLeftStep << " fluid particles left the domain box at time " << time
                   << " (the first: id " << l.id << " of phase " << model.phases[std::size_t(l.phase)].name
                   << ", through the " << faces[l.face] << " face at (" << l.x << " " << l.y << " " << l.z
                   << ") with |u| = " << u << ", Mach " << u/cOf[std::size_t(l.phase)] << "). The case has no "
                   "outlet, so a particle can only leave through a wall: the walls leak (too few layers, a gap in "
                   "the geometry) or the run is blowing up. Check the walls in system/sphSetParticlesDict and reduce "
                   "C1..C4 or maxDeltaT in system/sphSchemes; if the scene is open and particles may leave, set "
                   "blowUp { leavingDomain remove; } in system/sphSchemes. " << restart, "sphSolver::checkStability");
    }
    if (stats.maxMach > bu.maxMach)
        fatalError(msg() << "Particle " << fastestParticle(P, cOf, stats.maxMach) << " moves at Mach " << stats.maxMach
                   << " (|u|/c of its phase), above blowUp.maxMach " << bu.maxMach << " of system/sphSchemes: "
                   "the weakly-compressible model does not hold, the run is blowing up. Raise the phase's c in "
                   "constant/phaseProperties (c >= 10 |u|max) or reduce C1..C4. " << restart,
                   "sphSolver::checkStability");
    if (model.phases.size() > 1)
        for (std::size_t k = 0; k < stats.nStranded.size(); ++k)
            if (stats.nOfPhase[k] > 0 && stats.nStranded[k] > bu.maxStrandedFraction*stats.nOfPhase[k])
                fatalError(msg() << stats.nStranded[k] << " of the " << stats.nOfPhase[k] << " particles of phase "
                           << model.phases[k].name << " are stranded in another phase (no neighbour of their own "
                           "phase within the kernel support), above blowUp.maxStrandedFraction "
                           << bu.maxStrandedFraction << " of system/sphSchemes: the phases are interpenetrating, "
                           "the interface has broken down. For large density ratios use 'density continuity' in "
                           "constant/phaseProperties and a speed of sound of the light phase with rho c^2 well above "
                           "the heavy phase's pressure scale (see docs/stabilityMatrix.md); raise the threshold only "
                           "for a spray whose droplets are meant to be single particles. " << restart,
                           "sphSolver::checkStability");
    if (dtStable < bu.deltaTCollapse*dtReference)
        fatalError(msg() << "The stable time step has collapsed to " << dtStable << ", "
                   << dtStable/dtReference << " of its value " << dtReference << " at the start of the run "
                   "(blowUp.deltaTCollapse " << bu.deltaTCollapse << " in system/sphSchemes): a particle is "
                   "being accelerated without bound (max|a| = " << stats.maxA << "). Reduce C1..C4, or check "
                   "the walls and the initial state. " << restart, "sphSolver::checkStability");
}

} // namespace sph
