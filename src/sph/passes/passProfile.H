/*---------------------------------------------------------------------------*\
  sph4foam: where the time of a run goes, stage by stage (the log's Profile
  block, printed after the Run summary).

Description
    Wall-clock seconds of every stage of the time loop, summed over the run:
    the step's (predict, sort+migrate, ghosts, list build with the density,
    open-boundary buffers, colour gradient, normal smoothing, curvature, wall
    pass, momentum pass, halo refreshes, correct, events, statistics with the
    blow-up check) and the loop's (time-step control, load balance, log,
    output writes, function objects). Two steady_clock reads per stage and
    step: about 0.12 us a stage, 2 us a step of 16 stages, against
    milliseconds a step (0.03 % of a 20 000-particle 2D step at 0.3 us per
    particle-step); the clock is only read, so no result changes. Only the
    outermost open stage counts: the density and wall passes an output write
    runs (updateOutputFields) are the write's time. The halo refreshes of
    the passes the solver runs are "halo"; normal smoothing refreshes its own
    (they are in "smoothing"), the ghosts' set-up is "ghosts".

    The block (runLog::summary):
        Profile: stage  seconds  % of loop  us per particle-step per core
            predict      0.0123   1.2   0.0031
            ...
            other        ...          (the loop's time outside every stage)
            loop         ...
    Stages that never ran are left out. In parallel the seconds are the
    master rank's and a last column "max rank s" holds the maximum over the
    ranks, reduced once, at the end; us per particle-step per core counts
    every core (ranks x threads), as the Run summary does, so the column sums
    to its figure.

Usage
    profile.time(stage::momentum, [&] { momentumPass(...); });
    const scalar dt = profile.time(stage::timeStep, [&] { return next(); });
\*---------------------------------------------------------------------------*/
#pragma once

#include <array>
#include <chrono>
#include <ostream>

namespace sph
{

enum class stage : int
{
    predict, sortMigrate, ghosts, density, buffers, colourGradient, normalSmoothing, curvature,
    walls, momentum, halo, correct, events, statistics, timeStep, loadBalance, log, output,
    functionObjects, count
};

//- The stage's name in the Profile block (one word)
const char* stageName(stage s);

class passProfile
{
public:
    //- Run fn as stage s; its wall time counts unless another stage is open
    template<class Fn> decltype(auto) time(stage s, Fn&& fn)
    {
        const lap l(*this, s);
        return fn();
    }

    //- Forget what was timed (the loop starts)
    void reset() { *this = passProfile(); }

    double seconds(stage s) const { return seconds_[int(s)]; }
    long long calls(stage s) const { return calls_[int(s)]; }

    //- The Profile block. Parallel: collective (every rank calls it, once).
    //  loopSeconds: this rank's loop time; cores: ranks x threads.
    void report(std::ostream& os, double loopSeconds, double particleSteps, int cores) const;

private:
    using clock = std::chrono::steady_clock;
    static constexpr int nStages = int(stage::count);

    //- One stage's interval; the outermost open one is recorded at its end
    struct lap
    {
        lap(passProfile& p, stage s) : p_(p), s_(s), outer_(p.depth_++ == 0)
        {
            if (outer_) t0_ = clock::now();
        }
        ~lap()
        {
            if (outer_)
            {
                p_.seconds_[int(s_)] += std::chrono::duration<double>(clock::now() - t0_).count();
                ++p_.calls_[int(s_)];
            }
            --p_.depth_;
        }
        lap(const lap&) = delete;
        lap& operator=(const lap&) = delete;

        passProfile& p_;
        stage s_;
        bool outer_;
        clock::time_point t0_;
    };

    std::array<double, nStages> seconds_{};
    std::array<long long, nStages> calls_{};
    int depth_ = 0;
};

} // namespace sph
