/*---------------------------------------------------------------------------*\
  sph4foam: the diagnostics of a step: statistics over all ranks and the
  blow-up checks.

Description
    computeStatistics: counts, extrema and the kinetic energy of the owned
    particles, reduced over the ranks (counts and extrema exactly, the kinetic
    energy, a logged figure, in MPI's order). checkStability: NaN/inf states,
    particles leaving a closed domain, Mach above blowUp.maxMach, stranded
    phases, a collapsed time step; each a FatalError naming the cause, the fix
    and the last complete time. fastestParticle: the id at the maximum Mach.
\*---------------------------------------------------------------------------*/
#pragma once

#include "particleFields.H"
#include "sphModel.H"

#include <cstdint>
#include <string>
#include <vector>

namespace sph
{

struct stepStatistics
{
    label nFluid = 0, nWall = 0, nGhost = 0;
    label nInletBuffer = 0, nOutletBuffer = 0;
    label nInletBackflow = 0;       // fluid particles inside an inlet's buffer (flowing back)
    std::size_t nPairs = 0;
    label nInsideWalls = 0;         // fluid particles behind a wall surface after this step
    label nThroughWallLayer = 0;    // ... and past the first wall-particle layer (dx/2 deep)
    label nWallCrossingsTotal = 0;  // sums over steps of the two
    label nThroughWallLayerTotal = 0;
    label nEscapedTotal = 0;        // particles removed because they left the domain
    scalar maxU = 0, maxA = 0;
    scalar minRho = 0, maxRho = 0;  // over fluid, relative to the phase rho0
    scalar kineticEnergy = 0;
    scalar maxMach = 0;             // max |u|/c over fluid particles (c of their phase)
    label nNonFinite = 0;           // fluid particles with a NaN or infinite state
    label firstNonFinite = -1;      // ... the lowest id among them
    //- fluid particles that left the domain box this step other than through an
    //  open boundary, while blowUp.leavingDomain is stop (the run stops on them),
    //  and the one with the lowest id: where it left, and how fast
    struct leaver
    {
        long long id = -1;
        int phase = 0, face = 0;    // face 2 d + (0 min, 1 max) of the domain box
        double x = 0, y = 0, z = 0, ux = 0, uy = 0, uz = 0;
    };
    label nLeftStep = 0;
    leaver firstLeaver;
    std::vector<scalar> maxUOfPhase;    // max |u| of the fluid particles of each phase
    //- per phase: particles with fluid neighbours but none of their own phase
    //  (stranded in another phase: phase penetration), and the phase's count
    std::vector<label> nStranded, nOfPhase;
    // parallel runs: ghosts from other ranks, and mirror points of this rank's
    // buffers evaluated by another rank (totals over the ranks)
    label nRemoteGhosts = 0, nMirrorRequestsTotal = 0;
};

//- The statistics of the owned particles after a step; stranded: per owned
//  fluid particle (momentum pass), cOf: each phase's speed of sound,
//  mirrorRequests: this rank's since the last statistics
void computeStatistics(const sphModel& model, const particleFields& P, const std::vector<std::uint8_t>& stranded,
                       const std::vector<scalar>& cOf, long long mirrorRequests, stepStatistics& stats);

//- The id of a fluid particle at Mach maxMach (the lowest index on its rank; any rank)
label fastestParticle(const particleFields& P, const std::vector<scalar>& cOf, scalar maxMach);

void checkStability(const sphModel& model, const particleFields& P, const stepStatistics& stats,
                    const std::vector<scalar>& cOf, scalar time, scalar dtStable, scalar dtReference,
                    const std::string& lastWrite);

} // namespace sph
