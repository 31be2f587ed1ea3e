// The neighbour loops of pointBins (clusterLabelling.H): inline for the callers' lambdas
#pragma once

namespace sph
{

template<class F>
void pointBins::forNear(const Vec3& p, F&& f) const
{
    if (cellKey_.empty()) return;
    const int nz = dim_ == 3 ? 1 : 0;
    for (int oz = -nz; oz <= nz; ++oz)
        for (int oy = -1; oy <= 1; ++oy)
            for (int ox = -1; ox <= 1; ++ox)
            {
                const std::int64_t c = findCell(keyOf(p, ox, oy, oz));
                if (c < 0) continue;
                for (std::uint32_t k = cellStart_[c]; k < cellStart_[c + 1]; ++k)
                    if (within(p, pts_[order_[k]])) f(order_[k]);
            }
}

template<class F>
void pointBins::forPairs(F&& f) const
{
    // half of the stencil: the cell itself (pairs k < l) and the neighbours whose
    // offset is lexicographically positive (z, then y, then x)
    const int nz = dim_ == 3 ? 1 : 0;
    const std::size_t nCells = cellKey_.size();
    for (std::size_t c = 0; c < nCells; ++c)
    {
        const std::uint32_t b = cellStart_[c], e = cellStart_[c + 1];
        for (std::uint32_t k = b; k < e; ++k)
            for (std::uint32_t l = k + 1; l < e; ++l)
                if (within(pts_[order_[k]], pts_[order_[l]])) f(order_[k], order_[l]);
        const Vec3& p = pts_[order_[b]];
        for (int oz = 0; oz <= nz; ++oz)
            for (int oy = (oz > 0 ? -1 : 0); oy <= 1; ++oy)
                for (int ox = (oz > 0 || oy > 0 ? -1 : 1); ox <= 1; ++ox)
                {
                    const std::int64_t c2 = findCell(keyOf(p, ox, oy, oz));
                    if (c2 < 0) continue;
                    for (std::uint32_t k = b; k < e; ++k)
                        for (std::uint32_t l = cellStart_[c2]; l < cellStart_[c2 + 1]; ++l)
                            if (within(pts_[order_[k]], pts_[order_[l]])) f(order_[k], order_[l]);
                }
    }
}

} // namespace sph
