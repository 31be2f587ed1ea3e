/*---------------------------------------------------------------------------*\
  sph4foam: function objects (controlDict 'functions'), OpenFOAM style.

Description
    A function object observes the run: after every time step (in-run) or on
    every written time (sphFoam -postProcess). Each one is selected by 'type'
    from a registry and writes its data under
        <case>/postProcessing/<name>/<startTime>/<file>.dat
    as OpenFOAM does: '#' header lines, then one tab-separated row per write.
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
    | type          | openBoundaryFlux                             | -        |
    | writeControl  | timeStep, writeTime or runTime               | timeStep |
    | writeInterval | steps or seconds between rows                | 1        |
    | enabled       | switch the object off without removing it    | yes      |

    Parallel runs (the rule for every function object): write() and start()
    run on every rank with that rank's particles; totals are reduced through
    Pstream (exact for counts, min and max; sums of doubles that only go into
    a file may use Pstream::reduceSumLog); files are opened by the master only
    (openFile gives the other ranks a stream that discards what is written).
\*---------------------------------------------------------------------------*/
#pragma once

#include "dictionary.H"
#include "particleFields.H"
#include "sphModel.H"

#include <filesystem>
#include <fstream>
#include <memory>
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
};

class functionObject
{
public:
    functionObject(const word& name, const dictionary& d);
    virtual ~functionObject() = default;

    const word& name() const { return name_; }

    //- Once at the start of a run (or of -postProcess), at the start time
    virtual void start(const runState& s) = 0;
    //- After a step; isWriteTime: the solver writes this time
    void afterStep(const runState& s, bool isWriteTime);
    //- -postProcess: on one written time (in time order)
    virtual void postProcessTime(const runState& s) { write(s); }

    //- The registered type names
    static std::vector<word> types();
    static std::unique_ptr<functionObject> New(const word& name, const dictionary& d);

protected:
    //- Write a row (called when writeControl says so)
    virtual void write(const runState& s) = 0;
    //- <case>/postProcessing/<name>/<startTime>/<file>, opened for appending
    std::ofstream& openFile(const runState& s, const std::string& file, const std::string& startTimeName);

    word name_;
    word writeControl_ = "timeStep";
    scalar writeInterval_ = 1;
    label lastStepWritten_ = -1;
    scalar nextWrite_ = 0;
    std::ofstream file_;
};

class functionObjectList
{
public:
    //- From controlDict's 'functions' (absent: none)
    functionObjectList(const dictionary& controlDict);
    std::size_t size() const { return objects_.size(); }
    void start(const runState& s) { for (auto& f : objects_) f->start(s); }
    void afterStep(const runState& s, bool isWriteTime) { for (auto& f : objects_) f->afterStep(s, isWriteTime); }
    void postProcessTime(const runState& s) { for (auto& f : objects_) f->postProcessTime(s); }
    const std::vector<std::unique_ptr<functionObject>>& objects() const { return objects_; }
private:
    std::vector<std::unique_ptr<functionObject>> objects_;
};

} // namespace sph
