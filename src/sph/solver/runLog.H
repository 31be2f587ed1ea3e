/*---------------------------------------------------------------------------*\
  sph4foam: the log of a run (what tests, sphBenchmark and sphScaling parse).

Description
    Every logInterval steps, at write times and at the last step, a block:
        Time = <t>  (step <index>)
        deltaT = <dt>  limited by <what>
        Particles: fluid N  wall N  ghost N  pairs N
        max|U| = ..  max|a| = ..  rho/rho0 in [.., ..]  kinetic energy ..
        max|U| per phase: ... (Mach ..)          (several phases)
        Stranded in another phase: ...          (several phases, when any)
        Open boundaries: ... / mass in|out      (open boundaries)
        Boundary check: ...                     (fluid behind a wall or lost)
        Parallel: owned per rank .., halo .., communication .. % ..   (parallel)
        Progress <%>  ETA h:mm:ss
        ExecutionTime = <cpu> s  ClockTime = <wall> s
    Before the loop the threads (and ranks) and the memory per particle; after
    it the Run summary (us per particle-step per core), the wall check totals,
    each function object's timing, the Profile block (the loop's time per
    stage, passProfile.H) and the final ExecutionTime.
    The Parallel line's rates are since the previous block (max over the ranks).
\*---------------------------------------------------------------------------*/
#pragma once

#include "particleFields.H"
#include "runTime.H"
#include "sphModel.H"

#include <chrono>
#include <ostream>
#include <string>

namespace sph
{

class sphSolver;
class functionObjectList;

//- Wall-clock seconds since construction (the log's ClockTime)
class wallClock
{
public:
    double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
private:
    std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

//- Ranks other than the master write nothing to std::cout (their output is the master's)
void silenceOtherRanks();

//- "Threads: N (OMP_NUM_THREADS)" (and the ranks of a parallel run), then a blank line
void reportThreads(std::ostream& os);

class runLog
{
public:
    runLog(const wallClock& clock, const sphModel& model) : clock_(clock), model_(model) {}

    //- The memory line and "Starting time loop"; the loop's clock, counters and
    //  the solver's profile start
    void start(sphSolver& solver, const runTime& rt);

    //- Count a step of size dt just taken
    void countStep(scalar dt, const sphSolver& solver);
    label steps() const { return steps_; }

    //- The block of the step just counted, when it is due
    void step(const runTime& rt, const sphSolver& solver, const particleFields& P,
              const std::string& limitedBy, label nBalances);

    //- After the loop: Run summary, wall check, function objects' timing, Profile, End.
    //  Parallel: collective (the Profile's maximum over the ranks)
    void summary(const sphSolver& solver, const functionObjectList& functions) const;

private:
    void phaseLines(const sphSolver& solver) const;
    void openBoundaryLines(const sphSolver& solver) const;
    void parallelLine(const sphSolver& solver, const particleFields& P, label nBalances);

    const wallClock& clock_;
    const sphModel& model_;
    scalar tStart_ = 0, dtLast_ = 0;
    label steps_ = 0;
    double particleSteps_ = 0, loopClock0_ = 0;
    // the Parallel line's counters at the previous block
    double commAtLog_ = 0, wallAtLog_ = 0, haloAtLog_ = 0, haloWorkAtLog_ = 0;
    long long bytesAtLog_ = 0, haloBytesAtLog_ = 0;
    label stepsAtLog_ = 0;
};

} // namespace sph
