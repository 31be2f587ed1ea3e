#include "runTime.H"
#include "particleIO.H"

#include <cmath>
#include <limits>
#include <sstream>

namespace sph
{

namespace fs = std::filesystem;

runTime::runTime(const fs::path& caseDir)
    : case_(caseDir), dict_(dictionary::read(caseDir / "system" / "controlDict"))
{
    const dictionary& d = dict_;
    d.checkKeys({"application", "startFrom", "startTime", "stopAt", "endTime", "deltaT", "adjustTimeStep",
                 "writeControl", "writeInterval", "purgeWrite", "particleFormats", "timePrecision",
                 "timeFormat", "logInterval", "functions", "libs",
                 // accepted for OpenFOAM users, no effect on particle output
                 "writeFormat", "writePrecision", "writeCompression", "runTimeModifiable",
                 "maxCo", "maxAlphaCo", "maxDeltaT"});
    startFrom_ = d.getWord("startFrom", {"firstTime", "startTime", "latestTime"}, "latestTime");
    startTime_ = d.getOrDefault<scalar>("startTime", 0);
    stopAt_ = d.getWord("stopAt", {"endTime", "writeNow", "noWriteNow"}, "endTime");
    endTime_ = d.get<scalar>("endTime");
    deltaT0_ = d.get<scalar>("deltaT");
    if (!(deltaT0_ > 0))
        fatalIOError("deltaT must be positive", d.location("deltaT"), d.scopedKey("deltaT"));
    adjust_ = d.getOrDefault<bool>("adjustTimeStep", true);
    const word wc = d.getWord("writeControl", {"adjustableRunTime", "runTime", "timeStep"}, "adjustableRunTime");
    writeControl_ = wc == "timeStep" ? writeControlType::timeStep
                  : wc == "runTime" ? writeControlType::runTime : writeControlType::adjustableRunTime;
    writeInterval_ = d.get<scalar>("writeInterval");
    if (!(writeInterval_ > 0))
        fatalIOError("writeInterval must be positive", d.location("writeInterval"), d.scopedKey("writeInterval"));
    if (writeControl_ == writeControlType::timeStep && writeInterval_ != std::floor(writeInterval_))
        fatalIOError("writeInterval must be a whole number of steps with writeControl timeStep",
                     d.location("writeInterval"), d.scopedKey("writeInterval"));
    purge_ = d.getOrDefault<label>("purgeWrite", 0);
    if (purge_ < 0) fatalIOError("purgeWrite must be >= 0", d.location("purgeWrite"), d.scopedKey("purgeWrite"));
    precision_ = d.getOrDefault<int>("timePrecision", 6);
    logInterval_ = d.getOrDefault<int>("logInterval", 10);
    if (logInterval_ < 1) fatalIOError("logInterval must be >= 1", d.location("logInterval"), d.scopedKey("logInterval"));
    vtp_ = false;
    for (const word& f : d.getOrDefault<std::vector<word>>("particleFormats", {"vtkhdf", "vtp"}))
    {
        if (f == "vtp") vtp_ = true;
        else if (f != "vtkhdf")
            fatalIOError("Unknown particle format '" + f + "'", d.location("particleFormats"),
                         d.scopedKey("particleFormats"), {"vtkhdf", "vtp"});
    }
    if (d.found("timeFormat")) d.getWord("timeFormat", {"general"});
    if (!(endTime_ > startTime_) && startFrom_ == "startTime")
        fatalIOError("endTime must be later than startTime", d.location("endTime"), d.scopedKey("endTime"));
}

std::string runTime::selectStartTime(const std::vector<std::pair<scalar, std::string>>& times) const
{
    if (times.empty())
        fatalError("No time directory with particles in " + case_.string()
                   + ": run sphSetParticles to create the initial particles", "runTime::selectStartTime");
    if (startFrom_ == "latestTime") return times.back().second;
    if (startFrom_ == "firstTime") return times.front().second;
    for (const auto& [t, name] : times)
        if (std::abs(t - startTime_) <= 1e-12*std::max(1.0, std::abs(t))) return name;
    std::string avail;
    for (const auto& tn : times) avail += " " + tn.second;
    fatalIOError(msg() << "startTime " << startTime_ << " is not a written time. Written times:" << avail,
                 dict_.location("startTime"), dict_.scopedKey("startTime"));
}

void runTime::setTime(scalar t, label index)
{
    time_ = t;
    index_ = index;
    startOfRun_ = t;
    writeNow_ = false;
    lastName_ = timeName(t);
    lastTime_ = t;
}

bool runTime::running() const
{
    const scalar eps = 1e-12*std::max(1.0, std::abs(endTime_));
    return time_ < endTime_ - eps;
}

scalar runTime::nextWriteTime() const
{
    const scalar k = std::floor(time_/writeInterval_ + 1e-9) + 1;
    return std::min(k*writeInterval_, endTime_);
}

scalar runTime::adjustDeltaT(scalar dt) const
{
    if (!adjust_) dt = deltaT0_;
    else if (index_ == 0) dt = std::min(dt, deltaT0_);   // the first step of a simulation, not of a restart
    const scalar target = writeControl_ == writeControlType::adjustableRunTime ? nextWriteTime() : endTime_;
    const scalar remaining = target - time_;
    if (remaining <= 0) return dt;
    const scalar n = std::ceil(remaining/dt - 1e-9);
    return n <= 1 ? remaining : (adjust_ ? remaining/n : dt);
}

void runTime::checkWriteInterval(scalar dtStable) const
{
    if (writeControl_ == writeControlType::timeStep || !(writeInterval_ < 0.01*dtStable)) return;
    fatalIOError(msg() << "writeInterval " << writeInterval_ << " is below the stable time step " << dtStable
                 << ": every step would write a time directory ("
                 << std::ceil((endTime_ - time_)/writeInterval_) << " of them to endTime " << endTime_ << ")"
                 << (writeControl_ == writeControlType::adjustableRunTime
                         ? ", and the writes would shorten the time step by a factor " : "")
                 << (writeControl_ == writeControlType::adjustableRunTime ? timeName(dtStable/writeInterval_, 3) : "")
                 << ". Raise writeInterval to " << dtStable << " or more, or use writeControl timeStep",
                 dict_.location("writeInterval"), dict_.scopedKey("writeInterval"));
}

std::string runTime::limitedBy(scalar dt, scalar dtStable, const std::string& limiter) const
{
    const std::string stable = timeName(dtStable, 3);
    if (!adjust_) return "fixed deltaT of system/controlDict (stable: " + stable + ", " + limiter + ")";
    if (index_ == 0 && dt >= deltaT0_ && deltaT0_ < dtStable)
        return "deltaT of system/controlDict on the first step (stable: " + stable + ", " + limiter + ")";
    if (!(dt < dtStable)) return limiter;
    const bool toWrite = writeControl_ == writeControlType::adjustableRunTime && nextWriteTime() < endTime_;
    return limiter + ", shortened from " + stable + " to hit the " + (toWrite ? "write" : "end") + " time";
}

void runTime::advance(scalar dt)
{
    const scalar target = writeControl_ == writeControlType::adjustableRunTime ? nextWriteTime() : endTime_;
    const scalar before = time_;
    time_ += dt;
    ++index_;
    if (std::abs(time_ - target) <= 1e-9*dt) time_ = target;   // snapped onto an aligned step
    const scalar eps = 1e-12*std::max(1.0, std::abs(time_));
    switch (writeControl_)
    {
        case writeControlType::timeStep:
            writeNow_ = index_ % label(writeInterval_) == 0;
            break;
        default:
            writeNow_ = std::floor(time_/writeInterval_ + 1e-9) > std::floor(before/writeInterval_ + 1e-9);
    }
    if (time_ >= endTime_ - eps) writeNow_ = true;
}

std::string runTime::timeName(scalar t, int precision)
{
    std::ostringstream os;
    os.precision(precision);
    os << t;
    return os.str();
}

std::string runTime::timeName(scalar t) const
{
    return timeName(t, precision_);
}

std::string runTime::writeTimeName(scalar t)
{
    // OpenFOAM's rule: more digits when the name would equal the previous write's
    std::string name = timeName(t, precision_);
    for (int p = precision_ + 1; p <= 17 && name == lastName_ && t != lastTime_; ++p) name = timeName(t, p);
    lastName_ = name;
    lastTime_ = t;
    return name;
}

std::vector<std::string> runTime::purgeable(const std::vector<std::pair<scalar, std::string>>& times) const
{
    std::vector<std::string> candidates;
    if (purge_ <= 0) return candidates;
    for (const auto& [t, name] : times)
        if (t > startOfRun_) candidates.push_back(name);
    if (label(candidates.size()) <= purge_) return {};
    candidates.resize(candidates.size() - std::size_t(purge_));
    return candidates;
}

} // namespace sph
