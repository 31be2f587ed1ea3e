/*---------------------------------------------------------------------------*\
  sph4foam: the particle engine. All pair loops and their threading live here;
  the physics of a pair is in forces/ and boundaries/ as small inline pieces.

Description
    One step of the predictor-corrector (Monaghan 1989), one force evaluation
    per step:
        predictor   u* = u^n + dt/2 a^{n-1/2},  r* = r^n + dt/2 u^n
                    (continuity mode: rho* = rho^n + dt/2 (drho/dt)^{n-1/2})
        evaluate    sort by cell at r*, neighbour lists, density, wall
                    extrapolation, forces: a^{n+1/2} = a(r*, u*)
        corrector   u^{n+1} = u^n + dt a^{n+1/2}
                    r^{n+1} = r^n + dt/2 (u^n + u^{n+1})
                    (continuity mode: rho^{n+1} = rho^n + dt (drho/dt)^{n+1/2})
    Second order in dt (tested on a harmonic oscillator). The acceleration of the
    last evaluation is part of the state written with every time, so a restart
    continues bit for bit.

    The time step (paper Eq. 17) is computed from the state at the start of
    each step: min(C1 h/(|u| + c), C2 h^2/nu, C3 sqrt(rho h^3/(2 pi sigma)),
    C4 sqrt(h/|a|)), bounded by maxDeltaT; the limiting criterion is reported.

    Every summation runs over a particle's own neighbour list in list order, so
    results do not depend on the number of threads.
\*---------------------------------------------------------------------------*/
#pragma once

#include "cellList.H"
#include "particleFields.H"
#include "sphModel.H"

#include <cstdint>
#include <string>
#include <array>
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

//- Mass through the open boundaries, cumulative since the solver was created:
//  [patch k of model.openBoundaries][phase]
struct openBoundaryCounters
{
    std::vector<std::vector<scalar>> in;        // inlet buffer -> fluid (at the marker)
    std::vector<std::vector<scalar>> toOutlet;  // fluid -> outlet buffer, minus the way back
    std::vector<std::vector<scalar>> out;       // deleted at the end of an outlet buffer
    std::vector<scalar> lost;                   // [phase] fluid removed after leaving the domain
};

class sphSolver
{
public:
    sphSolver(const sphModel& model, particleFields& P);

    //- Accelerations at the current state (used when a case starts from time 0
    //  without an evaluated state)
    void initialise();

    //- Stable time step from the current state; limiter names the criterion
    scalar stableDeltaT(std::string& limiter) const;

    //- Advance the state by dt (from time(), which then advances by dt)
    void step(scalar dt);

    //- Physical time of the state (prescribed inlet profiles, ramps, outlet pressure)
    void setTime(scalar t) { time_ = t; }
    scalar time() const { return time_; }

    //- The next unique particle id (new inlet buffer particles); restart state
    void setNextId(label id) { nextId_ = id; }
    label nextId() const { return nextId_; }

    //- Open-boundary state a restart needs (the characteristic outlets' relaxed
    //  reference velocity, one per patch); empty: initialised from the particles
    //  and the cumulative mass counters, laid out as openBoundaryState
    std::vector<double> boundaryState() const;
    void setBoundaryState(const std::vector<double>& s);

    const openBoundaryCounters& boundaryCounters() const { return counters_; }

    //- Per open boundary: the factor on the inlet profile that makes the lattice
    //  columns of its buffer deliver rho0 Ubar A exactly (outlets: 1)
    const std::vector<scalar>& inletScale() const { return inletScale_; }

    //- Density and pressure at the current (not predicted) positions, for output
    void updateOutputFields();

    const stepStatistics& stats() const { return stats_; }

    //- Interface fields of the last evaluation (multiphase with surface tension or
    //  blending), indexed like the particles: curvature, colour gradient, distance
    const std::vector<scalar>& curvature() const { return kappa_; }
    Vec3 colourGradient(std::size_t i) const { return Vec3(gcx_[i], gcy_[i], gcz_[i]); }
    const std::vector<scalar>& interfaceDistance() const { return dist_; }
    const cellList& cells() const { return cells_; }

    //- Parallel runs: every rank's subdomain box (rank order; from the
    //  decomposition). Particles outside this rank's box migrate at the next
    //  evaluation. Results do not depend on the boxes (canonical order, exact
    //  or id-ordered reductions), so a rebalance changes no bit of the state.
    void setDecomposition(const std::vector<Vec3>& boxMin, const std::vector<Vec3>& boxMax);

    //- Per owned particle (after a step): an estimate of its work in the pair
    //  loops, 1 + its neighbour-list length (walls: a third of it); whole numbers.
    //  The load balancer's weight; empty before the first step.
    const std::vector<scalar>& costWeights() const { return cost_; }
    std::size_t bytesPerParticle() const;

