// sph4foam: the halo refresh of the declared fields (passDeclaration.H).
#include "passDeclaration.H"

#include <utility>

namespace sph
{

namespace
{
using fieldPtrs = std::array<std::vector<scalar>*, haloField::count>;

template<std::size_t... I>
void updateFirst(cellList& cells, const fieldPtrs& v, std::index_sequence<I...>)
{
    cells.updateGhosts(*v[I]...);
}

//- updateGhosts with the first n of v: one call, one message per neighbour rank
template<std::size_t... N>
void updateN(cellList& cells, const fieldPtrs& v, std::size_t n, std::index_sequence<N...>)
{
    using fn = void (*)(cellList&, const fieldPtrs&);
    static constexpr fn table[] = {[](cellList& c, const fieldPtrs& f)
                                   { updateFirst(c, f, std::make_index_sequence<N + 1>{}); }...};
    table[n - 1](cells, v);
}
}

void haloTracker::refresh(std::uint32_t fields)
{
    fieldPtrs v{};
    std::size_t n = 0;
    for (std::size_t i = 0; i < haloField::count; ++i)
        if (((fields >> i) & 1u) && table_[i]) v[n++] = table_[i];
    if (n) updateN(cells_, v, n, std::make_index_sequence<haloField::count>{});
    stale_ &= ~fields;
}

} // namespace sph
