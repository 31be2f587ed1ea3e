/*---------------------------------------------------------------------------*\
  sph4foam: sums that feed back into the state, independent of particle order
  and rank count.

Description
    A keyedTerm is one term of such a sum; gatherInOrder collects every rank's
    terms sorted by (id, type, bin), and orderedSum adds them on every rank in
    that order: the same bits with any number of threads or ranks.
\*---------------------------------------------------------------------------*/
#pragma once

#include "primitives.H"

#include <cstdint>
#include <vector>

namespace sph
{

struct keyedTerm { label id; std::int32_t bin, type; double v; };

//- The event types of the mass counters (the type of their keyedTerms)
enum : std::int32_t { evLost = 0, evToOutlet = 1, evOut = 2, evIn = 3 };

//- Every rank's terms, sorted by (id, type, bin): the order orderedSum adds in
std::vector<keyedTerm> gatherInOrder(const std::vector<keyedTerm>& terms);

//- sums[bin] += v over every rank's terms in (id, type, bin) order; terms
//  becomes that gathered list
void orderedSum(std::vector<keyedTerm>& terms, std::vector<scalar>& sums);

} // namespace sph
