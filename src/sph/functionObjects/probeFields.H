/*---------------------------------------------------------------------------*\
  sph4foam: what probes and volumeProbes share: the fields they sample, their
  output files in OpenFOAM's probes format, and rank-independent sums.

Description
    Fields (entry 'fields'), from the fluid particles (walls and open-boundary
    buffers are not sampled):
        alpha.<phase>   volume fraction of the phase
        U               velocity of the mixture (all phases)
        U.<phase>       velocity of one phase
        p               pressure of the mixture
        p.<phase>       pressure of one phase
    A particle's volume is m/rho (the written state, so that -postProcess
    reproduces a run's rows).

    Files, one per field, as OpenFOAM's probes write them (readers of
    OpenFOAM probe files read them):
        postProcessing/<name>/<startTime>/<field>
        # Probe 0 (0.1 0.05 0)              (volumeProbes: # Region 0 <name> ...)
        # Probe 1 (0.2 0.05 0)
        #       Probe             0             1
        #        Time
                    0         0.998             1
                1e-05  (0.1 0 -0.02)  (0 0 0)     (a vector: (x y z))
    Columns right-aligned in 13 characters, values with 10 significant digits,
    nan where a value is not defined (no particle to sample); flushed per row.

    Sums over particles go through exactSums (exactSum.H): each rank adds its
    owned particles' terms and the totals are exact, so a row is the same bit
    for bit on 1, 2 or 3 ranks and in -postProcess.
\*---------------------------------------------------------------------------*/
#pragma once

#include "exactSum.H"
#include "functionObject.H"

#include <fstream>
#include <string>
#include <vector>

namespace sph
{

struct probeField
{
    enum class kind { alpha, U, p };
    word name;
    kind what = kind::alpha;
    int phase = -1;                 // -1: the mixture (U, p)
};

//- The entry 'fields' of d checked against the model's phases (fatal on an
//  unknown field or phase, naming the entry and listing the valid names)
std::vector<probeField> readProbeFields(const dictionary& d, const sphModel& model);

//- Per-particle sums in groups, one exactSums each with its own bound (a
//  volume, a mass, a momentum do not share a scale); bounds are reduced to the
//  same value on every rank
class groupedSums
{
public:
    //- nSlots per group; localBound[g]: this rank's max |term| of group g
    groupedSums(std::size_t nSlots, std::vector<double> localBound);
    exactSums& operator[](std::size_t g) { return groups_[g]; }
    const exactSums& operator[](std::size_t g) const { return groups_[g]; }
    //- A zero copy for one thread, and adding it back
    groupedSums emptyCopy() const;
    void add(const groupedSums& o);
    void reduce();
private:
    groupedSums() = default;
    std::vector<exactSums> groups_;
};

//- A function object that samples fields at columns (points, regions) and
//  writes them as OpenFOAM's probes do: one file per field
class fieldSampler : public functionObject
{
public:
    fieldSampler(const word& name, const dictionary& d) : functionObject(name, d), dict_(d) {}
    //- Opens the files, writes their headers, and the start row (writesAtStart)
    void start(const runState& s) override;
    //- The values of each field (fields_) at each column: scalars in .x, vectors in full
    virtual std::vector<std::vector<Vec3>> sample(const runState& s) const = 0;

protected:
    void write(const runState& s) override;
    //- The lines naming the columns ("# Probe 0 (x y z)"), one per column
    virtual std::vector<std::string> columnHeader() const = 0;

    dictionary dict_;
    std::vector<probeField> fields_;    // set by check()

private:
    std::vector<std::ofstream> files_;
};

//- OpenFOAM's column width of probe files (precision 6 + 7)
constexpr int probeColumnWidth = 13;

//- A point as OpenFOAM writes it: (x y z)
std::string foamVector(const Vec3& v);

} // namespace sph
