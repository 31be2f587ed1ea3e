/*---------------------------------------------------------------------------*\
  sph4foam: the open-boundary buffers of the solver (openBoundary.H has the
  patches and the per-point physics).

Description
    Buffer particles behind each inlet and outlet: their kinematics in the
    predictor and corrector, their state at the predicted positions from the
    fluid at their mirror points (bufferPass.C, mirrorExchange.H), the
    characteristic outlets' reference velocity, and the events after a step
    (openBoundaryEvents.C): inlet buffer -> fluid with a new buffer particle
    upstream, fluid -> outlet buffer, outlet buffer -> deleted or back to
    fluid. The mass counters and the reference velocities are the restart
    state (boundaryState).
\*---------------------------------------------------------------------------*/
#pragma once

#include "cellList.H"
#include "kernels.H"
#include "orderedSums.H"
#include "passDeclaration.H"
#include "sphModel.H"

#include <vector>

namespace sph
{

//- Mass through the open boundaries, cumulative since the solver was created:
//  [patch k of model.openBoundaries][phase]
struct openBoundaryCounters
{
    std::vector<std::vector<scalar>> in;        // inlet buffer -> fluid (at the marker)
    std::vector<std::vector<scalar>> toOutlet;  // fluid -> outlet buffer, minus the way back
    std::vector<std::vector<scalar>> out;       // deleted at the end of an outlet buffer
    std::vector<scalar> lost;                   // [phase] fluid removed after leaving the domain
};

inline constexpr passDeclaration bufferDecl
{
    "openBoundaryBuffers", haloField::p | haloField::velocity | haloField::V,
    haloField::p | haloField::rhop | haloField::V | haloField::velocity
};

class openBoundaryBuffers
{
public:
    //- The inlets' profile scale from the buffer particles of P
    openBoundaryBuffers(const sphModel& model, const particleFields& P);

    bool any() const { return !model_.openBoundaries.empty(); }

    std::vector<double> boundaryState() const;
    void setBoundaryState(const std::vector<double>& s);
    const openBoundaryCounters& counters() const { return counters_; }
    openBoundaryCounters& counters() { return counters_; }
    const std::vector<scalar>& inletScale() const { return inletScale_; }

    //- ramp(t) x inletScale of the patch
    scalar inletFactor(const openBoundaryPatch& ob, scalar t) const;

    //- Buffers' predicted positions (inlets: the mean profile; outlets: their velocity)
    void predict(particleFields& P, scalar dt, scalar time) const;
    //- Buffers' corrector (inlets: the profile at the end of the step)
    void correct(particleFields& P, scalar dt, scalar time) const;

    //- The buffers' p, rho, V and velocity at the predicted state at time t
    template<class K, int D>
    void bufferPass(const cellList& cells, particleFields& P, const boundKernel<K, D>& kern, scalar t);

    //- The characteristic outlets' reference velocity relaxes toward the
    //  buffer's mean extrapolated u_n (in id order over the ranks)
    void relaxReference(const particleFields& P, scalar dt);

    //- After the corrector (see openBoundaryEvents.C); may append particles
    //  (their sources in sourceOf) and mark deletions
    void events(particleFields& P, std::vector<std::uint8_t>& remove, std::vector<keyedTerm>& events,
                label& nextId, std::vector<std::size_t>& sourceOf, scalar time, label& nInletBackflow);

    //- Mirror points evaluated for another rank since the last call
    long long takeMirrorRequests() { const long long r = mirrorRequests_; mirrorRequests_ = 0; return r; }
    std::size_t bytes() const { return mirrorUn_.capacity()*sizeof(scalar); }

private:
    const sphModel& model_;
    std::vector<double> uRef_;          // per reference tile of the outlets (NaN: not yet seen)
    std::vector<scalar> mirrorUn_;      // per particle: extrapolated u_n of outlet buffers
    openBoundaryCounters counters_;
    std::vector<scalar> inletScale_;
    long long mirrorRequests_ = 0;
};

} // namespace sph
