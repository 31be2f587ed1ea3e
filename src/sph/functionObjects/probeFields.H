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
    reproduces a run's rows). In-run, on a written time, the pressure is that
    of the written state; between written times it is the pressure of the
    step's last evaluation (at its predicted state: the solver evaluates the
    current state only to write it).

    Files, one per field, as OpenFOAM's probes write them (readers of
    OpenFOAM probe files read them):
        postProcessing/<name>/<startTime>/<field>
        # Probe 0 (0.1 0.05 0)              (volumeProbes: # Region 0 <name> ...)
        # Probe 1 (0.2 0.05 0)
        #           Probe                 0                 1
        #            Time
                        0             0.998                 1
                    1e-05                 (0.1 0 -0.02)                 (0 0 0)
    as OpenFOAM (v1912) writes them with writePrecision 10: columns
    right-aligned in 17 characters (precision + 7; a vector's width is that of
    its opening bracket), nan where a value is not defined (no particle to
    sample); flushed per row. Unlike OpenFOAM's, whose first row is after the
    first step, the start time has a row too (when the writeControl writes
    there: functionObject.H), so that -postProcess over the written times
    gives the in-run file.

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

//- The particles sampled: fluid (not walls, not open-boundary buffers)
constexpr auto sampledKind = std::int32_t(particleKind::fluid);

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
    //- fn(i, sums) for every i in [0, n) over the threads, each adding into its
    //  own zero copy; the copies added back and the ranks reduced (exact in any split)
    template<class Fn> void addOver(std::size_t n, Fn&& fn)
    {
        #pragma omp parallel
        {
            groupedSums mine = emptyCopy();
            #pragma omp for schedule(static)
            for (std::size_t i = 0; i < n; ++i) fn(i, mine);
            #pragma omp critical
            add(mine);
        }
        reduce();
    }
private:
    groupedSums() = default;
    std::vector<exactSums> groups_;
};

//- The sums of groupedSums laid out per column (point, region) k and phase j:
//  slot k nPhases + j (a vector group: 3 slots from 3 (k nPhases + j))
class phaseTotals
{
public:
    phaseTotals(const groupedSums& s, std::size_t nPhases) : s_(s), nP_(nPhases) {}
    //- Group g at column k of a phase (-1: the mixture, the phases' sums added in
    //  phase order: as rank-independent as they are); c: a vector group's component
    scalar operator()(std::size_t g, std::size_t k, int phase, int c = -1) const
    {
        auto one = [&](std::size_t j) { const std::size_t slot = k*nP_ + j; return s_[g].value(c < 0 ? slot : 3*slot + c); };
        if (phase >= 0) return one(std::size_t(phase));
        scalar t = 0;
        for (std::size_t j = 0; j < nP_; ++j) t += one(j);
        return t;
    }
private:
    const groupedSums& s_;
    std::size_t nP_;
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

//- The digits of probe files (functionObject::openStream's precision) and
//  OpenFOAM's column width for them: precision + 7
constexpr int probePrecision = 10;
constexpr int probeColumnWidth = probePrecision + 7;

//- A point as OpenFOAM writes it: (x y z)
std::string foamVector(const Vec3& v);

} // namespace sph
