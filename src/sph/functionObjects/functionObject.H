/*---------------------------------------------------------------------------*\
  sph4foam: function objects (controlDict 'functions'), OpenFOAM style.

Description
    A function object observes the run: after every time step (in-run) or on
    every written time (sphFoam -postProcess). Each one is selected by 'type'
    from functionObjectTable, to which its .C file adds it, and writes its data under
        <case>/postProcessing/<name>/<startTime>/<file>
    as OpenFOAM does: '#' header lines, then one row per write (openBoundaryFlux:
    massFlow.dat, tab-separated; probes and volumeProbes: a file per field in
    OpenFOAM's probes layout, probeFields.H; droplets: an HDF5 table per
    labelled step and droplets.dat, droplets.H; sliceStatistics: one long
    table, sliceStatistics.H; meshProjection writes OpenFOAM fields into the
    time directories of its mesh case instead, meshProjection.H).
    A restart starts a new <startTime> directory, so nothing written before is
    overwritten; a file is appended and flushed after every row, so a killed run
    keeps every complete row.

Usage (system/controlDict)
    functions
    {
        flux
        {
            type            openBoundaryFlux;
            writeControl    timeStep;       // timeStep | writeTime | runTime
            writeInterval   100;            // steps (timeStep) or seconds (runTime)
        }
    }

    | keyword       | description                                  | default  |
    | type          | openBoundaryFlux, probes, volumeProbes,      | -        |
    |               | meshProjection, droplets, sliceStatistics    |          |
    | writeControl  | timeStep, writeTime or runTime               | timeStep |
    | writeInterval | steps or seconds between rows                | 1        |
    | enabled       | switch the object off without removing it    | yes      |
    |               | (-postProcess -func NAME runs it anyway)     |          |

Post-processing (sphFoam -postProcess)
    sphFoam -postProcess [-func NAME] [-funcs '(a b)'] [-dict FILE]
                         [-time RANGES | -latestTime]

    Runs the function objects on written times, in time order, and exits;
    in serial (one whole particles.hdf per time; no -parallel).
        -func NAME     only the object NAME of the 'functions' dictionary (once:
                       for several, -funcs)
        -funcs '(a b)' only these (-func and -funcs together: the union);
                       an unknown name is fatal and lists the valid ones
        -dict FILE     the 'functions' of FILE (absolute, or relative to the
                       case) instead of system/controlDict's; FILE must hold a
                       'functions' dictionary (as in OpenFOAM, where it is merged
                       into controlDict)
        -time RANGES   times and ranges, '0.1,0.2', '0.1:0.3', ':0.2', '0.4:'
        -latestTime    the last written time only
    Without -time or -latestTime: every written time.

    start() runs on the first selected time, which need not be the case's
    first: the object's files go to postProcessing/<name>/<firstSelectedTime>/
    (as a restart's do) and what is measured since the start (openBoundaryFlux's
    rates and balance) is measured since that time. Each later selected time
    calls postProcessTime(), which writes a row whatever the writeControl.
    Sampling objects (probes, volumeProbes) also write a row at the first
    selected time. So -postProcess reproduces, row for row and digit for
    digit, the in-run file of a run that wrote its rows on the same times (e.g.
    writeControl writeTime), when it starts from the in-run start time.
    A run writes to its log, at its end, one line per object:
        functionObject <name>: <calls> calls, <rows> rows, <seconds> s
    (calls: start and every step or time; seconds: wall time inside the object,
    on the master rank) so that the cost of each object is visible.

    Parallel runs (the rule for every function object): write() and start()
    run on every rank with that rank's particles; totals are reduced through
    Pstream (exact for counts, min and max; sums of doubles through exactSums,
    exactSum.H, so that a file is the same bit for bit on any rank count, as
    probes and volumeProbes do; openBoundaryFlux's masses, a monitor, use
    Pstream::reduceSumLog); files are opened by the master only (openFile and
    openStream give the other ranks a stream that discards what is written).
\*---------------------------------------------------------------------------*/
#pragma once

