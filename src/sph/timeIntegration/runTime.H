/*---------------------------------------------------------------------------*\
  sph4foam: run control from system/controlDict.

Description
    Start and end times, write scheduling, time names and purging, with
    OpenFOAM's keywords:

        application     sphFoam;
        startFrom       latestTime;     // firstTime | startTime | latestTime
        startTime       0;
        stopAt          endTime;        // endTime | writeNow | noWriteNow
        endTime         0.2;
        deltaT          1e-4;           // bound on the first step (time index 0); the step if adjustTimeStep no
        adjustTimeStep  yes;            // time step from the stability criteria (Eq. 17)
        writeControl    adjustableRunTime;  // adjustableRunTime | runTime | timeStep
        writeInterval   0.01;
        purgeWrite      0;              // keep only the newest N times (0: keep all)
        particleFormats (vtkhdf vtp);   // vtkhdf always (restart state); vtp adds .vtp + .pvd
        timePrecision   6;
        logInterval     10;             // steps between log lines
        functions       { }

    adjustableRunTime shortens the steps before a write time so that the write
    happens exactly at it (as OpenFOAM's adjustTimeStep does); runTime writes at
    the first step at or past it. Write times are multiples of writeInterval.
\*---------------------------------------------------------------------------*/
#pragma once

#include "dictionary.H"
#include "primitives.H"

#include <filesystem>
#include <string>
#include <vector>

namespace sph
{

class runTime
{
public:
    enum class writeControlType { adjustableRunTime, runTime, timeStep };

    runTime(const std::filesystem::path& caseDir);

    const std::filesystem::path& casePath() const { return case_; }
    const dictionary& controlDict() const { return dict_; }

    //- Choose the start time among the written times; returns its directory name
    std::string selectStartTime(const std::vector<std::pair<scalar, std::string>>& times) const;

    void setTime(scalar t, label index);
    scalar value() const { return time_; }
    label timeIndex() const { return index_; }
    scalar endTime() const { return endTime_; }
    scalar startTime() const { return startTime_; }
    bool adjustTimeStep() const { return adjust_; }
    scalar deltaT0() const { return deltaT0_; }
    int logInterval() const { return logInterval_; }
    bool writeVtp() const { return vtp_; }
    label purgeWrite() const { return purge_; }
    bool stopAtEndTime() const { return stopAt_ == "endTime"; }
    const std::string& stopAt() const { return stopAt_; }

    bool running() const;

    //- Limit a stable step so that writes and the end time are hit exactly
    //  (adjustableRunTime); returns the step to take
    scalar adjustDeltaT(scalar dtStable) const;
    //- Stop when the write interval, not the physics, would set the time step: a
    //  writeInterval far below the stable step writes every step, each 1/N of it
    void checkWriteInterval(scalar dtStable) const;

    //- What limits the step dt = adjustDeltaT(dtStable) (called before advance):
    //  the stability criterion, and apart from it the shortening to land on the
    //  write or end time, e.g. "acoustic (C1), shortened from 2.1e-05 to hit the
    //  write time"; a fixed deltaT says so
    std::string limitedBy(scalar dt, scalar dtStable, const std::string& limiter) const;

    //- Advance by dt (snapping onto the write/end time when the step was aligned)
    void advance(scalar dt);

    //- Does the time just reached require a write?
    bool writeTime() const { return writeNow_; }

    //- Time directory name of a time (OpenFOAM's general format, timePrecision
    //  digits, more digits when needed to tell it from the previous write)
    std::string timeName(scalar t) const;
    static std::string timeName(scalar t, int precision);

    //- Name for a write at t: timeName, with more digits if needed to differ from
    //  the previous write's name
    std::string writeTimeName(scalar t);

    //- The oldest written times beyond purgeWrite (never the start time): those to
    //  remove (removeTimes, which rewrites the indices first)
    std::vector<std::string> purgeable(const std::vector<std::pair<scalar, std::string>>& times) const;

private:
    std::filesystem::path case_;
    dictionary dict_;
    std::string startFrom_, stopAt_;
    scalar startTime_ = 0, endTime_ = 0, deltaT0_ = 0, writeInterval_ = 0;
    writeControlType writeControl_ = writeControlType::adjustableRunTime;
    bool adjust_ = true, vtp_ = true;
    label purge_ = 0;
    int precision_ = 6, logInterval_ = 10;

    scalar time_ = 0;
    label index_ = 0;
    bool writeNow_ = false;
    scalar startOfRun_ = 0;
    std::string lastName_;
    scalar lastTime_ = 0;

    scalar nextWriteTime() const;
};

} // namespace sph
