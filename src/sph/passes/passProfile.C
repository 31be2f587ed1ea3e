// sph4foam: the log's Profile block (passProfile.H).
#include "passProfile.H"
#include "Pstream.H"

#include <algorithm>
#include <iomanip>
#include <vector>

namespace sph
{

const char* stageName(stage s)
{
    static constexpr const char* names[] =
    {
        "predict", "sort+migrate", "ghosts", "lists+density", "buffers", "colourGradient",
        "smoothing", "curvature", "walls", "momentum", "halo", "correct", "events", "statistics",
        "timeStep", "loadBalance", "log", "output", "functionObjects"
    };
    static_assert(sizeof(names)/sizeof(names[0]) == std::size_t(stage::count), "a name per stage");
    return names[int(s)];
}

void passProfile::report(std::ostream& os, double loopSeconds, double particleSteps, int cores) const
{
    double inStages = 0;
    for (double s : seconds_) inStages += s;
    const double other = std::max(loopSeconds - inStages, 0.0);
    // the maximum over the ranks of every stage, other and the loop; the calls
    // tell which stages ran on any rank
    std::vector<double> mx(seconds_.begin(), seconds_.end());
    mx.push_back(other);
    mx.push_back(loopSeconds);
    for (long long c : calls_) mx.push_back(double(c));
    const bool par = Pstream::parRun();
    if (par) Pstream::reduceMax(mx);

    const double perPs = particleSteps > 0 ? 1e6*cores/particleSteps : 0;
    const auto flags = os.flags();
    const auto prec = os.precision();
    os << "Profile: stage  seconds  % of loop  us per particle-step per core" << (par ? "  max rank s" : "") << "\n";
    auto row = [&](const char* name, double s, double sMax)
    {
        os << "    " << std::left << std::setw(16) << name << std::right << std::defaultfloat
           << std::setprecision(6) << std::setw(12) << s << std::fixed << std::setprecision(1) << std::setw(8)
           << 100*s/std::max(loopSeconds, 1e-300) << std::defaultfloat << std::setprecision(4)
           << std::setw(12) << s*perPs;
        if (par) os << std::setprecision(6) << std::setw(12) << sMax;
        os << "\n";
    };
    for (int k = 0; k < nStages; ++k)
        if (mx[nStages + 2 + k] > 0) row(stageName(stage(k)), seconds_[k], mx[k]);
    row("other", other, mx[nStages]);
    row("loop", loopSeconds, mx[nStages + 1]);
    os.flags(flags);
    os.precision(prec);
}

} // namespace sph
