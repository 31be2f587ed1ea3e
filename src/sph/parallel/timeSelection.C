#include "timeSelection.H"
#include "error.H"

#include <cmath>
#include <sstream>

namespace sph
{

void addTimeOptions(argList& args)
{
    args.addOption("time", "ranges", "Select times: a comma-separated list of times and ranges, "
                   "e.g. '0.1,0.2' or '0.1:0.3' or ':0.2'");
    args.addBoolOption("latestTime", "Select the latest time only");
}

namespace
{
bool toScalar(const std::string& s, scalar& v)
{
    if (s.empty()) return false;
    std::istringstream is(s);
    is >> v;
    return !is.fail() && is.eof();
}
}

timeList selectTimes(const argList& args, const timeList& times, timeDefault deflt)
{
    if (times.empty()) return {};
    if (args.found("latestTime")) return {times.back()};
    if (!args.found("time")) return deflt == timeDefault::all ? times : timeList{times.front()};
    const std::string spec = args.option("time");
    std::vector<std::pair<scalar, scalar>> ranges;
    std::stringstream ss(spec);
    std::string item;
    while (std::getline(ss, item, ','))
    {
        const auto colon = item.find(':');
        scalar lo = -1e300, hi = 1e300;
        bool ok;
        if (colon == std::string::npos) { ok = toScalar(item, lo); hi = lo; }
        else
        {
            const std::string a = item.substr(0, colon), b = item.substr(colon + 1);
            ok = (a.empty() || toScalar(a, lo)) && (b.empty() || toScalar(b, hi)) && !(a.empty() && b.empty());
        }
        if (!ok)
            fatalError("-time '" + spec + "': '" + item + "' is neither a time nor a range a:b. Examples: "
                       "-time 0.1,0.2   -time 0.1:0.3   -time ':0.2'", args.executable());
        ranges.emplace_back(lo, hi);
    }
    timeList out;
    for (const auto& tn : times)
        for (const auto& [lo, hi] : ranges)
        {
            const scalar eps = 1e-12*std::max(1.0, std::abs(tn.first));
            if (tn.first >= lo - eps && tn.first <= hi + eps) { out.push_back(tn); break; }
        }
    if (out.empty())
    {
        std::string avail;
        for (const auto& tn : times) avail += " " + tn.second;
        fatalError("-time '" + spec + "' selects none of the written times:" + avail, args.executable());
    }
    return out;
}

} // namespace sph