#include "dictionary.H"
#include "runTimeSelection.H"
#include "particleFields.H"
#include "sphModel.H"

#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <vector>

namespace sph
{

class sphSolver;

//- What a function object sees of the run
struct runState
{
    const std::filesystem::path& caseDir;
    const sphModel& model;
    const particleFields& P;        // owned particles [0, nOwned)
    scalar time = 0;
    label timeIndex = 0;
    //- cumulative open-boundary counters, laid out as openBoundaryState (openBoundary.H)
    const std::vector<double>& boundaryState;
    //- sphFoam -postProcess (on written times), not a run
    bool postProcess = false;
};

class functionObject
{
public:
    functionObject(const word& name, const dictionary& d);
    virtual ~functionObject() = default;

    const word& name() const { return name_; }

    //- The entries against the case (domain, phases), before any object
    //  starts: a bad entry is fatal before anything is written
    virtual void check(const runState&) {}
    //- Once at the start of a run (or of -postProcess), at the start time
    virtual void start(const runState& s) = 0;
    //- After a step; isWriteTime: the solver writes this time
    void afterStep(const runState& s, bool isWriteTime);
    //- -postProcess: on one written time after the first (in time order)
    virtual void postProcessTime(const runState& s) { write(s); ++nRows_; }

    //- Rows written so far (for the log's timing line)
    label nRows() const { return nRows_; }

    //- The registered type names
    static std::vector<word> types();
    static std::unique_ptr<functionObject> New(const word& name, const dictionary& d);

protected:
    //- Write a row (called when writeControl says so)
    virtual void write(const runState& s) = 0;
    //- <case>/postProcessing/<name>/<startTime>/<file>, opened for appending
    std::ofstream& openFile(const runState& s, const std::string& file, const std::string& startTimeName);
    //- Another file of the same directory (an object writing several files),
    //  opened like openFile's; the write clock is not reset
    std::ofstream openStream(const runState& s, const std::string& file, const std::string& startTimeName) const;
    //- runTime control: the next row at start + writeInterval (openFile calls it)
    void startWriteClock(const runState& s);
    //- Whether a sampling object writes a row at its start time: always in
    //  -postProcess; in-run when its writeControl would write there (timeStep:
    //  the time index a multiple of writeInterval; writeTime, runTime: yes)
    bool writesAtStart(const runState& s) const;
    //- Write a row at the start (when writesAtStart), counted
    void writeStartRow(const runState& s);

    word name_;
    word writeControl_ = "timeStep";
    scalar writeInterval_ = 1;
    label lastStepWritten_ = -1;
    scalar nextWrite_ = 0;
    label nRows_ = 0;
    std::ofstream file_;
};

//- The types of 'type': each type's .C file adds itself (functionObjectTable::add<T>)
using functionObjectTable = runTimeSelection<functionObject, const word&, const dictionary&>;

class functionObjectList
{
public:
    //- From the 'functions' of a dictionary (controlDict, or -postProcess -dict's
    //  file; absent: none). select non-empty: only the objects of these names,
    //  enabled or not; a name that 'functions' does not hold is fatal (naming its
    //  file and entry, listing the valid names)
    explicit functionObjectList(const dictionary& controlDict, const std::vector<word>& select = {});
    std::size_t size() const { return objects_.size(); }
    void start(const runState& s);
    void afterStep(const runState& s, bool isWriteTime);
    void postProcessTime(const runState& s);
    const std::vector<std::unique_ptr<functionObject>>& objects() const { return objects_; }
    //- One line per object: "functionObject <name>: <calls> calls, <rows> rows, <s> s"
    void reportTiming(std::ostream& os) const;
private:
    //- Run fn on object k, timed
    template<class Fn> void timed(std::size_t k, Fn&& fn);
    std::vector<std::unique_ptr<functionObject>> objects_;
    std::vector<double> seconds_;
    std::vector<label> calls_;
};

} // namespace sph
