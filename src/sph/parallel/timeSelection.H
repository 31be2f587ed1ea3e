/*---------------------------------------------------------------------------*\
  sph4foam: OpenFOAM's time selection for utilities (-time, -latestTime).

Description
    -time 'ranges': a comma-separated list of times and ranges, "0.1,0.2",
    "0.1:0.3" (inclusive), ":0.2", "0.4:"; -latestTime: the last written time.
    Without either: 'deflt' (all times, or only the first).
\*---------------------------------------------------------------------------*/
#pragma once

#include "argList.H"
#include "primitives.H"

#include <string>
#include <utility>
#include <vector>

namespace sph
{

using timeList = std::vector<std::pair<scalar, std::string>>;

enum class timeDefault { all, first };

//- Declare -time and -latestTime on args (before parse)
void addTimeOptions(argList& args);

//- The selected times of 'times' (sorted); fatal on a malformed -time
timeList selectTimes(const argList& args, const timeList& times, timeDefault deflt);

} // namespace sph
