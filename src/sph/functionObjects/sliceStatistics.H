/*---------------------------------------------------------------------------*\
  sph4foam: function object sliceStatistics, spray statistics per axial slice
  (paper section 2.4: SMD on slices), from the droplets of one phase.

Description
    The droplets are those of the droplets function object (the same entries
    phase, connectionDistance and minParticles; the same labelling code,
    dropletLabelling.H). Along the axis, s = (x - origin).axis/|axis|, the
    slices are [edges[k], edges[k+1]); per slice and labelled step:
        count   the droplets whose centre lies in the slice
        alpha   liquid volume fraction: the volume sum V_i (V_i = m_i/rho_i) of
                all the phase's fluid particles in the slice (dismissed
                clusters too) divided by the slice volume = thickness x area;
                area given, or else the domain box's cross-section normal to
                the axis, which must then be a coordinate direction (2D: the
                domain's width, per unit depth)
        SMD     Sauter mean diameter sum d^3 / sum d^2 of the droplets counted
                (0 where count is 0)
        U       the droplets' volume-weighted mean velocity sum V U / sum V
                (0 where count is 0)
    Across a periodic face: a droplet cut by it counts once, in the slice of its
    centre (computed from its unwrapped positions and wrapped back into the
    box, dropletLabelling.H); alpha takes every particle where it is.
    The particle volumes are summed with exactSums (exactSum.H) and the droplet
    figures on the master in the droplets' (smallest id) order: the same bit for
    bit on any rank count.

    Output: postProcessing/<name>/<startTime>/sliceStatistics.dat, one row per
    slice and labelled step (a long table: filter on the slice column):
        Time  slice  sMin  sMax  count  alpha  SMD  Ux  Uy  Uz

Usage (system/controlDict)
    functions
    {
        spray
        {
            type            sliceStatistics;
            phase           water;
            connectionDistance 1.5;     // in dx
            minParticles    5;
            origin          (0 0 0);
            axis            (0 0 1);
            nSlices         10;         // and range, or: edges (0 0.01 0.02 0.05);
            range           (0 0.03);
            area            1e-4;       // optional [m2; 2D: m]
            writeControl    timeStep;
            writeInterval   50;
        }
    }

    | keyword            | description                                        | default  |
    | type               | sliceStatistics                                    | -        |
    | phase              | the phase whose droplets are counted               | -        |
    | connectionDistance | as droplets, in dx                                 | 1.5      |
    | minParticles       | as droplets                                        | 5        |
    | origin             | origin of the axial coordinate s                   | (0 0 0)  |
    | axis               | the slices' normal (need not be unit)              | -        |
    | edges              | increasing slice edges in s (or nSlices and range) | -        |
    | nSlices, range     | nSlices equal slices over range (sMin sMax)        | -        |
    | area               | cross-section of a slice                           | domain's |
    | writeControl       | timeStep, writeTime or runTime                     | timeStep |
    | writeInterval      | steps or seconds between rows                      | 1        |
\*---------------------------------------------------------------------------*/
#pragma once

#include "dropletLabelling.H"
#include "functionObject.H"

namespace sph
{

class sliceStatistics : public functionObject
{
public:
    sliceStatistics(const word& name, const dictionary& d);
    //- The phase, and the axis when the slice area is the domain's
    void check(const runState& s) override;
    void start(const runState& s) override;

protected:
    void write(const runState& s) override;

private:
    void read(const dictionary& d);
    //- The slice of axial coordinate s, or -1 outside every slice
    int sliceOf(scalar s) const;

    dropletOptions options_;
    dictionary dict_;
    Vec3 origin_, axis_;
    std::vector<scalar> edges_;
    scalar area_ = 0;
};

} // namespace sph
