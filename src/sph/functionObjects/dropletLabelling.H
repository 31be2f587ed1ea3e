/*---------------------------------------------------------------------------*\
  sph4foam: the droplets of one phase's particles at one time, on any number
  of ranks (the labelling behind the droplets and sliceStatistics function
  objects; their Usage blocks are in droplets.H and sliceStatistics.H).

Description
    The fluid particles of the phase are connected when closer than
    connectionDistance x dx (clusterLabelling.H). In parallel each rank takes
    ghost copies of the other ranks' particles within that distance of its own
    bounding box (Pstream::allGather of the boxes, allToAllBytes), labels its
    particles and ghosts, and gives every local component the smallest particle
    id among its members; the ranks then exchange the labels of the shared
    particles (owner <-> ghost) and lower them to the minimum until no label
    changes (an exact reduceSum of the changes as the stop test). A particle's
    final label is the smallest id of its cluster: the same on any rank count.

    Each cluster's sums are taken on one rank over its particles sorted by id:
    a cluster that crosses no processor boundary (no ghost in it, none of it a
    ghost elsewhere) where it is, the others on a home rank (label mod nProcs)
    that their particles are sent to. The figures do not depend on how the
    particles were split (rather than exactSums: the sphericity needs all of a
    cluster's positions and its centre together anyway). The rows, with their
    ids, then go to the master, which writes them. The labelling runs on one
    thread per rank.

    Per droplet (clusters of at least minParticles particles), paper section 2.4
    and FORMULATION.md section 5, V_i = m_i/rho_i (2D: per unit depth):
        V        sum V_i
        centre   sum m_i x_i / sum m_i        (mass-weighted)
        U        sum m_i u_i / sum m_i
        d        (6 V/pi)^(1/3); 2D: the equivalent circle (4 V/pi)^(1/2)
        sphericity  the fraction of V inside the sphere (2D circle) of diameter
                 d centred on the centre: sum of V_i over the particles with
                 |x_i - centre| <= d/2, divided by V (paper Fig. 5: 1 for a
                 compact round droplet, small for a ligament)
        key      md5 of the droplet's particle ids sorted ascending, each as
                 8 bytes little-endian int64, concatenated; 32 lower-case hex
                 characters (python: hashlib.md5(np.sort(ids).astype('<i8').tobytes()))
    Clusters of fewer than minParticles particles are dismissed and counted.

    Periodic directions (the setup's domain) are followed: particles are
    connected across a periodic face by the minimum-image distance (the
    connection distance must not exceed half a periodic length: a FOAM FATAL IO
    error on connectionDistance), and in parallel a rank's ghosts include the
    periodic images of the particles near its box (from any rank, itself too:
    the minimum image pairs them). A droplet cut by a periodic face is one.
    Its centre, sphericity and axial extent come from its positions unwrapped
    along each periodic direction: the period is cut at the widest gap between
    the particles' wrapped coordinates (a droplet inside the box, spanning less
    than half the period, is taken as it is), so the droplet is contiguous; the
    centre written is wrapped back into the box. A droplet whose coordinates
    along a periodic direction leave no gap wider than the connection distance
    around the period (an intact periodic column, or a ligament that spans it)
    has no unique centre along it: there its positions are the minimum images
    from its smallest-id particle (within half a period of it), the centre is
    theirs (wrapped), and wrapsPeriod has the direction's bit set (1 x, 2 y,
    4 z). The intact length is the unwrapped axial extent (sMax - sMin): across
    a periodic face it is measured through the face, and for a droplet that
    wraps the axis' period it is at most that period. sliceStatistics counts a
    droplet in the slice of its (wrapped) centre.
\*---------------------------------------------------------------------------*/
#pragma once

#include "clusterLabelling.H"
#include "dictionary.H"
#include "functionObject.H"
#include "geometry.H"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace sph
{

//- What defines the droplets: the entries phase, connectionDistance, minParticles
//  and intactLength of a droplets or sliceStatistics dictionary
struct dropletOptions
{
    word phaseName;
    int phase = -1;
    scalar connectionDistance = 1.5;        // in dx
    label minParticles = 5;
    //- intactLength: the clusters that touch a patch (a particle within the
    //  connection distance of one of its particles) or lie partly in a region
    bool intact = false;
    word patchName;
    int patch = -1;
    std::shared_ptr<geometry> region;
    Vec3 axis{0, 0, 1};

    //- The entries (checked; the phase and patch names against the model in resolve)
    static dropletOptions read(const dictionary& d, bool withIntactLength);
    //- Names to indices, with FOAM FATAL IO errors naming the entry
    void resolve(const sphModel& model);

private:
    dictionary dict_;                       // kept for the locations of resolve's errors
};

struct dropletRow
{
    label minId = 0;                        // the row's label: its smallest particle id
    label n = 0;
    scalar V = 0, M = 0, d = 0, sphericity = 0;
    Vec3 centre, U;
    bool touches = false;                   // intactLength: touches the patch or region
    scalar sMin = 0, sMax = 0;              // extent along the intactLength axis
    std::array<char, 32> key{};
    std::uint8_t wrapsPeriod = 0;           // bits 1 x, 2 y, 4 z: no unique centre along it
    std::vector<label> ids;                 // sorted
};

//- One labelled time; rows on the master only, sorted by minId; totals on every rank
struct dropletFrame
{
    std::vector<dropletRow> rows;
    label nDismissed = 0, nDismissedParticles = 0;
    scalar volume() const;                  // of the rows (master), in row order
    //- intactLength: the axial extent of the largest touching droplet (most
    //  particles, then the smallest minId); 0 if none touches
    scalar intactLength() const;
};

dropletFrame labelDroplets(const runState& s, const dropletOptions& o);

//- The model's periodic directions as the labelling sees them (z not in 2D)
periodicBox labellingBox(const sphModel& model);

//- The md5 key of sorted ids (the byte form above), in hex
std::array<char, 32> dropletKey(const std::vector<label>& sortedIds);

} // namespace sph
