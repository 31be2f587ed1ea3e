// sph4foam: order-independent sums over the ranks (orderedSums.H).
#include "orderedSums.H"
#include "Pstream.H"

#include <algorithm>

namespace sph
{

std::vector<keyedTerm> gatherInOrder(const std::vector<keyedTerm>& terms)
{
    std::vector<keyedTerm> all = Pstream::allGather(terms);
    std::sort(all.begin(), all.end(), [](const keyedTerm& a, const keyedTerm& b)
    { return a.id != b.id ? a.id < b.id : (a.type != b.type ? a.type < b.type : a.bin < b.bin); });
    return all;
}

void orderedSum(std::vector<keyedTerm>& terms, std::vector<scalar>& sums)
{
    terms = gatherInOrder(terms);
    for (const keyedTerm& t : terms) sums.at(std::size_t(t.bin)) += t.v;
}

} // namespace sph
