/*---------------------------------------------------------------------------*\
  sph4foam: function object droplets, the droplets of one phase by connected-
  component labelling, one table per labelled step, and the intact length.

Description
    Every labelled step (as writeControl says, the start time included when it
    would label there; with sphFoam -postProcess every selected written time)
    the fluid particles of the phase are labelled into clusters: two are
    connected when at most connectionDistance x dx apart. Clusters of fewer than minParticles particles are dismissed (and
    counted); the others are droplets. The definitions (volume, centre,
    velocity, equivalent diameter, sphericity, md5 key) are in
    dropletLabelling.H; the table is the same bit for bit on any rank count.

    Output, under postProcessing/<name>/<startTime>/:

    droplets_<timeIndex>.h5 (HDF5, one per labelled step, written atomically:
    a hidden temporary, then renamed; HDF5 rather than CSV for the particle ids,
    8 bytes each and exact, and the same bytes for the same table: no time
    stamps), n droplets in rows sorted by their smallest particle id:
        time [1], timeIndex [1] (int64)
        key         (n) fixed-length strings of 32 bytes, the md5 in hex
        nParticles  (n) int64
        volume      (n) [m3; 2D: m2 per unit depth]
        diameter    (n) [m] equivalent sphere (2D: circle)
        centre      (n, 3), velocity (n, 3)   mass-weighted
        sphericity  (n) in [0, 1]
        touches     (n) uint8: 1 if the droplet touches the intactLength patch
                    or region (0 without intactLength)
        wrapsPeriod (n) uint8: bits 1 x, 2 y, 4 z set where the droplet wraps
                    that periodic direction (no unique centre: dropletLabelling.H);
                    absent in tables written before it (read as 0)
        offsets     (n + 1) int64, ids (sum of nParticles) int64: droplet k's
                    particle ids, sorted, are ids[offsets[k]:offsets[k+1]] (CSR)
        nDismissed [1], dismissedParticles [1] (int64), intactLength [1]
        phase [1] (string), connectionDistance [1] (in dx), minParticles [1],
        dimension [1], dx [1]
    Python: sph4foam.droplets.read_droplet_table(path).

    droplets.dat, one row per labelled step:
        Time  timeIndex  nDroplets  nDismissed  dismissedParticles  volume  intactLength
    volume: of the droplets (dismissed clusters left out); intactLength: the
    axial extent (max - min of x.axis/|axis| over its particles) of the largest
    droplet (most particles) that touches the patch (one of its particles
    within the connection distance of a particle of the patch: wall or buffer
    particles carry their patch) or the region (one of its particles inside);
    0 when none touches or without intactLength (of two as large, the one with
    the smaller smallest id).
    Periodic faces are followed: a droplet across one is one droplet, its
    centre (wrapped into the box), sphericity and axial extent from its
    unwrapped positions (dropletLabelling.H).
    Cost: about 1 us of CPU per particle of the phase and labelling (3D,
    tests/bench/benchDroplets.C), a third of a 3D time step's: every 50 steps
    it adds under 1 % to a run.

Usage (system/controlDict)
    functions
    {
        drops
        {
            type                droplets;
            phase               water;
            connectionDistance  1.5;        // in dx
            minParticles        5;
            writeControl        timeStep;
            writeInterval       50;
            intactLength
            {
                patch   nozzle;             // or: region { type box; min (..); max (..); }
                axis    (0 0 1);
            }
        }
    }

    | keyword            | description                                         | default  |
    | type               | droplets                                            | -        |
    | phase              | the phase whose particles are labelled              | -        |
    | connectionDistance | largest distance of connected particles, in dx      | 1.5      |
    |                    | (at most half a periodic length of the domain)      |          |
    | minParticles       | smaller clusters are dismissed (and counted)        | 5        |
    | intactLength       | patch NAME or region {geometry}, and axis (vector)  | none     |
    | writeControl       | timeStep, writeTime or runTime                      | timeStep |
    | writeInterval      | steps or seconds between labellings                 | 1        |
    | enabled            | switch the object off without removing it           | yes      |
\*---------------------------------------------------------------------------*/
#pragma once

#include "dropletLabelling.H"
#include "functionObject.H"

#include <filesystem>

namespace sph
{

class droplets : public functionObject
{
public:
    droplets(const word& name, const dictionary& d);
    //- The phase and the intactLength patch or region against the case
    void check(const runState& s) override;
    void start(const runState& s) override;

protected:
    void write(const runState& s) override;

private:
    dropletOptions options_;
    std::filesystem::path dir_;
};

//- Write a droplet table (the layout above) atomically; the master calls it
void writeDropletTable(const std::filesystem::path& file, const runState& s, const dropletOptions& o,
                       const dropletFrame& f);

} // namespace sph
