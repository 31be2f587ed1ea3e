/*---------------------------------------------------------------------------*\
  sph4foam: function object volumeProbes, fields averaged over regions.

Description
    For each region, over the fluid particles b whose position is inside it:
        alpha.<phase> = sum_{b in phase} V_b / |region|
        U             = sum_b m_b u_b / sum_b m_b            (mass-weighted, all phases)
        U.<phase>     = the same over the phase's particles
        p             = sum_b V_b p_b / sum_b V_b            (volume-weighted, all phases)
        p.<phase>     = the same over the phase's particles
    V_b = m_b/rho_b; |region| its analytic volume (2D: area). U and p are nan
    in a region with no (such) particle; alpha is 0 there. alpha counts whole
    particles: on a lattice of spacing dx its error is that of counting the
    lattice points inside the region, about (surface x dx/2)/|region| at most,
    much less when the surface cuts the lattice at random (the tests measure it).

    Regions (membership by src/sph/geometry where it has the shape):
        box       min, max                clipped to the domain box
        cylinder  point1, point2, radius  3D; must lie inside the domain box
        annulus   point1, point2, innerRadius, outerRadius (a ring) 3D; inside
        slice     point, normal, thickness: |(x - point).normal| < thickness/2,
                  clipped to the domain box (its volume: the exact volume of
                  the slab inside the box)
    In 2D a region is a figure in the xy-plane (z ignored): box and slice
    (cylinder and annulus are 3D shapes: a 2D ring around a circular column is
    not one of them).

    One file per field (OpenFOAM's probes format, probeFields.H), a column
    per region, the regions named in the header:
        postProcessing/<name>/<startTime>/<field>
        # Region 0 ring annulus volume 1.178e-05
    Rows, and when they are written, as for probes (probes.H).

Usage (system/controlDict)
    functions
    {
        rings
        {
            type            volumeProbes;
            fields          (alpha.water U.water p);
            writeControl    timeStep;
            writeInterval   10;
            regions
            {
                ring  { type annulus; point1 (0.02 0.02 0); point2 (0.02 0.02 0.04);
                        innerRadius 0.008; outerRadius 0.015; }
                inlet { type box; min (0 0 0); max (0.01 0.04 0.04); }
                cut   { type slice; point (0.03 0 0); normal (1 0 0); thickness 0.004; }
            }
        }
    }

    | keyword       | description                                      | default  |
    | type          | volumeProbes                                     | -        |
    | fields        | alpha.<phase>, U, U.<phase>, p, p.<phase>        | -        |
    | regions       | named regions (above), in the order of columns   | -        |
    | writeControl  | timeStep, writeTime or runTime                   | timeStep |
    | writeInterval | steps or seconds between rows                    | 1        |
    | enabled       | switch the object off without removing it        | yes      |

    Fatal at the start, before anything is written: a region with a
    non-positive size (radius, thickness, max <= min), one outside the domain
    box (or, for cylinder and annulus, reaching out of it), an unknown field,
    a phase that does not exist.
\*---------------------------------------------------------------------------*/
#pragma once

#include "geometry.H"
#include "probeFields.H"

#include <memory>

namespace sph
{

class volumeProbes : public fieldSampler
{
public:
    volumeProbes(const word& name, const dictionary& d);
    void check(const runState& s) override;
    std::vector<std::vector<Vec3>> sample(const runState& s) const override;

    //- Volume of {x in [lo, hi] : |(x - point).n| < thickness/2} in dim
    //  dimensions, n a unit vector (exact: inclusion-exclusion over the corners)
    static scalar slabVolume(const Vec3& lo, const Vec3& hi, const Vec3& point, const Vec3& n,
                             scalar thickness, int dim);

protected:
    std::vector<std::string> columnHeader() const override;

private:
    struct region
    {
        word name, type;
        std::unique_ptr<geometry> shape;        // box, cylinder, annulus
        Vec3 point, normal;                     // slice
        scalar halfThickness = 0;
        scalar volume = 0;
        Vec3 lo{-1e300, -1e300, -1e300}, hi{1e300, 1e300, 1e300};   // bounds: a cheap test first
        bool inside(const Vec3& x) const;
    };
    void readRegion(const word& name, const dictionary& r, const runState& s);

    std::vector<region> regions_;
};

} // namespace sph