    //- Blow-up detection after a step: NaN/inf states, Mach above blowUp.maxMach,
    //  a stable time step below blowUp.deltaTCollapse x dtReference. Throws a
    //  FatalError naming the cause, the fix and the last complete time.
    void checkStability(scalar dtStable, scalar dtReference, const std::string& lastWrite) const;


private:
    const sphModel& model_;
    particleFields& P_;
    cellList cells_;
    stepStatistics stats_;
    std::vector<std::uint8_t> nearWall_;

    //- What the force loop reads of a neighbour, packed
    struct packedState { scalar x, y, z, ux, uy, uz, p, V, rho, nu, dist, phase; };
    std::vector<packedState> pack_;
    //- per owned fluid particle: no fluid neighbour of its own phase (last force pass)
    std::vector<std::uint8_t> stranded_;

    // interface fields (multiphase): colour gradient, unit normal where it is
    // significant (else 0), curvature, sigma at the particle, distance to the
    // interface; indexed like the particles (owned and ghosts)
    std::vector<scalar> gcx_, gcy_, gcz_, nx_, ny_, nz_, kappa_, sigma_, dist_;
    //- the normals' smoothing passes: current and next colour gradient (x y z each)
    std::array<std::vector<scalar>, 6> smooth_;
    template<class K, int D> void interfacePass(const boundKernel<K, D>& kern);
    template<class K, int D> void curvaturePass(const boundKernel<K, D>& kern);
    std::vector<scalar> nuOf_, cOf_;

    void predict(scalar dt);
    void correct(scalar dt);
    void evaluate();                               // at the predicted state
    template<class K, int D> void evaluateT(const boundKernel<K, D>& kern);
    template<class K, int D> void densityStage(const boundKernel<K, D>& kern);   // sort .. buffers

    //- Call fn(boundKernel<K, D>) for the case's kernel and dimension: the one
    //  place where run-time selection meets the templated pair loops
    template<class Fn> void dispatch(Fn&& fn)
    {
        withKernel(model_.kernel, [&](auto K)
        {
            using Kern = decltype(K);
            if (model_.dim == 2) fn(boundKernel<Kern, 2>(model_.h));
            else fn(boundKernel<Kern, 3>(model_.h));
        });
    }
    template<class K, int D> void buildListsAndDensity(const boundKernel<K, D>& kern);
    template<class K, int D> void wallPass(const boundKernel<K, D>& kern);
    template<class K, int D> void forcePass(const boundKernel<K, D>& kern);
    void afterStep();
    //- Particle shifting (opt-in): grad C of the last force pass, per owned particle (x y z)
    std::vector<scalar> gradC_;
    void shiftParticles(scalar dt);
    //- Open boundaries: buffers' pressure, density and velocity at the predicted
    //  state (after the density pass), their kinematics, and the crossings
    template<class K, int D> void bufferPass(const boundKernel<K, D>& kern);
    void predictBuffers(scalar dt);
    void correctBuffers(scalar dt);
    struct keyedTerm;
    void openBoundaryEvents(std::vector<std::uint8_t>& remove, std::vector<keyedTerm>& events);
    bool hasBuffers_ = false;
    scalar time_ = 0, stageTime_ = 0;
    label nextId_ = 0;
    std::vector<double> uRef_;          // per reference tile of the outlets (NaN: not yet seen)
    std::vector<scalar> mirrorUn_;      // per particle: extrapolated u_n of outlet buffers
    openBoundaryCounters counters_;
    std::vector<scalar> inletScale_;
    scalar inletFactor(const openBoundaryPatch& ob, scalar t) const;   // ramp(t) x inletScale
    label fastestParticle() const;                 // id of the particle at stats_.maxMach (any rank)
    //- One term of a sum that feeds back into the state: added on every rank
    //  in (id, bin) order after a gather, so the result does not depend on the
    //  particles' order or the rank count
    struct keyedTerm { label id; std::int32_t bin, type; double v; };
    enum : std::int32_t { evLost = 0, evToOutlet = 1, evOut = 2, evIn = 3 };
    static void orderedSum(std::vector<keyedTerm>& terms, std::vector<scalar>& sums);
    //- Every rank's terms, sorted by (id, type, bin): the order orderedSum adds in
    static std::vector<keyedTerm> gatherInOrder(const std::vector<keyedTerm>& terms);
    //- The mirror-point sums at xm (openBoundary::mirrorSums), extrapolated by d
    template<class K, int D>
    bool mirrorValues(const boundKernel<K, D>& kern, const Vec3& xm, const scalar (&d)[3], int nf,
                      bool firstOrder, scalar (&out)[4]) const;
    void computeStatistics();
    std::vector<scalar> cost_;
    std::vector<std::size_t> sourceOf_;     // the inlet crossing each new particle of afterStep copies
    void measureCost();
    long long mirrorRequests_ = 0;          // this rank's, since the last statistics
};

} // namespace sph
